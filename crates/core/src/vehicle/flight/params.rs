//! Flight-model coefficients and settings, read from the `params.json` layout of the
//! gliderflight reference folder (`model`, `steady_state`, `dynamic`, `constants`), and
//! gliderflight's parameterisations of the wing lift slope `aw` and induced drag `Cd1`.

use serde::{Deserialize, Serialize};

use super::FlightError;

/// A coefficient that is either given or estimated by gliderflight's parameterisation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Estimable {
    /// A given value.
    Value(f64),
    /// The word `"estimate"`.
    Word(EstimateWord),
}

/// The only word accepted in place of a number.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum EstimateWord {
    /// Use the parameterisation.
    #[serde(rename = "estimate")]
    Estimate,
}

/// The `model` block: glider coefficients in SI units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelBlock {
    /// Glider mass (kg).
    pub mg: f64,
    /// Glider volume at the surface (m³).
    #[serde(rename = "Vg")]
    pub vg: f64,
    /// Parasite drag coefficient.
    #[serde(rename = "Cd0")]
    pub cd0: f64,
    /// Lift slope of the hull (rad⁻¹).
    pub ah: f64,
    /// Wing aspect ratio.
    #[serde(rename = "AR")]
    pub ar: f64,
    /// Wing sweep (degrees).
    #[serde(rename = "Omega_deg")]
    pub omega_deg: f64,
    /// Wing surface (m²).
    #[serde(rename = "S")]
    pub s: f64,
    /// Osborne span efficiency.
    #[serde(rename = "eOsborne")]
    pub e_osborne: f64,
    /// Induced drag of the hull (rad⁻²).
    #[serde(rename = "Cd1_hull")]
    pub cd1_hull: f64,
    /// Hull compressibility (Pa⁻¹).
    pub epsilon: f64,
    /// Wing lift slope (rad⁻¹) or `"estimate"`.
    pub aw: Estimable,
    /// Induced drag coefficient (rad⁻²) or `"estimate"`.
    #[serde(rename = "Cd1")]
    pub cd1: Estimable,
}

/// The `steady_state` block.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SteadyBlock {
    /// Density that turns pressure into depth in the depth rate (kg m⁻³).
    pub rho0: f64,
}

/// The `dynamic` block.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DynamicBlock {
    /// Density that turns pressure into depth in the depth rate (kg m⁻³).
    pub rho0: f64,
    /// Added mass along the glider's axis, as a fraction of `mg`.
    pub k1: f64,
    /// Added mass across the glider's axis, as a fraction of `mg`.
    pub k2: f64,
    /// Accepted and unused, as in gliderflight 1.2.1.
    #[serde(default)]
    pub dt: Option<f64>,
    /// Angle of attack up to which lift is linear (degrees).
    pub alpha_linear_deg: f64,
    /// Stall angle (degrees); gliderflight 1.2.1 ignores its argument and uses 90.
    pub alpha_stall_deg: f64,
    /// Pressure-sensor depth (m, as `pressure < this × 10⁴ Pa`) taken as the surface.
    pub max_depth_considered_surface: f64,
    /// Accepted for layout parity; the record is always integrated as one interval
    /// (gliderflight with `max_CPUs = 1`).
    #[serde(default, rename = "max_CPUs")]
    pub max_cpus: Option<u32>,
}

/// The whole `params.json`. Keys starting with `_` and the `units` block are notes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlightParams {
    /// Glider coefficients.
    pub model: ModelBlock,
    /// Steady-model settings.
    pub steady_state: SteadyBlock,
    /// Dynamic-model settings.
    pub dynamic: DynamicBlock,
}

impl FlightParams {
    /// Parses the reference folder's `params.json` layout.
    ///
    /// ```
    /// let p = glider_core::vehicle::flight::FlightParams::from_json(
    ///     include_str!("../../../../../tests/data/flight/slocum_params.json")).unwrap();
    /// let c = p.coefficients().unwrap();
    /// assert!((c.aw_per_rad - 3.7342698372847303).abs() < 1e-15);
    /// assert!((c.cd1_per_rad2 - 10.492635453419751).abs() < 1e-14);
    /// ```
    pub fn from_json(text: &str) -> Result<Self, FlightError> {
        serde_json::from_str(text).map_err(|e| FlightError::Params(e.to_string()))
    }

    /// The coefficients, with `aw` and `Cd1` estimated where asked, validated.
    pub fn coefficients(&self) -> Result<Coefficients, FlightError> {
        let m = &self.model;
        let omega_rad = m.omega_deg * core::f64::consts::PI / 180.;
        let aw = match m.aw {
            Estimable::Value(v) => v,
            Estimable::Word(_) => aw_estimate(m.ar, omega_rad),
        };
        let cd1 = match m.cd1 {
            Estimable::Value(v) => v,
            Estimable::Word(_) => cd1_estimate(aw, m.e_osborne, m.ar, m.cd1_hull),
        };
        let c = Coefficients {
            mg_kg: m.mg,
            vg_m3: m.vg,
            cd0: m.cd0,
            ah_per_rad: m.ah,
            aw_per_rad: aw,
            cd1_per_rad2: cd1,
            s_m2: m.s,
            epsilon_per_pa: m.epsilon,
        };
        c.validate()?;
        Ok(c)
    }

