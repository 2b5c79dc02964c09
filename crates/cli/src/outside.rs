//! An outside planner as a process (`--planner-cmd`): started with `sh -c`, spoken to in
//! `glider-range-planner/1` (`glider_core::planning::protocol`) over its stdin and stdout,
//! one JSON line per message, its stderr passed through. Each call has a timeout; a
//! planner that times out, exits, writes an over-long line or answers wrongly gets a typed
//! error naming the call. The command runs in a process group of its own, and when the
//! range is done with it (a timeout, a broken answer, the end of the run) its stdin is
//! closed, it has half a second to exit, and then the whole group is killed: `sh`, the
//! interpreter it started and any child that holds its pipes, so a hung planner can
//! neither outlive the range nor hold its stderr open. A
//! planner whose `hello` lists the `surfacing` capability is asked again at every
//! scheduled surfacing ([`Replanner`]); there a refused answer is recorded and the glider
//! flies on, and a timeout or exit ends the planner's part in the mission (a late answer
//! would otherwise be read as the next one).
//! [`OutsidePlanners`] are the benchmark's: started once, asked for every case they play.

use std::io::{BufRead, BufReader, Read, Write};
use std::path::PathBuf;
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError, channel};
use std::time::Duration;

use anyhow::Context as _;

use glider_core::foundation::canonical::sha256_hex;
use glider_core::pipeline::artifact::MissionResult;
use glider_core::pipeline::benchmark::Case;
use glider_core::pipeline::closed_loop::ClosedLoop;
use glider_core::pipeline::episode::Episode;
use glider_core::pipeline::run::{RunOptions, mission_for, run_closed_loop, run_plan, sealed_view};
use glider_core::planning::planners;
use glider_core::planning::protocol::{
    MAX_MESSAGE_BYTES, PlannerHello, ProtocolError, hello_request, parse_hello, parse_plan, parse_surfacing,
    plan_request, surfacing_request,
};
use glider_core::planning::replan::{Replanner, Reply, Surfacing};
use glider_core::vehicle::mission::MissionSpec;
use glider_core::vehicle::plan::FleetPlan;

/// Why an outside planner gave no usable answer.
#[derive(Debug, thiserror::Error)]
pub enum OutsideError {
    /// The command could not be started.
    #[error("could not start the planner `{command}`: {reason}")]
    Spawn {
        /// The command line.
        command: String,
        /// What the OS said.
        reason: String,
    },
    /// No answer within the timeout.
    #[error("the planner did not answer `{call}` within {seconds} s (--planner-timeout)")]
    Timeout {
        /// The call.
        call: &'static str,
        /// The timeout.
        seconds: f64,
    },
    /// The process ended (or closed its stdout) before answering.
    #[error("the planner exited before answering `{call}`{status}")]
    Exited {
        /// The call.
        call: &'static str,
        /// Its exit status, if known.
        status: String,
    },
    /// The answer broke the protocol.
    #[error(transparent)]
    Protocol(#[from] ProtocolError),
}

enum Line {
    Text(String),
    TooLong(usize),
    Closed,
}

/// A running planner process.
pub struct OutsidePlanner {
    child: Child,
    /// `None` once closed.
    stdin: Option<ChildStdin>,
    lines: Receiver<Line>,
    timeout: Duration,
    /// What it said of itself.
    pub hello: PlannerHello,
    /// `sha256:` of the command line, recorded with its results.
    pub command_sha256: String,
    /// The mission of the last `plan` call, which surfacing answers are read against.
    mission: Option<MissionSpec>,
    /// Whether the process can still be asked.
    alive: bool,
}

impl OutsidePlanner {
    /// Starts `command` and exchanges `hello`.
    pub fn start(command: &str, timeout: Duration) -> Result<Self, OutsideError> {
        let mut sh = Command::new("sh");
        #[cfg(unix)]
        std::os::unix::process::CommandExt::process_group(&mut sh, 0);
        let mut child = sh
            .arg("-c")
            .arg(command)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .map_err(|e| OutsideError::Spawn {
                command: command.to_owned(),
                reason: e.to_string(),
            })?;
        let (Some(stdin), Some(stdout)) = (child.stdin.take(), child.stdout.take()) else {
            return Err(OutsideError::Spawn {
                command: command.to_owned(),
                reason: "no pipes".into(),
            });
        };
        let (tx, lines) = channel();
        // A reader thread, so that a silent planner meets the timeout instead of a block.
        std::thread::spawn(move || {
            let mut reader = BufReader::new(stdout);
            loop {
                let mut buf = Vec::new();
                let read = (&mut reader)
                    .take(MAX_MESSAGE_BYTES as u64 + 1)
                    .read_until(b'\n', &mut buf);
                let line = match read {
                    Ok(0) | Err(_) => Line::Closed,
                    Ok(n) if n > MAX_MESSAGE_BYTES => Line::TooLong(n),
                    Ok(_) => Line::Text(String::from_utf8_lossy(&buf).trim_end().to_owned()),
                };
                let closed = matches!(line, Line::Closed | Line::TooLong(_));
                if tx.send(line).is_err() || closed {
                    return;
                }
            }
        });
        let mut p = Self {
            child,
            stdin: Some(stdin),
            lines,
            timeout,
            hello: PlannerHello {
                kind: "hello".into(),
                name: String::new(),
                version: String::new(),
                capabilities: vec![],
            },
            command_sha256: sha256_hex(command.as_bytes()),
            mission: None,
            alive: true,
        };
        let answer = p.call("hello", &hello_request())?;
        p.hello = parse_hello(&answer)?;
        Ok(p)
    }

