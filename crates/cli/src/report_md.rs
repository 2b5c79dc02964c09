//! The Markdown form of a bench report (`glider-range report DIR --out RESULTS.md`): the
//! batch's record and, per family, one table of every planner's S_rec with its interval,
//! its paired difference against the baseline, win rate and P(rank 1), with how many of its
//! missions were recovered and how far they flew. `scripts/results.sh` writes the
//! repository's RESULTS.md this way from the default (robust) preset.

use std::fmt::Write as _;

use anyhow::{Context, Result};
use serde_json::Value;

fn interval(i: &Value, signed: bool) -> String {
    match (i["estimate"].as_f64(), i["lo"].as_f64(), i["hi"].as_f64()) {
        (Some(e), Some(lo), Some(hi)) if signed => format!("{e:+.4} [{lo:+.4}, {hi:+.4}]"),
        (Some(e), Some(lo), Some(hi)) => format!("{e:.4} [{lo:.4}, {hi:.4}]"),
        _ => "—".into(),
    }
}

fn list(v: &Value) -> String {
    v.as_array()
        .map(|a| {
            a.iter()
                .map(|x| x.as_str().map_or_else(|| x.to_string(), str::to_owned))
                .collect::<Vec<_>>()
                .join(", ")
        })
        .unwrap_or_default()
}

/// The report as Markdown.
pub fn markdown(batch: &Value, stats: &Value) -> Result<String> {
    let families = stats["families"].as_array().context("stats.json has no families")?;
    let seeds = batch["seeds"].as_array().map_or(0, Vec::len);
    let mut m = String::from("# Benchmark results\n\n");
    writeln!(
        m,
        "`{}`, preset `{}`: {} missions, {} seeds ({}), families {}; planners {}; baseline `{}`; {} bootstrap resamples, {:.0} % intervals. Written by `glider-range report` from a `glider-range bench` folder (`scripts/results.sh` regenerates this file); docs/benchmark.md says how each number is computed.\n",
        batch["benchmark_version"].as_str().unwrap_or("?"),
        batch["preset"].as_str().unwrap_or("?"),
        batch["missions"],
        seeds,
        batch["seed_source"].as_str().unwrap_or("?"),
        list(&batch["episodes"]),
        list(&batch["planners"]),
        stats["baseline"].as_str().unwrap_or("?"),
        stats["resamples"],
        100.0 * stats["level"].as_f64().unwrap_or(0.95),
    )?;
    if let Some(f) = batch["forecast_skill"].as_object().filter(|f| !f.is_empty()) {
        m.push_str("Forecast skill of the planners' currents against the truth (1 − RMS vector error / RMS speed), mean over the seeds:");
        for (family, s) in f {
            write!(m, " {family} {:.3};", s["mean"].as_f64().unwrap_or(f64::NAN))?;
        }
        m.push_str("\n\n");
    }
    for f in families {
        let metric = |name: &str| {
            f["metrics"]
                .as_array()
                .and_then(|t| t.iter().find(|t| t["metric"] == name))
        };
        let Some(skill) = metric("skill") else { continue };
        writeln!(
            m,
            "## {}\n\nRank stability (mean Kendall τ-b of each seed's ranking against the means'): {}.\n",
            f["family"].as_str().unwrap_or("?"),
            skill["kendall_tau_mean"]
                .as_f64()
                .map_or("—".into(), |t| format!("{t:.3}"))
        )?;
        m.push_str("| planner | n | S_rec mean [interval] | minus baseline [interval] | wins | P(rank 1) | recovered | distance (km) |\n|---|---|---|---|---|---|---|---|\n");
        let rows = skill["rows"].as_array().context("a skill table without rows")?;
        for r in rows {
            let p = r["planner"].as_str().unwrap_or("?");
            let of = |name: &str| {
                metric(name).and_then(|t| t["rows"].as_array()?.iter().find(|q| q["planner"] == p).cloned())
            };
            let recovered = of("recovery_time_h").and_then(|q| q["n"].as_u64()).unwrap_or(0);
            let distance = of("executed_distance_km").map_or("—".into(), |q| {
                q["mean"]["estimate"].as_f64().map_or("—".into(), |d| format!("{d:.1}"))
            });
            let (diff, wins) = if r["vs_baseline"].is_null() {
                ("—".to_owned(), "—".to_owned())
            } else {
                (
                    interval(&r["vs_baseline"]["difference"], true),
                    format!("{:.2}", r["vs_baseline"]["win_rate"].as_f64().unwrap_or(f64::NAN)),
                )
            };
            writeln!(
                m,
                "| {p} | {} | {} | {diff} | {wins} | {} | {recovered} of {} | {distance} |",
                r["n"],
                interval(&r["mean"], false),
                r["p_first"].as_f64().map_or("—".into(), |x| format!("{x:.3}")),
                r["n"],
            )?;
        }
        m.push('\n');
    }
    Ok(m)
}
