//! One mission: `glider-range run` (a built-in planner, an outside planner process, a
//! plan file, or an experiment spec, with the artifacts and optionally the bundle written), `glider-range spec` (the
//! spec that changes nothing of a built-in episode) and `glider-range preflight`.

use crate::exit::{UsageError, out, outln};
use std::path::{Path, PathBuf};
use std::time::Duration;

use anyhow::{Context, Result};
use clap::Args;
use glider_core::foundation::canonical::{sha256_hex, to_canonical_file};
use glider_core::pipeline::artifact::MissionResult;
use glider_core::pipeline::episode::Episode;
use glider_core::pipeline::experiment::ExperimentSpec;
use glider_core::pipeline::run::{RunOptions, mission_for, run_plan, run_planner, sealed_view};
use glider_core::planning::planners;
use glider_core::vehicle::flight::vehicle::FlightTier;
use glider_core::vehicle::mission::{DivePreset, MissionSpec};
use glider_core::world::currents::ForecastSpec;

use crate::outside::OutsidePlanner;
use crate::{choices, episodes, planner_view};
use glider_core::pipeline::artifact::ARTIFACT_NAMES;
use glider_core::pipeline::closed_loop::{ClosedLoop, ReplanCounts, Replay};
use glider_core::pipeline::run::run_closed_loop;
use glider_core::vehicle::engine::EventKind;

/// Arguments of `run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Episode: a built-in name, a pack directory, or an episode.json file (default csf;
    /// with `--replay`, the built-in episode the run names).
    #[arg(long)]
    episode: Option<String>,
    /// Built-in planner.
    #[arg(long, default_value = "direct", value_parser = choices::planner())]
    planner: String,
    /// Run an experiment spec instead (from `glider-range spec` or the page's
    /// "Download spec"): it names its base episode, its edits, mission and route, so
    /// `--episode`, `--planner` and (without `--planner-cmd`) `--seed` cannot go with it.
    #[arg(long, conflicts_with_all = ["episode", "planner", "plan", "dive", "no_plan_check", "flight"])]
    spec: Option<PathBuf>,
    /// Fly this plan instead of running a planner: plan.json, a GeoJSON LineString,
    /// or a CSV of waypoints (lon_deg, lat_deg[, glider_id, acceptance_radius_m, dwell_s]).
    #[arg(long, conflicts_with = "planner")]
    plan: Option<PathBuf>,
    /// An outside planner: a command that speaks `glider-range-planner/1` on its stdin and
    /// stdout (docs/planner-protocol.md). It is given the sealed planner view, written to
    /// OUT/planner-view.json.
    /// With `--spec`, the spec's experiment is planned by this command instead of its route.
    #[arg(long, conflicts_with_all = ["plan", "planner"])]
    planner_cmd: Option<String>,
    /// Seconds an outside planner may take to answer one call.
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true, value_parser = choices::planner_timeout())]
    planner_timeout: f64,
    /// Fly a run written by `run` again, its plan and every answer its closed-loop planner
    /// gave at surfacings, without the planner: the same fingerprint.
    #[arg(long, conflicts_with_all = ["plan", "planner", "planner_cmd", "spec", "dive", "flight"])]
    replay: Option<PathBuf>,
    /// Planner seed (default 1).
    #[arg(long)]
    seed: Option<u64>,
    /// Dive policy preset for every glider.
    #[arg(long, value_parser = choices::dive())]
    dive: Option<DivePreset>,
    /// Fly plans that cross land or no-go zones and report the violation.
    #[arg(long)]
    no_plan_check: bool,
    /// Flight tier for every glider: kinematic (fixed speeds), or the Slocum flight model
    /// with its reference coefficients (see docs/flight.md).
    #[arg(long, value_parser = choices::flight())]
    flight: Option<FlightTier>,
    /// Planners see a forecast of the currents made from the truth with this error level
    /// (0 perfect, 1 the default model, up to 5; docs/benchmark.md), not the truth itself.
    #[arg(long, conflicts_with = "spec")]
    forecast_error: Option<f64>,
    /// Seed of the forecast's errors.
    #[arg(long, default_value_t = 1, requires = "forecast_error")]
    forecast_seed: u64,
    /// Issue a fresh forecast every this many hours; closed-loop planners receive each at
    /// their next surfacing. Without it, one forecast at the start.
    #[arg(long, requires = "forecast_error")]
    forecast_every_h: Option<f64>,
    /// Output directory.
    #[arg(long)]
    out: PathBuf,
    /// Also write the artifact bundle (zip of episode.json and every artifact), the
    /// same bytes the page downloads for the same inputs.
    #[arg(long)]
    bundle: Option<PathBuf>,
}

