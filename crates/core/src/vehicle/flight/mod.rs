//! The Slocum glider flight model (Merckelbach, Berger, Krahmann, Dengler and Carpenter
//! 2019, J. Atmos. Oceanic Technol. 36(2)): speed through water from the balance of
//! buoyancy, lift and drag, steady ([`steady`]) or with inertia and added mass
//! ([`dynamic`]), plus the calibration of its coefficients ([`calibrate`]).
//!
//! The models follow gliderflight 1.2.1 (MIT) formula for formula, so that a record run
//! here and there agrees to round-off; where gliderflight has a quirk that parity must
//! keep (the low-pitch angle-of-attack table, the loose default integrator), the module
//! doing it says so. The input record is a time series on one time base:
//!
//! | column | unit | meaning |
//! |---|---|---|
//! | `time_s` | s | sample time, strictly increasing |
//! | `pressure_bar` | bar | water pressure (gauge, 0 at the surface) |
//! | `pitch_rad` | rad | pitch, positive nose up |
//! | `buoyancy_change_cc` | cm³ | pumped volume relative to neutral |
//! | `density_kgm3` | kg m⁻³ | in-situ density |
//!
//! The result holds gliderflight's eight `Modelresult` fields. Its vertical axis is
//! gliderflight's, **positive up** (`w` < 0 on a dive), unlike the rest of this crate;
//! the names say so (`w_up_mps`).

pub mod calibrate;
pub mod ddmath;
pub mod dynamic;
pub mod interp;
pub mod params;
pub mod rk45;
pub mod steady;
pub mod vehicle;

pub use params::{Coefficients, DynamicSettings, FlightParams};

use serde::{Deserialize, Serialize};

/// Gravitational acceleration gliderflight fixes (`GliderModel.G`), m s⁻².
pub const G_MPS2: f64 = 9.81;

/// Errors from the flight model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FlightError {
    /// The record has fewer than two samples.
    #[error("the flight record has {0} samples; the model needs at least 2")]
    TooShort(usize),
    /// The columns have different lengths.
    #[error("column `{column}` has {len} values but `time_s` has {expected}")]
    Ragged {
        /// The short or long column.
        column: &'static str,
        /// Its length.
        len: usize,
        /// The length of `time_s`.
        expected: usize,
    },
    /// A value is NaN or infinite.
    #[error("column `{column}` row {row} is not finite ({value})")]
    NotFinite {
        /// Column name.
        column: &'static str,
        /// Row index.
        row: usize,
        /// The value.
        value: f64,
    },
    /// Time does not increase strictly.
    #[error("time_s must increase strictly: row {row} has {t_s} s after {prev_s} s")]
    TimeNotIncreasing {
        /// Row index.
        row: usize,
        /// Its time.
        t_s: f64,
        /// The previous time.
        prev_s: f64,
    },
    /// A coefficient is missing, not finite, or outside its physical range.
    #[error("flight coefficient `{name}` = {value} is invalid: {why}")]
    BadCoefficient {
        /// Coefficient name as in `params.json`.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What is wrong.
        why: &'static str,
    },
    /// The parameter file is malformed.
    #[error("flight parameters: {0}")]
    Params(String),
    /// The integrator could not make progress (step below round-off).
    #[error("dynamic flight model: the integrator's step fell below round-off at t = {t_s} s")]
    StepTooSmall {
        /// Where it stopped.
        t_s: f64,
    },
    /// A calibration was asked for nothing, or every sample is masked.
    #[error("calibration: {0}")]
    Calibration(String),
}

/// A measured flight record: the model's inputs on one time base.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FlightRecord {
    /// Sample time (s), strictly increasing.
    pub time_s: Vec<f64>,
    /// Water pressure (bar).
    pub pressure_bar: Vec<f64>,
    /// Pitch (rad, nose up positive).
    pub pitch_rad: Vec<f64>,
    /// Buoyancy change (cm³).
    pub buoyancy_change_cc: Vec<f64>,
    /// In-situ density (kg m⁻³).
    pub density_kgm3: Vec<f64>,
}

