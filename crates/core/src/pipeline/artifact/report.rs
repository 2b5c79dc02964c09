//! The human-readable report of a run (`report.md` in the artifact bundle): what was flown
//! on which inputs, what happened, and the numbers that score it, in Markdown a student
//! can read and a reviewer can diff. Every number is formatted here, deterministically,
//! from the result alone, so the same run gives the same report natively and in wasm, and
//! a re-imported bundle can be checked by writing the report again.

use core::fmt::Write;

use super::{GliderMetrics, MissionResult};
use crate::foundation::provenance::Provenance;

/// A provenance record in one line.
fn describe(p: &Provenance) -> String {
    match p {
        Provenance::Generator { name, .. } => format!("generator `{name}`"),
        Provenance::Source {
            source,
            variable,
            sha256,
            conversions,
            ..
        } => {
            let hash = sha256.as_deref().unwrap_or("not hashed");
            let conv = if conversions.is_empty() {
                String::new()
            } else {
                format!("; {}", conversions.join("; "))
            };
            format!("file `{source}` (`{variable}`, {hash}){conv}")
        }
        Provenance::Derived { operation, from } => {
            let parts: Vec<String> = from.iter().map(describe).collect();
            format!("{operation} from [{}]", parts.join("; "))
        }
    }
}

/// A metric value as text: numbers to six significant decimals, absent as a dash.
fn value(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::Null => "—".into(),
        serde_json::Value::String(s) => s.clone(),
        serde_json::Value::Number(n) => match n.as_f64() {
            Some(x) if n.is_f64() => format!("{x:.6}"),
            _ => n.to_string(),
        },
        other => other.to_string(),
    }
}

/// One glider's plan-versus-track group in a sentence.
fn plan_versus_track(g: &GliderMetrics) -> String {
    let (t, o) = (&g.plan_track, &g.operational);
    let signed = |v: Option<f64>, plus: &str, minus: &str| match v {
        Some(x) => format!("{x:+.3} m/s ({})", if x >= 0.0 { plus } else { minus }),
        None => "—".into(),
    };
    let still = match (t.still_water_recovery_time_h, t.current_time_gain_h) {
        (Some(s), Some(gain)) => format!(
            "in still water the same plan is recovered at {s:.2} h, so the currents {} {:.2} h",
            if gain >= 0.0 { "gained" } else { "cost" },
            gain.abs()
        ),
        (Some(s), None) => format!("in still water the same plan is recovered at {s:.2} h; this run was not"),
        (None, _) => format!(
            "in still water the same plan is not recovered either (ends at {:.2} h)",
            t.still_water_duration_h
        ),
    };
    format!(
        "planned {:.3} km; flew {:.3} km over ground and {:.3} km through water; at most {:.3} km off the plan (mean {:.3} km); current along the route {}, across it {}; {still}",
        t.planned_distance_km,
        o.executed_distance_km,
        o.through_water_distance_km,
        t.max_cross_track_km,
        t.mean_cross_track_km,
        signed(t.mean_along_track_current_mps, "helping", "hindering"),
        signed(t.mean_cross_track_current_mps, "to the right", "to the left"),
    )
}

impl MissionResult {
    /// The Markdown report.
    pub fn report(&self) -> String {
        let mut out = String::new();
        let m = &self.mission;
        let _ = writeln!(out, "# glider-range mission report\n");
        let _ = writeln!(out, "- episode: `{}` ({})", self.episode.id, self.episode.digest);
        let _ = writeln!(
            out,
            "- planner: `{}` {} seed {}",
            self.planner.id, self.planner.version, self.planner.seed
        );
        let _ = writeln!(
            out,
            "- clock: start {}, horizon {:.1} h, integration step {} s",
            m.clock.start_utc,
            m.clock.horizon_s / 3600.0,
            m.clock.integration_dt_s
        );
        let _ = writeln!(out, "- fingerprint: `{}`\n", self.fingerprint);
        let _ = writeln!(out, "## Inputs\n");
        for s in &self.sources {
            let _ = writeln!(out, "- {}: {}", s.role, describe(&s.provenance));
        }
        let _ = writeln!(out, "\n## Fleet\n");
        let _ = writeln!(
            out,
            "| glider | separation (km) | no-current lower bound (h) | slack (h) |"
        );
        let _ = writeln!(out, "|---|---|---|---|");
        for p in &self.preflight {
            let _ = writeln!(
                out,
                "| {} | {:.3} | {:.3} | {:.3} |",
                p.glider_id, p.separation_km, p.lower_bound_h, p.slack_h
            );
        }
        let _ = writeln!(out, "\n## Runs\n");
        for r in &self.runs {
            let s = &r.summary;
            let status = serde_json::to_value(s.status).map_or_else(|_| "?".into(), |v| value(&v));
            let _ = writeln!(
                out,
                "- {}: {status} at {:.2} h; completed {}, recovered {}; {:.3} km over ground, {:.3} km through water; {} dives; {} hard and {} clearance violations; {} events",
                r.glider_id,
                s.end_time_s / 3600.0,
                s.completed,
                s.recovered,
                s.executed_distance_m / 1000.0,
                s.through_water_distance_m / 1000.0,
                s.dives,
                s.hard_violations,
                s.clearance_violations,
                r.events.len()
            );
        }
        let _ = writeln!(out, "\n## Plan versus track\n");
        for g in &self.per_glider {
            let _ = writeln!(out, "- {}: {}", g.glider_id, plan_versus_track(g));
        }
        let _ = writeln!(out, "\n## Metrics (fleet)\n");
        let _ = writeln!(out, "| metric | value |");
        let _ = writeln!(out, "|---|---|");
        if let Ok(serde_json::Value::Object(map)) = serde_json::to_value(&self.metrics) {
            let mut keys: Vec<&String> = map.keys().collect();
            keys.sort();
            for k in keys {
                let _ = writeln!(out, "| {k} | {} |", value(&map[k]));
            }
        }
        let _ = writeln!(out, "\n## Segments\n");
        let _ = writeln!(
            out,
            "| segment | cells | track (km) | observations | RMSE prior → posterior | skill |"
        );
        let _ = writeln!(out, "|---|---|---|---|---|---|");
        for s in &self.segments {
            let skill = s.skill.map_or_else(|| "—".into(), |x| format!("{x:.6}"));
            let _ = writeln!(
                out,
                "| {} | {} | {:.3} | {} | {:.6} → {:.6} | {skill} |",
                s.name, s.cells, s.track_km, s.accepted_observations, s.rmse_prior, s.rmse_post
            );
        }
        out
    }
}
