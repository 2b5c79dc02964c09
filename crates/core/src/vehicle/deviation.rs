//! Plan versus executed track: how far the current pushed a glider off its plan, and how
//! much of the current ran along the route (helping or hindering) or across it.
//!
//! The planned route of a glider is the polyline deployment → waypoint 1 → … → waypoint n
//! → recovery. An executed state whose active waypoint is `k` ([`State::waypoint`]) is on
//! **leg `k`**, from route point `k` to route point `k + 1` (leg `n` is the homing leg to
//! the recovery point), which is the leg a pilot's cross-track error refers to.
//!
//! Legs are straight in longitude and latitude, as the map draws a route and as
//! [`FleetPlan::validate`](crate::vehicle::plan::FleetPlan::validate) checks it for land.
//! A state is measured in the local east/north metric at its own latitude
//! ([`metres_per_rad`]): `cross_track_m` is its perpendicular distance from the leg's
//! line, **positive to the right** (starboard) of the leg's direction, as in a pilot's
//! cross-track error, and `along_track_m` the distance made good along the leg from its
//! start. The perpendicular is short and measured where the glider is, so the offset is
//! accurate to about 1e-4 of itself for offsets of kilometres; the along-track distance
//! uses one scale for the whole leg and is good to about 1e-3 over 50 km. (A geodesic per
//! state would cost as much as the engine run itself.) Current components use the same
//! axes: `along_current_mps` is positive when the current runs with the leg (helping),
//! `cross_current_mps` when it pushes to the right.

use serde::{Deserialize, Serialize};

use crate::foundation::geo::{GeoPoint, LonLat, inverse, metres_per_rad, rad_from_deg, wrap_pi};
use crate::vehicle::engine::State;
use crate::vehicle::plan::{Plan, PlanError};

/// Shorter legs (m) have no direction of their own: they take their neighbour's line
/// ([`plan_track`]); where no leg has one, the offset is the distance from the start and
/// the current components are undefined.
const MIN_LEG_M: f64 = 1.0;

/// One executed state measured against its leg of the plan.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlanTrackSample {
    /// Time since the mission epoch (s).
    pub t_s: f64,
    /// The leg being flown (0 from the deployment; the waypoint count for the homing leg).
    pub leg: usize,
    /// Distance made good along the leg from its start (m); negative behind the start.
    pub along_track_m: f64,
    /// Perpendicular offset from the leg (m), positive to the right of its direction.
    pub cross_track_m: f64,
    /// Current component along the leg (m/s), positive helping; `None` where the state has
    /// no current or the leg no direction.
    pub along_current_mps: Option<f64>,
    /// Current component across the leg (m/s), positive pushing right.
    pub cross_current_mps: Option<f64>,
}

/// One leg, straight in longitude and latitude.
#[derive(Debug, Clone, Copy)]
struct Leg {
    start: LonLat,
    /// End minus start (radians of longitude, wrapped, and of latitude).
    d_lon_rad: f64,
    d_lat_rad: f64,
    /// Whether the leg is at least [`MIN_LEG_M`] long (otherwise it has no direction).
    directed: bool,
}

impl Leg {
    fn new(start: LonLat, end: LonLat) -> Self {
        let d_lon_rad = wrap_pi(end.lon_rad - start.lon_rad);
        let d_lat_rad = end.lat_rad - start.lat_rad;
        let (e, n) = metres_per_rad(0.5 * (start.lat_rad + end.lat_rad));
        Self {
            start,
            d_lon_rad,
            d_lat_rad,
            directed: libm::hypot(d_lon_rad * e, d_lat_rad * n) >= MIN_LEG_M,
        }
    }

    fn measure(&self, leg: usize, s: &State) -> PlanTrackSample {
        let p = LonLat::new(rad_from_deg(s.lon_deg), rad_from_deg(s.lat_deg));
        let (e, n) = metres_per_rad(p.lat_rad);
        let (px, py) = (
            wrap_pi(p.lon_rad - self.start.lon_rad) * e,
            (p.lat_rad - self.start.lat_rad) * n,
        );
        let (lx, ly) = (self.d_lon_rad * e, self.d_lat_rad * n);
        let len = libm::hypot(lx, ly);
        let current = s.current_u_mps.zip(s.current_v_mps);
        let (along_track_m, cross_track_m, along, cross) = if self.directed && len > 0.0 {
            let (ex, ey) = (lx / len, ly / len);
            (
                px * ex + py * ey,
                px * ey - py * ex,
                current.map(|(u, v)| u * ex + v * ey),
                current.map(|(u, v)| u * ey - v * ex),
            )
        } else {
            (0.0, libm::hypot(px, py), None, None)
        };
        PlanTrackSample {
            t_s: s.t_s,
            leg,
            along_track_m,
            cross_track_m,
            along_current_mps: along,
            cross_current_mps: cross,
        }
    }
}