    /// The dynamic model's settings, validated.
    pub fn dynamic_settings(&self) -> Result<DynamicSettings, FlightError> {
        let d = &self.dynamic;
        let s = DynamicSettings {
            rho0_kgm3: d.rho0,
            k1: d.k1,
            k2: d.k2,
            alpha_linear_rad: d.alpha_linear_deg * core::f64::consts::PI / 180.,
            alpha_stall_rad: d.alpha_stall_deg * core::f64::consts::PI / 180.,
            surface_depth_m: d.max_depth_considered_surface,
            ..DynamicSettings::default()
        };
        positive("dynamic.rho0", s.rho0_kgm3)?;
        non_negative("dynamic.k1", s.k1)?;
        non_negative("dynamic.k2", s.k2)?;
        non_negative("dynamic.max_depth_considered_surface", s.surface_depth_m)?;
        Ok(s)
    }
}

/// gliderflight's `awEstimate`: `2π AR / (2 + sqrt(AR² (1 + tan² Ω) + 4))`.
pub fn aw_estimate(ar: f64, omega_rad: f64) -> f64 {
    let tan = libm::tan(omega_rad);
    2. * core::f64::consts::PI * ar / (2. + libm::sqrt(ar * ar * (1. + tan * tan) + 4.))
}

/// gliderflight's `cd1Estimate`: `aw² / π / e / AR + Cd1_hull`.
pub fn cd1_estimate(aw: f64, e_osborne: f64, ar: f64, cd1_hull: f64) -> f64 {
    aw * aw / core::f64::consts::PI / e_osborne / ar + cd1_hull
}

/// Resolved glider coefficients (SI).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Coefficients {
    /// Mass (kg).
    pub mg_kg: f64,
    /// Volume (m³).
    pub vg_m3: f64,
    /// Parasite drag coefficient.
    pub cd0: f64,
    /// Hull lift slope (rad⁻¹).
    pub ah_per_rad: f64,
    /// Wing lift slope (rad⁻¹).
    pub aw_per_rad: f64,
    /// Induced drag (rad⁻²).
    pub cd1_per_rad2: f64,
    /// Wing surface (m²).
    pub s_m2: f64,
    /// Hull compressibility (Pa⁻¹).
    pub epsilon_per_pa: f64,
}

impl Coefficients {
    /// Checks every coefficient is finite and physical.
    pub fn validate(&self) -> Result<(), FlightError> {
        positive("mg", self.mg_kg)?;
        positive("Vg", self.vg_m3)?;
        positive("Cd0", self.cd0)?;
        non_negative("ah", self.ah_per_rad)?;
        non_negative("aw", self.aw_per_rad)?;
        non_negative("Cd1", self.cd1_per_rad2)?;
        positive("S", self.s_m2)?;
        non_negative("epsilon", self.epsilon_per_pa)?;
        if self.ah_per_rad + self.aw_per_rad <= 0. {
            return Err(FlightError::BadCoefficient {
                name: "ah",
                value: self.ah_per_rad,
                why: "ah + aw must be positive",
            });
        }
        Ok(())
    }

    /// The same coefficients with `mg`, `Vg` and `Cd0` replaced (calibration).
    pub fn with(&self, mg_kg: f64, vg_m3: f64, cd0: f64) -> Self {
        Self {
            mg_kg,
            vg_m3,
            cd0,
            ..*self
        }
    }
}

/// Settings of the dynamic model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DynamicSettings {
    /// Density for the depth rate (kg m⁻³).
    pub rho0_kgm3: f64,
    /// Added mass fraction along the axis.
    pub k1: f64,
    /// Added mass fraction across the axis.
    pub k2: f64,
    /// Linear-lift limit (rad).
    pub alpha_linear_rad: f64,
    /// Stall angle (rad).
    pub alpha_stall_rad: f64,
    /// Surface depth threshold (m).
    pub surface_depth_m: f64,
    /// Integrator relative tolerance (scipy's default 1e-3).
    pub rtol: f64,
    /// Integrator absolute tolerance (scipy's default 1e-6).
    pub atol: f64,
    /// First step (s; gliderflight passes 0.25).
    pub first_step_s: f64,
}

impl Default for DynamicSettings {
    fn default() -> Self {
        Self {
            rho0_kgm3: 1024.,
            k1: 0.2,
            k2: 0.92,
            alpha_linear_rad: core::f64::consts::FRAC_PI_2,
            alpha_stall_rad: core::f64::consts::FRAC_PI_2,
            surface_depth_m: 0.5,
            rtol: 1e-3,
            atol: 1e-6,
            first_step_s: 0.25,
        }
    }
}

fn positive(name: &'static str, value: f64) -> Result<(), FlightError> {
    if value.is_finite() && value > 0. {
        Ok(())
    } else {
        Err(FlightError::BadCoefficient {
            name,
            value,
            why: "must be a finite positive number",
        })
    }
}

fn non_negative(name: &'static str, value: f64) -> Result<(), FlightError> {
    if value.is_finite() && value >= 0. {
        Ok(())
    } else {
        Err(FlightError::BadCoefficient {
            name,
            value,
            why: "must be a finite non-negative number",
        })
    }
}
