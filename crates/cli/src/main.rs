//! `glider-range`: run missions headless, build and check episodes, verify artifacts.

mod bench;
mod drift_bench;
mod episodes;
mod flight;
mod import;

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand};
use glider_core::pipeline::artifact::MissionResult;
use glider_core::pipeline::episode::Episode;
use glider_core::pipeline::run::{RunOptions, mission_for, run_plan, run_planner};
use glider_core::planning::planners;
use glider_core::vehicle::flight::vehicle::FlightTier;
use glider_core::vehicle::mission::DivePreset;
use glider_core::vehicle::plan::PlannerRef;

#[derive(Parser)]
#[command(
    name = "glider-range",
    version,
    about = "Digital test range for ocean-glider planning"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Plan and run one mission; write result.json, plan.json, trajectory.csv,
    /// track.csv, observations.csv and manifest.json to --out.
    Run {
        /// Episode: a built-in name (csf), a pack directory, or an episode.json file.
        #[arg(long, default_value = "csf")]
        episode: String,
        /// Planner id (see `glider-range planners`).
        #[arg(long, default_value = "direct")]
        planner: String,
        /// Run an experiment spec instead (from `glider-range spec` or the page's
        /// "Download spec"): it names its base episode, its edits, mission and route.
        #[arg(long, conflicts_with_all = ["plan", "dive", "no_plan_check", "flight"])]
        spec: Option<PathBuf>,
        /// Fly this plan instead of running a planner: plan.json, a GeoJSON LineString,
        /// or a CSV of waypoints (lon_deg, lat_deg[, glider_id, acceptance_radius_m, dwell_s]).
        #[arg(long, conflicts_with = "planner")]
        plan: Option<PathBuf>,
        /// Planner seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Dive policy preset for every glider: fixed, shallow or deep.
        #[arg(long)]
        dive: Option<String>,
        /// Fly plans that cross land or no-go zones and report the violation.
        #[arg(long)]
        no_plan_check: bool,
        /// Flight tier for every glider: kinematic (fixed speeds), steady-flight or
        /// dynamic-flight (the Slocum flight model, reference coefficients; see docs/flight.md).
        #[arg(long, value_parser = parse_flight)]
        flight: Option<FlightTier>,
        /// Output directory.
        #[arg(long)]
        out: PathBuf,
        /// Also write the artifact bundle (zip of episode.json and every artifact), the
        /// same bytes the page downloads for the same inputs.
        #[arg(long)]
        bundle: Option<PathBuf>,
    },
    /// Print the experiment spec that changes nothing of a built-in episode (direct
    /// planner, seed 1): the starting point the page's tabs edit, for `run --spec`.
    Spec {
        /// Built-in base episode.
        #[arg(long, default_value = "csf")]
        base: String,
        /// Dive policy preset written into the spec's mission.
        #[arg(long)]
        dive: Option<String>,
    },
    /// Check a mission against its episode and print separations and lower bounds.
    Preflight {
        /// Episode: a built-in name, a pack directory, or an episode.json file.
        #[arg(long, default_value = "csf")]
        episode: String,
        /// Dive policy preset.
        #[arg(long)]
        dive: Option<String>,
    },
    /// Build or list episodes.
    Episode {
        #[command(subcommand)]
        command: EpisodeCommand,
    },
    /// List the built-in planners.
    Planners,
    /// Run the controlled planner benchmark (episodes × planners × seeds; see README).
    Bench {
        /// Output directory for summary.csv and dataset.jsonl.
        #[arg(long)]
        out: PathBuf,
        /// Episodes, comma-separated.
        #[arg(long, value_delimiter = ',', default_value = "csf,dse")]
        episodes: Vec<String>,
        /// Seeds, comma-separated.
        #[arg(long, value_delimiter = ',', default_value = "1,2,3")]
        seeds: Vec<u64>,
        /// Also write every mission's artifacts to a subdirectory.
        #[arg(long)]
        artifacts: bool,
        /// Fly every mission at this flight tier.
        #[arg(long, value_parser = parse_flight, default_value = "kinematic")]
        flight: FlightTier,
    },
    /// Run the planner benchmark at every flight tier (kinematic, steady-flight,
    /// dynamic-flight) and compare the planners' rankings (Kendall's τ against kinematic).
    BenchFidelity {
        /// Episodes, comma-separated.
        #[arg(long, value_delimiter = ',', default_value = "csf,dse")]
        episodes: Vec<String>,
        /// Seeds, comma-separated.
        #[arg(long, value_delimiter = ',', default_value = "1,2,3")]
        seeds: Vec<u64>,
    },
    /// Time the reference mission (CSF, direct, seed 1, fixed dive) end to end, the same
    /// loop the wasm benchmark runs under node (see BENCHMARKS.md).
    BenchMission {
        /// Timed runs after five warm-up runs.
        #[arg(long, default_value_t = 300)]
        runs: usize,
    },
    /// Time passive drifters in Parcels' moving-eddy field (see BENCHMARKS.md).
    DriftBench {
        /// Number of drifters.
        #[arg(long, default_value_t = 100_000)]
        particles: usize,
        /// Simulated hours.
        #[arg(long, default_value_t = 24.0)]
        hours: f64,
        /// RK4 step (s).
        #[arg(long, default_value_t = 300.0)]
        dt: f64,
        /// Write final positions (x_m,y_m) here.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Describe a NetCDF (classic, 64-bit offset, CDF-5, NetCDF-4), GeoTIFF or Slocum
    /// (.sbd/.tbd/.dbd/.ebd) file: format, dimensions, and per variable, band or sensor
    /// its shape, type and valid-value statistics after CF masking and scaling.
    Inspect {
        /// The file.
        file: PathBuf,
        /// Print one JSON object instead of text.
        #[arg(long)]
        json: bool,
        /// Most values one read may produce (guards against headers that claim too much).
        #[arg(long, default_value_t = glider_formats::Limits::default().max_cells)]
        max_cells: u64,
        /// Folder of Slocum sensor-list caches (`<crc>.cac`) for .sbd/.tbd/.dbd/.ebd files
        /// whose list is factored out; default: a `cac` folder beside the file.
        #[arg(long)]
        cache: Option<PathBuf>,
    },
    /// Run a Slocum flight model (steady or dynamic, gliderflight 1.2.1's physics) on a
    /// CSV record with gliderflight's params.json layout; write t,u,w,U,alpha,pitch,ww,depth.
    Flight(flight::FlightArgs),
    /// Fit Cd0, Vg and/or mg of a flight model to the record's measured depth rate and
    /// print the fitted values and the residual as JSON.
    FlightCalibrate(flight::CalibrateArgs),
    /// Time both flight models on one record (see BENCHMARKS.md).
    BenchFlight(flight::BenchArgs),
    /// Re-read a result directory or an artifact bundle (.zip), check every checksum, the
    /// fingerprint and (for a bundle) the episode digest.
    Verify {
        /// Directory written by `run`, or a bundle written by `run --bundle` or the page.
        dir: PathBuf,
    },
}

