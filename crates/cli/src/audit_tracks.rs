//! The audit's records and tables: an audited segment ([`Audited`]), audit.csv (one row per segment), the summary printed on standard
//! output, and the surfacing-fix tracks that cannot be replayed (no heading): their speed
//! over ground and how well one leg's displacement predicts the next leg's.

use glider_core::foundation::geo::LocalFrame;
use glider_core::pipeline::field_audit::summary::{Paired, Spread, paired, spread};
use glider_core::pipeline::field_audit::{Fix, Hypothesis, Replayed, Segment, Steering, distance_m};
use glider_core::pipeline::stats::{Bootstrap, quantile};
use glider_core::vehicle::engine::VehicleStatus;
use glider_core::vehicle::mission::format_utc;
use serde::Serialize;
use serde_json::Value;

/// The replay variants: the range's reference vehicle at two tiers, and the kinematic
/// speed fitted on the earlier half (scored on the later half only).
pub const VARIANTS: [&str; 3] = ["kinematic", "steady-flight", "fitted-kinematic"];

/// Paired comparisons reported: (hypothesis, baseline).
pub const PAIRS: [(Hypothesis, Hypothesis); 3] = [
    (Hypothesis::Persistence, Hypothesis::NoCurrent),
    (Hypothesis::File, Hypothesis::NoCurrent),
    (Hypothesis::File, Hypothesis::Persistence),
];

/// One replay as reported (`None` where the hypothesis does not apply).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Outcome {
    predicted_lat_deg: f64,
    predicted_lon_deg: f64,
    error_m: f64,
    status: VehicleStatus,
}

impl From<Replayed> for Outcome {
    fn from(r: Replayed) -> Self {
        Self {
            predicted_lat_deg: r.predicted.lat_deg,
            predicted_lon_deg: r.predicted.lon_deg,
            error_m: r.error_m,
            status: r.status,
        }
    }
}

/// One audited segment: the segment, its role and per variant and hypothesis its replay.
#[derive(Debug, Clone, Serialize)]
pub struct Audited {
    #[serde(flatten)]
    pub segment: Segment,
    pub role: &'static str,
    pub duration_s: f64,
    /// `[variant][hypothesis]`, in `VARIANTS` and `Hypothesis::ALL` order.
    #[serde(skip)]
    pub outcomes: [[Option<Outcome>; 3]; 3],
    pub replays: Value,
}

impl Audited {
    /// The error of a variant under a hypothesis.
    pub fn error_m(&self, variant: usize, h: Hypothesis) -> Option<f64> {
        self.outcomes[variant][h as usize].map(|o| o.error_m)
    }

    /// The predicted endpoint (lat, lon) of a variant under a hypothesis.
    pub fn predicted(&self, variant: usize, h: Hypothesis) -> Option<(f64, f64)> {
        self.outcomes[variant][h as usize].map(|o| (o.predicted_lat_deg, o.predicted_lon_deg))
    }
}

/// Legs between fixes this far apart (h) count as dives of a fix track.
pub const LEG_HOURS: (f64, f64) = (1.0, 6.0);
/// A leg predicts the next only if it ended at most this long before (h).
const PREDICTOR_MAX_AGE_H: f64 = 12.0;

/// Quartiles of a sample.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Quartiles {
    q25: f64,
    median: f64,
    q75: f64,
}

fn quartiles(v: &[f64]) -> Option<Quartiles> {
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    (!v.is_empty()).then(|| Quartiles {
        q25: quantile(&v, 0.25),
        median: quantile(&v, 0.5),
        q75: quantile(&v, 0.75),
    })
}

/// What a fix track can say without a heading.
#[derive(Debug, Clone, Serialize)]
pub struct FixTrack {
    name: String,
    fixes: usize,
    legs: usize,
    speed_over_ground_mps: Option<Quartiles>,
    /// Legs with a previous leg to predict them.
    predicted_legs: usize,
    /// Error of "the previous leg's ground velocity, kept" (m).
    previous_velocity_error: Option<Spread>,
    /// Error of "the glider stays where it surfaced" (m), the baseline.
    stay_put_error: Option<Spread>,
    /// Previous velocity against staying put.
    previous_velocity_vs_stay_put: Option<Paired>,
}

/// The fix-track summary of `fixes` (sorted by time).
pub fn fix_track(name: &str, fixes: &[Fix], boot: &Bootstrap) -> FixTrack {
    let legs: Vec<(Fix, Fix)> = fixes
        .windows(2)
        .map(|w| (w[0], w[1]))
        .filter(|(a, b)| {
            let h = (b.t_unix_s - a.t_unix_s) / 3600.0;
            h >= LEG_HOURS.0 && h <= LEG_HOURS.1
        })
        .collect();
    let speeds: Vec<f64> = legs
        .iter()
        .filter_map(|(a, b)| Some(distance_m(a.point(), b.point()).ok()? / (b.t_unix_s - a.t_unix_s)))
        .collect();
    let (mut kept, mut still) = (Vec::new(), Vec::new());
    for k in 1..legs.len() {
        let (prev, (a, b)) = (legs[k - 1], legs[k]);
        if a.t_unix_s - prev.1.t_unix_s > PREDICTOR_MAX_AGE_H * 3600.0 {
            continue;
        }
        let Ok(p0) = prev.0.point().to_lonlat("fix") else {
            continue;
        };
        let frame = LocalFrame::new(p0);
        let Ok(p1) = prev.1.point().to_lonlat("fix") else {
            continue;
        };
        let (dx, dy) = frame.to_local(p1);
        let dt_prev = prev.1.t_unix_s - prev.0.t_unix_s;
        let dt = b.t_unix_s - a.t_unix_s;
        let Ok(start) = a.point().to_lonlat("fix") else {
            continue;
        };
        let here = LocalFrame::new(start);
        let guess = here.from_local(dx / dt_prev * dt, dy / dt_prev * dt).to_geo();
        if let (Ok(e), Ok(s)) = (distance_m(guess, b.point()), distance_m(a.point(), b.point())) {
            kept.push(e);
            still.push(s);
        }
    }
    let wrap = |v: &[f64]| v.iter().map(|&x| Some(x)).collect::<Vec<_>>();
    FixTrack {
        name: name.to_string(),
        fixes: fixes.len(),
        legs: legs.len(),
        speed_over_ground_mps: quartiles(&speeds),
        predicted_legs: kept.len(),
        previous_velocity_error: spread(&kept, boot),
        stay_put_error: spread(&still, boot),
        previous_velocity_vs_stay_put: paired(&wrap(&kept), &wrap(&still), boot),
    }
}