/// The route points of `plan` for a glider deployed at `deployment` and recovered at
/// `recovery`, checked.
fn route(deployment: GeoPoint, recovery: GeoPoint, plan: &Plan) -> Result<Vec<LonLat>, PlanError> {
    let bad = |index: usize, e: crate::foundation::geo::GeoError| PlanError::BadWaypoint {
        glider: plan.glider_id.clone(),
        index,
        reason: e.to_string(),
    };
    let mut points = Vec::with_capacity(plan.waypoints.len() + 2);
    points.push(deployment.to_lonlat("deployment").map_err(|e| bad(0, e))?);
    for (k, w) in plan.waypoints.iter().enumerate() {
        points.push(w.point().to_lonlat("waypoint").map_err(|e| bad(k, e))?);
    }
    points.push(
        recovery
            .to_lonlat("recovery")
            .map_err(|e| bad(plan.waypoints.len(), e))?,
    );
    Ok(points)
}

/// Geodesic length of the planned route, deployment through every waypoint to the
/// recovery point (m).
pub fn planned_distance_m(deployment: GeoPoint, recovery: GeoPoint, plan: &Plan) -> Result<f64, PlanError> {
    let points = route(deployment, recovery, plan)?;
    Ok(points
        .windows(2)
        .map(|w| inverse(w[0], w[1]).map(|g| g.distance_m).unwrap_or(0.0))
        .sum())
}

/// Every state of `track` measured against the leg it was flying.
///
/// ```
/// use glider_core::foundation::geo::GeoPoint;
/// use glider_core::vehicle::deviation::plan_track;
/// use glider_core::vehicle::engine::{DivePhase, State, VehicleStatus};
/// use glider_core::vehicle::plan::{Plan, PlanProvenance};
/// // No waypoints: the one leg runs due north from the deployment to the recovery point.
/// let plan = Plan { glider_id: "g1".into(), waypoints: vec![],
///     provenance: PlanProvenance { planner: "manual".into(), version: "1".into(), seed: 0, params: serde_json::Value::Null } };
/// let state = State { t_s: 60.0, lon_deg: -87.99, lat_deg: 29.1, depth_m: 10.0, heading_deg: 0.0,
///     altitude_m: None, current_u_mps: Some(0.2), current_v_mps: Some(-0.1), phase: DivePhase::Descending,
///     status: VehicleStatus::Homing, waypoint: 0, in_shallow: false };
/// let s = plan_track(GeoPoint::new(-88.0, 29.0), GeoPoint::new(-88.0, 29.5), &plan, &[state]).unwrap()[0];
/// // 0.01° east of the meridian at 29.05° N is about 974 m to the right of a northbound leg.
/// assert!((s.cross_track_m - 974.0).abs() < 1.0, "{}", s.cross_track_m);
/// assert_eq!((s.along_current_mps, s.cross_current_mps), (Some(-0.1), Some(0.2)));
/// ```
pub fn plan_track(
    deployment: GeoPoint,
    recovery: GeoPoint,
    plan: &Plan,
    track: &[State],
) -> Result<Vec<PlanTrackSample>, PlanError> {
    let points = route(deployment, recovery, plan)?;
    let mut legs: Vec<Leg> = points.windows(2).map(|w| Leg::new(w[0], w[1])).collect();
    // A leg with no length (a waypoint on the recovery point, say) continues the line of
    // the leg before it, or else the one after, as a pilot would keep the course.
    let directed: Vec<usize> = (0..legs.len()).filter(|&k| legs[k].directed).collect();
    for k in 0..legs.len() {
        if !legs[k].directed
            && let Some(&j) = directed.iter().rev().find(|&&j| j < k).or_else(|| directed.first())
        {
            legs[k] = legs[j];
        }
    }
    let last = legs.len() - 1;
    Ok(track
        .iter()
        .map(|s| {
            let leg = s.waypoint.min(last);
            legs[leg].measure(leg, s)
        })
        .collect())
}

