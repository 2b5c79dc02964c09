//! Plan-versus-track metrics of whole runs against closed forms: a uniform current along a
//! meridian leg, with it, against it and across it, through the full pipeline
//! (`run_plan`: the engine, the still-water run of the same plan, the metrics).

use geographiclib_rs::{Geodesic, InverseGeodesic};
use glider_core::foundation::geo::GeoPoint;
use glider_core::pipeline::artifact::MissionResult;
use glider_core::pipeline::run::{RunOptions, run_plan};
use glider_core::vehicle::plan::{FleetPlan, PlannerRef};
use glider_core::world::currents::AnalyticCurrent;
use glider_tests::{Synthetic, mission, plan};

const START: GeoPoint = GeoPoint::new(-88.0, 29.0);
/// 0.3° of meridian north: about 33 km.
const END: GeoPoint = GeoPoint::new(-88.0, 29.3);

fn deep(_: f64, _: f64) -> f64 {
    2000.0
}

/// One glider flies START → END (the one waypoint is the recovery point) under `current`.
fn fly(current: AnalyticCurrent) -> MissionResult {
    let w = Synthetic::new(START, 0.05, deep, current);
    let m = mission(START, END, 48.0 * 3600.0, 30.0);
    let episode = w.episode(m.clone());
    let p = plan(&[(END.lon_deg, END.lat_deg, 200.0, 0.0)]);
    let planner = PlannerRef {
        id: "test".into(),
        version: "1".into(),
        seed: 0,
    };
    let options = RunOptions {
        check_plan: false,
        ..RunOptions::default()
    };
    run_plan(&episode, m, FleetPlan { plans: vec![p] }, planner, options).unwrap()
}

/// Share of the still-water run's time spent gliding (through-water distance over speed).
fn gliding_share(r: &MissionResult) -> f64 {
    let o = &r.metrics.operational;
    let speed_mps = r.mission.fleet[0].vehicle.speed_mps;
    o.through_water_distance_km * 1000.0 / speed_mps / (o.recovery_time_h.unwrap() * 3600.0)
}

#[test]
fn a_following_current_is_all_along_track_and_gains_the_closed_form_time() {
    let still = fly(AnalyticCurrent::Off {});
    let t = &still.metrics.plan_track;
    assert_eq!(t.current_time_gain_h, Some(0.0), "no current, nothing gained");
    assert_eq!(t.still_water_recovery_time_h, still.metrics.operational.recovery_time_h);
    assert!(
        t.max_cross_track_km < 1e-9,
        "a meridian in still water: {}",
        t.max_cross_track_km
    );

    for c_mps in [0.1, -0.1] {
        let r = fly(AnalyticCurrent::Uniform {
            u_mps: 0.0,
            v_mps: c_mps,
        });
        let m = &r.metrics.plan_track;
        // The whole run is on the northbound leg, so the current is exactly along it.
        assert!((m.mean_along_track_current_mps.unwrap() - c_mps).abs() < 1e-12);
        assert!(m.mean_cross_track_current_mps.unwrap().abs() < 1e-12);
        assert!(m.max_cross_track_km < 1e-9);
        assert_eq!(m.still_water_recovery_time_h, still.metrics.operational.recovery_time_h);
        // Ground speed is s·f + c (s while gliding, a share f of the time; the current all
        // the time), so the same distance takes T₀·s·f/(s·f + c): the gain is T₀·c/(s·f + c).
        let s_f = r.mission.fleet[0].vehicle.speed_mps * gliding_share(&still);
        let t0_h = still.metrics.operational.recovery_time_h.unwrap();
        let expected_h = t0_h * c_mps / (s_f + c_mps);
        let gain_h = m.current_time_gain_h.unwrap();
        assert!(gain_h.signum() == c_mps.signum(), "{c_mps} m/s gained {gain_h} h");
        assert!(
            (gain_h - expected_h).abs() < 0.05 * expected_h.abs(),
            "{gain_h} h vs {expected_h} h"
        );
    }
}

#[test]
fn a_cross_current_pushes_to_the_right_and_costs_time() {
    // East is to the right of a northbound leg.
    let r = fly(AnalyticCurrent::Uniform { u_mps: 0.1, v_mps: 0.0 });
    let m = &r.metrics.plan_track;
    assert!((m.mean_cross_track_current_mps.unwrap() - 0.1).abs() < 1e-12);
    assert!(m.mean_along_track_current_mps.unwrap().abs() < 1e-12);
    // The glider steers back toward the waypoint, so it never strays as far as an
    // uncorrected drift (0.1 m/s for the whole run) but is visibly off the line.
    let drift_km = 0.1 * r.metrics.operational.duration_h * 3.6;
    assert!(
        m.max_cross_track_km > 0.1 && m.max_cross_track_km < drift_km,
        "{} of {drift_km}",
        m.max_cross_track_km
    );
    assert!(m.mean_cross_track_km > 0.0 && m.mean_cross_track_km < m.max_cross_track_km);
    // Crabbing into a cross current costs time.
    assert!(m.current_time_gain_h.unwrap() < 0.0);
    let g = &r.per_glider[0].plan_track;
    assert_eq!(g, m, "one glider: the fleet is that glider");
    // The route is START → END → END: the meridian arc, per geographiclib.
    let (arc_m, _, _, _): (f64, f64, f64, f64) =
        Geodesic::wgs84().inverse(START.lat_deg, START.lon_deg, END.lat_deg, END.lon_deg);
    assert!(
        (m.planned_distance_km * 1000.0 - arc_m).abs() < 1e-6,
        "{} km vs {arc_m} m",
        m.planned_distance_km
    );
}
