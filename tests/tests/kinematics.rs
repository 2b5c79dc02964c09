//! Known-answer tests of the kinematic engine, each against an independent answer:
//! closed-form solutions or geographiclib's geodesics.

use geographiclib_rs::{Geodesic, InverseGeodesic};
use glider_core::foundation::geo::{GeoPoint, metres_per_rad, rad_from_deg};
use glider_core::vehicle::engine::{DivePhase, EventKind, State, VehicleStatus};
use glider_core::vehicle::mission::DivePolicy;
use glider_core::world::currents::AnalyticCurrent;
use glider_tests::{Synthetic, mission, plan};

const C: GeoPoint = GeoPoint::new(-88.0, 29.0);

/// (distance m, azimuth deg) between two states per geographiclib (Karney 2013).
/// The azimuth is the mean of the end azimuths: the direction of the rhumb line between
/// the points to third order.
fn karney(a: &State, b: &State) -> (f64, f64) {
    let (s12, azi1, azi2, _a12): (f64, f64, f64, f64) =
        Geodesic::wgs84().inverse(a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg);
    (s12, 0.5 * (azi1 + azi2))
}

fn deep(_: f64, _: f64) -> f64 {
    2000.0
}

#[test]
fn passive_drift_in_uniform_current_moves_360_m_east_and_180_m_north() {
    // Deployment begins with a surfacing; one hour long, the glider is a passive
    // drifter (no through-water velocity) for the whole run.
    let w = Synthetic::new(
        C,
        0.05,
        deep,
        AnalyticCurrent::Uniform {
            u_mps: 0.1,
            v_mps: 0.05,
        },
    );
    let mut m = mission(C, GeoPoint::new(-87.0, 29.0), 3600.0, 30.0);
    m.fleet[0].dive.surface_duration_s = 3600.0;
    let run = w.run(&m, &plan(&[(-87.0, 29.0, 200.0, 0.0)]));
    let (start, end) = (&run.track[0], run.track.last().unwrap());
    assert_eq!(end.t_s, 3600.0);
    assert!(
        run.track
            .iter()
            .all(|s| s.depth_m == 0.0 && s.phase == DivePhase::Surface)
    );
    // Constant east/north velocity traces a rhumb line of length |v|·t = 402.492 m at
    // azimuth atan2(360, 180); over 400 m it differs from the geodesic by ~1e-8 m.
    let (distance, azimuth) = karney(start, end);
    let expected = (360.0f64 * 360.0 + 180.0 * 180.0).sqrt();
    assert!((distance - expected).abs() < 1e-6, "distance {distance} vs {expected}");
    let east = distance * rad_from_deg(azimuth).sin();
    let north = distance * rad_from_deg(azimuth).cos();
    assert!(
        (east - 360.0).abs() < 1e-6 && (north - 180.0).abs() < 1e-6,
        "{east} {north}"
    );
    // Applied exactly once: twice the current would have moved it 805 m.
    assert!((run.summary.executed_distance_m - expected).abs() < 1e-6);
}

#[test]
fn zero_current_glider_flies_straight_at_through_water_speed() {
    let w = Synthetic::new(C, 0.05, deep, AnalyticCurrent::Off {});
    let target = GeoPoint::new(-88.0, 29.3);
    let m = mission(C, target, 24.0 * 3600.0, 30.0);
    let run = w.run(&m, &plan(&[(-88.0, 29.0, 200.0, 0.0), (-88.0, 29.3, 200.0, 0.0)]));
    // Due north: heading 0° throughout, longitude never changes.
    for s in &run.track {
        assert!(s.heading_deg.abs() < 1e-9, "heading {}", s.heading_deg);
        assert_eq!(s.lon_deg, -88.0);
    }
    // Every step that glides covers exactly 0.42 m/s × 30 s of meridian (geographiclib).
    for pair in run.track.windows(2) {
        let submerged = pair[0].depth_m > 0.0 || pair[1].depth_m > 0.0;
        let (d, _) = karney(&pair[0], &pair[1]);
        let expected = if submerged { 0.42 * 30.0 } else { 0.0 };
        assert!((d - expected).abs() < 1e-6, "step at {} moved {d} m", pair[0].t_s);
    }
    assert!(run.summary.completed && run.summary.recovered);
}