/// What a series of [`PlanTrackSample`]s says in a few numbers; means are over time, each
/// sample weighing the time to the next.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Deviation {
    /// Largest |cross-track offset| (m).
    pub max_cross_track_m: f64,
    /// Time-weighted mean |cross-track offset| (m).
    pub mean_cross_track_m: f64,
    /// Time-weighted mean current component along the route (m/s).
    pub mean_along_current_mps: Option<f64>,
    /// Time-weighted mean current component across the route (m/s).
    pub mean_cross_current_mps: Option<f64>,
    /// Time the means cover (s).
    pub duration_s: f64,
    /// Of which with a current component defined (s).
    pub current_duration_s: f64,
}

impl Deviation {
    /// Summarises one glider's series.
    pub fn of(samples: &[PlanTrackSample]) -> Self {
        let mut d = Self::default();
        let (mut xt, mut along, mut cross) = (0.0, 0.0, 0.0);
        for w in samples.windows(2) {
            let dt = w[1].t_s - w[0].t_s;
            d.duration_s += dt;
            xt += w[0].cross_track_m.abs() * dt;
            if let (Some(a), Some(c)) = (w[0].along_current_mps, w[0].cross_current_mps) {
                d.current_duration_s += dt;
                along += a * dt;
                cross += c * dt;
            }
        }
        d.max_cross_track_m = samples.iter().map(|s| s.cross_track_m.abs()).fold(0.0, f64::max);
        d.mean_cross_track_m = if d.duration_s > 0.0 { xt / d.duration_s } else { 0.0 };
        if d.current_duration_s > 0.0 {
            d.mean_along_current_mps = Some(along / d.current_duration_s);
            d.mean_cross_current_mps = Some(cross / d.current_duration_s);
        }
        d
    }