#[derive(Subcommand)]
enum EpisodeCommand {
    /// Rebuild a frozen episode from the ETOPO5 grid.
    Build {
        /// Episode id.
        id: String,
        /// Output directory (episode.json is written there).
        #[arg(long)]
        out: PathBuf,
        /// ETOPO5 NetCDF to build from (default: the copy embedded in this binary).
        #[arg(long)]
        source: Option<PathBuf>,
    },
    /// A new episode from a base one with its bathymetry and/or currents imported from
    /// files (NetCDF of any kind, GeoTIFF/COG), cut to its domain, with provenance.
    Import(Box<ImportCommand>),
    /// List built-in episodes.
    List,
}

/// Arguments of `episode import`.
#[derive(clap::Args)]
struct ImportCommand {
    /// Id of the new episode.
    id: String,
    /// Episode to start from: a built-in id or a pack path.
    #[arg(long, default_value = "csf")]
    base: String,
    /// Output directory (episode.json is written there).
    #[arg(long)]
    out: PathBuf,
    /// Relief or seabed-depth file (NetCDF or GeoTIFF).
    #[arg(long)]
    bathymetry: Option<PathBuf>,
    /// Current file (NetCDF: CF, HYCOM/RTOFS, Copernicus, GlobCurrent, ROMS, NEMO U file).
    #[arg(long)]
    currents: Option<PathBuf>,
    /// NEMO V-point file, when u and v are in separate files.
    #[arg(long)]
    currents_v: Option<PathBuf>,
    /// Scalar field (NetCDF, the episode's variable) to become the hidden reference.
    #[arg(long)]
    reference: Option<PathBuf>,
    /// Scalar field to become the planner's prior (default with --reference: the
    /// reference's horizontal mean per depth and time).
    #[arg(long)]
    prior: Option<PathBuf>,
    /// Variable of the --reference/--prior files, instead of detecting it.
    #[arg(long)]
    field_variable: Option<String>,
    /// Relief variable, instead of detecting it.
    #[arg(long)]
    variable: Option<String>,
    /// Eastward current variable, instead of detecting it.
    #[arg(long)]
    u: Option<String>,
    /// Northward current variable, instead of detecting it.
    #[arg(long)]
    v: Option<String>,
    /// Relief is positive up (`true`, elevation) or down (`false`, depth).
    #[arg(long)]
    positive_up: Option<bool>,
    /// Time units where the file's are missing or wrong (`hours since 2000-01-01`).
    #[arg(long)]
    time_units: Option<String>,
    /// Calendar instead of the file's (`standard`, `noleap`, `360_day`, ...).
    #[arg(long)]
    calendar: Option<String>,
    /// The file's instant (RFC 3339 UTC) to take as the mission start, to replay an
    /// archived field as a scenario.
    #[arg(long)]
    file_time_at_start: Option<String>,
    /// Notes kept with the provenance (licence, origin).
    #[arg(long, default_value = "")]
    notes: String,
}

