//! `glider-range report BENCH_DIR --out report.html`: one self-contained HTML file from a
//! batch's `batch.json`, `stats.json` and `summary.csv` — no script, no CDN, no fetched
//! file, so it opens offline anywhere. Per family: the skill table with intervals, paired
//! differences, win rates and P(rank 1); forest plots of the skill means and of the
//! differences against the baseline; skill against executed distance, mission by
//! mission; and, over every family, the heat map of each planner's probability of
//! ranking first. The figures are inline SVG written here (a few rectangles, lines and
//! labels each), which keeps the file free of any plotting library.

use crate::exit::outln;
use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use clap::Args;
use serde_json::Value;

/// Arguments of `report`.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// A `glider-range bench` output folder (batch.json, stats.json, summary.csv).
    dir: PathBuf,
    /// The HTML file to write (a `.md` name writes the tables as Markdown instead).
    #[arg(long)]
    out: PathBuf,
}

/// Okabe–Ito colours, distinguishable with the common colour-vision deficiencies.
const COLOURS: [&str; 8] = [
    "#0072B2", "#E69F00", "#009E73", "#CC79A7", "#56B4E9", "#D55E00", "#F0E442", "#000000",
];

/// Writes the report.
pub fn report(args: &ReportArgs) -> Result<()> {
    let read = |name: &str| -> Result<String> {
        let p = args.dir.join(name);
        std::fs::read_to_string(&p).with_context(|| {
            format!(
                "reading {} (is {} a bench output folder?)",
                p.display(),
                args.dir.display()
            )
        })
    };
    let batch: Value = serde_json::from_str(&read("batch.json")?).context("batch.json is not JSON")?;
    let stats: Value = serde_json::from_str(&read("stats.json")?).context("stats.json is not JSON")?;
    let summary = Summary::parse(&read("summary.csv")?)?;
    // RESULTS.md and the like: the tables alone, as Markdown.
    let text = if args.out.extension().is_some_and(|e| e == "md") {
        crate::report_md::markdown(&batch, &stats)?
    } else {
        render(&batch, &stats, &summary)?
    };
    std::fs::write(&args.out, text).with_context(|| format!("writing {}", args.out.display()))?;
    outln!("wrote {}", args.out.display());
    Ok(())
}

/// `summary.csv` by column name.
struct Summary {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Summary {
    fn parse(text: &str) -> Result<Self> {
        let mut lines = text.lines();
        let header: Vec<String> = lines
            .next()
            .context("summary.csv is empty")?
            .split(',')
            .map(str::to_owned)
            .collect();
        let rows: Vec<Vec<String>> = lines.map(|l| l.split(',').map(str::to_owned).collect()).collect();
        if let Some(bad) = rows.iter().position(|r| r.len() != header.len()) {
            bail!(
                "summary.csv line {} has {} fields, the header {}",
                bad + 2,
                rows[bad].len(),
                header.len()
            );
        }
        Ok(Self { header, rows })
    }

