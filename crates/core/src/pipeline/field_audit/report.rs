//! The audit of whole deployments: every segment replayed in every variant and
//! hypothesis ([`audit_segments`], with the held-out speed fit), the summaries
//! ([`summarise`]), audit.csv ([`csv`]), and the surfacing-fix tracks that cannot be
//! replayed (no heading): their speed over ground and how well one leg's displacement
//! predicts the next leg's ([`fix_track`]). The CLI and the page both call these, so
//! both report the same numbers.

use serde::Serialize;
use serde_json::{Value, json};

use super::fit::{fit_count, fit_speed};
use super::summary::{Growth, Paired, Spread, growth, paired, spread};
use super::{
    AuditError, Fix, FixSource, Forcing, Ground, Hypothesis, Replayed, Segment, Steering, Vehicle, distance_m, replay,
};
use crate::foundation::geo::LocalFrame;
use crate::pipeline::stats::{Bootstrap, quantile};
use crate::vehicle::engine::VehicleStatus;
use crate::vehicle::flight::vehicle::FlightTier;
use crate::vehicle::mission::format_utc;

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
    /// The segment.
    #[serde(flatten)]
    pub segment: Segment,
    /// `fit` (earlier half: fits the speed) or `score` (later half).
    pub role: &'static str,
    /// Duration (s).
    pub duration_s: f64,
    /// `[variant][hypothesis]`, in `VARIANTS` and `Hypothesis::ALL` order; in audit.json
    /// `replays: {variant: {hypothesis: outcome or null}}`.
    #[serde(rename = "replays", serialize_with = "replays_json")]
    pub outcomes: [[Option<Outcome>; 3]; 3],
}

/// `outcomes` as audit.json's `replays` object.
fn replays_json<S: serde::Serializer>(outcomes: &[[Option<Outcome>; 3]; 3], s: S) -> Result<S::Ok, S::Error> {
    let replays: serde_json::Map<String, Value> = VARIANTS
        .iter()
        .enumerate()
        .map(|(v, name)| {
            let per: serde_json::Map<String, Value> = Hypothesis::ALL
                .iter()
                .map(|h| (h.name().to_string(), json!(outcomes[v][*h as usize])))
                .collect();
            ((*name).to_string(), Value::Object(per))
        })
        .collect();
    replays.serialize(s)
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
    let whole = libm::floor(t_unix_s);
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

/// Replays one deployment's segments (time order) in every variant and hypothesis;
/// `file` gives the file hypothesis's forcing where a file covers a segment. Returns the
/// audited segments and the fitted speeds per hypothesis.
pub fn audit_segments<'a>(
    segments: &[Segment],
    ground: &Ground,
    file: &dyn Fn(&Segment) -> Option<Forcing<'a>>,
) -> Result<(Vec<Audited>, Value), AuditError> {
    let forcing = |s: &Segment, h: Hypothesis| -> Option<Forcing<'_>> {
        match h {
            Hypothesis::NoCurrent => Some(Forcing::None),
            Hypothesis::Persistence => s.persistence_mps.map(Forcing::Uniform),
            Hypothesis::File => file(s),
        }
    };
    let n_fit = fit_count(segments.len());
    let fit: Vec<&Segment> = segments[..n_fit].iter().collect();
    let mut fitted = [None; 3];
    for h in Hypothesis::ALL {
        fitted[h as usize] = fit_speed(&fit, ground, |s| forcing(s, h))?;
    }
    let mut out = Vec::new();
    for (k, s) in segments.iter().enumerate() {
        let role = if k < n_fit { "fit" } else { "score" };
        let mut outcomes = [[None; 3]; 3];
        for h in Hypothesis::ALL {
            let Some(f) = forcing(s, h) else { continue };
            let vehicles = [
                Some(Vehicle {
                    tier: FlightTier::Kinematic,
                    speed_mps: None,
                }),
                Some(Vehicle {
                    tier: FlightTier::SteadyFlight,
                    speed_mps: None,
                }),
                fitted[h as usize].filter(|_| role == "score").map(|u| Vehicle {
                    tier: FlightTier::Kinematic,
                    speed_mps: Some(u),
                }),
            ];
            for (v, vehicle) in vehicles.into_iter().enumerate() {
                let Some(vehicle) = vehicle else { continue };
                let r = replay(s, ground, f, vehicle)?;
                // A field that stops covering the glider mid-dive does not apply to it.
                if !(h == Hypothesis::File && r.status == VehicleStatus::OutOfDomain) {
                    outcomes[v][h as usize] = Some(Outcome::from(r));
                }
            }
        }
        out.push(Audited {
            segment: s.clone(),
            role,
            duration_s: s.duration_s(),
            outcomes,
        });
    }
    let fitted: serde_json::Map<String, Value> = Hypothesis::ALL
        .iter()
        .map(|h| (h.name().to_string(), json!(fitted[*h as usize])))
        .collect();
    Ok((out, Value::Object(fitted)))
}

