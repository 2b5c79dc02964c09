//! A closed-loop mission one surfacing at a time, for the Gymnasium environment
//! (`glider_range/env.py`): the caller gives the first plan, is handed each scheduled
//! surfacing's message, answers it, and is handed the next, until the mission ends and is
//! scored. Between answers the engine is paused, not re-flown: the mission runs in its own
//! thread through [`run_closed_loop`], whose [`Replanner`] hands each surfacing over a
//! channel and waits for the answer (the GIL is released while it waits). The answers are
//! read by the planner protocol's parsers, so a session's run is the run a planner giving
//! the same answers gets through any door, fingerprint included.
//!
//! After each surfacing the session also adds the glider's new accepted observations to a
//! [`KernelUpdate`] and reports the skill of the map so far: the evaluator's reconstruction
//! against the hidden reference, which the environment uses as a training reward only. The
//! reference stays inside the session; what it hands out are the protocol's messages and
//! that one number.

use std::sync::mpsc::{Receiver, Sender, channel};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

use glider_core::pipeline::artifact::MissionResult;
use glider_core::pipeline::closed_loop::ClosedLoop;
use glider_core::pipeline::episode::Episode as CoreEpisode;
use glider_core::pipeline::run::{ExperimentError, RunOptions, mission_for, run_closed_loop, sealed_view};
use glider_core::planning::protocol::{parse_hello, parse_plan, parse_surfacing, surfacing_request};
use glider_core::planning::replan::{Replanner, Reply, Surfacing};
use glider_core::science::evaluate::{KernelUpdate, LatticeTruth};
use glider_core::science::observe::{Observation, QcReason};
use glider_core::vehicle::mission::MissionSpec;
use pyo3::prelude::*;

use crate::{Episode, PlanError, RunError, RunResult, Seed, dive, experiment};

/// What the mission's thread hands back.
enum Step {
    Surfacing(Box<Surfacing>),
    Done(Box<Result<MissionResult, ExperimentError>>),
    /// The closed loop paused for an answer it did not get (a session answers every one).
    Paused(Box<Surfacing>),
}

/// The engine's side of the channel.
struct Link {
    steps: Sender<Step>,
    answers: Receiver<Reply>,
}

impl Replanner for Link {
    fn on_surfacing(&mut self, s: &Surfacing) -> Option<Reply> {
        let closed = || Reply::Failed {
            reason: format!("{}: the session was closed", s.call()),
            timed_out: false,
            retry: false,
        };
        if self.steps.send(Step::Surfacing(Box::new(s.clone()))).is_err() {
            return Some(closed());
        }
        Some(self.answers.recv().unwrap_or_else(|_| closed()))
    }
}

/// One mission flown surfacing by surfacing.
#[pyclass(module = "glider_range._glider_range")]
pub(crate) struct Session {
    episode: Arc<CoreEpisode>,
    mission: MissionSpec,
    options: RunOptions,
    seed: u64,
    lattice: LatticeTruth,
    update: KernelUpdate,
    /// Observations of each glider already added to `update`.
    seen: Vec<usize>,
    answers: Option<Sender<Reply>>,
    /// Behind a lock only because a Python object must be shareable between threads.
    steps: Option<Mutex<Receiver<Step>>>,
    thread: Option<JoinHandle<()>>,
    result: Option<MissionResult>,
}

impl Session {
    /// Waits for the mission's next step: the surfacing's message, or `None` once scored.
    fn next(&mut self, py: Python<'_>) -> PyResult<Option<String>> {
        let Some(steps) = &self.steps else {
            return Err(RunError::new_err("the session's mission has not started or has ended"));
        };
        let step = py.allow_threads(|| steps.lock().map_err(|_| ()).and_then(|r| r.recv().map_err(|_| ())));
        match step {
            Ok(Step::Surfacing(s)) => {
                self.observe(&s);
                Ok(Some(surfacing_request(&s)))
            }
            Ok(Step::Done(done)) => {
                self.answers = None;
                self.steps = None;
                if let Some(t) = self.thread.take() {
                    let _ = t.join();
                }
                self.result = Some((*done).map_err(experiment)?);
                Ok(None)
            }
            Ok(Step::Paused(s)) => Err(RunError::new_err(format!(
                "the mission paused without an answer at {}",
                s.call()
            ))),
            Err(_) => Err(RunError::new_err("the mission's thread ended without a result")),
        }
    }

    /// Adds the surfacing glider's new accepted observations to the kernel update.
    fn observe(&mut self, s: &Surfacing) {
        let own = &s.observations;
        let from = self.seen[s.glider_index].min(own.len());
        let new: Vec<Observation> = (from..own.len())
            .map(|i| Observation {
                glider_id: s.fix.glider_id.clone(),
                t_s: own.t_s[i],
                lon_deg: own.lon_deg[i],
                lat_deg: own.lat_deg[i],
                depth_m: own.depth_m[i],
                value: Some(own.value[i]),
                qc_flag: 1,
                qc: QcReason::Pass,
            })
            .collect();
        self.update.add(self.episode.environment(), &self.lattice, &new);
        self.seen[s.glider_index] = own.len();
    }
}

