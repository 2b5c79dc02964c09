//! Mission metrics in four separate groups — operational, plan versus track, dive,
//! science — per glider and for the fleet. Science metrics come only from the evaluator;
//! the others only from the plan, the executed trajectory (and the same plan flown in still
//! water) and the observation records.

use serde::{Deserialize, Serialize};

use crate::foundation::geo::{GeoPoint, local_offset_m};
use crate::planning::segments::Segmentation;
use crate::science::evaluate::{LatticeTruth, ScienceMetrics, skill};
use crate::science::observe::Observation;
use crate::vehicle::deviation::{Deviation, plan_track, planned_distance_m};
use crate::vehicle::engine::GliderRun;
use crate::vehicle::mission::MissionSpec;
use crate::vehicle::plan::{FleetPlan, PlanError};

/// Operational outcome.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OperationalMetrics {
    /// Ground-track length including surface drift (km).
    pub executed_distance_km: f64,
    /// Distance flown through the water (km).
    pub through_water_distance_km: f64,
    /// From deployment to the end of the run: recovery, violation or horizon (h).
    pub duration_h: f64,
    /// Every plan waypoint reached.
    pub completed: bool,
    /// Recovered before the horizon.
    pub recovered: bool,
    /// Recovery time (h); the latest glider's for a fleet.
    pub recovery_time_h: Option<f64>,
    /// Hard violations (grounding, land, no-go, out of domain).
    pub hard_violations: u32,
    /// Integration steps below the minimum altitude.
    pub clearance_violations: u32,
    /// Waypoints reached.
    pub waypoints_reached: usize,
    /// Smallest altitude above the seabed while submerged (m).
    pub min_altitude_m: Option<f64>,
    /// Time in water shallower than the shallow threshold (h).
    pub shallow_time_h: f64,
    /// Reported trajectory states per glider.
    pub states: usize,
}

/// Plan versus executed track ([`crate::vehicle::deviation`]): how far the current pushed
/// the glider off its plan, how much of it ran along or across the route, and the time it
/// gained or cost against the same plan flown through still water.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanTrackMetrics {
    /// Geodesic length of deployment → waypoints → recovery (km).
    pub planned_distance_km: f64,
    /// Largest distance of the executed track from the leg being flown (km).
    pub max_cross_track_km: f64,
    /// Time-mean of that distance (km).
    pub mean_cross_track_km: f64,
    /// Time-mean current along the route (m/s): positive helped, negative hindered.
    pub mean_along_track_current_mps: Option<f64>,
    /// Time-mean current across the route (m/s): positive pushed to the right of it.
    pub mean_cross_track_current_mps: Option<f64>,
    /// Duration of the same plan flown with no current (h).
    pub still_water_duration_h: f64,
    /// Its recovery time (h), if it was recovered.
    pub still_water_recovery_time_h: Option<f64>,
    /// Still-water recovery time minus this recovery time (h): positive when the currents
    /// shortened the mission; `None` unless both were recovered.
    pub current_time_gain_h: Option<f64>,
}

impl PlanTrackMetrics {
    fn new(
        planned_m: f64,
        d: &Deviation,
        still_end_s: f64,
        still_recovery_s: Option<f64>,
        recovery_s: Option<f64>,
    ) -> Self {
        Self {
            planned_distance_km: planned_m / 1000.0,
            max_cross_track_km: d.max_cross_track_m / 1000.0,
            mean_cross_track_km: d.mean_cross_track_m / 1000.0,
            mean_along_track_current_mps: d.mean_along_current_mps,
            mean_cross_track_current_mps: d.mean_cross_current_mps,
            still_water_duration_h: still_end_s / 3600.0,
            still_water_recovery_time_h: still_recovery_s.map(|t| t / 3600.0),
            current_time_gain_h: still_recovery_s.zip(recovery_s).map(|(s, r)| (s - r) / 3600.0),
        }
    }
}

