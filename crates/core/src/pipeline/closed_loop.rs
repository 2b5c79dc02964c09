//! Closed-loop missions: the engine pauses at every scheduled surfacing of every glider,
//! in time order (fleet order at equal times), and asks a [`Replanner`] whether to keep or
//! replace the remaining waypoints. The glider then flies on; the result records every
//! replacement and every refused or missing answer as events, so the same answers give a
//! bit-identical run natively and in wasm.
//!
//! A replacement is checked like a plan (finite coordinates, waypoints and legs in open
//! water, the leg from the glider's fix included) unless the run's options turn checks
//! off. A refused replacement, a planner error or a timeout is a
//! [`EventKind::ReplanFailed`] event: the
//! glider keeps its last valid waypoints, as a real glider does without new orders.
//!
//! An answer that is not ready ([`Replanner::on_surfacing`] returning `None`) pauses the
//! mission: [`crate::pipeline::run::run_closed_loop`] returns [`ClosedLoop::Waiting`] with
//! the question. An asynchronous caller (a page worker) answers by calling again with every
//! answer so far: the mission is flown
//! again from the start (a few milliseconds a time) and the recorded answers are replayed,
//! which gives the same run as answering in one pass.

use serde::{Deserialize, Serialize};

use crate::pipeline::artifact::MissionResult;
use crate::pipeline::episode::Episode;
use crate::planning::protocol::MAX_WAYPOINTS;
use crate::planning::replan::{IssuedForecast, OwnObservations, Replanner, Reply, Surfacing};
use crate::science::observe::observe_glider;
use crate::vehicle::engine::{EngineError, EventKind, GliderRun, GliderStepper, SurfacingFix, World};
use crate::vehicle::mission::MissionSpec;
use crate::vehicle::plan::{FleetPlan, Plan, PlanError, PlanProvenance, Waypoint};
use crate::world::currents::CurrentModel;

/// What a run's closed loop did, from its events: the replacements flown, the answers
/// refused or missing, and whether a planner call ran out of time (wall time then shaped
/// the run, so it may not repeat). All zero for an open-loop run.
///
/// ```
/// use glider_core::pipeline::{closed_loop::ReplanCounts, episode::Episode, run::{RunOptions, run_planner}};
/// use glider_core::planning::planners;
/// # let json = include_str!("../../../../episodes/csf/episode.json");
/// let episode = Episode::from_json(json).unwrap();
/// let adaptive = planners::by_id("adaptive-science").unwrap();
/// let r = run_planner(&episode, adaptive.as_ref(), 1, RunOptions::default()).unwrap();
/// let counts = ReplanCounts::of(&r);
/// assert!(counts.replans > 0, "adaptive-science re-plans at surfacings");
/// assert_eq!((counts.failures, counts.timed_out), (0, false));
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ReplanCounts {
    /// `replanned` events: replacements accepted and flown.
    pub replans: usize,
    /// `replan_failed` events: answers refused, malformed, missing or late.
    pub failures: usize,
    /// Whether any of the failures was a timeout.
    pub timed_out: bool,
}

impl ReplanCounts {
    /// The counts over every glider's events.
    pub fn of(result: &MissionResult) -> Self {
        let mut counts = Self::default();
        for e in result.runs.iter().flat_map(|r| &r.events) {
            match e.kind {
                EventKind::Replanned { .. } => counts.replans += 1,
                EventKind::ReplanFailed { timed_out, .. } => {
                    counts.failures += 1;
                    counts.timed_out |= timed_out;
                }
                _ => {}
            }
        }
        counts
    }
}

/// How a closed-loop call ended.
#[derive(Debug)]
pub enum ClosedLoop {
    /// The mission was flown to its end.
    Done(Box<MissionResult>),
    /// The planner's answer to this surfacing is not ready: call again with it.
    Waiting(Box<Surfacing>),
}

/// The world the engine flies in for `mission` on `episode`.
pub(crate) fn world<'a>(episode: &'a Episode, mission: &'a MissionSpec) -> World<'a, CurrentModel> {
    World {
        bathymetry: episode.bathymetry(),
        masks: episode.masks(),
        currents: episode.currents(),
        mission,
    }
}

