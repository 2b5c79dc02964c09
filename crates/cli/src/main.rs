//! `glider-range`: run missions headless, build and check episodes, verify artifacts.
//!
//! One module per command family; each owns its clap `Args` and its function, so this
//! file only names the commands and dispatches. Names taken from a fixed list (planners,
//! dive presets, flight tiers) are parsed by `choices`, from the core's own lists.

mod audit;
mod audit_html;
mod batch;
mod bench;
mod cases;
mod choices;
mod drift_bench;
mod drift_file;
mod episodes;
mod exit;
mod flight;
mod import;
mod inspect;
mod mission;
mod outside;
mod parquet_tables;
mod pilot_files;
mod planner_view;
mod report;
mod report_md;
mod resume;
mod verify;
mod view_netcdf;

use std::path::PathBuf;

use anyhow::Result;
use clap::{Parser, Subcommand};
use exit::outln;
use glider_core::planning::planners;

#[derive(Parser)]
#[command(
    name = "glider-range",
    version,
    about = "Digital test range for ocean-glider planning"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// How errors are printed on standard error: text, or one line of JSON with the exit
    /// code, kind, message and causes (for scripts). Exit codes: 0 success, 1 bad input,
    /// 2 usage, 3 a mission violation asked to fail on, 70 internal error, 74 output error.
    #[arg(long, global = true, value_enum, default_value_t)]
    errors: exit::ErrorFormat,
}

#[derive(Subcommand)]
enum Command {
    /// Plan and run one mission; write result.json, plan.json, trajectory.csv,
    /// track.csv, observations.csv, report.md and manifest.json to --out.
    Run(Box<mission::RunArgs>),
    /// Print the experiment spec that changes nothing of a built-in episode (direct
    /// planner, seed 1): the starting point the page's tabs edit, for `run --spec`.
    Spec(mission::SpecArgs),
    /// Check a mission against its episode and print separations and lower bounds.
    Preflight(mission::PreflightArgs),
    /// Build, import or list episodes.
    Episode {
        #[command(subcommand)]
        command: EpisodeCommand,
    },
    /// List the built-in planners with what each does.
    Planners,
    /// Run the controlled planner benchmark (episodes × planners × seeds; see README).
    Bench(bench::BenchArgs),
    /// Run the planner benchmark at every flight tier (kinematic, steady-flight,
    /// dynamic-flight) and compare the planners' rankings (Kendall's τ against kinematic).
    BenchFidelity(bench::FidelityArgs),
    /// Time the reference mission (CSF, direct, seed 1, fixed dive) end to end, the same
    /// loop the wasm benchmark runs under node (see BENCHMARKS.md).
    BenchMission(bench::MissionArgs),
    /// Time passive drifters in Parcels' moving-eddy field (see BENCHMARKS.md).
    DriftBench(drift_bench::DriftArgs),
    /// Describe a NetCDF (classic, 64-bit offset, CDF-5, NetCDF-4), GeoTIFF or Slocum
    /// (.sbd/.tbd/.dbd/.ebd) file: format, dimensions, and per variable, band or sensor
    /// its shape, type and valid-value statistics after CF masking and scaling.
    Inspect(inspect::InspectArgs),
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
    Verify(verify::VerifyArgs),
    /// Write the sealed planner view: exactly what a planner may see of a mission
    /// (mission, preflight, grid, masks, currents, prior, uncertainty, sampling value,
    /// segments, lattice geometry), nothing of the hidden reference.
    PlannerView(planner_view::PlannerViewArgs),
    /// Write a plan as a Slocum goto_l10.ma and a Seaglider targets file per glider
    /// (positions in DDDMM.MMMM), read back before they are written.
    PilotFiles(pilot_files::PilotArgs),
    /// Write one self-contained HTML report (tables, forest plots, skill against distance,
    /// who ranks first) of a bench output folder; it opens offline.
    Report(report::ReportArgs),
    /// Replay real glider dives (Slocum binaries, IOOS DAC profiles, or fix CSVs) in the
    /// engine and measure how far the predicted surfacings land from the real ones under no
    /// current, persistence and a current file; write audit.json, audit.csv and audit.html.
    Audit(Box<audit::AuditArgs>),
    /// Compare two verified bundles: print every fleet metric of A and B and B − A, and
    /// write both bundles with that table as one zip.
    Compare(verify::CompareArgs),
}

