//! What a `bench` batch records about itself and says with intervals: the seeds (a list, a
//! range, or drawn fresh at run time so no planner can be tuned to published seeds), the
//! batch record `batch.json` (benchmark version, seeds and where they came from, episodes,
//! planners, baseline, tier, bootstrap), and `stats.json`, the comparison of the planners
//! (`glider_core::pipeline::comparison`) with its headline table printed.

use crate::exit::outln;
use std::path::Path;

use anyhow::{Context, Result, bail};
use glider_core::foundation::canonical::to_canonical_file;
use glider_core::pipeline::artifact::MissionResult;
use glider_core::pipeline::benchmark::{self, BENCHMARK_VERSION, Case};
use glider_core::pipeline::comparison::{Comparison, compare};
use glider_core::pipeline::episode::Episode;
use glider_core::pipeline::stats::Bootstrap;
use glider_core::pipeline::{families, saturated};
use glider_core::planning::planners;

/// Which matrix a batch flies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Preset {
    /// The design paper's 54 missions on the frozen episodes; strict.
    Paper,
    /// The paper's 54 missions with its saturated skill reproduced
    /// (`glider_core::pipeline::saturated`); strict.
    PaperSaturated,
    /// Seeded ocean families × every built-in planner × seeds, fixed dive.
    Robust,
}

impl Preset {
    /// Its name in batch.json.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Paper => "paper",
            Preset::PaperSaturated => "paper-saturated",
            Preset::Robust => "robust",
        }
    }

    /// Seeds when `--seeds` is not given.
    pub fn default_seeds(self) -> &'static str {
        match self {
            Preset::Paper | Preset::PaperSaturated => "1,2,3",
            Preset::Robust => "1..30",
        }
    }

    /// Episodes (paper) or families (robust) when `--episodes` is not given.
    pub fn default_episodes(self) -> Vec<String> {
        let ids: &[&str] = match self {
            Preset::Paper => &glider_core::pipeline::frozen::EPISODES,
            Preset::PaperSaturated => &saturated::SATURATED,
            Preset::Robust => &families::FAMILIES,
        };
        ids.iter().map(|s| (*s).to_owned()).collect()
    }

    /// The episodes the matrix flies: the frozen ones by id, or one per family and seed.
    pub fn load(self, ids: &[String], seeds: &[u64], forecast_error: f64) -> Result<Vec<Loaded>> {
        if self != Preset::Robust {
            return ids
                .iter()
                .map(|id| {
                    let episode = if self == Preset::Paper {
                        crate::episodes::load(id)?
                    } else {
                        let base = saturated::base_of(id).with_context(|| {
                            format!(
                                "`{id}` is not a saturated episode (expected one of {})",
                                saturated::SATURATED.join(", ")
                            )
                        })?;
                        Episode::from_pack(saturated::saturate(crate::episodes::load(base)?.pack())?)?
                    };
                    Ok(Loaded {
                        id: id.clone(),
                        seed: None,
                        forecast_skill: None,
                        episode,
                    })
                })
                .collect();
        }
        let relief = glider_formats::builtin::source_relief()?;
        let mut loaded = Vec::with_capacity(ids.len() * seeds.len());
        for id in ids {
            for &seed in seeds {
                let pack = families::build(id, seed, forecast_error, &relief)?;
                let knob_skill = pack
                    .forecast_currents
                    .as_ref()
                    .and_then(|f| families::forecast_skill(&pack.currents, f));
                let episode = Episode::from_pack(pack)?;
                // A family of refreshed forecasts: the mean of its issues' skills while in use.
                let issued: Vec<f64> = episode.forecast_skills().into_iter().flatten().collect();
                let forecast_skill = knob_skill.or_else(|| glider_core::pipeline::stats::mean(&issued));
                loaded.push(Loaded {
                    id: id.clone(),
                    seed: Some(seed),
                    forecast_skill,
                    episode,
                });
            }
        }
        Ok(loaded)
    }

    /// The cases: the paper's matrix (with outside planners on its fixed-dive cases), or
    /// the robust one over every built-in planner and then the outside ones.
    pub fn matrix<'a>(self, ids: &'a [String], seeds: &[u64], extra: &[&'a str]) -> Vec<Case<'a>> {
        let ids: Vec<&'a str> = ids.iter().map(String::as_str).collect();
        match self {
            Preset::Paper | Preset::PaperSaturated => benchmark::matrix_with(&ids, seeds, extra),
            Preset::Robust => {
                let planners: Vec<&'a str> = planners::built_in()
                    .iter()
                    .map(|p| p.id())
                    .chain(extra.iter().copied())
                    .collect();
                benchmark::robust_matrix(&ids, seeds, &planners)
            }
        }
    }
}

