//! Planners compared over a batch, with intervals: for every family of cases (an episode
//! and a dive policy) and every metric, each planner's mean with its bootstrap interval,
//! its paired difference against a baseline planner with an interval and a win rate (pairs
//! share a seed), and how stable the ranking is: the mean Kendall τ-b between each seed's
//! ranking and the ranking of the means, and each planner's bootstrap probability of ranking
//! first. The CLI's `bench` writes it as `stats.json` (docs/benchmark.md says how to read it).
//!
//! A value a mission does not have (no recovery time when it was not recovered, no skill
//! without a reference) leaves that mission out of that metric's sample, and a pair out of
//! the paired statistics; `n` says how many were used. The rank statistics use only the
//! seeds on which every planner of the family has a value.

use serde::Serialize;

use crate::pipeline::artifact::MissionResult;
use crate::pipeline::benchmark::Case;
use crate::pipeline::stats::{Bootstrap, Interval, Resampler, kendall_tau_b, win_rate};

/// A metric the comparison reports, by its name in `result.json` and `summary.csv`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Metric {
    /// `skill`, S_rec (higher is better).
    Skill,
    /// `rmse_post`, the posterior RMSE against the reference.
    RmsePost,
    /// `executed_distance_km`.
    DistanceKm,
    /// `duration_h`.
    DurationH,
    /// `recovery_time_h` (recovered missions only).
    RecoveryH,
    /// `hard_violations`.
    HardViolations,
}

impl Metric {
    /// Every metric, in the report's order.
    pub const ALL: [Metric; 6] = [
        Metric::Skill,
        Metric::RmsePost,
        Metric::DistanceKm,
        Metric::DurationH,
        Metric::RecoveryH,
        Metric::HardViolations,
    ];

    /// Its name in `result.json` and `summary.csv`.
    pub fn name(self) -> &'static str {
        match self {
            Metric::Skill => "skill",
            Metric::RmsePost => "rmse_post",
            Metric::DistanceKm => "executed_distance_km",
            Metric::DurationH => "duration_h",
            Metric::RecoveryH => "recovery_time_h",
            Metric::HardViolations => "hard_violations",
        }
    }

    /// Whether more is better (only skill); less is better for the others.
    pub fn higher_is_better(self) -> bool {
        self == Metric::Skill
    }

    /// The mission's value, if it has a finite one.
    pub fn of(self, r: &MissionResult) -> Option<f64> {
        let (o, s) = (&r.metrics.operational, &r.metrics.science);
        let v = match self {
            Metric::Skill => s.skill,
            Metric::RmsePost => Some(s.rmse_post),
            Metric::DistanceKm => Some(o.executed_distance_km),
            Metric::DurationH => Some(o.duration_h),
            Metric::RecoveryH => o.recovery_time_h,
            Metric::HardViolations => Some(f64::from(o.hard_violations)),
        };
        v.filter(|x| x.is_finite())
    }
}

/// The comparison of a batch (`stats.json`).
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    /// The planner every other is paired against.
    pub baseline: String,
    /// Bootstrap resamples.
    pub resamples: usize,
    /// Coverage of the intervals.
    pub level: f64,
    /// Seed of the bootstrap's stream.
    pub bootstrap_seed: u64,
    /// One entry per family, in the batch's order.
    pub families: Vec<Family>,
}

/// One family of cases: an episode and a dive policy.
#[derive(Debug, Clone, Serialize)]
pub struct Family {
    /// `EPISODE/DIVE`.
    pub family: String,
    /// Its seeds, ascending.
    pub seeds: Vec<u64>,
    /// Its planners, in the batch's order.
    pub planners: Vec<String>,
    /// One table per metric.
    pub metrics: Vec<MetricTable>,
}