impl RunArgs {
    fn seed(&self) -> u64 {
        self.seed.unwrap_or(1)
    }
}

/// Arguments of `spec`.
#[derive(Debug, Args)]
pub struct SpecArgs {
    /// Built-in base episode.
    #[arg(long, default_value = "csf")]
    base: String,
    /// Dive policy preset written into the spec's mission.
    #[arg(long, value_parser = choices::dive())]
    dive: Option<DivePreset>,
}

/// Arguments of `preflight`.
#[derive(Debug, Args)]
pub struct PreflightArgs {
    /// Episode: a built-in name, a pack directory, or an episode.json file.
    #[arg(long, default_value = "csf")]
    episode: String,
    /// Dive policy preset.
    #[arg(long, value_parser = choices::dive())]
    dive: Option<DivePreset>,
}

/// `glider-range run`.
pub fn run(args: &RunArgs) -> Result<()> {
    if args.spec.is_some() && args.planner_cmd.is_none() && args.seed.is_some() {
        return Err(UsageError(
            "--seed cannot be used with --spec: the spec's route holds its planner's seed (edit `route.seed`); with --planner-cmd, --seed is the outside planner's".to_owned(),
        )
        .into());
    }
    let (episode, result) = match &args.spec {
        Some(path) => {
            let text = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
            let spec = ExperimentSpec::from_json(&text).with_context(|| format!("loading {}", path.display()))?;
            match &args.planner_cmd {
                None => episodes::run_spec(&spec)?,
                Some(command) => {
                    let episode = episodes::spec_episode(&spec)?;
                    let options = RunOptions {
                        check_plan: spec.check_plan,
                        ..RunOptions::default()
                    };
                    let result = fly_outside(&episode, spec.flown_mission(), command, args, options)?;
                    (episode, result)
                }
            }
        }
        None => {
            // The run to replay is read once; it flies on the episode it names unless told
            // otherwise.
            let recorded = args
                .replay
                .as_deref()
                .map(|dir| read_run(dir).map(|run| (dir, run)))
                .transpose()?;
            let name = args
                .episode
                .as_deref()
                .or(recorded.as_ref().map(|(_, run)| run.episode.id.as_str()))
                .unwrap_or("csf");
            let episode = with_forecast(episodes::load(name)?, args)?;
            let options = RunOptions {
                dive: args.dive,
                check_plan: !args.no_plan_check,
                flight: args.flight,
            };
            let result = match (&args.plan, &args.planner_cmd, recorded) {
                (Some(path), _, _) => fly_plan_file(&episode, path, options)?,
                (None, Some(command), _) => {
                    fly_outside(&episode, mission_for(&episode, options), command, args, options)?
                }
                (None, None, Some((dir, run))) => replay(&episode, dir, run, options)?,
                (None, None, None) => {
                    run_planner(&episode, planners::by_id(&args.planner)?.as_ref(), args.seed(), options)?
                }
            };
            (episode, result)
        }
    };
    write_result(&result, &args.out)?;
    // An earlier outside planner's view in a reused directory would read as this run's.
    if args.planner_cmd.is_none() {
        let stale = args.out.join(planner_view::VIEW_FILE);
        if stale.exists() {
            std::fs::remove_file(&stale).with_context(|| format!("removing the earlier {}", stale.display()))?;
        }
    }
    print_summary(&result, &args.out)?;
    if let Some(path) = &args.bundle {
        write_bundle(&episode, &result, path)?;
    }
    Ok(())
}

/// The episode with the forecast `--forecast-error` asks for in place of its own.
fn with_forecast(episode: Episode, args: &RunArgs) -> Result<Episode> {
    let Some(error) = args.forecast_error else {
        return Ok(episode);
    };
    let mut pack = episode.pack().clone();
    pack.forecast_currents = None;
    pack.forecast = Some(ForecastSpec {
        error,
        seed: args.forecast_seed,
        issue_interval_s: args.forecast_every_h.map(|h| h * 3600.0),
    });
    let episode = Episode::from_pack(pack).context("making the forecast")?;
    let skills: Vec<String> = episode
        .forecasts()
        .iter()
        .zip(episode.forecast_skills())
        .map(|(f, skill)| {
            let skill = skill.map_or("none".into(), |s| format!("{s:.3}"));
            format!("{:.0} h: {skill}", f.issued_s / 3600.0)
        })
        .collect();
    outln!(
        "planners see a forecast (error level {error}); its skill against the truth while in use, by issue: {}",
        skills.join(", ")
    );
    Ok(episode)
}

