//! The flight-model vehicle a mission's glider may carry: which fidelity the engine flies
//! it at (`kinematic`, `steady-flight`, `dynamic-flight`), its coefficients, and what the
//! dive controller commands (pitch angle and pump volume; the inflection depths and
//! surface times stay in the dive policy).

use serde::{Deserialize, Serialize};

use super::params::{aw_estimate, cd1_estimate};
use super::steady::{AoaTable, Glide, glide};
use super::{Coefficients, G_MPS2, net_buoyancy_n};
use crate::foundation::names::UnknownName;

/// How the engine moves a glider through the water.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub enum FlightTier {
    /// Fixed horizontal speed and dive/climb rates (the vehicle's and dive policy's).
    Kinematic,
    /// The steady-state flight model's glide for the commanded pitch and buoyancy.
    SteadyFlight,
    /// The dynamic flight model: inertia and added mass, from rest.
    DynamicFlight,
}

impl FlightTier {
    /// Every tier, in order of fidelity.
    pub const ALL: [Self; 3] = [Self::Kinematic, Self::SteadyFlight, Self::DynamicFlight];

    /// The tier's name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Kinematic => "kinematic",
            Self::SteadyFlight => "steady-flight",
            Self::DynamicFlight => "dynamic-flight",
        }
    }
}

impl core::str::FromStr for FlightTier {
    type Err = UnknownName;

    /// `kinematic`, `steady-flight` or `dynamic-flight`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|t| t.name() == s)
            .ok_or_else(|| UnknownName::new("flight tier", s, Self::ALL.map(Self::name)))
    }
}

/// The flight-model vehicle and the controller's commands.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct FlightVehicle {
    /// Fidelity.
    pub tier: FlightTier,
    /// Glider coefficients (SI).
    pub coefficients: Coefficients,
    /// Commanded |pitch| (degrees): nose down descending, nose up climbing.
    pub pitch_deg: f64,
    /// Commanded |buoyancy change| (cm³): heavy descending, light climbing.
    pub pump_cc: f64,
    /// In-situ density of the water (kg m⁻³), constant through the mission.
    pub density_kgm3: f64,
    /// Added mass along the hull, fraction of the mass (dynamic tier).
    pub k1: f64,
    /// Added mass across the hull, fraction of the mass (dynamic tier).
    pub k2: f64,
}

impl FlightVehicle {
    /// The Slocum of the gliderflight reference case (mg 60 kg, Vg 58.5 L, Cd0 0.15, aw and
    /// Cd1 from gliderflight's parameterisations), flown at 26° pitch with ±420 cm³: the
    /// benchmark trim, whose steady yo to 100 m averages 0.42 m/s through the water (0.4225),
    /// the reference mission's nominal speed, so the paper's 60 h missions stay feasible at
    /// every tier. A common Slocum 200 m pump moves about ±200–250 cm³; at ±200 cm³ the yo
    /// averages 0.286 m/s and the CSF mission's 74.1 km needs at least 72.05 h, which
    /// preflight then says (docs/flight.md).
    ///
    /// ```
    /// use glider_core::vehicle::flight::vehicle::{FlightTier, FlightVehicle};
    /// let v = FlightVehicle::slocum(FlightTier::SteadyFlight);
    /// assert!(v.check(200.).is_ok());
    /// // The hull compresses (0.29 L at 1000 m): too heavy to climb from 2000 m, and from
    /// // 1000 m already with a common ±200 cm³ pump.
    /// assert!(v.check(2000.).is_err());
    /// assert!(FlightVehicle { pump_cc: 200., ..v }.check(1000.).is_err());
    /// let (down, up) = v.steady_rates_mps(50.);
    /// assert!(down > 0.1 && up > 0.1);
    /// ```
    pub fn slocum(tier: FlightTier) -> Self {
        let (ar, omega_rad) = (7., 43. * core::f64::consts::PI / 180.);
        let aw = aw_estimate(ar, omega_rad);
        Self {
            tier,
            coefficients: Coefficients {
                mg_kg: 60.,
                vg_m3: 0.0585,
                cd0: 0.15,
                ah_per_rad: 3.8,
                aw_per_rad: aw,
                cd1_per_rad2: cd1_estimate(aw, 0.8, ar, 9.7),
                s_m2: 0.1,
                epsilon_per_pa: 5e-10,
            },
            pitch_deg: 26.,
            pump_cc: 420.,
            density_kgm3: 1025.,
            k1: 0.2,
            k2: 0.92,
        }
    }

    /// Commanded pitch (rad) and net buoyancy (N) at a depth, for `sign` −1 (dive: nose
    /// down, heavy) or +1 (climb: nose up, light).
    pub fn forcing(&self, sign: f64, depth_m: f64) -> (f64, f64) {
        let pressure_pa = self.density_kgm3 * G_MPS2 * depth_m.max(0.);
        let fbg = net_buoyancy_n(
            &self.coefficients,
            self.density_kgm3,
            pressure_pa,
            sign * self.pump_cc * 1e-6,
        );
        (sign * self.pitch_deg.to_radians(), fbg)
    }

