//! The controlled planner benchmark of the design paper ("Controlled Benchmark Design and
//! Results"): every episode × the five Track A planners × every seed with the fixed dive
//! policy, plus the shallow and deep policies for matched cases — direct transit and
//! science A* on every episode and seed. With two episodes and three seeds that is
//! 30 + 24 = 54 missions. Pure: the CLI writes the files, the wasm build reruns it.

use crate::vehicle::flight::vehicle::FlightTier;
use serde::Serialize;

use crate::pipeline::artifact::MissionResult;
use crate::pipeline::closed_loop::ReplanCounts;
use crate::pipeline::episode::Episode;
use crate::pipeline::run::{ExperimentError, RunOptions, run_planner};
use crate::planning::planners::{self, PlannerError};
use crate::vehicle::mission::DivePreset;

/// The benchmark's version id, recorded in every batch (`batch.json`): it changes whenever
/// the matrix, the episodes or the scoring change, so results under one id compare.
pub const BENCHMARK_VERSION: &str = "glider-range-bench/1";

/// The design paper's five planners, in its table's order.
pub const TRACK_A: [&str; 5] = ["direct", "transect", "bathy-astar", "current-astar", "science-astar"];
/// Planners also flown with the shallow and deep dive policies.
pub const MATCHED: [&str; 2] = ["direct", "science-astar"];

/// One mission of the matrix.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Case<'a> {
    /// Episode id.
    pub episode: &'a str,
    /// Planner id (a built-in's, or an outside planner's name).
    pub planner: &'a str,
    /// Seed.
    pub seed: u64,
    /// Dive policy.
    pub dive: DivePreset,
}

/// The matrix in run order: per episode, the fixed-dive cases (planner-major, then seed),
/// then the matched shallow and deep cases.
pub fn matrix<'a>(episodes: &[&'a str], seeds: &[u64]) -> Vec<Case<'a>> {
    matrix_with(episodes, seeds, &[])
}

/// [`matrix`] with outside planners beside the built-ins: each of `extra` (by name) runs
/// every fixed-dive case after the built-in ones of its episode, so the built-in rows keep
/// their order and fingerprints.
pub fn matrix_with<'a>(episodes: &[&'a str], seeds: &[u64], extra: &[&'a str]) -> Vec<Case<'a>> {
    let fixed: Vec<&'a str> = TRACK_A.into_iter().chain(extra.iter().copied()).collect();
    let mut cases = Vec::new();
    for &episode in episodes {
        push_cases(&mut cases, episode, &fixed, seeds, DivePreset::Fixed);
        for dive in [DivePreset::Shallow, DivePreset::Deep] {
            push_cases(&mut cases, episode, &MATCHED, seeds, dive);
        }
    }
    cases
}

/// The robust matrix: per family, every planner of `planners` (the built-ins, then outside
/// ones) × every seed, fixed dive, planner-major then seed.
pub fn robust_matrix<'a>(families: &[&'a str], seeds: &[u64], planners: &[&'a str]) -> Vec<Case<'a>> {
    let mut cases = Vec::new();
    for &episode in families {
        push_cases(&mut cases, episode, planners, seeds, DivePreset::Fixed);
    }
    cases
}

/// One episode's cases at one dive policy, planner-major then seed.
fn push_cases<'a>(cases: &mut Vec<Case<'a>>, episode: &'a str, planners: &[&'a str], seeds: &[u64], dive: DivePreset) {
    for &planner in planners {
        for &seed in seeds {
            cases.push(Case {
                episode,
                planner,
                seed,
                dive,
            });
        }
    }
}

/// Runs one case.
pub fn run_case(episode: &Episode, case: &Case<'_>) -> Result<MissionResult, ExperimentError> {
    run_case_at(episode, case, FlightTier::Kinematic)
}

/// Runs one case with every glider flown at a flight tier.
pub fn run_case_at(episode: &Episode, case: &Case<'_>, tier: FlightTier) -> Result<MissionResult, ExperimentError> {
    let planner = planners::by_id(case.planner).map_err(|e: PlannerError| ExperimentError::Planner(e))?;
    run_planner(
        episode,
        planner.as_ref(),
        case.seed,
        RunOptions {
            dive: Some(case.dive),
            flight: Some(tier),
            ..RunOptions::default()
        },
    )
}