/// Flies a checked `plan`, asking `replanner` at every scheduled surfacing: the runs, or
/// the surfacing whose answer is not ready. Replacements are checked against the masks
/// when `check_plan` is set. [`crate::pipeline::run::run_closed_loop`] scores the runs.
pub(crate) fn fly(
    episode: &Episode,
    mission: &MissionSpec,
    plan: &FleetPlan,
    check_plan: bool,
    replanner: &mut dyn Replanner,
) -> Result<Result<Vec<GliderRun>, Box<Surfacing>>, EngineError> {
    mission.validate()?;
    if plan.plans.len() != mission.fleet.len() {
        return Err(PlanError::FleetMismatch(format!(
            "{} plans for {} gliders",
            plan.plans.len(),
            mission.fleet.len()
        ))
        .into());
    }
    let w = world(episode, mission);
    let mut gliders = mission
        .fleet
        .iter()
        .zip(&plan.plans)
        .map(|(g, p)| GliderStepper::new(w, g, p))
        .collect::<Result<Vec<_>, _>>()?;
    let mut next: Vec<Option<SurfacingFix>> = gliders.iter_mut().map(GliderStepper::advance).collect();
    let mut asking = true;
    // Forecasts the planner has: the first came with its view.
    let mut heard = 1;
    // The earliest pending surfacing, fleet order at equal times.
    while let Some(k) = (0..next.len())
        .filter(|&k| next[k].is_some())
        .min_by(|&a, &b| surfacing_time(&next[a]).total_cmp(&surfacing_time(&next[b])))
    {
        let fix = next[k].take().expect("chosen among pending surfacings");
        if asking {
            let mut surfacing = surfacing(episode, mission, k, &gliders[k], fix);
            let issued = episode.forecasts().partition_point(|f| f.issued_s <= surfacing.fix.t_s);
            if issued > heard {
                let latest = &episode.forecasts()[issued - 1];
                surfacing.forecast = Some(IssuedForecast {
                    issued_s: latest.issued_s,
                    currents: latest.currents.spec().for_planners(),
                });
                heard = issued;
            }
            let Some(reply) = replanner.on_surfacing(&surfacing) else {
                return Ok(Err(Box::new(surfacing)));
            };
            asking = apply(episode, mission, check_plan, &mut gliders[k], &surfacing, reply);
        }
        next[k] = gliders[k].advance();
    }
    Ok(Ok(gliders.into_iter().map(GliderStepper::finish).collect()))
}

fn surfacing_time(fix: &Option<SurfacingFix>) -> f64 {
    fix.as_ref().map_or(f64::INFINITY, |f| f.t_s)
}

fn surfacing(
    episode: &Episode,
    mission: &MissionSpec,
    k: usize,
    glider: &GliderStepper<'_, CurrentModel>,
    fix: SurfacingFix,
) -> Surfacing {
    let schedule = &mission.observation;
    let own = observe_glider(k, &fix.glider_id, glider.track(), schedule, episode.environment());
    Surfacing {
        glider_index: k,
        time_left_s: mission.clock.horizon_s - fix.t_s,
        fix,
        observations: OwnObservations::accepted(&own),
        noise_std: schedule.noise_std,
        forecast: None,
    }
}

/// Applies a reply; returns whether to keep asking.
fn apply(
    episode: &Episode,
    mission: &MissionSpec,
    check_plan: bool,
    glider: &mut GliderStepper<'_, CurrentModel>,
    s: &Surfacing,
    reply: Reply,
) -> bool {
    match reply {
        Reply::Keep => true,
        Reply::Replace(waypoints) => {
            let outcome = check_replacement(episode, mission, check_plan, s, &waypoints)
                .and_then(|()| glider.replan(&waypoints).map_err(|e| e.to_string()));
            if let Err(e) = outcome {
                glider.replan_failed(format!("{}: replacement refused: {e}", s.call()), false);
            }
            true
        }
        Reply::Failed {
            reason,
            timed_out,
            retry,
        } => {
            glider.replan_failed(reason, timed_out);
            retry
        }
    }
}

