//! `glider-range bench`: the controlled planner benchmark (`glider_core::pipeline::benchmark`),
//! with a progress bar on a terminal, `summary.csv` (one row per mission),
//! `dataset.jsonl` (one record per mission: input fingerprints, plan, metrics as labels),
//! and the per-method and dive-policy tables printed; `bench-fidelity`, the same matrix at
//! every flight tier with the planners' rankings compared; and `bench-mission`, the timed
//! reference mission.

use crate::exit::outln;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::{Result, bail};
use clap::Args;
use glider_core::pipeline::artifact::MissionResult;
use glider_core::pipeline::benchmark::{self, Case, SUMMARY_HEADER};
use glider_core::pipeline::run::{RunOptions, run_planner};
use glider_core::planning::planners;
use glider_core::vehicle::flight::vehicle::FlightTier;
use glider_core::vehicle::mission::DivePreset;

use crate::cases::{run_cases, threads};
use crate::outside::OutsidePlanners;
use crate::{choices, episodes};

/// Arguments of `bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Output directory for summary.csv and dataset.jsonl.
    #[arg(long)]
    out: PathBuf,
    /// `robust` (the default): seeded ocean families, with and without a forecast, ×
    /// every built-in planner × 30 seeds, where a failed mission is an outcome. `paper`:
    /// the design paper's 54-mission matrix on the frozen episodes (strict: a mission that
    /// is not clean fails the command). `paper-saturated`: the same matrix with the paper's
    /// saturated skill reproduced (strict).
    #[arg(long, value_enum, default_value = "robust")]
    preset: crate::batch::Preset,
    /// Episodes (paper: default csf,dse; paper-saturated: csf-saturated,dse-saturated) or
    /// families (robust: default csf-seeded,csf-forecast,dse-seeded,dse-forecast; also
    /// csf-daily and dse-daily, and {csf,dse}-{front,eddy,plume,multiscale,bathymetry_linked}),
    /// comma-separated.
    #[arg(long, value_delimiter = ',')]
    episodes: Option<Vec<String>>,
    /// Seeds: a list (`1,2,3`), an inclusive range (`1..30`) or `random:N`, N seeds drawn
    /// at run time (recorded in batch.json), so no planner can be tuned to them. Default:
    /// 1,2,3 (paper), 1..30 (robust).
    #[arg(long)]
    seeds: Option<String>,
    /// The forecast families' error level (robust preset): 0 a perfect forecast, 1 the
    /// documented one, 2 twice its displacement and attenuation (docs/benchmark.md).
    #[arg(long, default_value_t = glider_core::pipeline::families::DEFAULT_FORECAST_ERROR)]
    forecast_error: f64,
    /// Fail the command when any mission is not completed and recovered without a hard
    /// violation (always so for the paper preset).
    #[arg(long)]
    fail_on_violation: bool,
    /// The planner every other is paired against in stats.json.
    #[arg(long, default_value = "direct")]
    baseline: String,
    /// Bootstrap resamples for the intervals in stats.json.
    #[arg(long, default_value_t = glider_core::pipeline::stats::RESAMPLES)]
    resamples: usize,
    /// Seed of the bootstrap's random stream.
    #[arg(long, default_value_t = 1)]
    bootstrap_seed: u64,
    /// Also write every mission's artifacts to a subdirectory.
    #[arg(long)]
    artifacts: bool,
    /// Do not write the Parquet tables (parquet/: missions, plans, trajectories,
    /// observations, metrics).
    #[arg(long)]
    no_parquet: bool,
    /// Fly every mission at this flight tier.
    #[arg(long, value_parser = choices::flight(), default_value = "kinematic")]
    flight: FlightTier,
    /// An outside planner beside the built-ins, as NAME=COMMAND (repeatable): a process
    /// speaking glider-range-planner/1 (docs/planner-protocol.md). It plays every
    /// fixed-dive case; its rows carry its name, and its plans its version and the
    /// SHA-256 of the command and of the files it names.
    #[arg(long = "planner")]
    planners: Vec<String>,
    /// Seconds an outside planner may take to answer one call.
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true, value_parser = choices::planner_timeout())]
    planner_timeout: f64,
    /// Threads for the built-in planners' missions (0: every core); the files are the same
    /// at any count.
    #[arg(long, default_value_t = 0)]
    threads: usize,
}