/// The spread and growth of each variant and hypothesis, the paired comparisons, and under
/// `later-half` the reference vehicle on the fitted variant's own segments with the fit's
/// paired gain over it.
pub fn summarise(segs: &[&Audited], boot: &Bootstrap) -> Value {
    let mut variants = serde_json::Map::new();
    for (v, name) in VARIANTS.iter().enumerate() {
        let mut per = serde_json::Map::new();
        for h in Hypothesis::ALL {
            let errors: Vec<f64> = segs.iter().filter_map(|s| s.error_m(v, h)).collect();
            let samples: Vec<(f64, f64)> = segs
                .iter()
                .filter_map(|s| Some((s.duration_s, s.error_m(v, h)?)))
                .collect();
            let spread: Option<Spread> = spread(&errors, boot);
            let growth: Option<Growth> = growth(&samples, boot);
            per.insert(h.name().into(), json!({"spread": spread, "growth": growth}));
        }
        let mut pairs = serde_json::Map::new();
        for (h, base) in PAIRS {
            let a: Vec<Option<f64>> = segs.iter().map(|s| s.error_m(v, h)).collect();
            let b: Vec<Option<f64>> = segs.iter().map(|s| s.error_m(v, base)).collect();
            let p: Option<Paired> = paired(&a, &b, boot);
            pairs.insert(format!("{}-vs-{}", h.name(), base.name()), json!(p));
        }
        per.insert("paired".into(), Value::Object(pairs));
        variants.insert((*name).into(), Value::Object(per));
    }
    // The fitted variant scores the later half only: the reference vehicle on those same
    // segments, and the fit's paired gain over it, so the two are compared like for like.
    let later: Vec<&Audited> = segs.iter().copied().filter(|s| s.role == "score").collect();
    let mut same = serde_json::Map::new();
    for h in Hypothesis::ALL {
        let reference: Vec<Option<f64>> = later.iter().map(|s| s.error_m(0, h)).collect();
        let fitted: Vec<Option<f64>> = later.iter().map(|s| s.error_m(2, h)).collect();
        let both: Vec<f64> = reference.iter().zip(&fitted).filter_map(|(r, f)| f.and(*r)).collect();
        same.insert(
            h.name().into(),
            json!({
                "kinematic_spread": spread(&both, boot),
                "fitted_vs_kinematic": paired(&fitted, &reference, boot),
            }),
        );
    }
    variants.insert("later-half".into(), Value::Object(same));
    Value::Object(variants)
}

/// The ground note of an audit flown in open water.
pub const OPEN_WATER: &str =
    "open water: a flat floor 100 m below each deployment's deepest sample, no land or masks (no relief given)";

/// One deployment's audited segments.
#[derive(Debug, Clone)]
pub struct DeploymentAudit {
    /// Its name.
    pub name: String,
    /// Flight files read.
    pub files: usize,
    /// GPS fixes.
    pub fixes: usize,
    /// Deepest sample (m).
    pub max_depth_m: f64,
    /// Its segments, audited.
    pub segments: Vec<Audited>,
    /// The fitted speeds per hypothesis ([`audit_segments`]).
    pub fitted_speed_mps: Value,
    /// Where its segment endpoints come from.
    pub fix_source: FixSource,
    /// What the reader noticed and assumed (units, missing variables).
    pub notes: Vec<String>,
}

/// audit.json: the rules (the reader's, in `rules`), per deployment and overall the
/// summaries, every segment, the fix tracks.
pub fn assemble(
    deployments: &[DeploymentAudit],
    tracks: &[FixTrack],
    ground: &str,
    currents_file: Option<&str>,
    rules: Value,
    boot: &Bootstrap,
) -> Value {
    let roles = |d: &DeploymentAudit, role: &str| -> Vec<usize> {
        d.segments
            .iter()
            .filter(|s| s.role == role)
            .map(|s| s.segment.index)
            .collect()
    };
    let per: Vec<Value> = deployments
        .iter()
        .map(|d| {
            json!({
                "name": d.name,
                "files": d.files,
                "fixes": d.fixes,
                "fix_source": d.fix_source,
                "notes": d.notes,
                "segments": d.segments.len(),
                "max_depth_m": d.max_depth_m,
                "fitted_speed_mps": d.fitted_speed_mps,
                "fit_segments": roles(d, "fit"),
                "score_segments": roles(d, "score"),
                "summary": summarise(&d.segments.iter().collect::<Vec<_>>(), boot),
            })
        })
        .collect();
    let all: Vec<&Audited> = deployments.iter().flat_map(|d| &d.segments).collect();
    json!({
        "format": "glider-range-audit/1",
        "ground": ground,
        "currents_file": currents_file,
        "variants": VARIANTS,
        "hypotheses": Hypothesis::ALL.map(Hypothesis::name),
        "rules": rules,
        "deployments": per,
        "overall": summarise(&all, boot),
        "segments": all,
        "fix_tracks": tracks,
    })
}