#[test]
fn heading_is_clockwise_from_north_and_depth_is_positive_down() {
    let w = Synthetic::new(C, 0.05, deep, AnalyticCurrent::Off {});
    for (target, heading) in [((-87.7, 29.0), 90.0), ((-88.0, 28.7), 180.0), ((-88.3, 29.0), 270.0)] {
        let mut m = mission(C, GeoPoint::new(target.0, target.1), 3600.0, 30.0);
        m.fleet[0].dive.surface_duration_s = 0.0;
        let run = w.run(&m, &plan(&[(target.0, target.1, 200.0, 0.0)]));
        let s = &run.track[10];
        assert!((s.heading_deg - heading).abs() < 1e-6, "{} vs {heading}", s.heading_deg);
    }
    let mut m = mission(C, GeoPoint::new(-87.7, 29.0), 3600.0, 30.0);
    m.fleet[0].dive.surface_duration_s = 0.0;
    let run = w.run(&m, &plan(&[(-87.7, 29.0, 200.0, 0.0)]));
    // The glider leaves the surface descending: depth grows at the dive rate.
    assert_eq!(run.track[1].phase, DivePhase::Descending);
    assert!((run.track[1].depth_m - 0.15 * 30.0).abs() < 1e-12);
    assert!(run.track.iter().all(|s| s.depth_m >= 0.0));
}

#[test]
fn currents_are_sampled_at_the_executed_state() {
    // u = k·y (y north of C), v = v0: a passive drifter starting at y = 0 moves north, so
    // the current it meets grows: x(t) = k·v0·t²/2. Sampling at the planned (start)
    // state would give x = 0.
    let (k, v0, t) = (1e-5, 0.1, 3600.0);
    let field = AnalyticCurrent::Sum {
        parts: vec![
            AnalyticCurrent::LinearShear {
                center: C,
                u0_mps: 0.0,
                du_dy_per_s: k,
            },
            AnalyticCurrent::Uniform { u_mps: 0.0, v_mps: v0 },
        ],
    };
    let w = Synthetic::new(C, 0.05, deep, field);
    let mut m = mission(C, GeoPoint::new(-87.0, 29.0), t, 30.0);
    m.fleet[0].dive.surface_duration_s = t;
    let run = w.run(&m, &plan(&[(-87.0, 29.0, 200.0, 0.0)]));
    let end = run.track.last().unwrap();
    let (east_m_per_rad, _) = metres_per_rad(rad_from_deg(C.lat_deg));
    let x = rad_from_deg(end.lon_deg - C.lon_deg) * east_m_per_rad;
    let expected = 0.5 * k * v0 * t * t;
    // The shear's y is the equirectangular northing at C, within 1e-5 of true metres.
    assert!((x - expected).abs() < 1e-3, "x {x} vs closed form {expected}");
}

/// ∫ u(z(t)) dt over a linear depth ramp z0 → z1 at rate w for the tanh reversal.
fn reversal_integral(u: f64, r: f64, z_r: f64, h: f64, z0: f64, z1: f64, w: f64) -> f64 {
    let t = (z1 - z0).abs() / w;
    let lncosh = |z: f64| ((z - z_r) / h).cosh().ln();
    let tanh_integral = h / w * (lncosh(z1.max(z0)) - lncosh(z1.min(z0)));
    u * (0.5 * (1.0 - r) * t - 0.5 * (1.0 + r) * tanh_integral)
}

