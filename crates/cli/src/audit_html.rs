//! audit.html: the field audit as one self-contained page (inline SVG, no script, opens
//! offline): per deployment a map of start fixes, real and predicted surfacings, and per
//! variant the error distribution of each hypothesis, with the summary tables.

use std::fmt::Write as _;

use glider_core::pipeline::field_audit::{FixSource, Hypothesis};
use glider_formats::deployment::Deployment;
use serde_json::Value;

use glider_core::pipeline::field_audit::report::{Audited, VARIANTS};

const COLOURS: [&str; 3] = ["#d62728", "#1f77b4", "#2ca02c"];

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

fn km(v: &Value) -> String {
    v.as_f64().map_or_else(|| "–".into(), |m| format!("{:.2}", m / 1000.0))
}

/// A map of one deployment: start fix (grey), real end fix (black), predicted end per
/// hypothesis (coloured), kinematic tier.
fn map(segs: &[&Audited]) -> String {
    let mut pts: Vec<(f64, f64)> = Vec::new();
    for a in segs {
        pts.push((a.segment.start.lat_deg, a.segment.start.lon_deg));
        pts.push((a.segment.end.lat_deg, a.segment.end.lon_deg));
        for h in Hypothesis::ALL {
            pts.extend(a.predicted(0, h));
        }
    }
    if pts.is_empty() {
        return String::new();
    }
    let (mut s, mut n, mut w, mut e) = (90.0f64, -90.0f64, 180.0f64, -180.0f64);
    for (lat, lon) in &pts {
        (s, n, w, e) = (s.min(*lat), n.max(*lat), w.min(*lon), e.max(*lon));
    }
    let coslat = ((s + n) / 2.0).to_radians().cos().max(0.05);
    let span = ((e - w) * coslat).max(n - s).max(1e-4) * 1.1;
    let (cx, cy) = ((w + e) / 2.0, (s + n) / 2.0);
    let size = 420.0;
    let x = |lon: f64| size / 2.0 + (lon - cx) * coslat / span * size;
    let y = |lat: f64| size / 2.0 - (lat - cy) / span * size;
    let mut svg = format!(
        "<svg width=\"{size}\" height=\"{size}\" viewBox=\"0 0 {size} {size}\" role=\"img\"><rect width=\"100%\" height=\"100%\" fill=\"#f7f9fb\"/>"
    );
    for a in segs {
        let (s0, s1) = (&a.segment.start, &a.segment.end);
        let _ = write!(
            svg,
            "<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"#999\" stroke-width=\"1\"/>",
            x(s0.lon_deg),
            y(s0.lat_deg),
            x(s1.lon_deg),
            y(s1.lat_deg)
        );
        let _ = write!(
            svg,
            "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"2\" fill=\"#999\"/>",
            x(s0.lon_deg),
            y(s0.lat_deg)
        );
        for (h, colour) in Hypothesis::ALL.iter().zip(COLOURS) {
            if let Some((lat, lon)) = a.predicted(0, *h) {
                let _ = write!(
                    svg,
                    "<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"{colour}\" stroke-width=\"0.7\" stroke-dasharray=\"2 2\"/><circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"2.5\" fill=\"{colour}\"><title>segment {} {}: {:.0} m</title></circle>",
                    x(s1.lon_deg),
                    y(s1.lat_deg),
                    x(lon),
                    y(lat),
                    x(lon),
                    y(lat),
                    a.segment.index,
                    h.name(),
                    a.error_m(0, *h).unwrap_or(f64::NAN)
                );
            }
        }
        let _ = write!(
            svg,
            "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"3\" fill=\"#000\"><title>segment {} real surfacing</title></circle>",
            x(s1.lon_deg),
            y(s1.lat_deg),
            a.segment.index
        );
    }
    let bar_km = nice(span * 111.32 / 4.0);
    let bar_px = bar_km / (span * 111.32) * size;
    let _ = write!(
        svg,
        "<line x1=\"10\" y1=\"{0}\" x2=\"{1:.1}\" y2=\"{0}\" stroke=\"#000\" stroke-width=\"2\"/><text x=\"10\" y=\"{2}\" font-size=\"11\">{bar_km} km</text></svg>",
        size - 12.0,
        10.0 + bar_px,
        size - 16.0
    );
    svg
}