/// Planners of each episode ranked by mean `S_rec` over seeds (fixed dive), best first.
pub fn rankings(rows: &[(Case<'_>, &MissionResult)]) -> Vec<(String, Vec<String>)> {
    let means = method_means(rows);
    let mut episodes: Vec<String> = means.iter().map(|m| m.episode.to_string()).collect();
    episodes.dedup();
    episodes
        .into_iter()
        .map(|e| {
            let mut ms: Vec<&MethodMean> = means.iter().filter(|m| m.episode == e).collect();
            ms.sort_by(|a, b| b.skill.total_cmp(&a.skill).then_with(|| a.planner.cmp(&b.planner)));
            (e, ms.iter().map(|m| m.planner.clone()).collect())
        })
        .collect()
}

/// Kendall's τ between two rankings of the same items (1 identical, −1 reversed).
///
/// ```
/// use glider_core::pipeline::benchmark::kendall_tau;
/// let a = ["x", "y", "z"].map(String::from);
/// assert_eq!(kendall_tau(&a, &a), 1.0);
/// assert_eq!(kendall_tau(&a, &["z", "y", "x"].map(String::from)), -1.0);
/// ```
pub fn kendall_tau(a: &[String], b: &[String]) -> f64 {
    // Each item's places in the two rankings (items missing from `b` left out): τ-b of
    // places without ties is the rankings' τ.
    let (in_a, in_b): (Vec<f64>, Vec<f64>) = a
        .iter()
        .enumerate()
        .filter_map(|(i, x)| Some((i as f64, b.iter().position(|y| y == x)? as f64)))
        .unzip();
    crate::pipeline::stats::kendall_tau_b(&in_a, &in_b).unwrap_or(1.0)
}

/// Runs the matrix over `episodes` (id, episode) × `seeds`.
pub fn run_matrix<'a>(
    episodes: &[(&'a str, &Episode)],
    seeds: &[u64],
) -> Result<Vec<(Case<'a>, MissionResult)>, ExperimentError> {
    let ids: Vec<&'a str> = episodes.iter().map(|(id, _)| *id).collect();
    let mut out = Vec::new();
    for case in matrix(&ids, seeds) {
        if let Some((_, episode)) = episodes.iter().find(|(id, _)| *id == case.episode) {
            out.push((case, run_case(episode, &case)?));
        }
    }
    Ok(out)
}

/// One line per mission, `episode planner seed dive fingerprint`: the golden list's
/// format, which the native and the wasm builds must both reproduce.
pub fn fingerprint_lines(results: &[(Case<'_>, MissionResult)]) -> String {
    results
        .iter()
        .map(|(c, r)| {
            format!(
                "{} {} {} {} {}\n",
                c.episode,
                c.planner,
                c.seed,
                c.dive.name(),
                r.fingerprint
            )
        })
        .collect()
}

/// Header of `summary.csv`.
pub const SUMMARY_HEADER: &str = "episode,planner,planner_version,seed,dive,executed_distance_km,through_water_distance_km,duration_h,completed,recovered,recovery_time_h,hard_violations,clearance_violations,waypoints_reached,dives,max_sampled_depth_m,mean_observation_depth_m,accepted_observations,total_observations,states,skill,rmse_prior,rmse_post,lattice_points,obs_to_lattice_ratio,replans,replan_failures,planner_timed_out,fingerprint";

fn opt(v: Option<f64>) -> String {
    v.map(|x| x.to_string()).unwrap_or_default()
}

/// One `summary.csv` row (no newline).
pub fn summary_row(case: &Case<'_>, r: &MissionResult) -> String {
    let (o, d, s) = (&r.metrics.operational, &r.metrics.dive, &r.metrics.science);
    let replans = ReplanCounts::of(r);
    [
        case.episode.to_owned(),
        case.planner.to_owned(),
        r.planner.version.clone(),
        case.seed.to_string(),
        case.dive.name().to_owned(),
        o.executed_distance_km.to_string(),
        o.through_water_distance_km.to_string(),
        o.duration_h.to_string(),
        o.completed.to_string(),
        o.recovered.to_string(),
        opt(o.recovery_time_h),
        o.hard_violations.to_string(),
        o.clearance_violations.to_string(),
        o.waypoints_reached.to_string(),
        d.dives.to_string(),
        opt(d.max_sampled_depth_m),
        opt(d.mean_observation_depth_m),
        d.accepted_observations.to_string(),
        d.total_observations.to_string(),
        o.states.to_string(),
        opt(s.skill),
        s.rmse_prior.to_string(),
        s.rmse_post.to_string(),
        s.lattice_points.to_string(),
        s.obs_to_lattice_ratio.to_string(),
        replans.replans.to_string(),
        replans.failures.to_string(),
        replans.timed_out.to_string(),
        r.fingerprint.clone(),
    ]
    .join(",")
}

/// One `dataset.jsonl` record: inputs by fingerprint, the decision (plan), labels (metrics).
#[derive(Serialize)]
pub struct DatasetRecord<'a> {
    /// Episode id and digest.
    pub episode: &'a crate::pipeline::artifact::EpisodeRef,
    /// Dive policy name.
    pub dive: &'a str,
    /// SHA-256 of the mission as flown.
    pub mission_digest: String,
    /// Planner id, version, seed.
    pub planner: &'a crate::vehicle::plan::PlannerRef,
    /// The plan: ordered waypoints per glider.
    pub plan: &'a crate::vehicle::plan::FleetPlan,
    /// Operational, dive and science metrics.
    pub labels: &'a crate::pipeline::artifact::Metrics,
    /// Result fingerprint.
    pub fingerprint: &'a str,
}

/// The dataset record of a result, as canonical JSON.
pub fn dataset_line(
    case: &Case<'_>,
    r: &MissionResult,
) -> Result<String, crate::foundation::canonical::CanonicalError> {
    crate::foundation::canonical::to_canonical_json(&DatasetRecord {
        episode: &r.episode,
        dive: case.dive.name(),
        mission_digest: crate::foundation::canonical::digest(&r.mission)?,
        planner: &r.planner,
        plan: &r.plan,
        labels: &r.metrics,
        fingerprint: &r.fingerprint,
    })
}

/// Mean of the fixed-dive runs of one episode and planner.
#[derive(Debug, Clone, PartialEq)]
pub struct MethodMean {
    /// Episode id.
    pub episode: String,
    /// Planner id.
    pub planner: String,
    /// Runs averaged.
    pub runs: usize,
    /// Mean executed distance (km).
    pub distance_km: f64,
    /// Mean S_rec.
    pub skill: f64,
    /// Mean recovery time (h) over recovered runs (NaN when none was).
    pub recovery_h: f64,
    /// Runs recovered.
    pub recovered: usize,
}

/// Per-episode, per-method means over the fixed-dive runs.
pub fn method_means(rows: &[(Case<'_>, &MissionResult)]) -> Vec<MethodMean> {
    let mut out: Vec<MethodMean> = Vec::new();
    for (case, r) in rows.iter().filter(|(c, _)| c.dive == DivePreset::Fixed) {
        let k = match out
            .iter()
            .position(|m| m.episode == case.episode && m.planner == case.planner)
        {
            Some(k) => k,
            None => {
                out.push(MethodMean {
                    episode: case.episode.into(),
                    planner: case.planner.into(),
                    runs: 0,
                    distance_km: 0.0,
                    skill: 0.0,
                    recovery_h: 0.0,
                    recovered: 0,
                });
                out.len() - 1
            }
        };
        let m = &mut out[k];
        m.runs += 1;
        m.distance_km += r.metrics.operational.executed_distance_km;
        m.skill += r.metrics.science.skill.unwrap_or(0.0);
        if let Some(h) = r.metrics.operational.recovery_time_h {
            m.recovery_h += h;
            m.recovered += 1;
        }
    }
    for m in &mut out {
        let n = m.runs as f64;
        m.distance_km /= n;
        m.skill /= n;
        m.recovery_h /= m.recovered as f64;
    }
    out
}

/// Mean deep-minus-shallow changes over matched (episode, planner, seed) pairs.
#[derive(Debug, Clone, PartialEq)]
pub struct DiveEffect {
    /// Episode id.
    pub episode: String,
    /// Planner id.
    pub planner: String,
    /// Pairs averaged.
    pub pairs: usize,
    /// Δ maximum sampled depth (m).
    pub max_depth_m: f64,
    /// Δ mean observation depth (m).
    pub mean_depth_m: f64,
    /// Δ accepted observations.
    pub accepted: f64,
    /// Δ executed distance (km).
    pub distance_km: f64,
    /// Δ S_rec.
    pub skill: f64,
}

/// Deep minus shallow, per episode and planner.
pub fn dive_effects(rows: &[(Case<'_>, &MissionResult)]) -> Vec<DiveEffect> {
    let mut out: Vec<DiveEffect> = Vec::new();
    for (deep, rd) in rows.iter().filter(|(c, _)| c.dive == DivePreset::Deep) {
        let Some((_, rs)) = rows.iter().find(|(c, _)| {
            c.dive == DivePreset::Shallow
                && c.episode == deep.episode
                && c.planner == deep.planner
                && c.seed == deep.seed
        }) else {
            continue;
        };
        let k = match out
            .iter()
            .position(|e| e.episode == deep.episode && e.planner == deep.planner)
        {
            Some(k) => k,
            None => {
                out.push(DiveEffect {
                    episode: deep.episode.into(),
                    planner: deep.planner.into(),
                    pairs: 0,
                    max_depth_m: 0.0,
                    mean_depth_m: 0.0,
                    accepted: 0.0,
                    distance_km: 0.0,
                    skill: 0.0,
                });
                out.len() - 1
            }
        };
        let (a, b) = (&rd.metrics, &rs.metrics);
        let e = &mut out[k];
        e.pairs += 1;
        e.max_depth_m += a.dive.max_sampled_depth_m.unwrap_or(0.0) - b.dive.max_sampled_depth_m.unwrap_or(0.0);
        e.mean_depth_m +=
            a.dive.mean_observation_depth_m.unwrap_or(0.0) - b.dive.mean_observation_depth_m.unwrap_or(0.0);
        e.accepted += a.dive.accepted_observations as f64 - b.dive.accepted_observations as f64;
        e.distance_km += a.operational.executed_distance_km - b.operational.executed_distance_km;
        e.skill += a.science.skill.unwrap_or(0.0) - b.science.skill.unwrap_or(0.0);
    }
    for e in &mut out {
        let n = e.pairs as f64;
        e.max_depth_m /= n;
        e.mean_depth_m /= n;
        e.accepted /= n;
        e.distance_km /= n;
        e.skill /= n;
    }
    out
}