impl FlightRecord {
    /// The input column names, in file order.
    pub const COLUMNS: [&'static str; 5] = [
        "time_s",
        "pressure_bar",
        "pitch_rad",
        "buoyancy_change_cc",
        "density_kgm3",
    ];

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// Whether the record is empty.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// Checks lengths, finiteness and the time base.
    pub fn validate(&self) -> Result<(), FlightError> {
        let n = self.time_s.len();
        if n < 2 {
            return Err(FlightError::TooShort(n));
        }
        let columns: [(&'static str, &[f64]); 5] = [
            ("time_s", &self.time_s),
            ("pressure_bar", &self.pressure_bar),
            ("pitch_rad", &self.pitch_rad),
            ("buoyancy_change_cc", &self.buoyancy_change_cc),
            ("density_kgm3", &self.density_kgm3),
        ];
        for (column, values) in columns {
            if values.len() != n {
                return Err(FlightError::Ragged {
                    column,
                    len: values.len(),
                    expected: n,
                });
            }
            if let Some((row, &value)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(FlightError::NotFinite { column, row, value });
            }
        }
        for row in 1..n {
            if self.time_s[row] <= self.time_s[row - 1] {
                return Err(FlightError::TimeNotIncreasing {
                    row,
                    t_s: self.time_s[row],
                    prev_s: self.time_s[row - 1],
                });
            }
        }
        Ok(())
    }

    /// Pressure in Pa.
    pub fn pressure_pa(&self) -> Vec<f64> {
        self.pressure_bar.iter().map(|p| p * 1e5).collect()
    }

    /// The measured depth rate (m/s, positive up, as gliderflight's `dhdt`):
    /// `-gradient(p) / gradient(t) / rho0 / g` with numpy's `gradient`.
    pub fn depth_rate_up_mps(&self, rho0_kgm3: f64) -> Vec<f64> {
        let gp = interp::gradient(&self.pressure_pa());
        let gt = interp::gradient(&self.time_s);
        gp.iter().zip(&gt).map(|(p, t)| -p / t / rho0_kgm3 / G_MPS2).collect()
    }
}

/// The model's output: gliderflight's `Modelresult` fields, one value per input row.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FlightResult {
    /// Time (s), the input's.
    pub t_s: Vec<f64>,
    /// Horizontal glider speed through water (m/s).
    pub u_mps: Vec<f64>,
    /// Vertical glider speed through water (m/s, positive up).
    pub w_up_mps: Vec<f64>,
    /// Incident (total) speed through water (m/s).
    pub speed_mps: Vec<f64>,
    /// Angle of attack (rad).
    pub alpha_rad: Vec<f64>,
    /// Pitch (rad), the input's.
    pub pitch_rad: Vec<f64>,
    /// Vertical water velocity: measured depth rate minus `w_up_mps` (m/s, positive up).
    pub water_w_up_mps: Vec<f64>,
    /// Integrated glider height (m, positive up; the steady model reports 0).
    pub height_m: Vec<f64>,
}

impl FlightResult {
    /// The output column names, as gliderflight's `Modelresult` spells them.
    pub const COLUMNS: [&'static str; 8] = ["t", "u", "w", "U", "alpha", "pitch", "ww", "depth"];

    /// The eight columns in [`Self::COLUMNS`] order.
    pub fn columns(&self) -> [&[f64]; 8] {
        [
            &self.t_s,
            &self.u_mps,
            &self.w_up_mps,
            &self.speed_mps,
            &self.alpha_rad,
            &self.pitch_rad,
            &self.water_w_up_mps,
            &self.height_m,
        ]
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    /// Whether there are no rows.
    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }
}

/// Net vertical force `FB − Fg` (N, positive up): buoyancy of the compressible hull at
/// `pressure_pa` plus the pumped volume, minus weight.
pub fn net_buoyancy_n(c: &Coefficients, rho_kgm3: f64, pressure_pa: f64, vbp_m3: f64) -> f64 {
    let fb = G_MPS2 * rho_kgm3 * (c.vg_m3 * (1. - c.epsilon_per_pa * pressure_pa) + vbp_m3);
    fb - c.mg_kg * G_MPS2
}

/// [`net_buoyancy_n`] at every sample of a record.
pub(crate) fn record_net_buoyancy_n(record: &FlightRecord, c: &Coefficients) -> Vec<f64> {
    (0..record.len())
        .map(|i| {
            net_buoyancy_n(
                c,
                record.density_kgm3[i],
                record.pressure_bar[i] * 1e5,
                record.buoyancy_change_cc[i] * 1e-6,
            )
        })
        .collect()
}

/// Which flight model to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ModelKind {
    /// Equilibrium glide at every sample ([`steady`]).
    Steady,
    /// Inertia and added mass, integrated from rest ([`dynamic`]).
    Dynamic,
}

impl ModelKind {
    /// Parses `steady` or `dynamic`.
    pub fn parse(name: &str) -> Result<Self, FlightError> {
        match name {
            "steady" => Ok(Self::Steady),
            "dynamic" => Ok(Self::Dynamic),
            other => Err(FlightError::Params(format!(
                "unknown flight model `{other}`: choose steady or dynamic"
            ))),
        }
    }
}

/// Runs a model on a record with the parameter file's settings (the dynamic model's
/// integrator tolerances from `settings` where given); the dynamic model also returns its
/// integrator's counters.
///
/// ```
/// use glider_core::vehicle::flight::{FlightParams, FlightRecord, ModelKind, run};
/// let p = FlightParams::from_json(include_str!("../../../../../tests/data/flight/slocum_params.json")).unwrap();
/// let rec = FlightRecord { time_s: vec![0., 4.], pressure_bar: vec![1., 1.05], pitch_rad: vec![-0.4; 2],
///     buoyancy_change_cc: vec![-200.; 2], density_kgm3: vec![1025.; 2] };
/// assert_eq!(run(ModelKind::Steady, &rec, &p, None).unwrap().0.len(), 2);
/// ```
pub fn run(
    kind: ModelKind,
    record: &FlightRecord,
    params: &FlightParams,
    settings: Option<DynamicSettings>,
) -> Result<(FlightResult, Option<rk45::Stats>), FlightError> {
    let c = params.coefficients()?;
    match kind {
        ModelKind::Steady => Ok((steady::solve(record, &c, params.steady_state.rho0)?, None)),
        ModelKind::Dynamic => {
            let s = match settings {
                Some(s) => s,
                None => params.dynamic_settings()?,
            };
            let (out, stats) = dynamic::solve(record, &c, &s)?;
            Ok((out, Some(stats)))
        }
    }
}