    /// Several gliders together: the largest maximum, means weighted by each one's time.
    pub fn combine(parts: &[Self]) -> Self {
        let mut d = Self::default();
        let (mut xt, mut along, mut cross) = (0.0, 0.0, 0.0);
        for p in parts {
            d.max_cross_track_m = d.max_cross_track_m.max(p.max_cross_track_m);
            d.duration_s += p.duration_s;
            d.current_duration_s += p.current_duration_s;
            xt += p.mean_cross_track_m * p.duration_s;
            along += p.mean_along_current_mps.unwrap_or(0.0) * p.current_duration_s;
            cross += p.mean_cross_current_mps.unwrap_or(0.0) * p.current_duration_s;
        }
        d.mean_cross_track_m = if d.duration_s > 0.0 { xt / d.duration_s } else { 0.0 };
        if d.current_duration_s > 0.0 {
            d.mean_along_current_mps = Some(along / d.current_duration_s);
            d.mean_cross_current_mps = Some(cross / d.current_duration_s);
        }
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::engine::{DivePhase, VehicleStatus};
    use crate::vehicle::mission::WaypointDefaults;
    use crate::vehicle::plan::{PlanProvenance, Waypoint};
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn deg(lon_deg: f64, lat_deg: f64) -> LonLat {
        GeoPoint::new(lon_deg, lat_deg).to_lonlat("p").unwrap()
    }

    fn plan(points: &[(f64, f64)]) -> Plan {
        let d = WaypointDefaults {
            acceptance_radius_m: 500.0,
            dwell_s: 0.0,
        };
        Plan {
            glider_id: "g1".into(),
            waypoints: points
                .iter()
                .map(|&(lon, lat)| Waypoint::at(GeoPoint::new(lon, lat), &d))
                .collect(),
            provenance: PlanProvenance {
                planner: "manual".into(),
                version: "1".into(),
                seed: 0,
                params: serde_json::Value::Null,
            },
        }
    }

    fn state(t_s: f64, lon_deg: f64, lat_deg: f64, waypoint: usize, current: Option<(f64, f64)>) -> State {
        State {
            t_s,
            lon_deg,
            lat_deg,
            depth_m: 0.0,
            heading_deg: 0.0,
            altitude_m: None,
            current_u_mps: current.map(|c| c.0),
            current_v_mps: current.map(|c| c.1),
            phase: DivePhase::Surface,
            status: VehicleStatus::Underway,
            waypoint,
            in_shallow: false,
        }
    }

    #[test]
    fn offsets_match_geodesics_and_signs_follow_the_leg() {
        // Route: (-88, 29) → east to (-87.5, 29) → north to (-87.5, 29.5) = recovery.
        let p = plan(&[(-87.5, 29.0)]);
        let (dep, rec) = (GeoPoint::new(-88.0, 29.0), GeoPoint::new(-87.5, 29.5));
        let north = state(0.0, -87.75, 29.02, 0, Some((0.3, 0.1)));
        let west = state(1.0, -87.52, 29.25, 1, Some((0.3, 0.1)));
        let s = plan_track(dep, rec, &p, &[north, west]).unwrap();
        let geo = |a: (f64, f64), b: (f64, f64)| inverse(deg(a.0, a.1), deg(b.0, b.1)).unwrap().distance_m;
        // North of an eastbound leg (along the parallel, as the map draws it) is to its
        // left, by the meridian arc to 29.02° N (a geodesic).
        let arc = geo((-87.75, 29.0), (-87.75, 29.02));
        assert!(
            (s[0].cross_track_m + arc).abs() < 1e-4 * arc,
            "{} vs {arc}",
            s[0].cross_track_m
        );
        assert!((s[0].along_track_m - geo((-88.0, 29.0), (-87.75, 29.0))).abs() < 1e-3 * 24_000.0);
        assert_eq!(
            (s[0].along_current_mps, s[0].cross_current_mps),
            (Some(0.3), Some(-0.1))
        );
        // West of a northbound leg (a meridian) is to its left too, by the parallel's arc
        // (a geodesic to within its curvature); the current runs north (along) and east (right).
        let chord = geo((-87.52, 29.25), (-87.5, 29.25));
        assert!(
            (s[1].cross_track_m + chord).abs() < 1e-4 * chord,
            "{} vs {chord}",
            s[1].cross_track_m
        );
        let (a, c) = (s[1].along_current_mps.unwrap(), s[1].cross_current_mps.unwrap());
        assert!((a - 0.1).abs() < 1e-12 && (c - 0.3).abs() < 1e-12);
        assert_eq!(s[1].leg, 1);
    }

    #[test]
    fn the_planned_distance_is_the_sum_of_geodesic_legs() {
        let p = plan(&[(-87.5, 29.0)]);
        let d = planned_distance_m(GeoPoint::new(-88.0, 29.0), GeoPoint::new(-87.5, 29.5), &p).unwrap();
        let a = inverse(deg(-88.0, 29.0), deg(-87.5, 29.0)).unwrap();
        let b = inverse(deg(-87.5, 29.0), deg(-87.5, 29.5)).unwrap();
        assert!((d - a.distance_m - b.distance_m).abs() < 1e-6);
    }

    #[test]
    fn means_weigh_each_sample_by_its_time() {
        let s = |t_s, x, a: Option<f64>| PlanTrackSample {
            t_s,
            leg: 0,
            along_track_m: 0.0,
            cross_track_m: x,
            along_current_mps: a,
            cross_current_mps: a.map(|v| -v),
        };
        // 10 s at 100 m right, 30 s at 50 m left, then the last sample (no time of its own).
        let d = Deviation::of(&[
            s(0.0, 100.0, Some(0.2)),
            s(10.0, -50.0, None),
            s(40.0, 400.0, Some(1.0)),
        ]);
        assert_eq!(d.max_cross_track_m, 400.0);
        assert!((d.mean_cross_track_m - (100.0 * 10.0 + 50.0 * 30.0) / 40.0).abs() < 1e-12);
        assert_eq!((d.mean_along_current_mps, d.current_duration_s), (Some(0.2), 10.0));
        let both = Deviation::combine(&[
            d,
            Deviation {
                max_cross_track_m: 10.0,
                mean_cross_track_m: 10.0,
                duration_s: 40.0,
                ..d
            },
        ]);
        assert!((both.mean_cross_track_m - (62.5 + 10.0) / 2.0).abs() < 1e-12);
        assert_eq!(both.max_cross_track_m, 400.0);
    }

    #[test]
    fn a_leg_without_length_keeps_the_line_of_the_leg_before() {
        // The waypoint is the recovery point, so the homing leg has no length.
        let p = plan(&[(-88.0, 29.5)]);
        let (dep, rec) = (GeoPoint::new(-88.0, 29.0), GeoPoint::new(-88.0, 29.5));
        let near = state(0.0, -88.001, 29.5005, 1, Some((0.1, 0.0)));
        let s = plan_track(dep, rec, &p, &[near]).unwrap()[0];
        // Measured against the meridian: 0.001° west at 29.5° N is about 97 m to the left.
        assert!((s.cross_track_m + 97.0).abs() < 1.0, "{}", s.cross_track_m);
        assert!((s.cross_current_mps.unwrap() - 0.1).abs() < 1e-12);
        // Nowhere to take a line from: the distance itself, and no current components.
        let p = plan(&[(-88.0, 29.0)]);
        let s = plan_track(dep, dep, &p, &[state(0.0, -88.0, 29.01, 0, Some((0.1, 0.1)))]).unwrap();
        assert!((s[0].cross_track_m - 1108.0).abs() < 2.0 && s[0].along_current_mps.is_none());
    }
}