/// Plans `mission` with an outside planner process on the sealed view and flies its plan.
fn fly_outside(
    episode: &Episode,
    mission: MissionSpec,
    command: &str,
    args: &RunArgs,
    options: RunOptions,
) -> Result<MissionResult> {
    let view = sealed_view(episode, &mission)?;
    crate::exit::create_out_dir(&args.out)?;
    let view_path = args.out.join(planner_view::VIEW_FILE);
    std::fs::write(&view_path, view.to_file()?).with_context(|| format!("writing {}", view_path.display()))?;
    let mut planner = OutsidePlanner::start(command, Duration::from_secs_f64(args.planner_timeout))?;
    let plan = planner.plan(&view_path.to_string_lossy(), &mission, args.seed())?;
    outln!(
        "outside planner {} {} ({}, command {}), view {}",
        planner.hello.name,
        planner.hello.version,
        if planner.closed_loop() {
            "closed loop"
        } else {
            "open loop"
        },
        planner.command_sha256,
        view.digest
    );
    let result = planner.fly(episode, mission, plan, command, options)?;
    for e in result.runs.iter().flat_map(|r| &r.events) {
        if let EventKind::ReplanFailed { reason, .. } = &e.kind {
            eprintln!("warning: {reason}; the glider kept its waypoints");
        }
    }
    if ReplanCounts::of(&result).timed_out {
        eprintln!("warning: a planner call timed out, so wall time shaped this run and it may not repeat");
    }
    Ok(result)
}

/// The run written by `run` into `dir`, from its artifacts.
fn read_run(dir: &Path) -> Result<MissionResult> {
    let files = ARTIFACT_NAMES
        .iter()
        .map(|name| {
            let path = dir.join(name);
            std::fs::read(&path)
                .with_context(|| format!("reading {}", path.display()))
                .map(|b| (*name, b))
        })
        .collect::<Result<Vec<_>>>()?;
    let borrowed: Vec<(&str, &[u8])> = files.iter().map(|(n, b)| (*n, b.as_slice())).collect();
    MissionResult::from_artifacts(&borrowed).with_context(|| format!("reading the run in {}", dir.display()))
}

/// Flies `run` (read from `dir`) again: its mission, plan and recorded answers.
fn replay(episode: &Episode, dir: &Path, run: MissionResult, options: RunOptions) -> Result<MissionResult> {
    if run.episode.digest != episode.digest() {
        anyhow::bail!(
            "{} was flown on episode {} ({}), not this one ({}): give the episode it was flown on with --episode",
            dir.display(),
            run.episode.id,
            run.episode.digest,
            episode.digest()
        );
    }
    let mut answers = Replay::of(&run.runs);
    match run_closed_loop(episode, run.mission, run.plan, run.planner, options, &mut answers)? {
        ClosedLoop::Done(r) => Ok(*r),
        ClosedLoop::Waiting(s) => anyhow::bail!("no recorded answer at t = {} s", s.fix.t_s),
    }
}

/// Flies a plan file (plan.json, GeoJSON, CSV) under the planner its provenance names.
fn fly_plan_file(episode: &Episode, path: &Path, options: RunOptions) -> Result<MissionResult> {
    let bytes = std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("plan");
    let mission = mission_for(episode, options);
    let first = mission.fleet.first().map(|g| g.id.clone()).unwrap_or_default();
    let fleet = glider_formats::plan_import::read_plan(name, &bytes, &first, &mission.waypoints)?;
    if fleet.plans.is_empty() {
        anyhow::bail!("{} has no plans", path.display());
    }
    let planner = fleet.planner_ref();
    Ok(run_plan(episode, mission, fleet, planner, options)?)
}

/// `glider-range spec`.
pub fn spec(args: &SpecArgs) -> Result<()> {
    let pack = episodes::load(&args.base)?.pack().clone();
    let mut spec = ExperimentSpec::from_pack(&pack);
    if let Some(d) = args.dive {
        spec.mission = spec.mission.with_dive(d);
    }
    out!("{}", to_canonical_file(&spec)?);
    Ok(())
}