    /// The steady glide for `sign` (as [`Self::forcing`]) at a depth, on a table built for
    /// the vehicle's coefficients.
    pub fn glide(&self, table: &AoaTable, sign: f64, depth_m: f64) -> Glide {
        let (pitch, fbg) = self.forcing(sign, depth_m);
        glide(&self.coefficients, table, pitch, fbg, self.density_kgm3)
    }

    /// Steady descent and ascent rates (m/s, both positive when the glider can dive and
    /// climb) at a depth.
    pub fn steady_rates_mps(&self, depth_m: f64) -> (f64, f64) {
        rates(self, &AoaTable::new(&self.coefficients), depth_m)
    }

    /// Mean horizontal speed through the water (m/s) over one steady yo: a dive from the
    /// surface to `target_depth_m` and the climb back, integrated over depth in 1 m steps
    /// (the hull's compression changes the glide with depth), time-weighted; `None` when the
    /// trim cannot make the yo. The surface time between dives is not counted, as the
    /// kinematic tier's `speed_mps` does not count it.
    ///
    /// ```
    /// use glider_core::vehicle::flight::vehicle::{FlightTier, FlightVehicle};
    /// let v = FlightVehicle::slocum(FlightTier::SteadyFlight);
    /// let u = v.yo_speed_mps(100.).unwrap();
    /// // The steady glide at the surface bounds the yo's mean from either side of depth.
    /// let (dive, climb) = (v.steady_rates_mps(0.), v.steady_rates_mps(100.));
    /// assert!(u > 0.2 && u < 0.5 && dive.0 > 0.0 && climb.1 > 0.0, "{u}");
    /// ```
    pub fn yo_speed_mps(&self, target_depth_m: f64) -> Option<f64> {
        let table = AoaTable::new(&self.coefficients);
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let steps = target_depth_m.ceil().max(1.0) as usize;
        let dz = target_depth_m.max(1e-3) / steps as f64;
        let (mut x_m, mut t_s) = (0.0, 0.0);
        for k in 0..steps {
            let z = (k as f64 + 0.5) * dz;
            for sign in [-1.0, 1.0] {
                let g = self.glide(&table, sign, z);
                let w = g.w_up_mps.abs();
                if !(w > 1e-3 && g.u_mps.is_finite()) || g.w_up_mps * sign <= 0.0 {
                    return None;
                }
                t_s += dz / w;
                x_m += g.u_mps.abs() * dz / w;
            }
        }
        Some(x_m / t_s)
    }

    /// Checks the vehicle for dives to `max_depth_m`; on failure names the field (under
    /// `vehicle.flight`), its value and what it must be.
    pub fn check(&self, max_depth_m: f64) -> Result<(), (&'static str, f64, &'static str)> {
        let c = &self.coefficients;
        let checks: [(&'static str, f64, bool, &'static str); 8] = [
            (
                "pitch_deg",
                self.pitch_deg,
                (10.0..=45.0).contains(&self.pitch_deg),
                "must be 10-45 degrees",
            ),
            (
                "pump_cc",
                self.pump_cc,
                self.pump_cc > 0. && self.pump_cc <= 1000.,
                "must be in (0, 1000] cm³",
            ),
            (
                "density_kgm3",
                self.density_kgm3,
                (990.0..=1100.0).contains(&self.density_kgm3),
                "must be 990-1100 kg/m³",
            ),
            ("k1", self.k1, self.k1 >= 0. && self.k1 <= 5., "must be 0-5"),
            ("k2", self.k2, self.k2 >= 0. && self.k2 <= 5., "must be 0-5"),
            (
                "coefficients.mg_kg",
                c.mg_kg,
                c.mg_kg > 0. && c.mg_kg < 1e4,
                "must be a positive mass below 10 t",
            ),
            (
                "coefficients.vg_m3",
                c.vg_m3,
                c.vg_m3 > 0. && c.vg_m3 < 10.,
                "must be a positive volume below 10 m³",
            ),
            (
                "coefficients.cd0",
                c.cd0,
                c.cd0 > 0. && c.cd0 < 10.,
                "must be in (0, 10)",
            ),
        ];
        for (field, value, ok, why) in checks {
            if !(ok && value.is_finite()) {
                return Err((field, value, why));
            }
        }
        if c.validate().is_err() {
            return Err((
                "coefficients",
                f64::NAN,
                "every coefficient must be finite and physical",
            ));
        }
        // The trim must let the glider dive at the surface and climb from its deepest
        // turnaround (the hull's compression makes it heavier with depth).
        let table = AoaTable::new(c);
        let (down, _) = rates(self, &table, 0.);
        let (_, up) = rates(self, &table, max_depth_m);
        if down.is_nan() || down <= 0.01 {
            return Err((
                "pump_cc",
                self.pump_cc,
                "too small to make the glider heavy enough to dive",
            ));
        }
        if up.is_nan() || up <= 0.01 {
            return Err((
                "pump_cc",
                self.pump_cc,
                "too small to make the glider light enough to climb from the dive's target depth",
            ));
        }
        Ok(())
    }
}

fn rates(v: &FlightVehicle, table: &AoaTable, depth_m: f64) -> (f64, f64) {
    (
        -v.glide(table, -1., depth_m).w_up_mps,
        v.glide(table, 1., depth_m).w_up_mps,
    )
}