    fn col(&self, name: &str) -> Result<usize> {
        self.header
            .iter()
            .position(|h| h == name)
            .with_context(|| format!("summary.csv has no column `{name}`"))
    }
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn num(v: &Value) -> Option<f64> {
    v.as_f64()
}

fn render(batch: &Value, stats: &Value, summary: &Summary) -> Result<String> {
    let families = stats["families"].as_array().context("stats.json has no families")?;
    let planners: Vec<String> = batch["planners"]
        .as_array()
        .context("batch.json has no planners")?
        .iter()
        .filter_map(|p| p.as_str().map(str::to_owned))
        .collect();
    let colour = |p: &str| COLOURS[planners.iter().position(|q| q == p).unwrap_or(0) % COLOURS.len()];
    let mut h = String::new();
    let seeds = batch["seeds"].as_array().map_or(0, Vec::len);
    write!(
        h,
        "<!doctype html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>glider-range benchmark report</title><style>{STYLE}</style></head><body>\
         <h1>glider-range benchmark report</h1><p class=\"meta\">{} · {} missions · seeds: {} ({}) · episodes: {} · flight tier: {} · baseline <b>{}</b> · {} bootstrap resamples, {:.0} % intervals</p>",
        esc(batch["benchmark_version"].as_str().unwrap_or("?")),
        batch["missions"],
        seeds,
        esc(batch["seed_source"].as_str().unwrap_or("?")),
        esc(&batch["episodes"]
            .as_array()
            .map(|a| a.iter().filter_map(Value::as_str).collect::<Vec<_>>().join(", "))
            .unwrap_or_default()),
        esc(batch["flight_tier"].as_str().unwrap_or("?")),
        esc(stats["baseline"].as_str().unwrap_or("?")),
        stats["resamples"],
        100.0 * num(&stats["level"]).unwrap_or(0.95),
    )?;
    h.push_str("<p>Skill is S_rec = 1 − RMSE_post / RMSE_prior (higher is better). Missions are paired by seed: the same ocean and noise for every planner, so a difference is the planners'. An interval of zero width means every seed gave that planner the same mission.</p>");
    h.push_str(&heat_map(families, &planners)?);
    let (ep, pl, dv, sk, di) = (
        summary.col("episode")?,
        summary.col("planner")?,
        summary.col("dive")?,
        summary.col("skill")?,
        summary.col("executed_distance_km")?,
    );
    for f in families {
        let name = f["family"].as_str().unwrap_or("?");
        let Some(skill) = f["metrics"]
            .as_array()
            .and_then(|m| m.iter().find(|t| t["metric"] == "skill"))
        else {
            continue;
        };
        let rows = skill["rows"].as_array().context("a skill table without rows")?;
        write!(
            h,
            "<section><h2>{}</h2><p class=\"meta\">{} seeds; rank stability (mean Kendall τ-b of each seed's ranking against the means'): {}</p>",
            esc(name),
            f["seeds"].as_array().map_or(0, Vec::len),
            skill["kendall_tau_mean"]
                .as_f64()
                .map_or("—".into(), |t| format!("{t:.3}"))
        )?;
        h.push_str("<table><thead><tr><th>planner</th><th>n</th><th>S_rec mean [interval]</th><th>minus baseline [interval]</th><th>wins</th><th>P(rank 1)</th></tr></thead><tbody>");
        for r in rows {
            let p = r["planner"].as_str().unwrap_or("?");
            let mean = interval_text(&r["mean"]);
            let (diff, wins) = if r["vs_baseline"].is_null() {
                ("—".to_owned(), "—".to_owned())
            } else {
                (
                    interval_text(&r["vs_baseline"]["difference"]),
                    format!("{:.2}", num(&r["vs_baseline"]["win_rate"]).unwrap_or(f64::NAN)),
                )
            };
            let first = num(&r["p_first"]).map_or("—".into(), |x| format!("{x:.3}"));
            write!(
                h,
                "<tr><td><span class=\"key\" style=\"background:{}\"></span>{}</td><td>{}</td><td>{mean}</td><td>{diff}</td><td>{wins}</td><td>{first}</td></tr>",
                colour(p),
                esc(p),
                r["n"]
            )?;
        }
        h.push_str("</tbody></table><div class=\"figs\">");
        h.push_str(&forest("S_rec, mean and interval", rows, |r| &r["mean"], None, &colour));
        let paired: Vec<Value> = rows.iter().filter(|r| !r["vs_baseline"].is_null()).cloned().collect();
        if !paired.is_empty() {
            h.push_str(&forest(
                "S_rec minus the baseline's, paired by seed",
                &paired,
                |r| &r["vs_baseline"]["difference"],
                Some(0.0),
                &colour,
            ));
        }
        let (episode, dive) = name.split_once('/').unwrap_or((name, ""));
        let points: Vec<(String, f64, f64)> = summary
            .rows
            .iter()
            .filter(|r| r[ep] == episode && r[dv] == dive)
            .filter_map(|r| Some((r[pl].clone(), r[di].parse().ok()?, r[sk].parse().ok()?)))
            .collect();
        h.push_str(&scatter(&points, &colour));
        h.push_str("</div></section>");
    }
    h.push_str("<p class=\"meta\">Written by <code>glider-range report</code> from batch.json, stats.json and summary.csv; docs/benchmark.md says how each number is computed.</p></body></html>\n");
    Ok(h)
}

fn interval_text(i: &Value) -> String {
    match (num(&i["estimate"]), num(&i["lo"]), num(&i["hi"])) {
        (Some(e), Some(lo), Some(hi)) => format!("{e:.4} [{lo:.4}, {hi:.4}]"),
        _ => "—".into(),
    }
}

/// A forest plot: one row per planner, its estimate as a dot and its interval as a bar.
fn forest<'a>(
    title: &str,
    rows: &'a [Value],
    pick: impl Fn(&'a Value) -> &'a Value,
    zero: Option<f64>,
    colour: &dyn Fn(&str) -> &'static str,
) -> String {
    let (w, row_h, left, right) = (460.0, 22.0, 120.0, 20.0);
    let hgt = 40.0 + row_h * rows.len() as f64;
    let vals: Vec<(f64, f64, f64)> = rows
        .iter()
        .filter_map(|r| Some((num(&pick(r)["estimate"])?, num(&pick(r)["lo"])?, num(&pick(r)["hi"])?)))
        .collect();
    let (mut lo, mut hi) = vals
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v.1), b.max(v.2)));
    if let Some(z) = zero {
        lo = lo.min(z);
        hi = hi.max(z);
    }
    if !(lo.is_finite() && hi.is_finite()) {
        return String::new();
    }
    let pad = ((hi - lo) * 0.08).max(1e-3);
    let (lo, hi) = (lo - pad, hi + pad);
    let x = |v: f64| left + (v - lo) / (hi - lo) * (w - left - right);
    let mut s = format!(
        "<figure><svg viewBox=\"0 0 {w} {hgt}\" width=\"{w}\" height=\"{hgt}\" role=\"img\" aria-label=\"{}\">",
        esc(title)
    );
    let _ = write!(s, "<text x=\"{left}\" y=\"14\" class=\"t\">{}</text>", esc(title));
    if let Some(z) = zero {
        let _ = write!(
            s,
            "<line x1=\"{0:.1}\" x2=\"{0:.1}\" y1=\"22\" y2=\"{1:.1}\" class=\"zero\"/>",
            x(z),
            hgt - 18.0
        );
    }
    for (k, r) in rows.iter().enumerate() {
        let p = r["planner"].as_str().unwrap_or("?");
        let y = 34.0 + row_h * k as f64;
        let _ = write!(
            s,
            "<text x=\"{:.1}\" y=\"{:.1}\" class=\"l\">{}</text>",
            left - 6.0,
            y + 4.0,
            esc(p)
        );
        if let (Some(e), Some(a), Some(b)) = (num(&pick(r)["estimate"]), num(&pick(r)["lo"]), num(&pick(r)["hi"])) {
            let c = colour(p);
            let _ = write!(
                s,
                "<line x1=\"{:.1}\" x2=\"{:.1}\" y1=\"{y:.1}\" y2=\"{y:.1}\" stroke=\"{c}\" stroke-width=\"3\"/><circle cx=\"{:.1}\" cy=\"{y:.1}\" r=\"4.5\" fill=\"{c}\"/>",
                x(a),
                x(b),
                x(e)
            );
        }
    }
    let _ = write!(
        s,
        "<text x=\"{left}\" y=\"{:.1}\" class=\"a\">{lo:.3}</text><text x=\"{:.1}\" y=\"{:.1}\" class=\"a\" text-anchor=\"end\">{hi:.3}</text></svg></figure>",
        hgt - 4.0,
        w - right,
        hgt - 4.0
    );
    s
}