/// Plan-versus-track metrics of every glider and of the fleet, from the executed `runs`
/// and the `still` runs of the same plan with no current. The fleet's planned distance is
/// the sum, its deviation the largest and the time-weighted means, its still-water times
/// the latest glider's (recovered only if every glider was).
pub fn plan_track_metrics(
    mission: &MissionSpec,
    plan: &FleetPlan,
    runs: &[GliderRun],
    still: &[GliderRun],
) -> Result<(PlanTrackMetrics, Vec<PlanTrackMetrics>), PlanError> {
    let mut parts = Vec::with_capacity(runs.len());
    let mut per = Vec::with_capacity(runs.len());
    let mut planned_m = 0.0;
    for ((glider, p), (run, calm)) in mission.fleet.iter().zip(&plan.plans).zip(runs.iter().zip(still)) {
        let planned = planned_distance_m(glider.deployment, glider.recovery, p)?;
        let d = Deviation::of(&plan_track(glider.deployment, glider.recovery, p, &run.track)?);
        per.push(PlanTrackMetrics::new(
            planned,
            &d,
            calm.summary.end_time_s,
            calm.summary.recovery_time_s,
            run.summary.recovery_time_s,
        ));
        planned_m += planned;
        parts.push(d);
    }
    let latest = |rs: &[GliderRun]| -> Option<f64> {
        rs.iter()
            .map(|r| r.summary.recovery_time_s)
            .try_fold(0.0_f64, |m, t| t.map(|t| m.max(t)))
    };
    let still_end_s = still.iter().map(|r| r.summary.end_time_s).fold(0.0, f64::max);
    let fleet = PlanTrackMetrics::new(
        planned_m,
        &Deviation::combine(&parts),
        still_end_s,
        latest(still),
        latest(runs),
    );
    Ok((fleet, per))
}

/// Dive-policy outcome.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DiveMetrics {
    /// Dives begun.
    pub dives: u32,
    /// Deepest accepted observation (m).
    pub max_sampled_depth_m: Option<f64>,
    /// Mean depth of accepted observations (m).
    pub mean_observation_depth_m: Option<f64>,
    /// Observations that passed QC.
    pub accepted_observations: usize,
    /// Observations scheduled while in the water.
    pub total_observations: usize,
    /// Hydraulic work of the buoyancy pumps (J), the flight tiers' energy proxy.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pump_work_j: Option<f64>,
}

/// Fleet metrics: the three groups side by side (flattened in JSON).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// Operational group.
    #[serde(flatten)]
    pub operational: OperationalMetrics,
    /// Plan-versus-track group.
    #[serde(flatten)]
    pub plan_track: PlanTrackMetrics,
    /// Dive group.
    #[serde(flatten)]
    pub dive: DiveMetrics,
    /// Science group.
    #[serde(flatten)]
    pub science: ScienceMetrics,
}

/// Operational and dive metrics of one glider.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GliderMetrics {
    /// Glider id.
    pub glider_id: String,
    /// Operational group.
    #[serde(flatten)]
    pub operational: OperationalMetrics,
    /// Plan-versus-track group.
    #[serde(flatten)]
    pub plan_track: PlanTrackMetrics,
    /// Dive group.
    #[serde(flatten)]
    pub dive: DiveMetrics,
}

fn operational(run: &GliderRun) -> OperationalMetrics {
    let s = &run.summary;
    OperationalMetrics {
        executed_distance_km: s.executed_distance_m / 1000.0,
        through_water_distance_km: s.through_water_distance_m / 1000.0,
        duration_h: s.end_time_s / 3600.0,
        completed: s.completed,
        recovered: s.recovered,
        recovery_time_h: s.recovery_time_s.map(|t| t / 3600.0),
        hard_violations: s.hard_violations,
        clearance_violations: s.clearance_violations,
        waypoints_reached: s.waypoints_reached,
        min_altitude_m: s.min_altitude_m,
        shallow_time_h: s.shallow_time_s / 3600.0,
        states: run.states.len(),
    }
}

fn dive<'a>(dives: u32, pump_work_j: Option<f64>, obs: impl Iterator<Item = &'a Observation>) -> DiveMetrics {
    let (mut total, mut accepted, mut depth_sum) = (0usize, 0usize, 0.0);
    let mut max_depth: Option<f64> = None;
    for o in obs {
        total += 1;
        if o.accepted() {
            accepted += 1;
            depth_sum += o.depth_m;
            max_depth = Some(max_depth.map_or(o.depth_m, |m| m.max(o.depth_m)));
        }
    }
    DiveMetrics {
        dives,
        max_sampled_depth_m: max_depth,
        mean_observation_depth_m: (accepted > 0).then(|| depth_sum / accepted as f64),
        accepted_observations: accepted,
        total_observations: total,
        pump_work_j,
    }
}

/// Per-glider metrics, with each glider's plan-versus-track group.
pub fn glider_metrics(
    runs: &[GliderRun],
    observations: &[Observation],
    plan_track: Vec<PlanTrackMetrics>,
) -> Vec<GliderMetrics> {
    runs.iter()
        .zip(plan_track)
        .map(|(r, plan_track)| GliderMetrics {
            glider_id: r.glider_id.clone(),
            operational: operational(r),
            plan_track,
            dive: dive(
                r.summary.dives,
                r.summary.pump_work_j,
                observations.iter().filter(|o| o.glider_id == r.glider_id),
            ),
        })
        .collect()
}