#[test]
fn depth_shear_reversal_gives_the_closed_form_net_drift() {
    let (u, r, z_r, h) = (0.2, 1.0, 40.0, 5.0);
    let field = AnalyticCurrent::DepthShearReversal {
        u_upper_mps: u,
        v_upper_mps: 0.0,
        reversal_depth_m: z_r,
        lower_ratio: r,
        transition_m: h,
    };
    let w = Synthetic::new(C, 0.05, deep, field);
    // Ten 100 m yos at 0.1 m/s (2000 s each) without surfacing, heading due east.
    let yos = 10.0;
    let mut m = mission(C, GeoPoint::new(-86.5, 29.0), yos * 2000.0, 10.0);
    m.fleet[0].dive = DivePolicy {
        name: "test".into(),
        target_depth_m: 100.0,
        min_altitude_m: 10.0,
        surface_interval_s: 1e9,
        surface_duration_s: 0.0,
        dive_rate_mps: 0.1,
        climb_rate_mps: 0.1,
    };
    let run = w.run(&m, &plan(&[(-86.5, 29.0, 200.0, 0.0)]));
    let end = run.track.last().unwrap();
    let (east_m_per_rad, _) = metres_per_rad(rad_from_deg(C.lat_deg));
    let x = rad_from_deg(end.lon_deg - C.lon_deg) * east_m_per_rad;
    let per_yo = reversal_integral(u, r, z_r, h, 0.0, 100.0, 0.1) + reversal_integral(u, r, z_r, h, 100.0, 0.0, 0.1);
    let expected = 0.42 * yos * 2000.0 + yos * per_yo;
    // Above 40 m for 800 s of each 2000 s yo: a sharp reversal would give 0.2·(800−1200)
    // = −80 m per yo; the shear layer's closed form differs from that by ln cosh terms.
    assert!((per_yo - (-80.0)).abs() < 5.0, "{per_yo}");
    assert!((x - expected).abs() < 1e-3, "x {x} vs {expected}");
    assert_eq!(end.depth_m, 0.0);
}

#[test]
fn waypoint_acceptance_and_dwell_timing() {
    let w = Synthetic::new(C, 0.05, deep, AnalyticCurrent::Off {});
    let m = mission(C, GeoPoint::new(-87.8, 29.0), 24.0 * 3600.0, 30.0);
    let p = plan(&[
        (-88.0, 29.0, 200.0, 0.0),
        (-87.9, 29.0, 300.0, 1800.0),
        (-87.8, 29.0, 200.0, 0.0),
    ]);
    let run = w.run(&m, &p);
    let when = |kind: &EventKind| run.events.iter().find(|e| e.kind == *kind).map(|e| e.t_s).unwrap();
    let reached = when(&EventKind::WaypointReached { index: 1 });
    let done = when(&EventKind::DwellComplete { index: 1 });
    assert_eq!(done - reached, 1800.0);
    // Reached at the first state inside the 300 m radius, not before.
    let wp = State {
        lon_deg: -87.9,
        lat_deg: 29.0,
        ..run.track[0]
    };
    let first_inside = run.track.iter().find(|s| karney(s, &wp).0 <= 300.0).unwrap();
    assert_eq!(first_inside.t_s, reached);
    // While dwelling the active waypoint stays 1 and the status says so.
    for s in run.track.iter().filter(|s| s.t_s > reached && s.t_s < done) {
        assert_eq!((s.waypoint, s.status), (1, VehicleStatus::Dwelling));
    }
    assert!(run.track.iter().any(|s| s.t_s > done && s.waypoint == 2));
}

#[test]
fn clearance_is_never_violated_over_a_steep_escarpment() {
    // A wall rising from 400 m to 30 m over 1.5 km (a 14° slope) on the way east.
    let wall_lon = -87.85;
    let depth = move |lon: f64, _| {
        let x = (lon - wall_lon) / 0.0155;
        if x <= 0.0 {
            400.0
        } else if x >= 1.0 {
            30.0
        } else {
            400.0 - 370.0 * x
        }
    };
    let w = Synthetic::new(C, 0.0025, depth, AnalyticCurrent::Uniform { u_mps: 0.1, v_mps: 0.0 });
    let mut m = mission(C, GeoPoint::new(-87.7, 29.0), 24.0 * 3600.0, 30.0);
    m.fleet[0].dive.target_depth_m = 300.0;
    m.fleet[0].dive.min_altitude_m = 10.0;
    let run = w.run(&m, &plan(&[(-87.7, 29.0, 200.0, 0.0)]));
    assert!(run.summary.completed, "{:?}", run.summary.status);
    assert_eq!(run.summary.clearance_violations, 0);
    assert_eq!(run.summary.hard_violations, 0);
    for s in &run.track {
        if s.depth_m > 0.0 {
            assert!(
                s.altitude_m.unwrap() >= 10.0 - 1e-9,
                "altitude {:?} at {}",
                s.altitude_m,
                s.t_s
            );
        }
    }
    // It did dive deep before the wall and shallow after it.
    assert!(run.track.iter().any(|s| s.depth_m > 250.0));
    assert!(
        run.track
            .iter()
            .any(|s| s.lon_deg > wall_lon + 0.02 && s.depth_m > 15.0)
    );
}