/// `glider-range preflight`.
pub fn preflight(args: &PreflightArgs) -> Result<()> {
    let episode = episodes::load(&args.episode)?;
    let options = RunOptions {
        dive: args.dive,
        ..RunOptions::default()
    };
    let mission = mission_for(&episode, options);
    for p in episode.preflight(&mission)? {
        outln!(
            "{}: separation {:.3} km, no-current lower bound {:.3} h at {} m/s, horizon {:.1} h, slack {:.3} h",
            p.glider_id,
            p.separation_km,
            p.lower_bound_h,
            mission.fleet[0].vehicle.speed_mps,
            mission.clock.horizon_s / 3600.0,
            p.slack_h
        );
    }
    Ok(())
}

/// Writes every artifact of `result` into `out`.
pub fn write_result(result: &MissionResult, out: &Path) -> Result<()> {
    crate::exit::create_out_dir(out)?;
    for f in result.export()? {
        let path = out.join(f.name);
        std::fs::write(&path, &f.bytes).with_context(|| format!("writing {}", path.display()))?;
    }
    // A copy of the trajectory for NetCDF readers, outside the checksummed bundle.
    let nc = out.join(glider_formats::trajectory_netcdf::TRAJECTORY_NETCDF_FILE);
    std::fs::write(&nc, glider_formats::trajectory_netcdf::write_trajectory_netcdf(result)?)
        .with_context(|| format!("writing {}", nc.display()))?;
    Ok(())
}

fn print_summary(result: &MissionResult, out: &Path) -> Result<()> {
    let m = &result.metrics;
    let o = &m.operational;
    let dives: Vec<&str> = result.mission.fleet.iter().map(|g| g.dive.name.as_str()).collect();
    outln!(
        "episode {} | planner {} seed {} | {}",
        result.episode.id,
        result.planner.id,
        result.planner.seed,
        dives.join(",")
    );
    for p in &result.preflight {
        outln!(
            "preflight {}: separation {:.3} km, no-current lower bound {:.3} h, slack {:.3} h",
            p.glider_id,
            p.separation_km,
            p.lower_bound_h,
            p.slack_h
        );
    }
    outln!(
        "distance {:.3} km | duration {:.2} h | completed {} | recovered {} | hard violations {}",
        o.executed_distance_km,
        o.duration_h,
        o.completed,
        o.recovered,
        o.hard_violations
    );
    let t = &m.plan_track;
    let speed = |v: Option<f64>| v.map_or("-".into(), |x| format!("{x:+.3}"));
    outln!(
        "plan vs track: planned {:.3} km | off the plan max {:.3} km, mean {:.3} km | current along {} m/s, across {} m/s | {}",
        t.planned_distance_km,
        t.max_cross_track_km,
        t.mean_cross_track_km,
        speed(t.mean_along_track_current_mps),
        speed(t.mean_cross_track_current_mps),
        t.current_time_gain_h.map_or_else(
            || match t.still_water_recovery_time_h {
                Some(s) => format!("in still water recovered at {s:.2} h, with the currents not"),
                None => format!(
                    "in still water not recovered (ends at {:.2} h)",
                    t.still_water_duration_h
                ),
            },
            |g| format!(
                "currents {} {:.2} h against still water",
                if g >= 0.0 { "gained" } else { "cost" },
                g.abs()
            )
        )
    );
    outln!(
        "dives {} | observations {}/{} accepted | max sampled depth {} m",
        m.dive.dives,
        m.dive.accepted_observations,
        m.dive.total_observations,
        m.dive.max_sampled_depth_m.map_or("-".into(), |d| format!("{d:.1}"))
    );
    outln!(
        "skill {} | rmse prior {:.5} post {:.5} | lattice {}",
        m.science.skill.map_or("-".into(), |s| format!("{s:.6}")),
        m.science.rmse_prior,
        m.science.rmse_post,
        m.science.lattice_points
    );
    outln!("fingerprint {}", result.fingerprint);
    outln!("wrote {}", out.display());
    Ok(())
}

/// Writes the artifact bundle and prints its size and digest.
fn write_bundle(episode: &Episode, result: &MissionResult, path: &Path) -> Result<()> {
    let bytes = glider_formats::bundle::write_bundle(episode, result)?;
    std::fs::write(path, &bytes).with_context(|| format!("writing {}", path.display()))?;
    outln!(
        "bundle {} ({} bytes, {})",
        path.display(),
        bytes.len(),
        sha256_hex(&bytes)
    );
    Ok(())
}
