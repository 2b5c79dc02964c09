//! Planners and what they may see. A [`Planner`] receives a [`PlannerView`] — bathymetry,
//! masks, currents, prior, uncertainty, sampling value, objective and mission — and
//! returns a [`Plan`]. The view holds no reference to the hidden reference field, so no
//! planner, built-in or external, can condition on the truth it is scored against.
//!
//! ```compile_fail,E0609
//! # fn f(view: &glider_core::planning::planners::PlannerView<'_>) {
//! let _ = view.reference; // no such field: the boundary is a type
//! # }
//! ```

mod adaptive;
pub mod costs;
mod direct;
mod routes;

pub use adaptive::AdaptiveScience;
pub use direct::Direct;
pub use routes::{AStar, AStarKind, SCIENCE_DWELL_S, SCIENCE_WAYPOINTS, Transect};

use crate::foundation::geo::BoundingBox;
use crate::foundation::names::UnknownName;
use crate::planning::replan::Replanner;
use crate::planning::segments::Segmentation;
use crate::science::environment::{Objective, QcSpec, ScalarField};
use crate::vehicle::mission::{GliderSpec, MissionSpec};
use crate::vehicle::plan::Plan;
use crate::world::bathymetry::{Bathymetry, OperationalMasks};
use crate::world::currents::CurrentModel;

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
    /// Its units.
    pub units: &'a str,
    /// QC limits the sensor's observations are checked against.
    pub qc: &'a QcSpec,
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
    /// Task decomposition: where each glider may route, and targets to visit.
    pub segments: &'a Segmentation,
}

impl PlannerView<'_> {
    /// Cells glider `id` may route through, if its segment restricts it.
    pub fn allowed_for(&self, id: &str) -> Option<&[bool]> {
        let k = self.mission.fleet.iter().position(|g| g.id == id)?;
        self.segments.allowed(k)
    }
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
    #[error(transparent)]
    Unknown(#[from] UnknownName),
}

/// A route planner: built in (the [`BUILT_IN`] list), or your own type passed to
/// [`crate::pipeline::run::run_planner`] (`crates/core/examples/custom_planner.rs`).
pub trait Planner {
    /// Stable id (used on the command line and in provenance).
    fn id(&self) -> &'static str;
    /// Version, bumped whenever the planner's output for a given input changes.
    fn version(&self) -> &'static str;
    /// One sentence for lists: the CLI's help and `glider-range planners`, the page's
    /// planner menu.
    fn description(&self) -> &'static str;
    /// Plans a route for one glider; deterministic given the view and the seed.
    fn plan(&self, view: &PlannerView<'_>, glider: &GliderSpec, seed: u64) -> Result<Plan, PlannerError>;
    /// For a closed-loop planner, what answers at every surfacing of the mission its
    /// [`Planner::plan`] began ([`crate::pipeline::closed_loop`]); `None` (the default) for
    /// an open-loop planner.
    fn replanner<'a>(&self, _view: &PlannerView<'a>, _seed: u64) -> Option<Box<dyn Replanner + 'a>> {
        None
    }

    /// Whether the plan depends on the seed. `false` promises that [`Planner::plan`] at
    /// any two seeds gives the same plan but for its provenance's `seed`; a batch then
    /// plans the planner once per view and sets the seed in the copies
    /// ([`crate::pipeline::flights::plan_group`]). The default, `true`, is always right.
    fn seeded(&self) -> bool {
        true
    }
}

/// The built-in planners, in the order lists show them: the design paper's five, then
/// additions. Adding a planner is its file in this folder and one line here; every list
/// (`ids`, `by_id`, the CLI, the page) comes from this one.
pub const BUILT_IN: [fn() -> Box<dyn Planner>; 7] = [
    || Box::new(Direct),
    || Box::new(Transect),
    || Box::new(AStar(AStarKind::Bathymetry)),
    || Box::new(AStar(AStarKind::Current)),
    || Box::new(AStar(AStarKind::Science)),
    || Box::new(AStar(AStarKind::Time)),
    || Box::new(AdaptiveScience),
];

/// The built-in planners, in list order.
pub fn built_in() -> Vec<Box<dyn Planner>> {
    BUILT_IN.iter().map(|make| make()).collect()
}

/// Ids of the built-in planners, in list order.
pub fn ids() -> Vec<&'static str> {
    built_in().iter().map(|p| p.id()).collect()
}

/// Looks up a built-in planner by id.
///
/// ```
/// use glider_core::planning::planners::by_id;
/// assert_eq!(by_id("direct").unwrap().id(), "direct");
/// let e = by_id("teleport").err().unwrap();
/// assert!(e.to_string().starts_with("unknown planner `teleport`; use direct, transect"));
/// ```
pub fn by_id(id: &str) -> Result<Box<dyn Planner>, PlannerError> {
    built_in()
        .into_iter()
        .find(|p| p.id() == id)
        .ok_or_else(|| UnknownName::new("planner", id, ids()).into())
}

/// Plans every glider of the view's mission. Where the segmentation names target
/// regions, each glider's route is planned leg by leg — deployment, each target centroid
/// in track order, recovery — with the same planner, and the targets become waypoints.
pub fn plan_fleet(
    planner: &dyn Planner,
    view: &PlannerView<'_>,
    seed: u64,
) -> Result<crate::vehicle::plan::FleetPlan, PlannerError> {
    let targets = &view.segments.targets;
    let mut plans = Vec::with_capacity(view.mission.fleet.len());
    for glider in &view.mission.fleet {
        if targets.is_empty() {
            plans.push(planner.plan(view, glider, seed)?);
            continue;
        }
        let stops: Vec<crate::foundation::geo::GeoPoint> = core::iter::once(glider.deployment)
            .chain(targets.iter().map(|(_, p)| *p))
            .chain(core::iter::once(glider.recovery))
            .collect();
        let mut whole: Option<Plan> = None;
        for leg in stops.windows(2) {
            let leg_glider = GliderSpec {
                deployment: leg[0],
                recovery: leg[1],
                ..glider.clone()
            };
            let part = planner.plan(view, &leg_glider, seed)?;
            match whole.as_mut() {
                None => whole = Some(part),
                Some(w) => w.waypoints.extend(part.waypoints.into_iter().skip(1)),
            }
        }
        plans.extend(whole);
    }
    Ok(crate::vehicle::plan::FleetPlan { plans })
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn the_registry_is_consistent() {
        let ids = ids();
        assert_eq!(ids.len(), BUILT_IN.len());
        let mut unique = ids.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!(unique.len(), ids.len(), "ids are unique: {ids:?}");
        for id in &ids {
            let p = by_id(id).unwrap();
            assert_eq!(p.id(), *id, "by_id({id}) gives the planner of that id");
            assert!(!p.version().is_empty() && !p.description().is_empty(), "{id}");
            assert!(
                id.chars().all(|c| c.is_ascii_lowercase() || c == '-'),
                "{id}: ids are kebab-case, for the command line"
            );
        }
        assert!(
            matches!(by_id("Direct"), Err(PlannerError::Unknown(_))),
            "ids are exact"
        );
    }
}
