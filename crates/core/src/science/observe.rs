//! The observation operator: pseudo-observations generated on the sensor schedule from
//! the executed trajectory, valued from the hidden reference, with optional seeded noise
//! and QC flags (QARTOD convention: 1 pass, 4 fail).

use serde::{Deserialize, Serialize};

use crate::foundation::geo::GeoPoint;
use crate::foundation::rng::{Purpose, gaussian, stream_for};
use crate::science::environment::Environment;
use crate::vehicle::engine::{GliderRun, State};
use crate::vehicle::mission::ObservationSchedule;

/// Why an observation failed QC, or `Pass`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum QcReason {
    /// Accepted.
    Pass,
    /// The sensor does not sample this close to the surface.
    AboveSensorDepth,
    /// The reference has no value here (outside its support or missing data).
    OutOfDomain,
    /// The value lies outside the QC limits.
    OutOfRange,
}

impl QcReason {
    /// QARTOD flag: 1 pass, 4 fail.
    pub fn flag(self) -> u8 {
        if self == Self::Pass { 1 } else { 4 }
    }
}

/// One observation record (I/O: degrees).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Observation {
    /// Glider that took it.
    pub glider_id: String,
    /// Time (s since epoch).
    pub t_s: f64,
    /// Longitude (degrees).
    pub lon_deg: f64,
    /// Latitude (degrees).
    pub lat_deg: f64,
    /// Depth (m).
    pub depth_m: f64,
    /// Observed value (reference plus noise); `None` when it could not be taken.
    pub value: Option<f64>,
    /// QARTOD flag.
    pub qc_flag: u8,
    /// QC outcome.
    pub qc: QcReason,
}

impl Observation {
    /// Whether the observation passed QC.
    pub fn accepted(&self) -> bool {
        self.qc == QcReason::Pass
    }
}

/// Generates observations for every glider at each multiple of the sampling interval
/// while the glider is in the water ([`observe_glider`] for each, in fleet order).
pub fn observe(runs: &[GliderRun], schedule: &ObservationSchedule, env: &Environment) -> Vec<Observation> {
    runs.iter()
        .enumerate()
        .flat_map(|(k, run)| observe_glider(k, &run.glider_id, &run.track, schedule, env))
        .collect()
}

/// The observations of glider `k` of the fleet from its integration-step `track` (or the
/// part flown so far: a prefix of the track gives a prefix of the observations, which is
/// what a closed-loop planner is told at a surfacing). Noise is drawn in time order from
/// the glider's own seeded stream ([`stream_for`]), so one glider's values do not depend
/// on how far the others have flown.
pub fn observe_glider(
    k: usize,
    glider_id: &str,
    track: &[State],
    schedule: &ObservationSchedule,
    env: &Environment,
) -> Vec<Observation> {
    let mut rng = stream_for(schedule.noise_seed, Purpose::ObservationNoise, k);
    let mut out = Vec::new();
    let Some(dt) = track.get(1).map(|s| s.t_s - track[0].t_s) else {
        return out;
    };
    let stride = (schedule.interval_s / dt).round().max(1.0) as usize;
    for s in track.iter().step_by(stride).skip(1) {
        if !s.status.in_water() {
            continue;
        }
        let p = match GeoPoint::new(s.lon_deg, s.lat_deg).to_lonlat("observation") {
            Ok(p) => p,
            Err(_) => continue,
        };
        let (value, qc) = if s.depth_m < schedule.min_depth_m {
            (None, QcReason::AboveSensorDepth)
        } else {
            match env.reference().sample(p, s.depth_m, s.t_s) {
                Err(_) => (None, QcReason::OutOfDomain),
                Ok(v) => {
                    let v = if schedule.noise_std > 0.0 {
                        v + schedule.noise_std * gaussian(&mut rng)
                    } else {
                        v
                    };
                    let qc = if (env.qc.valid_min..=env.qc.valid_max).contains(&v) {
                        QcReason::Pass
                    } else {
                        QcReason::OutOfRange
                    };
                    (Some(v), qc)
                }
            }
        };
        out.push(Observation {
            glider_id: glider_id.to_owned(),
            t_s: s.t_s,
            lon_deg: s.lon_deg,
            lat_deg: s.lat_deg,
            depth_m: s.depth_m,
            value,
            qc_flag: qc.flag(),
            qc,
        });
    }
    out
}
