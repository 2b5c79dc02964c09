//! The engine's flight tiers on the reference CSF mission: the kinematic tier is the
//! golden mission unchanged, the steady and dynamic tiers fly the Slocum flight model
//! (speeds, dive rates and the pump-work energy proxy checked against the model and
//! against physics), runs are reproducible, and a vehicle that cannot dive is refused
//! by field name.

use glider_core::pipeline::episode::Episode;
use glider_core::pipeline::run::{RunOptions, run_planner};
use glider_core::planning::planners::Direct;
use glider_core::vehicle::flight::vehicle::{FlightTier, FlightVehicle};
use glider_core::vehicle::mission::DivePreset;

const PACK: &str = include_str!("../../episodes/csf/episode.json");

fn run(tier: FlightTier) -> glider_core::pipeline::artifact::MissionResult {
    let episode = Episode::from_json(PACK).unwrap();
    let options = RunOptions {
        dive: Some(DivePreset::Fixed),
        flight: Some(tier),
        ..RunOptions::default()
    };
    run_planner(&episode, &Direct, 1, options).unwrap()
}

#[test]
fn kinematic_tier_is_the_golden_reference_mission() {
    let golden = include_str!("../../crates/core/tests/golden/csf-direct-seed1-fixed.txt");
    let r = run(FlightTier::Kinematic);
    assert!(golden.contains(&r.fingerprint), "{}", r.fingerprint);
    assert_eq!(r.metrics.dive.pump_work_j, None);
}

#[test]
fn flight_tiers_fly_at_the_flight_models_speeds() {
    let v = FlightVehicle::slocum(FlightTier::SteadyFlight);
    let (down, up) = v.steady_rates_mps(50.);
    for tier in [FlightTier::SteadyFlight, FlightTier::DynamicFlight] {
        let r = run(tier);
        let run = &r.runs[0];
        assert!(run.summary.recovered, "{tier:?}: {:?}", run.summary.status);
        // Mean descent and ascent rates over the whole track, within 10 % of the steady
        // glide's (the dynamic tier adds inflection transients).
        let (mut sink, mut rise, mut t_sink, mut t_rise) = (0., 0., 0., 0.);
        for w in run.track.windows(2) {
            let dz = w[1].depth_m - w[0].depth_m;
            let dt = w[1].t_s - w[0].t_s;
            if dz > 0. {
                sink += dz;
                t_sink += dt;
            } else if dz < 0. {
                rise -= dz;
                t_rise += dt;
            }
        }
        let (mean_down, mean_up) = (sink / t_sink, rise / t_rise);
        assert!(
            (mean_down / down - 1.).abs() < 0.1,
            "{tier:?}: descends at {mean_down} vs {down}"
        );
        assert!((mean_up / up - 1.).abs() < 0.1, "{tier:?}: climbs at {mean_up} vs {up}");
        // Through-water distance over time submerged: the trim's steady yo-mean speed, the
        // speed the mission (and so every planner and the preflight) was given.
        let yo = v.yo_speed_mps(100.).unwrap();
        assert_eq!(r.mission.fleet[0].vehicle.speed_mps, yo);
        let submerged_s: f64 = run
            .track
            .windows(2)
            .filter(|w| w[0].depth_m > 0. || w[1].depth_m > 0.)
            .map(|w| w[1].t_s - w[0].t_s)
            .sum();
        let horizontal = run.summary.through_water_distance_m / submerged_s;
        assert!(
            (horizontal / yo - 1.).abs() < 0.03,
            "{tier:?}: {horizontal} m/s against the yo's {yo}"
        );
        // Pump work: each bottom inflection pumps 2 × pump_cc against ρ g z. With dives to
        // at most 100 m, it lies between 0 and dives × ρ g 100 m × 2 pump_cc.
        let pump = r.metrics.dive.pump_work_j.unwrap();
        let ceiling = f64::from(run.summary.dives) * 1025. * 9.81 * 100. * 2. * v.pump_cc * 1e-6;
        assert!(
            pump > 0.3 * ceiling && pump <= ceiling,
            "{tier:?}: {pump} J of at most {ceiling}"
        );
    }
}

#[test]
fn flight_tier_runs_are_reproducible_and_differ_by_tier() {
    let a = run(FlightTier::DynamicFlight);
    let b = run(FlightTier::DynamicFlight);
    assert_eq!(a.fingerprint, b.fingerprint);
    assert_ne!(a.fingerprint, run(FlightTier::SteadyFlight).fingerprint);
}

#[test]
fn vehicle_too_light_to_dive_is_refused_by_field() {
    let episode = Episode::from_json(PACK).unwrap();
    let mut mission = episode.mission().clone().with_flight(FlightTier::SteadyFlight);
    if let Some(f) = mission.fleet[0].vehicle.flight.as_mut() {
        f.coefficients.vg_m3 = 0.062; // 3.5 L more hull: 35 N of buoyancy the pump cannot cancel
    }
    let e = mission.validate().unwrap_err().to_string();
    assert!(
        e.contains("fleet[0].vehicle.flight.pump_cc") && e.contains("dive"),
        "{e}"
    );
}

#[test]
fn mission_model_doc_example_vehicle_is_the_reference_slocum() {
    let doc = include_str!("../../docs/mission-model.md");
    let start = doc.find("```json\n").unwrap() + 8;
    let end = start + doc[start..].find("```").unwrap();
    let wrapped: serde_json::Value = serde_json::from_str(&format!("{{{}}}", &doc[start..end])).unwrap();
    let vehicle: glider_core::vehicle::mission::Vehicle = serde_json::from_value(wrapped["vehicle"].clone()).unwrap();
    assert_eq!(vehicle.flight, Some(FlightVehicle::slocum(FlightTier::SteadyFlight)));
}

/// With a common Slocum pump (±200 cm³) the glider's yo averages 0.286 m/s, and preflight
/// refuses the 60 h CSF mission by that speed, as it refuses a kinematic horizon.
#[test]
fn preflight_bounds_a_flight_tier_horizon_by_the_speed_the_trim_flies() {
    let episode = Episode::from_json(PACK).unwrap();
    let mut mission = episode
        .mission()
        .clone()
        .with_dive(DivePreset::Fixed)
        .with_flight(FlightTier::SteadyFlight);
    assert!(episode.preflight(&mission).is_ok(), "the benchmark trim is feasible");
    mission.fleet[0].vehicle.flight.as_mut().unwrap().pump_cc = 200.;
    let mission = mission.with_flown_speeds();
    let e = episode.preflight(&mission).unwrap_err().to_string();
    assert!(e.contains("lower bound 72.054 h") && e.contains("at 0.2856 m/s"), "{e}");
}