#[pymethods]
impl Session {
    /// A session of `episode`'s mission (with a dive preset if given); the planner's seed
    /// is recorded in the plan.
    #[new]
    #[pyo3(signature = (episode, seed = Seed(1), dive = None))]
    fn new(episode: &Episode, seed: Seed, dive: Option<&str>) -> PyResult<Self> {
        let seed = seed.0;
        let options = RunOptions {
            dive: self::dive(dive)?,
            ..RunOptions::default()
        };
        let ep = Arc::clone(&episode.0);
        let mission = mission_for(&ep, options);
        // Preflight (the view's own check) refuses an infeasible mission here, not later.
        ep.preflight(&mission).map_err(|e| experiment(e.into()))?;
        let lattice = LatticeTruth::new(ep.environment(), ep.bathymetry());
        Ok(Self {
            update: KernelUpdate::new(&lattice),
            seen: vec![0; mission.fleet.len()],
            episode: ep,
            mission,
            options,
            seed,
            lattice,
            answers: None,
            steps: None,
            thread: None,
            result: None,
        })
    }

    /// The sealed planner view as JSON text: `planner-view.json`'s content, its keys in
    /// the struct's order rather than the file's canonical order (which costs as much
    /// again to make). Made on each call: it is the same for every session of one
    /// episode and dive, so keep it.
    fn view_json(&self, py: Python<'_>) -> PyResult<String> {
        py.allow_threads(|| {
            let view = sealed_view(&self.episode, &self.mission).map_err(|e| e.to_string())?;
            serde_json::to_string(&view).map_err(|e| e.to_string())
        })
        .map_err(RunError::new_err)
    }

    /// Starts the mission with a `plan` answer (the protocol's line) from planner `name`
    /// `version` whose code has the SHA-256 digests `code` (recorded in the plan, as the
    /// CLI records a planner command's files): the first surfacing's message, or `None`
    /// when the mission ended before one.
    #[pyo3(signature = (plan, name = "glider-range-gym", version = "1", code = Vec::new()))]
    fn start(
        &mut self,
        py: Python<'_>,
        plan: &str,
        name: &str,
        version: &str,
        mut code: Vec<String>,
    ) -> PyResult<Option<String>> {
        if self.steps.is_some() || self.result.is_some() {
            return Err(RunError::new_err("the session's mission has already started"));
        }
        let hello = serde_json::json!({"type": "hello", "name": name, "version": version, "capabilities": ["plan", "surfacing"]});
        let hello = parse_hello(&hello.to_string()).map_err(|e| PlanError::new_err(e.to_string()))?;
        let mut plan =
            parse_plan(plan, &self.mission, &hello, self.seed).map_err(|e| PlanError::new_err(e.to_string()))?;
        if !code.is_empty() {
            code.sort();
            code.dedup();
            for p in &mut plan.plans {
                p.provenance.params["code"] = serde_json::json!(code);
            }
        }
        let (answers, answered) = channel();
        let (stepped, steps) = channel();
        let (episode, mission, options) = (Arc::clone(&self.episode), self.mission.clone(), self.options);
        let thread = std::thread::Builder::new()
            .name("glider-range-session".into())
            .spawn(move || {
                let planner = plan.planner_ref();
                let mut link = Link {
                    steps: stepped,
                    answers: answered,
                };
                let step = match run_closed_loop(&episode, mission, plan, planner, options, &mut link) {
                    Ok(ClosedLoop::Done(r)) => Step::Done(Box::new(Ok(*r))),
                    Ok(ClosedLoop::Waiting(s)) => Step::Paused(s),
                    Err(e) => Step::Done(Box::new(Err(e))),
                };
                let _ = link.steps.send(step);
            })
            .map_err(|e| RunError::new_err(format!("cannot start the mission's thread: {e}")))?;
        self.answers = Some(answers);
        self.steps = Some(Mutex::new(steps));
        self.thread = Some(thread);
        self.next(py)
    }

    /// Answers the current surfacing with a `surfacing` answer line (`{"type":"keep"}` or
    /// `{"type":"replace","waypoints":[…]}`): the next surfacing's message, or `None` once
    /// the mission ended. A malformed answer raises `PlanError` and leaves the surfacing
    /// unanswered.
    fn answer(&mut self, py: Python<'_>, line: &str) -> PyResult<Option<String>> {
        let reply = parse_surfacing(line, &self.mission).map_err(|e| PlanError::new_err(e.to_string()))?;
        let Some(answers) = &self.answers else {
            return Err(RunError::new_err("the session has no surfacing to answer"));
        };
        answers
            .send(reply)
            .map_err(|_| RunError::new_err("the mission's thread has ended"))?;
        self.next(py)
    }

    /// The skill S_rec of the map from every accepted observation reported so far (the
    /// scored result's once the mission ended); NaN where the prior is already exact.
    fn skill(&self) -> f64 {
        match &self.result {
            Some(r) => r.metrics.science.skill.unwrap_or(f64::NAN),
            None => self
                .update
                .skill(self.episode.environment(), &self.lattice)
                .unwrap_or(f64::NAN),
        }
    }

    /// The scored mission once it ended, else `None`.
    fn result(&self) -> Option<RunResult> {
        self.result.clone().map(RunResult)
    }
}
