//! Ocean currents: the [`CurrentField`] trait the engine samples, the serialized
//! [`CurrentSpec`] an episode stores (off, analytic generator, or frozen grid), and the
//! compiled [`CurrentModel`] ready for sampling.
//!
//! Velocities are (u east, v north) in m/s at a position, a depth (m, positive down)
//! and a time (s since the mission epoch).

mod analytic;
mod compiled;
mod forecast;
mod gridded;

use serde::{Deserialize, Serialize};

pub use analytic::{AnalyticCurrent, GeneratorError, MaterializeError};
pub use forecast::{
    ANALYTIC_DEPTHS_M, ForecastError, ForecastIssue, ForecastSpec, MAX_FORECAST_ERROR, MIN_ISSUE_INTERVAL_S,
};
pub use gridded::{CurrentSlice, GriddedCurrent};

use crate::foundation::geo::LonLat;
use crate::foundation::grid::{GridError, SampleError};
use crate::foundation::provenance::Provenance;

/// Anything that gives a current at a point in space and time.
pub trait CurrentField {
    /// (u east, v north) in m/s, or why there is no value here.
    fn velocity(&self, p: LonLat, depth_m: f64, t_s: f64) -> Result<[f64; 2], SampleError>;
}

impl CurrentField for GriddedCurrent {
    #[inline]
    fn velocity(&self, p: LonLat, depth_m: f64, t_s: f64) -> Result<[f64; 2], SampleError> {
        self.sample(p, depth_m, t_s)
    }
}

/// The currents an episode declares.
///
/// (A variant with no members is `{}`, so that it refuses members beside its tag:
/// see [`crate::foundation::json_path::from_str_strict`].)
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(tag = "mode", rename_all = "snake_case", deny_unknown_fields)]
pub enum CurrentSpec {
    /// No current.
    Off {},
    /// A closed-form generator, evaluated exactly wherever it is sampled.
    Analytic {
        /// The generator.
        field: AnalyticCurrent,
    },
    /// A frozen grid (from a generator or a file; see its provenance).
    Gridded {
        /// The grid.
        field: Box<GriddedCurrent>,
    },
}

impl CurrentSpec {
    /// These currents as an outside planner receives them (its view file, a forecast at a
    /// surfacing): the same field, a grid's provenance without its generators' parameters
    /// ([`Provenance::without_parameters`]), which an OSSE draws with the hidden truth. An
    /// analytic current is its parameters, and stays as it is.
    pub fn for_planners(&self) -> Self {
        match self {
            Self::Gridded { field } => {
                let mut field = field.clone();
                field.provenance = field.provenance.without_parameters();
                Self::Gridded { field }
            }
            other => other.clone(),
        }
    }
}

/// Errors building a current model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CurrentError {
    /// Invalid generator parameters.
    #[error(transparent)]
    Generator(#[from] GeneratorError),
    /// Invalid grid.
    #[error("current grid: {0}")]
    Grid(#[from] GridError),
}

/// A current ready for sampling.
#[derive(Debug, Clone, PartialEq)]
pub struct CurrentModel {
    spec: CurrentSpec,
    compiled: Option<compiled::Compiled>,
}

impl CurrentModel {
    /// Validates a spec and prepares it for sampling.
    ///
    /// ```
    /// use glider_core::world::currents::{AnalyticCurrent, CurrentField, CurrentModel, CurrentSpec};
    /// use glider_core::foundation::geo::GeoPoint;
    /// let m = CurrentModel::new(CurrentSpec::Analytic {
    ///     field: AnalyticCurrent::Uniform { u_mps: 0.1, v_mps: 0.05 },
    /// })
    /// .unwrap();
    /// let p = GeoPoint::new(-88.0, 29.5).to_lonlat("p").unwrap();
    /// assert_eq!(m.velocity(p, 20.0, 0.0).unwrap(), [0.1, 0.05]);
    /// ```
    pub fn new(spec: CurrentSpec) -> Result<Self, CurrentError> {
        let compiled = match &spec {
            CurrentSpec::Off {} => None,
            CurrentSpec::Analytic { field } => Some(field.compile()?),
            CurrentSpec::Gridded { field } => {
                field.validate()?;
                None
            }
        };
        Ok(Self { spec, compiled })
    }

    /// No current anywhere.
    pub fn off() -> Self {
        Self {
            spec: CurrentSpec::Off {},
            compiled: None,
        }
    }

    /// The spec this model was built from.
    pub fn spec(&self) -> &CurrentSpec {
        &self.spec
    }

    /// Where the field came from.
    pub fn provenance(&self) -> Provenance {
        match &self.spec {
            CurrentSpec::Off {} => Provenance::generator("off", &()),
            CurrentSpec::Analytic { field } => Provenance::generator("analytic_current", field),
            CurrentSpec::Gridded { field } => field.provenance.clone(),
        }
    }

    /// Time support (first, last) in seconds, if the field has one.
    pub fn time_support_s(&self) -> Option<(f64, f64)> {
        match &self.spec {
            CurrentSpec::Gridded { field } => {
                let t = &field.axes.time_s.values;
                Some((t[0], t[t.len() - 1]))
            }
            _ => None,
        }
    }
}

impl CurrentModel {
    /// [`CurrentField::velocity`] at one position and `N` (depth, time) pairs: a gridded
    /// field forms its horizontal stencil once ([`GriddedCurrent::sample_column`]). Each
    /// answer is what `velocity` gives for its pair.
    #[inline]
    pub fn velocity_column<const N: usize>(
        &self,
        p: LonLat,
        at: [(f64, f64); N],
    ) -> [Result<[f64; 2], SampleError>; N] {
        match &self.spec {
            CurrentSpec::Gridded { field } => field.sample_column(p, at),
            _ => at.map(|(z, t)| self.velocity(p, z, t)),
        }
    }
}

impl CurrentField for CurrentModel {
    #[inline]
    fn velocity(&self, p: LonLat, depth_m: f64, t_s: f64) -> Result<[f64; 2], SampleError> {
        match (&self.spec, &self.compiled) {
            (CurrentSpec::Gridded { field }, _) => field.sample(p, depth_m, t_s),
            (_, Some(c)) => Ok(c.velocity(p, depth_m, t_s)),
            _ => Ok([0.0, 0.0]),
        }
    }
}