/// An episode a batch flies: a frozen one (any seed), or a family's for one ocean seed.
pub struct Loaded {
    /// Episode or family id.
    pub id: String,
    /// The ocean seed, for a family's episode.
    pub seed: Option<u64>,
    /// How well its planners' forecast currents predict the truth, when they differ
    /// ([`families::forecast_skill`]).
    pub forecast_skill: Option<f64>,
    /// The episode.
    pub episode: Episode,
}

impl Loaded {
    /// The case as its planner is given it: on a seeded ocean the planner's seed is derived
    /// from the ocean's ([`families::planner_seed`]), so it cannot rebuild the truth.
    pub fn planners_case<'a>(&self, case: &Case<'a>) -> Case<'a> {
        match self.seed {
            Some(s) => Case {
                seed: families::planner_seed(s),
                ..*case
            },
            None => *case,
        }
    }
}

/// The seeds of a batch and where they came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Seeds {
    /// The seeds, in run order.
    pub seeds: Vec<u64>,
    /// `list`, `range` or `random` (drawn from the operating system at run time).
    pub source: &'static str,
}

/// Most seeds `random:N` or a range may name (a batch is missions × seeds).
const MAX_SEEDS: u64 = 10_000;

/// Parses `--seeds`: `1,2,3`, `1..30` (inclusive) or `random:N`.
pub fn parse_seeds(text: &str) -> Result<Seeds> {
    let text = text.trim();
    if let Some(n) = text.strip_prefix("random:") {
        let n: u64 = n
            .parse()
            .with_context(|| format!("--seeds {text}: N in random:N must be a whole number"))?;
        if n == 0 || n > MAX_SEEDS {
            bail!("--seeds {text}: draw between 1 and {MAX_SEEDS} seeds");
        }
        return Ok(Seeds {
            seeds: draw(n as usize)?,
            source: "random",
        });
    }
    if let Some((a, b)) = text.split_once("..") {
        let (a, b): (u64, u64) = (
            a.trim()
                .parse()
                .with_context(|| format!("--seeds {text}: bad range start"))?,
            b.trim()
                .parse()
                .with_context(|| format!("--seeds {text}: bad range end"))?,
        );
        if a > b || b - a >= MAX_SEEDS {
            bail!("--seeds {text}: a range runs from a lower to a higher seed, at most {MAX_SEEDS} seeds");
        }
        return Ok(Seeds {
            seeds: (a..=b).collect(),
            source: "range",
        });
    }
    let seeds = text
        .split(',')
        .map(|s| {
            s.trim()
                .parse::<u64>()
                .with_context(|| format!("--seeds: `{s}` is not a seed (a whole number)"))
        })
        .collect::<Result<Vec<_>>>()?;
    let mut unique = seeds.clone();
    unique.sort_unstable();
    unique.dedup();
    if unique.len() != seeds.len() {
        bail!("--seeds {text}: a seed is named twice (paired statistics need each seed once)");
    }
    Ok(Seeds { seeds, source: "list" })
}

/// `n` distinct seeds below 2⁶³ from the operating system's random source: so many that a
/// planner cannot search them for the one its derived seed came from.
fn draw(n: usize) -> Result<Vec<u64>> {
    let mut seeds: Vec<u64> = Vec::with_capacity(n);
    while seeds.len() < n {
        let mut b = [0u8; 8];
        getrandom::getrandom(&mut b).map_err(|e| anyhow::anyhow!("drawing seeds from the operating system: {e}"))?;
        let s = u64::from_le_bytes(b) >> 1;
        if !seeds.contains(&s) {
            seeds.push(s);
        }
    }
    Ok(seeds)
}

/// The batch's own record, written as `batch.json`.
pub struct Batch<'a> {
    /// The preset.
    pub preset: Preset,
    /// The forecast families' error level.
    pub forecast_error: f64,
    /// The seeds.
    pub seeds: &'a Seeds,
    /// Episode ids.
    pub episodes: &'a [String],
    /// Planner ids in the matrix, built-in and outside.
    pub planners: Vec<String>,
    /// The flight tier's name.
    pub tier: &'a str,
    /// The paired statistics' baseline.
    pub baseline: &'a str,
    /// The bootstrap.
    pub bootstrap: Bootstrap,
    /// Each family's forecast skills over its seeds (forecast families only).
    pub forecasts: Vec<(String, Vec<f64>)>,
}

/// Mean, lowest and highest of a family's forecast skills, for batch.json and the table.
fn spread(skills: &[f64]) -> serde_json::Value {
    let mean = skills.iter().sum::<f64>() / skills.len().max(1) as f64;
    let (lo, hi) = skills
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    serde_json::json!({"mean": mean, "min": lo, "max": hi, "seeds": skills.len()})
}

