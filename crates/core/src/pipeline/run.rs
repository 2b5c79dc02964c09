//! The plan-to-observation pipeline: preflight → planner (through the [`PlannerView`]) →
//! engine (and the same plan once more through still water, for the plan-versus-track
//! metrics) → observation operator → evaluator → [`MissionResult`]. Manual and imported
//! plans enter at [`run_plan`] and meet the same engine, sensor and evaluator.

use crate::pipeline::artifact::{ArtifactError, EpisodeRef, MissionResult, metrics};
use crate::pipeline::closed_loop::{ClosedLoop, fly, world};
use crate::pipeline::episode::{Episode, PreflightError};
use crate::planning::planners::{Planner, PlannerError, PlannerView, plan_fleet};
use crate::planning::replan::Replanner;
use crate::planning::sealed::SealedView;
use crate::planning::segments::SegmentError;
use crate::science::{evaluate, observe};
use crate::vehicle::engine::{EngineError, GliderRun, World, flown_plan, run_fleet};
use crate::vehicle::flight::vehicle::FlightTier;
use crate::vehicle::mission::{DivePreset, GliderPreflight, MissionSpec};
use crate::vehicle::plan::{FleetPlan, PlanError, PlannerRef};
use crate::world::currents::{CurrentModel, CurrentSpec};

/// Options of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunOptions {
    /// Replace every glider's dive policy with a preset.
    pub dive: Option<DivePreset>,
    /// Refuse plans whose waypoints or legs leave open water (on by default). Off, the
    /// engine flies the plan and reports the violation as a vehicle state.
    pub check_plan: bool,
    /// Fly every glider at this flight tier (the reference Slocum for the flight tiers).
    pub flight: Option<FlightTier>,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            dive: None,
            check_plan: true,
            flight: None,
        }
    }
}