/// 1, 2 or 5 times a power of ten at or below `v`.
fn nice(v: f64) -> f64 {
    let p = 10f64.powf(v.max(1e-6).log10().floor());
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|m| m * p)
        .find(|&c| c <= v)
        .unwrap_or(p)
}

/// Error strips per hypothesis of one variant (km, log-free linear axis).
fn strips(segs: &[&Audited], variant: usize) -> String {
    let max = segs
        .iter()
        .flat_map(|a| Hypothesis::ALL.map(|h| a.error_m(variant, h)))
        .flatten()
        .fold(0.0f64, f64::max)
        .max(1.0);
    let (w, row) = (420.0, 26.0);
    let mut svg = format!(
        "<svg width=\"{}\" height=\"{}\" role=\"img\">",
        w + 110.0,
        row * 3.0 + 24.0
    );
    for (k, (h, colour)) in Hypothesis::ALL.iter().zip(COLOURS).enumerate() {
        let yy = 12.0 + row * k as f64;
        let _ = write!(
            svg,
            "<text x=\"0\" y=\"{:.0}\" font-size=\"11\">{}</text>",
            yy + 4.0,
            h.name()
        );
        for a in segs {
            if let Some(e) = a.error_m(variant, *h) {
                let _ = write!(
                    svg,
                    "<circle cx=\"{:.1}\" cy=\"{yy:.0}\" r=\"3\" fill=\"{colour}\" fill-opacity=\"0.6\"><title>{} #{}: {:.0} m</title></circle>",
                    100.0 + e / max * w,
                    esc(&a.segment.deployment),
                    a.segment.index,
                    e
                );
            }
        }
    }
    let _ = write!(
        svg,
        "<text x=\"100\" y=\"{0:.0}\" font-size=\"10\">0</text><text x=\"{1:.0}\" y=\"{0:.0}\" font-size=\"10\" text-anchor=\"end\">{2:.1} km</text></svg>",
        row * 3.0 + 20.0,
        100.0 + w,
        max / 1000.0
    );
    svg
}

fn summary_table(summary: &Value) -> String {
    let mut t = String::from(
        "<table><tr><th>variant</th><th>hypothesis</th><th>n</th><th>median km [95% CI]</th><th>IQR km [95% CI]</th><th>growth m/h [95% CI]</th></tr>",
    );
    for variant in VARIANTS {
        let per = &summary[variant];
        for h in Hypothesis::ALL {
            let s = &per[h.name()]["spread"];
            if s.is_null() {
                continue;
            }
            let g = &per[h.name()]["growth"]["slope_m_per_h"];
            let _ = write!(
                t,
                "<tr><td>{variant}</td><td>{}</td><td>{}</td><td>{} [{}, {}]</td><td>{} [{}, {}]</td><td>{:.0} [{:.0}, {:.0}]</td></tr>",
                h.name(),
                s["n"],
                km(&s["median_m"]["estimate"]),
                km(&s["median_m"]["lo"]),
                km(&s["median_m"]["hi"]),
                km(&s["iqr_m"]["estimate"]),
                km(&s["iqr_m"]["lo"]),
                km(&s["iqr_m"]["hi"]),
                g["estimate"].as_f64().unwrap_or(f64::NAN),
                g["lo"].as_f64().unwrap_or(f64::NAN),
                g["hi"].as_f64().unwrap_or(f64::NAN)
            );
        }
        for (pair, p) in per["paired"].as_object().into_iter().flatten() {
            if p.is_null() {
                continue;
            }
            let c = &p["median_change_m"];
            let _ = write!(
                t,
                "<tr class=\"pair\"><td>{variant}</td><td colspan=\"2\">{pair}</td><td colspan=\"3\">improved {} · worsened {} of {} · median paired change {} km [{}, {}]</td></tr>",
                p["improved"],
                p["worsened"],
                p["n"],
                km(&c["estimate"]),
                km(&c["lo"]),
                km(&c["hi"])
            );
        }
    }
    for h in Hypothesis::ALL {
        let same = &summary["later-half"][h.name()];
        let (k, p) = (&same["kinematic_spread"], &same["fitted_vs_kinematic"]);
        if k.is_null() || p.is_null() {
            continue;
        }
        let _ = write!(
            t,
            "<tr class=\"pair\"><td>later half</td><td colspan=\"2\">{}: fitted vs reference</td><td colspan=\"3\">reference {} km on the same {} segments; the fit improved {} · worsened {} · median paired change {} km [{}, {}]</td></tr>",
            h.name(),
            km(&k["median_m"]["estimate"]),
            k["n"],
            p["improved"],
            p["worsened"],
            km(&p["median_change_m"]["estimate"]),
            km(&p["median_change_m"]["lo"]),
            km(&p["median_change_m"]["hi"])
        );
    }
    t + "</table>"
}

