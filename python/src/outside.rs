//! Python objects as planners: the planner protocol (docs/planner-protocol.md) spoken
//! in-process instead of over a pipe. The package's adapter (`glider_range/_planner.py`)
//! turns a user's object or module into the protocol's text: `plan(view_json, gliders,
//! seed)` answers a `plan` line and `on_surfacing(state_json)` a `surfacing` answer; this
//! module reads those answers with the CLI's own parsers ([`parse_plan`],
//! [`parse_surfacing`]), records the planner's name, version and code digests as the CLI
//! does, and flies the mission with the GIL released, taking it back only for each
//! surfacing call. So the same planner file gives the same fingerprint here as through
//! `glider-range run --planner-cmd "python3 FILE"` and the page.
//!
//! An exception from `on_surfacing` is what a planner process's exit is to the CLI: the
//! glider keeps its waypoints, the result records a `replan_failed` event and the planner
//! is not asked again in that mission. A `KeyboardInterrupt` (any exception that is not
//! an `Exception`) stops the run and is raised again. There is no time limit per call: an
//! in-process call cannot be interrupted safely (the CLI's door has `--planner-timeout`).

use glider_core::pipeline::artifact::MissionResult;
use glider_core::pipeline::closed_loop::ClosedLoop;
use glider_core::pipeline::episode::Episode as CoreEpisode;
use glider_core::pipeline::run::{RunOptions, run_closed_loop, run_plan, sealed_view};
use glider_core::planning::protocol::{parse_hello, parse_plan, parse_surfacing, surfacing_request};
use glider_core::planning::replan::{Replanner, Reply, Surfacing};
use glider_core::vehicle::mission::MissionSpec;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;

use crate::{PlanError, RunError, experiment};

/// What the adapter says of the planner: the protocol's `hello`, and the code digests.
struct About {
    hello: glider_core::planning::protocol::PlannerHello,
    code: Vec<String>,
}

fn about(adapter: &Bound<'_, PyAny>) -> PyResult<About> {
    let name: String = adapter.getattr("name")?.extract()?;
    let version: String = adapter.getattr("version")?.extract()?;
    let closed_loop: bool = adapter.getattr("closed_loop")?.extract()?;
    let mut code: Vec<String> = adapter.getattr("code")?.extract()?;
    code.sort();
    code.dedup();
    let capabilities = if closed_loop {
        vec!["plan", "surfacing"]
    } else {
        vec!["plan"]
    };
    // The CLI's own check of a hello: the same names are refused through both doors.
    let line = serde_json::json!({"type": "hello", "name": name, "version": version, "capabilities": capabilities});
    let hello = parse_hello(&line.to_string()).map_err(|e| PlanError::new_err(e.to_string()))?;
    Ok(About { hello, code })
}

/// An exception from the planner's `call`, as the error the run raises: a `PlanError`
/// naming the call and the exception, the exception itself as its cause.
fn raised(py: Python<'_>, call: &str, e: PyErr) -> PyErr {
    if !e.is_instance_of::<PyException>(py) {
        return e;
    }
    let err = PlanError::new_err(format!("the planner raised in `{call}`: {e}"));
    err.set_cause(py, Some(e));
    err
}

/// Plans `mission` on `episode` with the adapter's planner and flies it (asking it at
/// every surfacing when it is closed loop).
pub(crate) fn fly(
    py: Python<'_>,
    episode: &CoreEpisode,
    mission: MissionSpec,
    adapter: &Bound<'_, PyAny>,
    seed: u64,
    options: RunOptions,
) -> PyResult<MissionResult> {
    let about = about(adapter)?;
    let view = sealed_view(episode, &mission).map_err(experiment)?;
    let text = view.to_file().map_err(|e| RunError::new_err(e.to_string()))?;
    let gliders: Vec<String> = mission.fleet.iter().map(|g| g.id.clone()).collect();
    let answer: String = adapter
        .call_method1("plan", (text, gliders, seed))
        .map_err(|e| raised(py, "plan", e))?
        .extract()?;
    let mut plan = parse_plan(&answer, &mission, &about.hello, seed).map_err(|e| PlanError::new_err(e.to_string()))?;
    let code = serde_json::json!(about.code);
    for p in &mut plan.plans {
        p.provenance.params["code"] = code.clone();
    }
    let planner = plan.planner_ref();
    if about.hello.capabilities.iter().all(|c| c != "surfacing") {
        return py
            .allow_threads(|| run_plan(episode, mission, plan, planner, options))
            .map_err(experiment);
    }
    let mut replanner = PyReplanner {
        adapter: adapter.clone().unbind(),
        mission: mission.clone(),
        alive: true,
        interrupt: None,
    };
    let flown = py.allow_threads(|| run_closed_loop(episode, mission, plan, planner, options, &mut replanner));
    if let Some(e) = replanner.interrupt {
        return Err(e);
    }
    match flown.map_err(experiment)? {
        ClosedLoop::Done(r) => Ok(*r),
        ClosedLoop::Waiting(s) => Err(RunError::new_err(format!("no answer at {}", s.call()))),
    }
}

/// Asks the adapter at each surfacing, taking the GIL for the call only.
struct PyReplanner {
    adapter: Py<PyAny>,
    mission: MissionSpec,
    alive: bool,
    /// A `KeyboardInterrupt` or `SystemExit` from the planner: the run stops asking and
    /// the caller raises it.
    interrupt: Option<PyErr>,
}

impl Replanner for PyReplanner {
    fn on_surfacing(&mut self, s: &Surfacing) -> Option<Reply> {
        let failed = |reason: String, retry: bool| Reply::Failed {
            reason,
            timed_out: false,
            retry,
        };
        if !self.alive {
            return Some(failed(format!("{}: the planner is no longer asked", s.call()), false));
        }
        let at = s.call();
        Python::with_gil(|py| {
            let answer = self
                .adapter
                .bind(py)
                .call_method1("on_surfacing", (surfacing_request(s),))
                .and_then(|v| v.extract::<String>());
            Some(match answer {
                Ok(line) => match parse_surfacing(&line, &self.mission) {
                    Ok(reply) => reply,
                    Err(e) => failed(format!("{at}: {e}"), true),
                },
                Err(e) => {
                    self.alive = false;
                    let reason = format!("{at}: the planner raised {e}");
                    if !e.is_instance_of::<PyException>(py) {
                        self.interrupt = Some(e);
                    }
                    failed(reason, false)
                }
            })
        })
    }
}