/// `glider-range episode ...`.
#[derive(clap::Subcommand)]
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
    Import(Box<import::ImportArgs>),
    /// List built-in episodes.
    List,
}

/// Runs one `episode` subcommand.
fn episode(command: EpisodeCommand) -> Result<()> {
    match command {
        EpisodeCommand::Build { id, out, source } => {
            outln!("wrote {}", episodes::build(&id, &out, source.as_deref())?.display());
        }
        EpisodeCommand::Import(args) => {
            let (path, lines) = import::import(&args)?;
            for l in lines {
                outln!("{l}");
            }
            outln!("wrote {}", path.display());
        }
        EpisodeCommand::List => {
            for (id, title) in episodes::list()? {
                outln!("{id}\t{title}");
            }
        }
    }
    Ok(())
}

/// Runs the command; an error is printed as its message and its causes, one per line, and
/// never with a backtrace (anyhow captures one when `RUST_BACKTRACE` is set, which is for
/// panics, not for a user's bad input).
fn main() -> std::process::ExitCode {
    use std::process::ExitCode;
    let args: Vec<String> = std::env::args().collect();
    let format = exit::requested_format(&args);
    let cli = match Cli::try_parse_from(&args) {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                // Help or version was asked for; a closed pipe may cut it short.
                let _ = e.print();
                return ExitCode::SUCCESS;
            }
            if format == exit::ErrorFormat::Text {
                let _ = e.print();
                return ExitCode::from(exit::Kind::Usage.code());
            }
            // clap's message without its usage and help lines, on one line.
            let text = e.render().to_string();
            let head = text.split("\n\nUsage:").next().unwrap_or(&text);
            let message = head.split_whitespace().collect::<Vec<_>>().join(" ");
            let message = message.trim_start_matches("error: ");
            return ExitCode::from(exit::report(exit::Kind::Usage, message, &[], format));
        }
    };
    if format == exit::ErrorFormat::Json {
        // One line of JSON on standard error: the panic is reported below, not by the hook.
        std::panic::set_hook(Box::new(|_| {}));
    }
    let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run(cli.command)));
    let code = match outcome {
        Ok(Ok(())) => 0,
        Ok(Err(e)) => {
            let causes: Vec<String> = e.chain().skip(1).map(ToString::to_string).collect();
            exit::report(exit::kind(&e), &e.to_string(), &causes, format)
        }
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| (*s).to_owned())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a panic".to_owned());
            let message = format!("internal error, a bug in glider-range (please report it with the command): {what}");
            exit::report(exit::Kind::Internal, &message, &[], format)
        }
    };
    ExitCode::from(code)
}

fn run(command: Command) -> Result<()> {
    match command {
        Command::Run(args) => mission::run(&args),
        Command::Spec(args) => mission::spec(&args),
        Command::Preflight(args) => mission::preflight(&args),
        Command::Episode { command } => episode(command),
        Command::Planners => {
            for p in planners::built_in() {
                outln!("{}\t{}", p.id(), p.description());
            }
            Ok(())
        }
        Command::Bench(args) => bench::run(&args),
        Command::BenchFidelity(args) => bench::fidelity(&args),
        Command::BenchMission(args) => bench::mission(&args),
        Command::DriftBench(args) => drift_bench::drift(&args),
        Command::Inspect(args) => inspect::inspect(&args),
        Command::Flight(args) => flight::run(&args),
        Command::FlightCalibrate(args) => flight::calibrate(&args),
        Command::BenchFlight(args) => flight::bench(&args),
        Command::Verify(args) => verify::verify(&args),
        Command::Compare(args) => verify::compare(&args),
        Command::PlannerView(args) => planner_view::planner_view(&args),
        Command::PilotFiles(args) => pilot_files::pilot_files(&args),
        Command::Report(args) => report::report(&args),
        Command::Audit(args) => audit::audit(&args),
    }
}