/// Errors that stop an experiment (inputs, not vehicle outcomes).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExperimentError {
    /// Preflight refused the mission.
    #[error("preflight: {0}")]
    Preflight(PreflightError),
    /// The planner failed.
    #[error(transparent)]
    Planner(#[from] PlannerError),
    /// The plan is invalid (its message already names the plan's glider).
    #[error("{0}")]
    Plan(PlanError),
    /// The engine refused its inputs.
    #[error("engine: {0}")]
    Engine(EngineError),
    /// The segmentation could not be built for this mission.
    #[error(transparent)]
    Segments(#[from] SegmentError),
    /// The result could not be encoded.
    #[error(transparent)]
    Artifact(#[from] ArtifactError),
}

// By hand rather than `#[from]`, which would also make the inner error the `source` and
// have an error chain (the CLI's) print its message twice under the prefix.
impl From<PreflightError> for ExperimentError {
    fn from(e: PreflightError) -> Self {
        Self::Preflight(e)
    }
}

impl From<PlanError> for ExperimentError {
    fn from(e: PlanError) -> Self {
        Self::Plan(e)
    }
}

impl From<EngineError> for ExperimentError {
    fn from(e: EngineError) -> Self {
        Self::Engine(e)
    }
}

/// The episode's mission with options applied.
pub fn mission_for(episode: &Episode, options: RunOptions) -> MissionSpec {
    let m = episode.mission().clone();
    let m = match options.dive {
        Some(d) => m.with_dive(d),
        None => m,
    };
    match options.flight {
        Some(tier) => m.with_flight(tier),
        None => m.with_flown_speeds(),
    }
}

/// Plans every glider with a built-in or custom planner and runs the mission; a
/// closed-loop planner ([`Planner::replanner`]) is asked again at every surfacing.
pub fn run_planner(
    episode: &Episode,
    planner: &dyn Planner,
    seed: u64,
    options: RunOptions,
) -> Result<MissionResult, ExperimentError> {
    let mission = mission_for(episode, options);
    episode.preflight(&mission)?;
    let segments = episode.segmentation(&mission)?;
    let view = episode.planner_view(&mission, &segments);
    let plan = plan_fleet(planner, &view, seed)?;
    let planner_ref = planner_ref(planner, seed);
    let Some(mut replanner) = planner.replanner(&view, seed) else {
        return run_plan(episode, mission.clone(), plan, planner_ref, options);
    };
    match run_closed_loop(episode, mission.clone(), plan, planner_ref, options, replanner.as_mut())? {
        ClosedLoop::Done(result) => Ok(*result),
        ClosedLoop::Waiting(s) => Err(PlannerError::NoRoute {
            planner: planner.id().to_owned(),
            glider: s.fix.glider_id,
            reason: format!("gave no answer at the surfacing at t = {} s", s.fix.t_s),
        }
        .into()),
    }
}

/// Preflights `mission` and plans every glider through the [`PlannerView`], without
/// running it: what the page's Routes tab shows before a run.
pub fn plan_mission(
    episode: &Episode,
    mission: &MissionSpec,
    planner: &dyn Planner,
    seed: u64,
) -> Result<(FleetPlan, PlannerRef), ExperimentError> {
    episode.preflight(mission)?;
    let segments = episode.segmentation(mission)?;
    let view: PlannerView<'_> = episode.planner_view(mission, &segments);
    let plan = plan_fleet(planner, &view, seed)?;
    Ok((plan, planner_ref(planner, seed)))
}

pub(crate) fn planner_ref(planner: &dyn Planner, seed: u64) -> PlannerRef {
    PlannerRef {
        id: planner.id().to_owned(),
        version: planner.version().to_owned(),
        seed,
    }
}

/// What an outside planner may see of `mission` on `episode`: the [`PlannerView`] as a
/// file ([`SealedView`]), after preflight.
pub fn sealed_view(episode: &Episode, mission: &MissionSpec) -> Result<SealedView, ExperimentError> {
    let preflight = episode.preflight(mission)?;
    let segments = episode.segmentation(mission)?;
    let view = episode.planner_view(mission, &segments);
    Ok(SealedView::of(&view, preflight).map_err(ArtifactError::from)?)
}

/// Runs a given fleet plan (manual, imported, or from [`run_planner`]).
pub fn run_plan(
    episode: &Episode,
    mission: MissionSpec,
    plan: FleetPlan,
    planner: PlannerRef,
    options: RunOptions,
) -> Result<MissionResult, ExperimentError> {
    let preflight = checked(episode, &mission, &plan, options)?;
    let runs = run_fleet(world(episode, &mission), &plan)?;
    score(episode, mission, preflight, plan, planner, runs)
}

/// Flies `plan` on `episode` and asks `replanner` at every scheduled surfacing of every
/// glider ([`crate::pipeline::closed_loop`]): the result, or the surfacing whose answer
/// is not ready yet (call again with it answered; the answers so far are replayed).
pub fn run_closed_loop(
    episode: &Episode,
    mission: MissionSpec,
    plan: FleetPlan,
    planner: PlannerRef,
    options: RunOptions,
    replanner: &mut dyn Replanner,
) -> Result<ClosedLoop, ExperimentError> {
    let preflight = checked(episode, &mission, &plan, options)?;
    match fly(episode, &mission, &plan, options.check_plan, replanner)? {
        Ok(runs) => score(episode, mission, preflight, plan, planner, runs).map(|r| ClosedLoop::Done(Box::new(r))),
        Err(waiting) => Ok(ClosedLoop::Waiting(waiting)),
    }
}

/// Preflight, and the plan's check against the masks unless `options` turn it off.
fn checked(
    episode: &Episode,
    mission: &MissionSpec,
    plan: &FleetPlan,
    options: RunOptions,
) -> Result<Vec<GliderPreflight>, ExperimentError> {
    let preflight = episode.preflight(mission)?;
    if options.check_plan {
        plan.validate(mission, episode.bathymetry(), episode.masks())?;
    } else {
        plan.check_values()?;
    }
    Ok(preflight)
}

/// Everything after the flight: the still-water run of the plans flown, observations,
/// evaluation, metrics and the fingerprint.
fn score(
    episode: &Episode,
    mission: MissionSpec,
    preflight: Vec<GliderPreflight>,
    plan: FleetPlan,
    planner: PlannerRef,
    runs: Vec<GliderRun>,
) -> Result<MissionResult, ExperimentError> {
    // What each glider actually flew toward: the plan with a closed-loop planner's
    // replacements applied (the plan itself for an open-loop run).
    let flown = FleetPlan {
        plans: plan
            .plans
            .iter()
            .zip(&runs)
            .map(|(p, r)| flown_plan(p, &r.events))
            .collect(),
    };
    let world = world(episode, &mission);
    // The same plan through still water: what the currents gained or cost (with no
    // current, the run itself).
    let still_water = CurrentModel::off();
    let still = match episode.currents().spec() {
        CurrentSpec::Off {} => None,
        _ => Some(run_fleet(
            World {
                currents: &still_water,
                ..world
            },
            &flown,
        )?),
    };
    let (fleet_track, glider_track) =
        metrics::plan_track_metrics(&mission, &flown, &runs, still.as_deref().unwrap_or(&runs))?;
    let observations = observe::observe(&runs, &mission.observation, episode.environment());
    let segmentation = episode.segmentation(&mission)?;
    let (science, lattice, posterior) =
        evaluate::evaluate_on_lattice(episode.environment(), episode.bathymetry(), &observations);
    let segments = metrics::segment_metrics(&segmentation, &lattice, &posterior, &runs, &observations);
    let per_glider = metrics::glider_metrics(&runs, &observations, glider_track);
    let fleet = metrics::fleet_metrics(&runs, &observations, fleet_track, science);
    let mut result = MissionResult {
        episode: EpisodeRef {
            id: episode.id().to_owned(),
            digest: episode.digest().to_owned(),
        },
        sources: episode.sources(),
        mission,
        planner,
        preflight,
        plan,
        runs,
        observations,
        metrics: fleet,
        per_glider,
        segments,
        fingerprint: String::new(),
    };
    result.fingerprint = result.compute_fingerprint().map_err(ArtifactError::from)?;
    Ok(result)
}