/// Fitted speeds as `no-current 0.236, persistence 0.258`.
fn fitted(v: &Value) -> String {
    let parts: Vec<String> = v
        .as_object()
        .into_iter()
        .flatten()
        .filter_map(|(h, u)| Some(format!("{h} {:.3}", u.as_f64()?)))
        .collect();
    if parts.is_empty() {
        "–".into()
    } else {
        parts.join(", ")
    }
}

/// What the reader noticed, as a list.
fn notes(notes: &[String]) -> String {
    if notes.is_empty() {
        return String::new();
    }
    let items: String = notes.iter().map(|n| format!("<li>{}</li>", esc(n))).collect();
    format!("<ul>{items}</ul>")
}

/// The whole page.
pub fn html(report: &Value, segments: &[Audited], deployments: &[Deployment]) -> String {
    let mut body = String::new();
    let _ = write!(
        body,
        "<h1>Field audit</h1><p>{} segments from {} deployments. Ground: {}. Legend: grey start fix, black real surfacing, predicted surfacing <span style=\"color:{}\">no current</span>, <span style=\"color:{}\">persistence</span>, <span style=\"color:{}\">file</span> (kinematic tier, reference vehicle). Method: docs/field-audit.md.</p>",
        segments.len(),
        deployments.len(),
        esc(report["ground"].as_str().unwrap_or("")),
        COLOURS[0],
        COLOURS[1],
        COLOURS[2]
    );
    let top: Vec<String> = report["notes"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|n| n.as_str().map(String::from))
        .collect();
    body.push_str(&notes(&top));
    body.push_str("<h2>All deployments</h2>");
    body.push_str(&summary_table(&report["overall"]));
    let all: Vec<&Audited> = segments.iter().collect();
    for (v, name) in ["kinematic", "steady-flight", "fitted-kinematic (later half)"]
        .iter()
        .enumerate()
    {
        let _ = write!(body, "<h3>Errors, {name}</h3>{}", strips(&all, v));
    }
    for (d, dj) in deployments
        .iter()
        .zip(report["deployments"].as_array().into_iter().flatten())
    {
        let segs: Vec<&Audited> = segments.iter().filter(|a| a.segment.deployment == d.name).collect();
        let _ = write!(
            body,
            "<h2>{}</h2><p>{} {}, {} segments, deepest {:.0} m; fit segments {}, scored {}; fitted speed (m/s) {}</p>{}<div class=\"row\">{}<div>{}</div></div>",
            esc(&d.name),
            d.fixes.len(),
            match d.fix_source {
                FixSource::Gps => "GPS fixes",
                FixSource::FilePositions => "file positions (not GPS fixes)",
            },
            segs.len(),
            d.max_depth_m,
            dj["fit_segments"],
            dj["score_segments"],
            esc(&fitted(&dj["fitted_speed_mps"])),
            notes(&d.notes),
            map(&segs),
            summary_table(&dj["summary"])
        );
    }
    if let Some(tracks) = report["fix_tracks"].as_array().filter(|t| !t.is_empty()) {
        body.push_str("<h2>Fix tracks (no heading: not replayed)</h2><pre>");
        body.push_str(&esc(&serde_json::to_string_pretty(tracks).unwrap_or_default()));
        body.push_str("</pre>");
    }
    format!(
        "<!doctype html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>Field audit</title><style>body{{font:14px system-ui,sans-serif;margin:2em;max-width:1200px}}table{{border-collapse:collapse;font-size:12px}}td,th{{border:1px solid #ccc;padding:2px 6px}}tr.pair td{{background:#f4f4f4}}.row{{display:flex;gap:1.5em;align-items:flex-start}}pre{{font-size:11px}}</style></head><body>{body}</body></html>\n"
    )
}