/// One metric over a family.
#[derive(Debug, Clone, Serialize)]
pub struct MetricTable {
    /// The metric's name.
    pub metric: &'static str,
    /// Whether more is better.
    pub higher_is_better: bool,
    /// One row per planner, in the family's order.
    pub rows: Vec<PlannerRow>,
    /// Seeds on which every planner has a value (the rank statistics use these).
    pub complete_seeds: usize,
    /// Mean over those seeds of Kendall's τ-b between the seed's values and the planners'
    /// means (1: every seed ranks the planners as the means do); `None` when undefined.
    pub kendall_tau_mean: Option<f64>,
}

/// One planner's statistics for one metric.
#[derive(Debug, Clone, Serialize)]
pub struct PlannerRow {
    /// Planner id.
    pub planner: String,
    /// Missions with a value.
    pub n: usize,
    /// Mean with its interval.
    pub mean: Option<Interval>,
    /// Against the baseline (absent for the baseline itself, or when it is not in the family).
    pub vs_baseline: Option<Paired>,
    /// Bootstrap probability of ranking first by mean over the complete seeds.
    pub p_first: Option<f64>,
}

/// A planner paired with the baseline by seed.
#[derive(Debug, Clone, Serialize)]
pub struct Paired {
    /// Pairs (seeds where both have a value).
    pub n: usize,
    /// Mean of planner − baseline, with its interval.
    pub difference: Interval,
    /// Share of pairs the planner wins (ties count half).
    pub win_rate: f64,
}

/// A mission's value of every metric, in [`Metric::ALL`] order: what the comparison reads
/// of a result, small enough to send between the page's workers.
pub type MetricValues = [Option<f64>; 6];

impl Metric {
    /// Every metric's value of `r`, in [`Metric::ALL`] order.
    pub fn values(r: &MissionResult) -> MetricValues {
        Metric::ALL.map(|m| m.of(r))
    }
}