    fn call(&mut self, call: &'static str, request: &str) -> Result<String, OutsideError> {
        let exited = |p: &mut Self| OutsideError::Exited {
            call,
            status: p
                .child
                .try_wait()
                .ok()
                .flatten()
                .map_or_else(String::new, |s| format!(" ({s})")),
        };
        let Some(stdin) = self.stdin.as_mut() else {
            return Err(exited(self));
        };
        if writeln!(stdin, "{request}").and_then(|_| stdin.flush()).is_err() {
            return Err(exited(self));
        }
        match self.lines.recv_timeout(self.timeout) {
            Ok(Line::Text(t)) => Ok(t),
            Ok(Line::TooLong(n)) => Err(ProtocolError::TooLarge { call, bytes: n }.into()),
            Ok(Line::Closed) | Err(RecvTimeoutError::Disconnected) => {
                // Give the process a moment to report its status.
                std::thread::sleep(Duration::from_millis(50));
                Err(exited(self))
            }
            Err(RecvTimeoutError::Timeout) => Err(OutsideError::Timeout {
                call,
                seconds: self.timeout.as_secs_f64(),
            }),
        }
    }

    /// Asks for the fleet's plan from the sealed view at `view_path`.
    pub fn plan(&mut self, view_path: &str, mission: &MissionSpec, seed: u64) -> Result<FleetPlan, OutsideError> {
        let gliders: Vec<String> = mission.fleet.iter().map(|g| g.id.clone()).collect();
        let answer = self.call("plan", &plan_request(view_path, &gliders, seed))?;
        self.mission = Some(mission.clone());
        Ok(parse_plan(&answer, mission, &self.hello, seed)?)
    }

    /// Whether it asked to be called at surfacings.
    pub fn closed_loop(&self) -> bool {
        self.hello.capabilities.iter().any(|c| c == "surfacing")
    }