/// Fleet metrics: distances, counts and violations summed; duration and recovery time
/// the latest glider's; completed and recovered only if every glider was.
pub fn fleet_metrics(
    runs: &[GliderRun],
    observations: &[Observation],
    plan_track: PlanTrackMetrics,
    science: ScienceMetrics,
) -> Metrics {
    let per: Vec<OperationalMetrics> = runs.iter().map(operational).collect();
    let all_recovered = per.iter().all(|m| m.recovered);
    let max_of = |f: fn(&OperationalMetrics) -> f64| per.iter().map(f).fold(0.0, f64::max);
    let min_alt = per.iter().filter_map(|m| m.min_altitude_m).reduce(f64::min);
    Metrics {
        operational: OperationalMetrics {
            executed_distance_km: per.iter().map(|m| m.executed_distance_km).sum(),
            through_water_distance_km: per.iter().map(|m| m.through_water_distance_km).sum(),
            duration_h: max_of(|m| m.duration_h),
            completed: per.iter().all(|m| m.completed),
            recovered: all_recovered,
            recovery_time_h: all_recovered.then(|| max_of(|m| m.recovery_time_h.unwrap_or(0.0))),
            hard_violations: per.iter().map(|m| m.hard_violations).sum(),
            clearance_violations: per.iter().map(|m| m.clearance_violations).sum(),
            waypoints_reached: per.iter().map(|m| m.waypoints_reached).sum(),
            min_altitude_m: min_alt,
            shallow_time_h: per.iter().map(|m| m.shallow_time_h).sum(),
            states: per.first().map_or(0, |m| m.states),
        },
        plan_track,
        dive: dive(
            runs.iter().map(|r| r.summary.dives).sum(),
            runs.iter().filter_map(|r| r.summary.pump_work_j).reduce(|a, b| a + b),
            observations.iter(),
        ),
        science,
    }
}

/// Scores within one segment of the segmentation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SegmentMetrics {
    /// Segment name.
    pub name: String,
    /// Mission-grid cells in the segment.
    pub cells: usize,
    /// Executed ground track inside the segment, all gliders (km).
    pub track_km: f64,
    /// Accepted observations inside the segment.
    pub accepted_observations: usize,
    /// Lattice points inside the segment.
    pub lattice_points: usize,
    /// RMSE of the prior there.
    pub rmse_prior: f64,
    /// RMSE of the posterior there.
    pub rmse_post: f64,
    /// S_rec there; `None` without lattice points or with an exact prior.
    pub skill: Option<f64>,
}

/// Per-segment operational and science scores.
pub fn segment_metrics(
    seg: &Segmentation,
    lattice: &LatticeTruth,
    posterior: &[f64],
    runs: &[GliderRun],
    observations: &[Observation],
) -> Vec<SegmentMetrics> {
    let cell_of = |lon_deg: f64, lat_deg: f64| {
        GeoPoint::new(lon_deg, lat_deg)
            .to_lonlat("p")
            .ok()
            .and_then(|p| seg.cell_of(p))
    };
    seg.segments
        .iter()
        .map(|s| {
            let inside = |cell: Option<usize>| cell.is_some_and(|c| s.mask[c]);
            let track_m: f64 = runs
                .iter()
                .flat_map(|r| r.track.windows(2))
                .filter(|w| inside(cell_of(w[0].lon_deg, w[0].lat_deg)))
                .map(|w| {
                    let a = GeoPoint::new(w[0].lon_deg, w[0].lat_deg).to_lonlat("a");
                    let b = GeoPoint::new(w[1].lon_deg, w[1].lat_deg).to_lonlat("b");
                    match (a, b) {
                        (Ok(a), Ok(b)) => {
                            let (dx, dy) = local_offset_m(a, b);
                            (dx * dx + dy * dy).sqrt()
                        }
                        _ => 0.0,
                    }
                })
                .sum();
            let accepted = observations
                .iter()
                .filter(|o| o.accepted() && inside(cell_of(o.lon_deg, o.lat_deg)))
                .count();
            let (rmse_prior, rmse_post, points) =
                lattice.rmse_where(posterior, |k| inside(seg.cell_of(lattice.position(k))));
            SegmentMetrics {
                name: s.name.clone(),
                cells: s.mask.iter().filter(|&&m| m).count(),
                track_km: track_m / 1000.0,
                accepted_observations: accepted,
                lattice_points: points,
                rmse_prior,
                rmse_post,
                skill: if points == 0 {
                    None
                } else {
                    skill(rmse_prior, rmse_post)
                },
            }
        })
        .collect()
}