/// Compares the planners of a batch, family by family.
pub fn compare(rows: &[(Case<'_>, &MissionResult)], baseline: &str, boot: &Bootstrap) -> Comparison {
    let values: Vec<(Case<'_>, MetricValues)> = rows.iter().map(|(c, r)| (*c, Metric::values(r))).collect();
    compare_values(&values, baseline, boot)
}

/// [`compare`] on each mission's [`MetricValues`] instead of its result.
pub fn compare_values(rows: &[(Case<'_>, MetricValues)], baseline: &str, boot: &Bootstrap) -> Comparison {
    let mut families: Vec<String> = Vec::new();
    for (c, _) in rows {
        let f = family_of(c);
        if !families.contains(&f) {
            families.push(f);
        }
    }
    // One draw of index sets per sample size for the whole comparison.
    let mut resampler = Resampler::new(*boot);
    Comparison {
        baseline: baseline.to_owned(),
        resamples: boot.resamples,
        level: boot.level,
        bootstrap_seed: boot.seed,
        families: families
            .into_iter()
            .map(|f| {
                let members: Vec<&(Case<'_>, MetricValues)> = rows.iter().filter(|(c, _)| family_of(c) == f).collect();
                family(f, &members, baseline, &mut resampler)
            })
            .collect(),
    }
}

fn family_of(c: &Case<'_>) -> String {
    format!("{}/{}", c.episode, c.dive.name())
}

fn family(name: String, members: &[&(Case<'_>, MetricValues)], baseline: &str, boot: &mut Resampler) -> Family {
    let mut planners: Vec<String> = Vec::new();
    let mut seeds: Vec<u64> = Vec::new();
    for (c, _) in members {
        if !planners.iter().any(|p| p == c.planner) {
            planners.push(c.planner.to_owned());
        }
        if !seeds.contains(&c.seed) {
            seeds.push(c.seed);
        }
    }
    seeds.sort_unstable();
    let value = |planner: &str, seed: u64, m: Metric| {
        members
            .iter()
            .find(|(c, _)| c.planner == planner && c.seed == seed)
            .and_then(|(_, v)| {
                let k = Metric::ALL.iter().position(|x| *x == m)?;
                v[k]
            })
    };
    let metrics = Metric::ALL
        .iter()
        .map(|&m| {
            // values[planner][seed], None where the mission has no value.
            let values: Vec<Vec<Option<f64>>> = planners
                .iter()
                .map(|p| seeds.iter().map(|&s| value(p, s, m)).collect())
                .collect();
            table(m, &planners, &values, planners.iter().position(|p| p == baseline), boot)
        })
        .collect();
    Family {
        family: name,
        seeds,
        planners,
        metrics,
    }
}

fn table(
    m: Metric,
    planners: &[String],
    values: &[Vec<Option<f64>>],
    baseline: Option<usize>,
    boot: &mut Resampler,
) -> MetricTable {
    let better = m.higher_is_better();
    let seeds = values.first().map_or(0, Vec::len);
    let complete: Vec<usize> = (0..seeds)
        .filter(|&s| values.iter().all(|row| row[s].is_some()))
        .collect();
    let full: Vec<Vec<f64>> = values
        .iter()
        .map(|row| complete.iter().filter_map(|&s| row[s]).collect())
        .collect();
    let p_first = (!complete.is_empty()).then(|| boot.first_place(&full, better));
    let means: Vec<f64> = full
        .iter()
        .map(|row| row.iter().sum::<f64>() / row.len().max(1) as f64)
        .collect();
    let taus: Vec<f64> = (0..complete.len())
        .filter_map(|k| kendall_tau_b(&full.iter().map(|row| row[k]).collect::<Vec<_>>(), &means))
        .collect();
    let rows = planners
        .iter()
        .enumerate()
        .map(|(i, planner)| {
            let own: Vec<f64> = values[i].iter().flatten().copied().collect();
            let vs_baseline = baseline.filter(|&b| b != i).and_then(|b| {
                let (mine, theirs): (Vec<f64>, Vec<f64>) = values[i]
                    .iter()
                    .zip(&values[b])
                    .filter_map(|(x, y)| Some(((*x)?, (*y)?)))
                    .unzip();
                let d: Vec<f64> = mine.iter().zip(&theirs).map(|(x, y)| x - y).collect();
                Some(Paired {
                    n: d.len(),
                    difference: boot.mean(&d)?,
                    win_rate: win_rate(&mine, &theirs, better)?,
                })
            });
            PlannerRow {
                planner: planner.clone(),
                n: own.len(),
                mean: boot.mean(&own),
                vs_baseline,
                p_first: p_first.as_ref().map(|p| p[i]),
            }
        })
        .collect();
    MetricTable {
        metric: m.name(),
        higher_is_better: better,
        rows,
        complete_seeds: complete.len(),
        kendall_tau_mean: crate::pipeline::stats::mean(&taus),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_table_with_a_gap_uses_what_it_has() {
        let planners = ["direct".to_owned(), "astar".to_owned()];
        // astar is better (higher) on every seed but has no value on the third.
        let values = vec![vec![Some(0.1), Some(0.2), Some(0.3)], vec![Some(0.5), Some(0.6), None]];
        let boot = Bootstrap {
            resamples: 500,
            ..Bootstrap::default()
        };
        let t = table(Metric::Skill, &planners, &values, Some(0), &mut Resampler::new(boot));
        assert_eq!((t.rows[0].n, t.rows[1].n, t.complete_seeds), (3, 2, 2));
        let paired = t.rows[1].vs_baseline.as_ref().unwrap();
        assert_eq!((paired.n, paired.win_rate), (2, 1.0));
        assert!((paired.difference.estimate - 0.4).abs() < 1e-12);
        assert!(
            t.rows[0].vs_baseline.is_none(),
            "the baseline is not paired with itself"
        );
        assert_eq!((t.rows[0].p_first, t.rows[1].p_first), (Some(0.0), Some(1.0)));
        assert_eq!(t.kendall_tau_mean, Some(1.0));
    }
}