fn parse_flight(tier: &str) -> Result<FlightTier, String> {
    FlightTier::parse(tier)
        .ok_or_else(|| format!("unknown flight tier `{tier}`; use kinematic, steady-flight or dynamic-flight"))
}

fn parse_dive(dive: Option<&str>) -> Result<Option<DivePreset>> {
    dive.map(|d| DivePreset::parse(d).with_context(|| format!("unknown dive policy `{d}`; use fixed, shallow or deep")))
        .transpose()
}

fn write_result(result: &MissionResult, out: &Path) -> Result<()> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    for f in result.export()? {
        let path = out.join(f.name);
        std::fs::write(&path, &f.bytes).with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(())
}

fn print_summary(result: &MissionResult, out: &Path) {
    let m = &result.metrics;
    let o = &m.operational;
    println!(
        "episode {} | planner {} seed {} | {}",
        result.episode.id,
        result.planner.id,
        result.planner.seed,
        result
            .mission
            .fleet
            .iter()
            .map(|g| g.dive.name.as_str())
            .collect::<Vec<_>>()
            .join(",")
    );
    for p in &result.preflight {
        println!(
            "preflight {}: separation {:.3} km, no-current lower bound {:.3} h, slack {:.3} h",
            p.glider_id, p.separation_km, p.lower_bound_h, p.slack_h
        );
    }
    println!(
        "distance {:.3} km | duration {:.2} h | completed {} | recovered {} | hard violations {}",
        o.executed_distance_km, o.duration_h, o.completed, o.recovered, o.hard_violations
    );
    println!(
        "dives {} | observations {}/{} accepted | max sampled depth {} m",
        m.dive.dives,
        m.dive.accepted_observations,
        m.dive.total_observations,
        m.dive.max_sampled_depth_m.map_or("-".into(), |d| format!("{d:.1}"))
    );
    println!(
        "skill {} | rmse prior {:.5} post {:.5} | lattice {}",
        m.science.skill.map_or("-".into(), |s| format!("{s:.6}")),
        m.science.rmse_prior,
        m.science.rmse_post,
        m.science.lattice_points
    );
    println!("fingerprint {}", result.fingerprint);
    println!("wrote {}", out.display());
}

/// Median and mean of `runs` timed reference missions, as JSON like the node benchmark's.
fn bench_mission(runs: usize) -> Result<()> {
    let episode = episodes::load("csf")?;
    let options = RunOptions {
        dive: Some(DivePreset::Fixed),
        ..RunOptions::default()
    };
    let planner = planners::Direct;
    let mut fingerprint = String::new();
    for _ in 0..5 {
        fingerprint = run_planner(&episode, &planner, 1, options)?.fingerprint;
    }
    let mut samples = Vec::with_capacity(runs);
    for _ in 0..runs {
        let t0 = std::time::Instant::now();
        run_planner(&episode, &planner, 1, options)?;
        samples.push(t0.elapsed().as_secs_f64() * 1000.0);
    }
    samples.sort_by(f64::total_cmp);
    let median = samples.get(runs / 2).copied().unwrap_or(f64::NAN);
    let mean = samples.iter().sum::<f64>() / runs.max(1) as f64;
    let json = serde_json::json!({
        "workload": "reference_mission", "runs": runs, "median_ms": median, "mean_ms": mean, "fingerprint": fingerprint,
    });
    println!("{json}");
    Ok(())
}