#[test]
fn route_across_land_is_a_hard_violation_not_clipped() {
    // An island from -87.9 to -87.8 (seabed -5 m) between deployment and recovery.
    let w = Synthetic::new(
        C,
        0.01,
        |lon, _| if (-87.9..=-87.8).contains(&lon) { -5.0 } else { 100.0 },
        AnalyticCurrent::Off {},
    );
    let m = mission(C, GeoPoint::new(-87.7, 29.0), 24.0 * 3600.0, 30.0);
    let p = plan(&[(-88.0, 29.0, 200.0, 0.0), (-87.7, 29.0, 200.0, 0.0)]);
    let run = w.run(&m, &p);
    // Approaching the coast the turnaround depth shrinks with the seabed until the
    // glider, at the surface, cannot dive: stranded, a hard violation that ends the run.
    assert_eq!(run.summary.status, VehicleStatus::Stranded);
    assert_eq!(run.summary.hard_violations, 1);
    assert!(!run.summary.completed && !run.summary.recovered);
    let last = run.track.last().unwrap();
    assert!(last.lon_deg > -87.92 && last.lon_deg < -87.9, "{}", last.lon_deg);
    assert!(last.altitude_m.unwrap() < 5.0 + 2.0);
    assert!(
        run.states
            .iter()
            .rev()
            .take(5)
            .all(|s| s.status == VehicleStatus::Stranded)
    );
    // Plan validation names the blocked leg before anything flies.
    let e = p.validate(&w.bathymetry, &w.masks).unwrap_err();
    assert!(
        matches!(
            e,
            glider_core::vehicle::plan::PlanError::LegBlocked {
                leg: 0,
                ref class,
                ..
            } if class == "land"
        ),
        "{e}"
    );
    let detail = run.events.iter().rev().find_map(|e| match &e.kind {
        EventKind::Terminal { detail, .. } => Some(detail.clone()),
        _ => None,
    });
    assert!(detail.unwrap().contains("too shallow"));
}

#[test]
fn entering_a_no_go_zone_ends_the_run_naming_the_zone() {
    use glider_core::world::bathymetry::{MaskSpec, NoGoZone, OperationalMasks};
    let mut w = Synthetic::new(C, 0.05, deep, AnalyticCurrent::Off {});
    let zone = NoGoZone {
        name: "firing range".into(),
        polygon: vec![
            GeoPoint::new(-87.9, 28.9),
            GeoPoint::new(-87.85, 28.9),
            GeoPoint::new(-87.85, 29.1),
            GeoPoint::new(-87.9, 29.1),
        ],
    };
    w.masks = OperationalMasks::new(MaskSpec {
        shallow_threshold_m: 0.0,
        no_go: vec![zone],
    })
    .unwrap();
    let m = mission(C, GeoPoint::new(-87.7, 29.0), 24.0 * 3600.0, 30.0);
    let p = plan(&[(-88.0, 29.0, 200.0, 0.0), (-87.7, 29.0, 200.0, 0.0)]);
    let run = w.run(&m, &p);
    assert_eq!(run.summary.status, VehicleStatus::InNoGo);
    assert_eq!(run.summary.hard_violations, 1);
    let last = run.track.last().unwrap();
    // Stopped on entering: within one step (12.6 m ≈ 1.3e-4°) of the zone's west edge.
    assert!(last.lon_deg >= -87.9 && last.lon_deg < -87.9 + 2e-4, "{}", last.lon_deg);
    let detail = run.events.iter().rev().find_map(|e| match &e.kind {
        EventKind::Terminal { detail, .. } => Some(detail.clone()),
        _ => None,
    });
    assert!(detail.unwrap().contains("firing range"));
    let e = p.validate(&w.bathymetry, &w.masks).unwrap_err();
    assert!(
        matches!(
            e,
            glider_core::vehicle::plan::PlanError::LegBlocked {
                leg: 0,
                ref class,
                ..
            } if class == "the no-go zone `firing range`"
        ),
        "{e}"
    );
}