/// Skill against executed distance, one dot per mission.
fn scatter(points: &[(String, f64, f64)], colour: &dyn Fn(&str) -> &'static str) -> String {
    if points.is_empty() {
        return String::new();
    }
    let (w, hgt, left, bottom) = (460.0, 260.0, 56.0, 34.0);
    let span = |f: &dyn Fn(&(String, f64, f64)) -> f64| {
        let (a, b) = points
            .iter()
            .map(f)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
        let pad = ((b - a) * 0.08).max(1e-3);
        (a - pad, b + pad)
    };
    let ((x0, x1), (y0, y1)) = (span(&|p| p.1), span(&|p| p.2));
    let x = |v: f64| left + (v - x0) / (x1 - x0) * (w - left - 12.0);
    let y = |v: f64| (hgt - bottom) - (v - y0) / (y1 - y0) * (hgt - bottom - 24.0);
    let mut s = format!(
        "<figure><svg viewBox=\"0 0 {w} {hgt}\" width=\"{w}\" height=\"{hgt}\" role=\"img\" aria-label=\"skill against executed distance\"><text x=\"{left}\" y=\"14\" class=\"t\">S_rec against executed distance, one dot per mission</text>"
    );
    let _ = write!(
        s,
        "<line x1=\"{left}\" x2=\"{left}\" y1=\"24\" y2=\"{0}\" class=\"ax\"/><line x1=\"{left}\" x2=\"{1}\" y1=\"{0}\" y2=\"{0}\" class=\"ax\"/>",
        hgt - bottom,
        w - 12.0
    );
    for (p, d, k) in points {
        let _ = write!(
            s,
            "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"4\" fill=\"{}\" fill-opacity=\"0.75\"><title>{} {d:.2} km, S_rec {k:.4}</title></circle>",
            x(*d),
            y(*k),
            colour(p),
            esc(p)
        );
    }
    let _ = write!(
        s,
        "<text x=\"{left}\" y=\"{:.1}\" class=\"a\">{x0:.1} km</text><text x=\"{:.1}\" y=\"{:.1}\" class=\"a\" text-anchor=\"end\">{x1:.1} km</text><text x=\"{:.1}\" y=\"{:.1}\" class=\"a\" text-anchor=\"end\">{y0:.3}</text><text x=\"{:.1}\" y=\"30\" class=\"a\" text-anchor=\"end\">{y1:.3}</text></svg></figure>",
        hgt - bottom + 16.0,
        w - 12.0,
        hgt - bottom + 16.0,
        left - 4.0,
        hgt - bottom,
        left - 4.0
    );
    s
}