/// Writes the artifact bundle and prints its size and digest.
fn write_bundle(episode: &Episode, result: &MissionResult, path: &Path) -> Result<()> {
    let bytes = glider_formats::bundle::write_bundle(episode, result)?;
    std::fs::write(path, &bytes).with_context(|| format!("writing {}", path.display()))?;
    println!(
        "bundle {} ({} bytes, {})",
        path.display(),
        bytes.len(),
        glider_core::foundation::canonical::sha256_hex(&bytes)
    );
    Ok(())
}

fn main() -> Result<()> {
    let cli = Cli::parse();
    match cli.command {
        Command::Run {
            spec: Some(path),
            out,
            bundle,
            ..
        } => {
            let text = std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))?;
            let spec = glider_core::pipeline::experiment::ExperimentSpec::from_json(&text)
                .with_context(|| format!("loading {}", path.display()))?;
            let (episode, result) = episodes::run_spec(&spec)?;
            write_result(&result, &out)?;
            print_summary(&result, &out);
            if let Some(path) = bundle {
                write_bundle(&episode, &result, &path)?;
            }
        }
        Command::Spec { base, dive } => {
            let pack = episodes::load(&base)?.pack().clone();
            let mut spec = glider_core::pipeline::experiment::ExperimentSpec::from_pack(&pack);
            if let Some(d) = parse_dive(dive.as_deref())? {
                spec.mission = spec.mission.with_dive(d);
            }
            print!("{}", glider_core::foundation::canonical::to_canonical_file(&spec)?);
        }
        Command::Run {
            spec: None,
            episode,
            planner,
            plan,
            seed,
            dive,
            no_plan_check,
            flight,
            out,
            bundle,
        } => {
            let episode = episodes::load(&episode)?;
            let options = RunOptions {
                dive: parse_dive(dive.as_deref())?,
                check_plan: !no_plan_check,
                flight,
            };
            let result = match plan {
                Some(path) => {
                    let bytes = std::fs::read(&path).with_context(|| format!("reading {}", path.display()))?;
                    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("plan");
                    let mission = mission_for(&episode, options);
                    let first = mission.fleet.first().map(|g| g.id.clone()).unwrap_or_default();
                    let fleet = glider_formats::plan_import::read_plan(name, &bytes, &first, &mission.waypoints)?;
                    let p = &fleet.plans.first().context("the plan file has no plans")?.provenance;
                    let planner = PlannerRef {
                        id: p.planner.clone(),
                        version: p.version.clone(),
                        seed: p.seed,
                    };
                    run_plan(&episode, mission, fleet, planner, options)?
                }
                None => run_planner(&episode, planners::by_id(&planner)?.as_ref(), seed, options)?,
            };
            write_result(&result, &out)?;
            print_summary(&result, &out);
            if let Some(path) = bundle {
                write_bundle(&episode, &result, &path)?;
            }
        }
        Command::Preflight { episode, dive } => {
            let episode = episodes::load(&episode)?;
            let mission = mission_for(
                &episode,
                RunOptions {
                    dive: parse_dive(dive.as_deref())?,
                    ..RunOptions::default()
                },
            );
            for p in episode.preflight(&mission)? {
                println!(
                    "{}: separation {:.3} km, no-current lower bound {:.3} h at {} m/s, horizon {:.1} h, slack {:.3} h",
                    p.glider_id,
                    p.separation_km,
                    p.lower_bound_h,
                    mission.fleet[0].vehicle.speed_mps,
                    mission.clock.horizon_s / 3600.0,
                    p.slack_h
                );
            }
        }
        Command::Episode {
            command: EpisodeCommand::Build { id, out, source },
        } => {
            let path = episodes::build(&id, &out, source.as_deref())?;
            println!("wrote {}", path.display());
        }
        Command::Episode {
            command: EpisodeCommand::Import(cmd),
        } => {
            let ImportCommand {
                id,
                base,
                out,
                bathymetry,
                currents,
                currents_v,
                reference,
                prior,
                field_variable,
                variable,
                u,
                v,
                positive_up,
                time_units,
                calendar,
                file_time_at_start,
                notes,
            } = *cmd;
            let args = import::ImportArgs {
                base: &base,
                id: &id,
                bathymetry: bathymetry.as_deref(),
                currents: currents.as_deref(),
                currents_v: currents_v.as_deref(),
                reference: reference.as_deref(),
                prior: prior.as_deref(),
                field_variable: field_variable.as_deref(),
                overrides: glider_formats::import::Overrides {
                    variable,
                    u,
                    v,
                    positive_up,
                    time_units,
                    calendar,
                    convention: None,
                },
                file_time_at_start: file_time_at_start.as_deref(),
                notes: &notes,
                out: &out,
            };
            let (path, lines) = import::import(&args)?;
            for l in lines {
                println!("{l}");
            }
            println!("wrote {}", path.display());
        }
        Command::Episode {
            command: EpisodeCommand::List,
        } => {
            for (id, title) in episodes::list()? {
                println!("{id}\t{title}");
            }
        }
        Command::BenchMission { runs } => bench_mission(runs)?,
        Command::Bench {
            out,
            episodes,
            seeds,
            artifacts,
            flight,
        } => bench::run(&episodes, &seeds, &out, artifacts, flight)?,
        Command::BenchFidelity { episodes, seeds } => bench::fidelity(&episodes, &seeds)?,
        Command::DriftBench {
            particles,
            hours,
            dt,
            out,
        } => {
            drift_bench::run(particles, hours, dt, out.as_deref())?;
        }
        Command::Planners => {
            for id in planners::ids() {
                println!("{id}");
            }
        }
        Command::Inspect {
            file,
            json,
            max_cells,
            cache,
        } => {
            let head = std::fs::read(&file).with_context(|| format!("reading {}", file.display()))?;
            let report = if glider_formats::slocum::sniff(&head) {
                let name = file.display().to_string();
                let dbd = glider_formats::slocum::read_dbd_path(&file, cache.as_deref())?;
                glider_formats::slocum::report(&name, &head, &dbd)
            } else {
                glider_formats::inspect::inspect_path(&file, glider_formats::Limits { max_cells })?
            };
            if json {
                println!("{}", serde_json::to_string_pretty(&report)?);
            } else {
                print!("{}", report.to_text());
            }
        }
        Command::Flight(args) => flight::run(&args)?,
        Command::FlightCalibrate(args) => flight::calibrate(&args)?,
        Command::BenchFlight(args) => flight::bench(&args)?,
        Command::Verify { dir } if dir.is_file() => {
            let bytes = std::fs::read(&dir).with_context(|| format!("reading {}", dir.display()))?;
            let name = dir.display().to_string();
            let back = glider_formats::bundle::read_bundle(&name, &bytes)?;
            let again = glider_formats::bundle::write_bundle(&back.episode, &back.result)?;
            if again != bytes {
                bail!("{name} does not re-export to the same bytes");
            }
            println!(
                "ok: bundle of episode {} verified: checksums, episode digest {} and fingerprint {}",
                back.episode.id(),
                back.episode.digest(),
                back.result.fingerprint
            );
        }
        Command::Verify { dir } => {
            let names = [
                "result.json",
                "plan.json",
                "trajectory.csv",
                "track.csv",
                "observations.csv",
                "report.md",
                "manifest.json",
            ];
            let mut files = Vec::new();
            for n in names {
                let path = dir.join(n);
                files.push((
                    n,
                    std::fs::read(&path).with_context(|| format!("reading {}", path.display()))?,
                ));
            }
            let refs: Vec<(&str, &[u8])> = files.iter().map(|(n, b)| (*n, b.as_slice())).collect();
            let result = MissionResult::from_artifacts(&refs)?;
            let again = result.export()?;
            for f in &again {
                if let Some((_, original)) = files.iter().find(|(n, _)| *n == f.name)
                    && *original != f.bytes
                {
                    bail!("{} does not re-export to the same bytes", f.name);
                }
            }
            println!(
                "ok: {} files, checksums and fingerprint {} verified",
                files.len(),
                result.fingerprint
            );
        }
    }
    Ok(())
}