/// Arguments of `bench-fidelity`.
#[derive(Debug, Args)]
pub struct FidelityArgs {
    /// Episodes, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "csf,dse")]
    episodes: Vec<String>,
    /// Seeds, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "1,2,3")]
    seeds: Vec<u64>,
    /// Threads for the missions (0: every core).
    #[arg(long, default_value_t = 0)]
    threads: usize,
}

/// Arguments of `bench-mission`.
#[derive(Debug, Args)]
pub struct MissionArgs {
    /// Timed runs after five warm-up runs.
    #[arg(long, default_value_t = 300)]
    runs: usize,
}

/// Runs the matrix over the episodes × seeds at a flight tier and writes
/// `out/summary.csv` and `out/dataset.jsonl`.
pub fn run(args: &BenchArgs) -> Result<()> {
    let (out, artifacts, tier) = (args.out.as_path(), args.artifacts, args.flight);
    let preset = args.preset;
    let drawn = crate::batch::parse_seeds(args.seeds.as_deref().unwrap_or(preset.default_seeds()))
        .map_err(|e| crate::exit::UsageError(format!("{e:#}")))?;
    let seeds = &drawn.seeds;
    if drawn.source == "random" {
        let list: Vec<String> = seeds.iter().map(u64::to_string).collect();
        outln!("seeds drawn at run time (rerun with --seeds {})", list.join(","));
    }
    if args.resamples == 0 {
        bail!("--resamples must be at least 1");
    }
    let episode_ids = args.episodes.clone().unwrap_or_else(|| preset.default_episodes());
    if !glider_core::pipeline::families::is_forecast_error(args.forecast_error) {
        let max = glider_core::pipeline::families::MAX_FORECAST_ERROR;
        bail!("--forecast-error must be between 0 and {max} (1 is the documented forecast)");
    }
    let loaded = preset.load(&episode_ids, seeds, args.forecast_error)?;
    let mut outside = OutsidePlanners::parse(
        &args.planners,
        Duration::from_secs_f64(args.planner_timeout),
        out.join("views"),
    )?;
    let names: Vec<String> = outside.names().into_iter().map(str::to_owned).collect();
    let extra: Vec<&str> = names.iter().map(String::as_str).collect();
    let all = preset.matrix(&episode_ids, seeds, &extra);
    let mut planner_ids: Vec<String> = Vec::new();
    for c in &all {
        if !planner_ids.iter().any(|p| p == c.planner) {
            planner_ids.push(c.planner.to_owned());
        }
    }
    if !planner_ids.contains(&args.baseline) {
        bail!(
            "--baseline {}: not a planner of this batch ({})",
            args.baseline,
            planner_ids.join(", ")
        );
    }
    // Missions already flown by a killed run of this same command are taken from there.
    let key = format!("{args:?}\n{}", outside.record());
    let checkpoints = crate::resume::Checkpoints::open(out, &key)?;
    let start = Instant::now();
    let crate::cases::Ran {
        cases,
        results,
        failures: planner_failures,
        flights,
    } = run_cases(
        &loaded,
        &all,
        tier,
        &mut outside,
        threads(args.threads),
        Some(&checkpoints),
    )?;
    let strict = args.fail_on_violation || preset != crate::batch::Preset::Robust;
    let elapsed = start.elapsed().as_secs_f64();
    crate::exit::create_out_dir(out)?;
    let mut summary = format!("{SUMMARY_HEADER}\n");
    let mut dataset = String::new();
    for (case, r) in cases.iter().zip(&results) {
        summary.push_str(&benchmark::summary_row(case, r));
        summary.push('\n');
        dataset.push_str(&benchmark::dataset_line(case, r)?);
        dataset.push('\n');
        if artifacts {
            let dir = out.join(format!(
                "{}-{}-seed{}-{}",
                case.episode,
                case.planner,
                case.seed,
                case.dive.name()
            ));
            crate::exit::create_out_dir(&dir)?;
            crate::mission::write_result(r, &dir)?;
        }
    }
    std::fs::write(out.join("summary.csv"), summary)?;
    std::fs::write(out.join("dataset.jsonl"), dataset)?;
    if !names.is_empty() {
        // Which command and code each outside planner's rows came from.
        std::fs::write(
            out.join("outside-planners.json"),
            glider_core::foundation::canonical::to_canonical_file(&outside.record())?,
        )?;
    }
    let rows: Vec<(Case<'_>, &MissionResult)> = cases.iter().copied().zip(&results).collect();
    if !args.no_parquet {
        crate::parquet_tables::write_tables(&out.join(crate::parquet_tables::PARQUET_DIR), &rows)?;
    }
    report(&rows, flights, elapsed)?;
    crate::batch::Batch {
        preset,
        forecast_error: args.forecast_error,
        seeds: &drawn,
        episodes: &episode_ids,
        planners: planner_ids,
        tier: tier.name(),
        baseline: &args.baseline,
        forecasts: crate::batch::forecasts(&loaded),
        bootstrap: glider_core::pipeline::stats::Bootstrap {
            resamples: args.resamples,
            seed: args.bootstrap_seed,
            ..Default::default()
        },
    }
    .write(out, &rows)?;
    // Every output is written: a rerun starts afresh.
    checkpoints.finish()?;
    outln!(
        "wrote {} and {}",
        out.join("summary.csv").display(),
        out.join("dataset.jsonl").display()
    );
    if !planner_failures.is_empty() {
        let text: String = planner_failures.iter().map(|f| format!("{f}\n")).collect();
        std::fs::write(out.join("planner-failures.txt"), &text)?;
        eprint!("{text}");
    }
    let failed: Vec<String> = rows
        .iter()
        .filter(|(_, r)| {
            !(r.metrics.operational.completed
                && r.metrics.operational.recovered
                && r.metrics.operational.hard_violations == 0)
        })
        .map(|(c, _)| format!("{} {} seed {} {}", c.episode, c.planner, c.seed, c.dive.name()))
        .collect();
    if !failed.is_empty() && !strict {
        // An outcome, not an error: the rows are in summary.csv and the statistics.
        let more = failed.len().saturating_sub(12);
        outln!(
            "{} of {} missions did not complete and recover cleanly (outcomes, in summary.csv): {}{}",
            failed.len(),
            rows.len(),
            failed[..failed.len() - more].join("; "),
            if more > 0 {
                format!("; and {more} more")
            } else {
                String::new()
            }
        );
    } else if !failed.is_empty() {
        return Err(crate::exit::MissionViolation(format!(
            "{} missions did not complete and recover cleanly: {}",
            failed.len(),
            failed.join("; ")
        ))
        .into());
    }
    if !planner_failures.is_empty() && strict {
        bail!(
            "{} missions had no plan from their outside planner (planner-failures.txt)",
            planner_failures.len()
        );
    }
    Ok(())
}

/// Runs the matrix at every flight tier and prints, per episode, the planners ranked by
/// mean S_rec at each tier, Kendall's τ against the kinematic ranking, and the fleet's
/// distance, recovery and pump work per tier.
pub fn fidelity(args: &FidelityArgs) -> Result<()> {
    let seeds = &args.seeds;
    let loaded = crate::batch::Preset::Paper.load(&args.episodes, seeds, 0.0)?;
    let ids: Vec<&str> = loaded.iter().map(|l| l.id.as_str()).collect();
    let cases = benchmark::matrix(&ids, seeds);
    let mut by_tier = Vec::new();
    let mut skills = Vec::new();
    for tier in FlightTier::ALL {
        let start = Instant::now();
        let crate::cases::Ran { cases, results, .. } = run_cases(
            &loaded,
            &cases,
            tier,
            &mut OutsidePlanners::parse(&[], Duration::ZERO, PathBuf::new())?,
            threads(args.threads),
            None,
        )?;
        let rows: Vec<(Case<'_>, &MissionResult)> = cases.iter().copied().zip(&results).collect();
        let clean = rows
            .iter()
            .filter(|(_, r)| r.metrics.operational.recovered && r.metrics.operational.hard_violations == 0)
            .count();
        let recovery: Vec<f64> = rows
            .iter()
            .filter_map(|(_, r)| r.metrics.operational.recovery_time_h)
            .collect();
        let pump = rows
            .iter()
            .filter_map(|(_, r)| r.metrics.dive.pump_work_j)
            .reduce(|a, b| a + b);
        outln!(
            "{:<15} {} missions in {:.2} s: {clean} recovered cleanly, mean recovery {:.2} h, pump work {} in all",
            tier.name(),
            rows.len(),
            start.elapsed().as_secs_f64(),
            recovery.iter().sum::<f64>() / recovery.len().max(1) as f64,
            pump.map_or("n/a (kinematic)".to_string(), |j| format!("{:.1} kJ", j / 1000.))
        );
        by_tier.push((tier, benchmark::rankings(&rows)));
        let fixed = rows.iter().filter(|(c, _)| c.dive == DivePreset::Fixed);
        skills.push(
            fixed
                .map(|(c, r)| {
                    let s = r.metrics.science.skill.unwrap_or(f64::NAN);
                    ((c.episode.to_owned(), c.planner.to_owned(), c.seed), s)
                })
                .collect::<Vec<_>>(),
        );
    }
    print_tier_intervals(&skills)?;
    outln!("\nPlanners ranked by mean S_rec (fixed dive), best first");
    let kinematic = by_tier[0].1.clone();
    for (tier, ranks) in &by_tier {
        for (episode, order) in ranks {
            let base = kinematic
                .iter()
                .find(|(e, _)| e == episode)
                .map(|(_, o)| o.as_slice())
                .unwrap_or(&[]);
            outln!(
                "{episode:<6} {:<15} τ vs kinematic {:+.2}  {}",
                tier.name(),
                benchmark::kendall_tau(base, order),
                order.join(" > ")
            );
        }
    }
    Ok(())
}

/// One fixed-dive mission's skill at a tier, keyed by (episode, planner, seed).
type TierSkill = ((String, String, u64), f64);

/// Per episode and planner, the mean S_rec over seeds at each tier with its bootstrap
/// interval and, at the flight tiers, the paired difference from the kinematic tier.
fn print_tier_intervals(skills: &[Vec<TierSkill>]) -> Result<()> {
    let boot = glider_core::pipeline::stats::Bootstrap::default();
    let ci = |v: &[f64]| {
        boot.mean(v).map_or("—".into(), |i| {
            format!("{:.4} [{:.4}, {:.4}]", i.estimate, i.lo, i.hi)
        })
    };
    outln!(
        "\nS_rec (fixed dive): mean [95 % bootstrap interval] over seeds; Δ: paired by seed against the kinematic tier"
    );
    let Some(kinematic) = skills.first() else { return Ok(()) };
    let mut keys: Vec<(String, String)> = kinematic.iter().map(|((e, p, _), _)| (e.clone(), p.clone())).collect();
    keys.dedup();
    for (episode, planner) in keys {
        let of = |tier: &[TierSkill]| -> Vec<(u64, f64)> {
            tier.iter()
                .filter(|((e, p, _), _)| *e == episode && *p == planner)
                .map(|((_, _, seed), s)| (*seed, *s))
                .collect()
        };
        let base = of(kinematic);
        let mut line = format!(
            "{episode:<6} {planner:<14} kinematic {}",
            ci(&base.iter().map(|x| x.1).collect::<Vec<_>>())
        );
        for (tier, at) in FlightTier::ALL.iter().zip(skills).skip(1) {
            let here = of(at);
            let diff: Vec<f64> = here
                .iter()
                .filter_map(|(seed, s)| base.iter().find(|b| b.0 == *seed).map(|b| s - b.1))
                .collect();
            line.push_str(&format!(
                " | {} {} Δ {}",
                tier.name(),
                ci(&here.iter().map(|x| x.1).collect::<Vec<_>>()),
                ci(&diff)
            ));
        }
        outln!("{line}");
    }
    Ok(())
}

/// Median and mean of timed reference missions (CSF, direct, seed 1, fixed dive), as JSON
/// like the node benchmark's: the loop the wasm benchmark runs (see BENCHMARKS.md).
pub fn mission(args: &MissionArgs) -> Result<()> {
    let runs = args.runs;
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
        let t0 = Instant::now();
        run_planner(&episode, &planner, 1, options)?;
        samples.push(t0.elapsed().as_secs_f64() * 1000.0);
    }
    samples.sort_by(f64::total_cmp);
    let median = samples.get(runs / 2).copied().unwrap_or(f64::NAN);
    let mean = samples.iter().sum::<f64>() / runs.max(1) as f64;
    let json = serde_json::json!({
        "workload": "reference_mission", "runs": runs, "median_ms": median, "mean_ms": mean, "fingerprint": fingerprint,
    });
    outln!("{json}");
    Ok(())
}

/// The batch's first line: missions, time, the built-in planners' distinct flights, and
/// the missions' outcomes.
fn report(rows: &[(Case<'_>, &MissionResult)], flights: usize, elapsed: f64) -> Result<()> {
    let clean = rows
        .iter()
        .filter(|(_, r)| {
            r.metrics.operational.completed
                && r.metrics.operational.recovered
                && r.metrics.operational.hard_violations == 0
        })
        .count();
    let recovery: Vec<f64> = rows
        .iter()
        .filter_map(|(_, r)| r.metrics.operational.recovery_time_h)
        .collect();
    let (lo, hi) = recovery
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    let mean = recovery.iter().sum::<f64>() / recovery.len().max(1) as f64;
    outln!(
        "{} missions in {:.3} s ({flights} distinct built-in flights): {clean}/{} completed and recovered with zero hard violations; recovery {lo:.2}–{hi:.2} h (mean {mean:.2} h)",
        rows.len(),
        elapsed,
        rows.len()
    );
    outln!("\nFixed-dive means over seeds");
    outln!(
        "{:<10} {:<17} {:>5} {:>14} {:>10} {:>9} {:>12}",
        "episode",
        "method",
        "runs",
        "distance (km)",
        "S_rec",
        "recovered",
        "recovery (h)"
    );
    for m in benchmark::method_means(rows) {
        outln!(
            "{:<10} {:<17} {:>5} {:>14.3} {:>10.6} {:>9} {:>12.2}",
            m.episode,
            m.planner,
            m.runs,
            m.distance_km,
            m.skill,
            m.recovered,
            m.recovery_h
        );
    }
    let effects = benchmark::dive_effects(rows);
    if effects.is_empty() {
        return Ok(());
    }
    outln!("\nDive policy: deep minus shallow, mean over matched seeds");
    outln!(
        "{:<8} {:<15} {:>5} {:>12} {:>13} {:>10} {:>14} {:>10}",
        "episode",
        "method",
        "pairs",
        "Δmax depth",
        "Δmean depth",
        "Δaccepted",
        "Δdistance (km)",
        "ΔS_rec"
    );
    for e in effects {
        outln!(
            "{:<8} {:<15} {:>5} {:>10.1} m {:>11.1} m {:>10.1} {:>14.3} {:>10.5}",
            e.episode,
            e.planner,
            e.pairs,
            e.max_depth_m,
            e.mean_depth_m,
            e.accepted,
            e.distance_km,
            e.skill
        );
    }
    Ok(())
}