/// Planners × families, each cell its probability of ranking first by mean skill.
fn heat_map(families: &[Value], planners: &[String]) -> Result<String> {
    let mut h = String::from(
        "<section><h2>Who ranks first, and how surely</h2><p>Each cell: the bootstrap probability that the planner has the best mean S_rec in that family (blank: not in it).</p><table class=\"heat\"><thead><tr><th>planner</th>",
    );
    for f in families {
        write!(h, "<th>{}</th>", esc(f["family"].as_str().unwrap_or("?")))?;
    }
    h.push_str("</tr></thead><tbody>");
    for p in planners {
        write!(h, "<tr><td>{}</td>", esc(p))?;
        for f in families {
            let cell = f["metrics"]
                .as_array()
                .and_then(|m| m.iter().find(|t| t["metric"] == "skill"))
                .and_then(|t| {
                    t["rows"]
                        .as_array()?
                        .iter()
                        .find(|r| r["planner"] == p.as_str())
                        .cloned()
                })
                .and_then(|r| num(&r["p_first"]));
            match cell {
                Some(v) => write!(
                    h,
                    "<td style=\"background:rgba(0,114,178,{:.3})\" class=\"{}\">{v:.2}</td>",
                    v,
                    if v > 0.55 { "on" } else { "" }
                )?,
                None => h.push_str("<td></td>"),
            }
        }
        h.push_str("</tr>");
    }
    h.push_str("</tbody></table></section>");
    Ok(h)
}

const STYLE: &str = "body{font:15px/1.45 system-ui,sans-serif;margin:24px auto;max-width:1000px;color:#1b1f24;padding:0 16px}\
h1{font-size:24px}h2{font-size:19px;margin-top:28px}.meta{color:#555}table{border-collapse:collapse;margin:8px 0}\
th,td{padding:4px 10px;border-bottom:1px solid #ddd;text-align:right}th:first-child,td:first-child{text-align:left}\
.key{display:inline-block;width:10px;height:10px;margin-right:6px;border-radius:2px}.figs{display:flex;flex-wrap:wrap;gap:12px}\
figure{margin:0}svg text{font:12px system-ui,sans-serif;fill:#333}svg .t{font-weight:600}svg .l{text-anchor:end}\
svg .zero{stroke:#888;stroke-dasharray:3 3}svg .ax{stroke:#888}.heat td{min-width:70px;text-align:center}.heat td:first-child{text-align:left}.heat td.on{color:#fff}";