    /// Flies `plan` (its own, from [`OutsidePlanner::plan`]): open loop, or asking the
    /// planner at every surfacing when it is a closed-loop planner.
    pub fn fly(
        &mut self,
        episode: &Episode,
        mission: MissionSpec,
        mut plan: FleetPlan,
        command: &str,
        options: RunOptions,
    ) -> anyhow::Result<MissionResult> {
        let code = code_digests(command);
        for p in &mut plan.plans {
            p.provenance.params["code"] = code.clone();
        }
        let planner_ref = plan.planner_ref();
        let whose = format!(
            "flying the plan of outside planner `{}` {}",
            self.hello.name, self.hello.version
        );
        if !self.closed_loop() {
            return run_plan(episode, mission, plan, planner_ref, options).context(whose);
        }
        match run_closed_loop(episode, mission, plan, planner_ref, options, self).context(whose)? {
            ClosedLoop::Done(r) => Ok(*r),
            ClosedLoop::Waiting(s) => anyhow::bail!("no answer at the surfacing at t = {} s", s.fix.t_s),
        }
    }
}

impl Replanner for OutsidePlanner {
    fn on_surfacing(&mut self, s: &Surfacing) -> Option<Reply> {
        let failed = |reason: String, timed_out: bool, retry: bool| Reply::Failed {
            reason,
            timed_out,
            retry,
        };
        let (Some(mission), true) = (self.mission.clone(), self.alive) else {
            return Some(failed(
                "the planner was not started for this mission".into(),
                false,
                false,
            ));
        };
        let at = s.call();
        Some(match self.call("surfacing", &surfacing_request(s)) {
            Ok(line) => match parse_surfacing(&line, &mission) {
                Ok(reply) => reply,
                Err(e) => failed(format!("{at}: {e}"), false, true),
            },
            Err(e) => {
                // Out of step or gone: ask no more in this mission.
                self.alive = false;
                self.stop();
                failed(format!("{at}: {e}"), matches!(e, OutsideError::Timeout { .. }), false)
            }
        })
    }
}

impl OutsidePlanner {
    /// Closes its stdin, gives it half a second to exit, then kills its process group
    /// (whatever it started as well) and reaps it.
    fn stop(&mut self) {
        self.stdin = None;
        let until = std::time::Instant::now() + Duration::from_millis(500);
        while std::time::Instant::now() < until && matches!(self.child.try_wait(), Ok(None)) {
            std::thread::sleep(Duration::from_millis(10));
        }
        #[cfg(unix)]
        {
            use nix::sys::signal::{Signal, killpg};
            use nix::unistd::Pid;
            // The group outlives `sh` while anything it started runs; gone, this is ESRCH.
            if let Ok(pid) = i32::try_from(self.child.id()) {
                let _ = killpg(Pid::from_raw(pid), Signal::SIGKILL);
            }
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Drop for OutsidePlanner {
    fn drop(&mut self) {
        self.stop();
    }
}

/// Outside planners of a benchmark (`bench --planner NAME=CMD`), each started once when
/// first needed and asked for every case it plays; the sealed views are written under
/// `views/` in the output directory, one per distinct view (episode, dive policy, the
/// first 12 hex digits of its digest: a seeded family has one per ocean).
pub struct OutsidePlanners {
    entries: Vec<(String, String, Option<OutsidePlanner>)>,
    timeout: Duration,
    views: PathBuf,
}

impl OutsidePlanners {
    /// Parses `NAME=CMD` arguments; names must be kebab-case and not a built-in's.
    pub fn parse(specs: &[String], timeout: Duration, views: PathBuf) -> anyhow::Result<Self> {
        let mut entries: Vec<(String, String, Option<OutsidePlanner>)> = Vec::new();
        for s in specs {
            let Some((name, cmd)) = s.split_once('=') else {
                anyhow::bail!("--planner `{s}`: expected NAME=COMMAND");
            };
            let kebab = !name.is_empty()
                && name
                    .chars()
                    .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-');
            if !kebab || planners::ids().contains(&name) || entries.iter().any(|(n, _, _)| n == name) {
                anyhow::bail!("--planner `{name}`: the name must be new, in kebab-case (a-z, 0-9, -)");
            }
            entries.push((name.to_owned(), cmd.to_owned(), None));
        }
        Ok(Self {
            entries,
            timeout,
            views,
        })
    }

    /// The planners' names, in the order given.
    pub fn names(&self) -> Vec<&str> {
        self.entries.iter().map(|(n, _, _)| n.as_str()).collect()
    }

    /// Each planner's name, command line, its SHA-256 and its code's ([`code_digests`]).
    pub fn record(&self) -> serde_json::Value {
        self.entries
            .iter()
            .map(|(name, command, _)| {
                serde_json::json!({
                    "name": name,
                    "command": command,
                    "command_sha256": sha256_hex(command.as_bytes()),
                    "code": code_digests(command),
                })
            })
            .collect()
    }

    /// Whether `name` is one of these planners.
    pub fn has(&self, name: &str) -> bool {
        self.entries.iter().any(|(n, _, _)| n == name)
    }

    /// Runs one case with the outside planner it names; a failure is this case's alone
    /// (the planner is restarted for the next one).
    pub fn run_case(
        &mut self,
        episode: &Episode,
        case: &Case<'_>,
        options: RunOptions,
    ) -> anyhow::Result<MissionResult> {
        let mission = mission_for(episode, options);
        let view = sealed_view(episode, &mission)?;
        crate::exit::create_out_dir(&self.views)?;
        // Named by its digest as well: a seeded family's oceans share the episode's name and
        // the dive, and each seed's planner must be given its own ocean's view.
        let hex = view.digest.strip_prefix("sha256:").unwrap_or(&view.digest);
        let path = self.views.join(format!(
            "{}-{}-{}.json",
            case.episode,
            case.dive.name(),
            &hex[..hex.len().min(12)]
        ));
        if !path.is_file() {
            std::fs::write(&path, view.to_file()?)?;
        }
        let timeout = self.timeout;
        let entry = self
            .entries
            .iter_mut()
            .find(|(n, _, _)| n == case.planner)
            .ok_or_else(|| anyhow::anyhow!("no outside planner `{}`", case.planner))?;
        if entry.2.is_none() {
            entry.2 = Some(OutsidePlanner::start(&entry.1, timeout)?);
        }
        let planner = entry.2.as_mut().ok_or_else(|| anyhow::anyhow!("planner not started"))?;
        let answer = planner.plan(&path.to_string_lossy(), &mission, case.seed);
        let plan = match answer {
            Ok(p) => p,
            Err(e) => {
                entry.2 = None;
                return Err(e.into());
            }
        };
        let result = planner.fly(episode, mission, plan, &entry.1, options);
        if !planner.alive {
            // It timed out or exited mid-mission: a fresh process for the next case.
            entry.2 = None;
        }
        result
    }
}

/// The SHA-256 of every file a command line names (its words that are readable files),
/// sorted: recorded in the plan's provenance as `code`, so a result says which planner
/// code made it. Neither paths nor the command line enter it, so the same planner file
/// gives the same plan, and fingerprint, through every door (the page records the
/// SHA-256 of the module it was given).
pub fn code_digests(command: &str) -> serde_json::Value {
    let mut out: Vec<String> = command
        .split_whitespace()
        .map(|w| w.trim_matches(|c| c == '"' || c == '\''))
        .filter_map(|w| std::fs::read(w).ok())
        .map(|bytes| sha256_hex(&bytes))
        .collect();
    out.sort();
    out.dedup();
    serde_json::json!(out)
}