fn check_replacement(
    episode: &Episode,
    mission: &MissionSpec,
    check_plan: bool,
    s: &Surfacing,
    waypoints: &[Waypoint],
) -> Result<(), String> {
    if waypoints.len() > MAX_WAYPOINTS {
        return Err(format!(
            "`waypoints` has {} entries, over {MAX_WAYPOINTS}",
            waypoints.len()
        ));
    }
    if !check_plan || waypoints.is_empty() {
        return Ok(());
    }
    // The leg from where the glider is counts: a replacement may not send it across land.
    let here = Waypoint {
        lon_deg: s.fix.fix.lon_deg,
        lat_deg: s.fix.fix.lat_deg,
        acceptance_radius_m: mission.waypoints.acceptance_radius_m,
        dwell_s: 0.0,
    };
    let probe = Plan {
        glider_id: s.fix.glider_id.clone(),
        waypoints: core::iter::once(here).chain(waypoints.iter().copied()).collect(),
        provenance: PlanProvenance {
            planner: String::new(),
            version: String::new(),
            seed: 0,
            params: serde_json::Value::Null,
        },
    };
    // Indices are the answer's (`waypoints[i]`), not the probe's with the fix in front.
    probe
        .validate(episode.bathymetry(), episode.masks())
        .map_err(|e| match e {
            PlanError::WaypointNotInOcean {
                index,
                lon_deg,
                lat_deg,
                class,
                ..
            } => format!("`waypoints[{}]` ({lon_deg:.5}, {lat_deg:.5}) is {class}", index - 1),
            PlanError::BadWaypoint { index, reason, .. } => format!("`waypoints[{}]`: {reason}", index - 1),
            PlanError::LegBlocked {
                leg,
                lon_deg,
                lat_deg,
                class,
                ..
            } => {
                let from = if leg == 0 {
                    "the glider's position".to_owned()
                } else {
                    format!("`waypoints[{}]`", leg - 1)
                };
                format!("the leg from {from} to `waypoints[{leg}]` crosses {class} near ({lon_deg:.5}, {lat_deg:.5})")
            }
            other => other.to_string(),
        })
}

/// One answer of a closed-loop planner as a spec records it: which glider, when, and what
/// (a replacement or a failure; a surfacing with no record was answered `keep`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct RecordedAnswer {
    /// Glider id.
    pub glider_id: String,
    /// Time of the surfacing (s since the mission epoch).
    pub t_s: f64,
    /// What it answered.
    #[serde(flatten)]
    pub answer: Recorded,
}

/// What a recorded answer was.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(tag = "answer", rename_all = "snake_case")]
pub enum Recorded {
    /// The waypoints from the active one on were replaced.
    Replace {
        /// The new waypoints.
        waypoints: Vec<Waypoint>,
    },
    /// The answer was refused or missing.
    Failed {
        /// Why.
        reason: String,
        /// It did not come in time.
        timed_out: bool,
    },
}

/// The answers a closed-loop run recorded in its events, to fly it again without its
/// planner: a replacement where it re-planned, the recorded failure where an answer was
/// refused or missing, and `keep` at every other surfacing. Flying the run's plan with
/// this replanner gives the run's fingerprint.
#[derive(Debug, Clone, Default)]
pub struct Replay {
    answers: Vec<RecordedAnswer>,
}

impl Replay {
    /// The answers recorded in `runs`.
    pub fn of(runs: &[GliderRun]) -> Self {
        let mut answers = Vec::new();
        for r in runs {
            for e in &r.events {
                let answer = match &e.kind {
                    EventKind::Replanned { waypoints, .. } => Recorded::Replace {
                        waypoints: waypoints.clone(),
                    },
                    EventKind::ReplanFailed { reason, timed_out } => Recorded::Failed {
                        reason: reason.clone(),
                        timed_out: *timed_out,
                    },
                    _ => continue,
                };
                answers.push(RecordedAnswer {
                    glider_id: r.glider_id.clone(),
                    t_s: e.t_s,
                    answer,
                });
            }
        }
        Self { answers }
    }

    /// Answers recorded in a spec.
    pub fn of_answers(answers: &[RecordedAnswer]) -> Self {
        Self {
            answers: answers.to_vec(),
        }
    }

    /// The recorded answers, fleet order then time.
    pub fn answers(&self) -> &[RecordedAnswer] {
        &self.answers
    }
}

impl Replanner for Replay {
    fn on_surfacing(&mut self, s: &Surfacing) -> Option<Reply> {
        let recorded = self
            .answers
            .iter()
            .find(|a| a.glider_id == s.fix.glider_id && a.t_s == s.fix.t_s);
        Some(match recorded.map(|a| &a.answer) {
            None => Reply::Keep,
            Some(Recorded::Replace { waypoints }) => Reply::Replace(waypoints.clone()),
            Some(Recorded::Failed { reason, timed_out }) => Reply::Failed {
                reason: reason.clone(),
                timed_out: *timed_out,
                retry: true,
            },
        })
    }
}