/// Forecast skills by family, in the order the families were loaded.
pub fn forecasts(loaded: &[Loaded]) -> Vec<(String, Vec<f64>)> {
    let mut out: Vec<(String, Vec<f64>)> = Vec::new();
    for l in loaded {
        let Some(s) = l.forecast_skill else { continue };
        match out.iter_mut().find(|(id, _)| *id == l.id) {
            Some((_, v)) => v.push(s),
            None => out.push((l.id.clone(), vec![s])),
        }
    }
    out
}

impl Batch<'_> {
    /// Writes `batch.json` and `stats.json` into `out` and prints the skill table.
    pub fn write(&self, out: &Path, rows: &[(Case<'_>, &MissionResult)]) -> Result<Comparison> {
        let record = serde_json::json!({
            "benchmark_version": BENCHMARK_VERSION,
            "preset": self.preset.name(),
            "forecast_error": self.forecast_error,
            "seeds": self.seeds.seeds,
            "seed_source": self.seeds.source,
            "episodes": self.episodes,
            "planners": self.planners,
            "flight_tier": self.tier,
            "baseline": self.baseline,
            "bootstrap": {"resamples": self.bootstrap.resamples, "level": self.bootstrap.level, "seed": self.bootstrap.seed},
            "missions": rows.len(),
            "forecast_skill": self.forecasts.iter().map(|(id, s)| (id.clone(), spread(s))).collect::<serde_json::Map<_, _>>(),
        });
        for (id, s) in &self.forecasts {
            let v = spread(s);
            outln!(
                "{id}: the planners' forecast currents against the truth, skill (1 − RMS vector error / RMS speed) mean {:.3}, {:.3} to {:.3} over {} seeds",
                v["mean"].as_f64().unwrap_or(f64::NAN),
                v["min"].as_f64().unwrap_or(f64::NAN),
                v["max"].as_f64().unwrap_or(f64::NAN),
                s.len()
            );
        }
        std::fs::write(out.join("batch.json"), to_canonical_file(&record)?)?;
        let stats = compare(rows, self.baseline, &self.bootstrap);
        std::fs::write(out.join("stats.json"), to_canonical_file(&stats)?)?;
        print_skill(&stats)?;
        Ok(stats)
    }
}

/// The skill table: mean with interval, paired difference against the baseline, win rate,
/// probability of ranking first; then each family's rank stability.
fn print_skill(stats: &Comparison) -> Result<()> {
    let pct = 100.0 * stats.level;
    outln!(
        "\nS_rec with {pct:.0} % bootstrap intervals ({} resamples), paired by seed against `{}`",
        stats.resamples,
        stats.baseline
    );
    outln!(
        "{:<18} {:<17} {:>3} {:>27} {:>30} {:>5} {:>7}",
        "family",
        "planner",
        "n",
        "mean [interval]",
        "minus baseline [interval]",
        "wins",
        "P(1st)"
    );
    for f in &stats.families {
        let Some(t) = f.metrics.iter().find(|t| t.metric == "skill") else {
            continue;
        };
        for r in &t.rows {
            let mean = r
                .mean
                .map(|m| format!("{:.4} [{:.4}, {:.4}]", m.estimate, m.lo, m.hi))
                .unwrap_or_else(|| "—".into());
            let (diff, wins) = r.vs_baseline.as_ref().map_or(("—".into(), "—".into()), |p| {
                (
                    format!(
                        "{:+.4} [{:+.4}, {:+.4}]",
                        p.difference.estimate, p.difference.lo, p.difference.hi
                    ),
                    format!("{:.2}", p.win_rate),
                )
            });
            let first = r.p_first.map_or("—".into(), |p| format!("{p:.3}"));
            outln!(
                "{:<18} {:<17} {:>3} {mean:>27} {diff:>30} {wins:>5} {first:>7}",
                f.family,
                r.planner,
                r.n
            );
        }
        if let Some(tau) = t.kendall_tau_mean {
            outln!(
                "{:<18} rank stability: mean Kendall τ-b of each seed's ranking against the means' {tau:.3} over {} seeds",
                f.family,
                t.complete_seeds
            );
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_are_a_list_a_range_or_drawn() {
        assert_eq!(parse_seeds("1,2,3").unwrap().seeds, vec![1, 2, 3]);
        let r = parse_seeds("1..30").unwrap();
        assert_eq!((r.seeds.len(), r.seeds[0], r.seeds[29], r.source), (30, 1, 30, "range"));
        let d = parse_seeds("random:40").unwrap();
        let mut unique = d.seeds.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!((unique.len(), d.source), (40, "random"));
        assert_ne!(
            parse_seeds("random:40").unwrap().seeds,
            d.seeds,
            "drawn afresh each time"
        );
        for bad in ["1,1", "5..2", "random:0", "random:x", "1,two", "0..20000"] {
            assert!(parse_seeds(bad).is_err(), "{bad}");
        }
    }
}
