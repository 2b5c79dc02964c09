//! Planners and what they may see. A [`Planner`] receives a [`PlannerView`] — bathymetry,
//! masks, currents, prior, uncertainty, sampling value, objective and mission — and
//! returns a [`Plan`]. The view holds no reference to the hidden reference field, so no
//! planner, built-in or external, can condition on the truth it is scored against.
//!
//! ```compile_fail,E0609
//! # fn f(view: &glider_core::planners::PlannerView<'_>) {
//! let _ = view.reference; // no such field: the boundary is a type
//! # }
//! ```

mod direct;

use serde::{Deserialize, Serialize};

pub use direct::Direct;

use crate::bathymetry::{Bathymetry, OperationalMasks};
use crate::currents::CurrentModel;
use crate::environment::{Objective, ScalarField};
use crate::geo::BoundingBox;
use crate::mission::{GliderSpec, MissionSpec};
use crate::plan::Plan;

/// Everything a planner is permitted to see.
#[derive(Debug, Clone, Copy)]
pub struct PlannerView<'a> {
    /// Analysis domain.
    pub domain: &'a BoundingBox,
    /// Mission depth grid.
    pub bathymetry: &'a Bathymetry,
    /// Operational masks.
    pub masks: &'a OperationalMasks,
    /// Permitted currents.
    pub currents: &'a CurrentModel,
    /// Variable name of the science objective.
    pub variable: &'a str,
    /// Planner prior.
    pub prior: &'a ScalarField,
    /// Prior uncertainty σ.
    pub uncertainty: &'a ScalarField,
    /// Sampling value V.
    pub sampling_value: &'a ScalarField,
    /// Declared objective (lattice and kernel).
    pub objective: &'a Objective,
    /// Mission constraints.
    pub mission: &'a MissionSpec,
}

/// Why a planner could not produce a plan.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlannerError {
    /// No route exists under the planner's constraints.
    #[error("planner `{planner}` found no route for glider `{glider}`: {reason}")]
    NoRoute {
        /// Planner id.
        planner: String,
        /// Glider id.
        glider: String,
        /// Why.
        reason: String,
    },
    /// The planner id is unknown.
    #[error("unknown planner `{0}`; available: {ids}", ids = ids().join(", "))]
    Unknown(String),
}

/// A route planner.
pub trait Planner {
    /// Stable id (used on the command line and in provenance).
    fn id(&self) -> &'static str;
    /// Version, bumped whenever the planner's output for a given input changes.
    fn version(&self) -> &'static str;
    /// Plans a route for one glider; deterministic given the view and the seed.
    fn plan(&self, view: &PlannerView<'_>, glider: &GliderSpec, seed: u64) -> Result<Plan, PlannerError>;
}

/// Ids of the built-in planners.
pub fn ids() -> Vec<&'static str> {
    vec![Direct.id()]
}

/// Looks up a built-in planner by id.
///
/// ```
/// assert_eq!(glider_core::planners::by_id("direct").unwrap().id(), "direct");
/// assert!(glider_core::planners::by_id("teleport").is_err());
/// ```
pub fn by_id(id: &str) -> Result<Box<dyn Planner>, PlannerError> {
    match id {
        "direct" => Ok(Box::new(Direct)),
        _ => Err(PlannerError::Unknown(id.to_owned())),
    }
}

/// Identity of the planner that made a result.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct PlannerRef {
    /// Planner id.
    pub id: String,
    /// Planner version.
    pub version: String,
    /// Seed.
    pub seed: u64,
}