fn utc(t_unix_s: f64) -> String {
    let whole = t_unix_s.floor();
    format_utc(whole as i64, t_unix_s - whole)
}

fn cell(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.3}")).unwrap_or_default()
}

/// audit.csv: one row per segment, errors per hypothesis for each variant (empty where a
/// hypothesis does not apply).
pub fn csv(segments: &[Audited]) -> String {
    let mut head = String::from(
        "deployment,segment,role,start_utc,end_utc,start_lat_deg,start_lon_deg,end_lat_deg,end_lon_deg,duration_s,max_depth_m,steering,persistence_u_mps,persistence_v_mps",
    );
    for prefix in ["", "steady_", "fitted_"] {
        for h in Hypothesis::ALL {
            head.push_str(&format!(",{prefix}error_m_{}", h.name()));
        }
    }
    let mut out = head + "\n";
    for a in segments {
        let s = &a.segment;
        let p = s.persistence_mps;
        let steering = match &s.steering {
            Steering::Waypoints { points } if points.len() > 1 => {
                format!("{} ({} waypoints)", s.steering.source().name(), points.len())
            }
            _ => s.steering.source().name().to_string(),
        };
        out.push_str(&format!(
            "{},{},{},{},{},{:.6},{:.6},{:.6},{:.6},{:.1},{:.1},{},{},{}",
            s.deployment,
            s.index,
            a.role,
            utc(s.start.t_unix_s),
            utc(s.end.t_unix_s),
            s.start.lat_deg,
            s.start.lon_deg,
            s.end.lat_deg,
            s.end.lon_deg,
            a.duration_s,
            s.max_depth_m,
            steering,
            cell(p.map(|c| c[0])),
            cell(p.map(|c| c[1])),
        ));
        for v in 0..3 {
            for h in Hypothesis::ALL {
                out.push(',');
                out.push_str(&a.error_m(v, h).map(|e| format!("{e:.1}")).unwrap_or_default());
            }
        }
        out.push('\n');
    }
    out
}

fn km(v: &Value) -> String {
    v.as_f64().map_or_else(|| "-".into(), |m| format!("{:.2}", m / 1000.0))
}

/// The summary printed on standard output: per deployment and overall, the median error
/// (km) per hypothesis of the kinematic replay and persistence's improved/worsened count.
pub fn table(report: &Value) -> Vec<String> {
    let mut lines = vec![format!(
        "{:<24} {:>4} {:>8} {:>8} {:>8}  {}",
        "deployment", "segs", "still", "persist", "file", "persistence vs still (improved/worsened)"
    )];
    let row = |name: &str, n: String, s: &Value| {
        let k = &s["kinematic"];
        let med = |h: &str| km(&k[h]["spread"]["median_m"]["estimate"]);
        let p = &k["paired"]["persistence-vs-no-current"];
        let pw = if p.is_null() {
            "-".to_string()
        } else {
            format!("{}/{}", p["improved"], p["worsened"])
        };
        format!(
            "{name:<24} {n:>4} {:>8} {:>8} {:>8}  {pw}",
            med("no-current"),
            med("persistence"),
            med("file")
        )
    };
    for d in report["deployments"].as_array().into_iter().flatten() {
        lines.push(row(
            d["name"].as_str().unwrap_or(""),
            d["segments"].to_string(),
            &d["summary"],
        ));
    }
    let n = report["segments"].as_array().map_or(0, Vec::len);
    lines.push(row("overall", n.to_string(), &report["overall"]));
    lines.push("median endpoint error (km), kinematic tier, reference vehicle; audit.json has the rest".into());
    for t in report["fix_tracks"].as_array().into_iter().flatten() {
        let p = &t["previous_velocity_vs_stay_put"];
        lines.push(format!(
            "fix track {}: {} fixes, {} legs, speed over ground median {:.3} m/s; previous leg's velocity {} km vs staying put {} km (median), better on {} of {}",
            t["name"].as_str().unwrap_or(""),
            t["fixes"],
            t["legs"],
            t["speed_over_ground_mps"]["median"].as_f64().unwrap_or(f64::NAN),
            km(&t["previous_velocity_error"]["median_m"]["estimate"]),
            km(&t["stay_put_error"]["median_m"]["estimate"]),
            p["improved"],
            p["n"]
        ));
    }
    lines
}
