//! Known answers for the replay: a deployment the engine flew itself under a known uniform
//! current is recovered by persistence and by a gridded file, a waypoint switch mid-dive
//! is followed, and the held-out speed fit finds the speed that made the data.

use super::fit::fit_speed;
use super::*;
use crate::foundation::grid::{Axes4, PointsAxis, RegularAxis, SupportPolicy};

const T0: f64 = 1_655_231_388.8;
const CURRENT: [f64; 2] = [0.12, -0.07];

fn segment(index: usize, start: Fix, duration_s: f64, steering: Steering) -> Segment {
    Segment {
        deployment: "synthetic".into(),
        index,
        start,
        end: Fix {
            t_unix_s: start.t_unix_s + duration_s,
            ..start
        },
        dive_start_unix_s: start.t_unix_s + 120.0,
        max_depth_m: 150.0,
        steering,
        persistence_mps: None,
    }
}

fn ground() -> Ground {
    Ground::open_water(BoundingBox::new(-123.6, 48.5, -123.3, 48.8).unwrap(), 400.0).unwrap()
}

fn kinematic(speed_mps: f64) -> Vehicle {
    Vehicle {
        tier: FlightTier::Kinematic,
        speed_mps: Some(speed_mps),
    }
}

/// Three dives, each ending where the engine put it under `CURRENT`, each carrying the
/// current "reported" at its start (the previous dive's, here the same uniform one).
fn synthetic_deployment(speed_mps: f64) -> Vec<Segment> {
    let g = ground();
    let mut start = Fix {
        t_unix_s: T0,
        lat_deg: 48.65,
        lon_deg: -123.47,
    };
    let mut out = Vec::new();
    for (k, heading_deg) in [200.0, 20.0, 290.0, 110.0].into_iter().enumerate() {
        let steering = Steering::Heading {
            heading_deg,
            source: SteeringSource::MeasuredHeading,
        };
        let mut s = segment(k, start, 5400.0 + 900.0 * k as f64, steering);
        let truth = replay(&s, &g, Forcing::Uniform(CURRENT), kinematic(speed_mps)).unwrap();
        s.end = Fix {
            t_unix_s: s.end.t_unix_s,
            lat_deg: truth.predicted.lat_deg,
            lon_deg: truth.predicted.lon_deg,
        };
        s.persistence_mps = (k > 0).then_some(CURRENT);
        start = Fix {
            t_unix_s: s.end.t_unix_s + 600.0,
            ..s.end
        };
        out.push(s);
    }
    out
}

fn uniform_file() -> GriddedCurrent {
    let geometry = GridGeometry {
        lon: RegularAxis::new("lon", -124.0, 0.25, 9).unwrap(),
        lat: RegularAxis::new("lat", 48.0, 0.25, 9).unwrap(),
    };
    let axes = Axes4 {
        time_s: PointsAxis::new("time", vec![0.0, 86_400.0]).unwrap(),
        depth_m: PointsAxis::new("depth", vec![0.0, 500.0]).unwrap(),
        geometry,
    };
    let n = 2 * 2 * 81;
    GriddedCurrent::new(
        axes,
        vec![CURRENT[0] as f32; n],
        vec![CURRENT[1] as f32; n],
        SupportPolicy::default(),
        Provenance::generator("uniform", &CURRENT),
    )
    .unwrap()
}

#[test]
fn persistence_and_file_recover_a_known_uniform_current() {
    let g = ground();
    let file = uniform_file();
    let epoch_unix_s = T0 - 3600.0;
    for s in synthetic_deployment(0.3) {
        let v = kinematic(0.3);
        let still = replay(&s, &g, Forcing::None, v).unwrap();
        let drift_m = libm::hypot(CURRENT[0], CURRENT[1]) * s.duration_s();
        assert!(
            (still.error_m - drift_m).abs() < 0.01 * drift_m,
            "{}: still water misses by the drift, {} vs {drift_m}",
            s.label(),
            still.error_m
        );
        if let Some(c) = s.persistence_mps {
            let p = replay(&s, &g, Forcing::Uniform(c), v).unwrap();
            assert!(p.error_m < 1e-6, "{}: persistence {} m", s.label(), p.error_m);
        }
        let f = replay(
            &s,
            &g,
            Forcing::Field {
                field: &file,
                epoch_unix_s,
            },
            v,
        )
        .unwrap();
        // The file stores f32: 0.12 m/s to 1e-8 m/s, a few micrometres over the dive.
        assert!(f.error_m < 1e-3, "{}: file {} m", s.label(), f.error_m);
        assert_eq!(f.status, VehicleStatus::HorizonReached);
    }
}

#[test]
fn a_held_out_fit_finds_the_speed_that_made_the_data() {
    let segs = synthetic_deployment(0.27);
    let fit: Vec<&Segment> = segs.iter().take(3).collect();
    let u = fit_speed(&fit, &ground(), |_| Some(Forcing::Uniform(CURRENT)))
        .unwrap()
        .unwrap();
    assert!((u - 0.27).abs() < 1e-3, "fitted {u}");
    let too_few = fit_speed(&fit[..2], &ground(), |_| Some(Forcing::Uniform(CURRENT))).unwrap();
    assert_eq!(too_few, None, "two segments are too few to fit on");
}

#[test]
fn a_waypoint_switch_mid_dive_is_followed() {
    let g = ground();
    let start = Fix {
        t_unix_s: T0,
        lat_deg: 48.65,
        lon_deg: -123.47,
    };
    let frame = crate::foundation::geo::LocalFrame::new(start.point().to_lonlat("start").unwrap());
    let first = frame.from_local(0.0, 500.0).to_geo();
    let second = frame.from_local(1000.0, 500.0).to_geo();
    let both = Steering::Waypoints {
        points: vec![first, second],
    };
    let mut s = segment(0, start, 4000.0, both);
    s.dive_start_unix_s = T0;
    let r = replay(&s, &g, Forcing::None, kinematic(0.25)).unwrap();
    // 1000 m flown: 400 m north to the first acceptance circle, then 600 m toward the
    // second waypoint from there (turn-rate limits make the corner a few metres wide).
    let (x, y) = frame.to_local(r.predicted.to_lonlat("p").unwrap());
    let (bx, by) = (1000.0f64, 100.0f64);
    let k = 600.0 / libm::hypot(bx, by);
    let (ex, ey) = (bx * k, 400.0 + by * k);
    assert!(
        libm::hypot(x - ex, y - ey) < 30.0,
        "at ({x:.0}, {y:.0}), expected ({ex:.0}, {ey:.0})"
    );
    // Past its last known waypoint the glider flies on along the last leg, not parks.
    let only_first = Steering::Waypoints { points: vec![first] };
    let mut s1 = segment(0, start, 4000.0, only_first);
    s1.dive_start_unix_s = T0;
    let one = replay(&s1, &g, Forcing::None, kinematic(0.25)).unwrap();
    let (x1, y1) = frame.to_local(one.predicted.to_lonlat("p").unwrap());
    assert!(
        libm::hypot(x1, y1 - 1000.0) < 30.0,
        "on along the leg: ({x1:.0}, {y1:.0})"
    );
}

#[test]
fn a_segment_that_ends_before_it_starts_is_refused() {
    let start = Fix {
        t_unix_s: T0,
        lat_deg: 48.65,
        lon_deg: -123.47,
    };
    let s = segment(
        3,
        start,
        -10.0,
        Steering::Heading {
            heading_deg: 0.0,
            source: SteeringSource::CommandedHeading,
        },
    );
    let e = replay(&s, &ground(), Forcing::None, kinematic(0.3)).unwrap_err();
    assert!(
        e.to_string().contains("synthetic#3") && e.to_string().contains("not after"),
        "{e}"
    );
}

/// A held heading is flown as that heading: in still water the endpoint bears it from the
/// start (to 0.02°, the geodesic against the engine's local metric over 2 km) at the
/// vehicle's speed times the duration, at 48° N where a far target placed along a geodesic
/// bent the track by up to 2.5°.
#[test]
fn a_held_heading_is_flown_as_that_heading() {
    let start = Fix {
        t_unix_s: T0,
        lat_deg: 48.65,
        lon_deg: -123.47,
    };
    for heading_deg in [0.0, 45.0, 110.0, 200.0, 290.0, 330.0] {
        let steering = Steering::Heading {
            heading_deg,
            source: SteeringSource::MeasuredHeading,
        };
        let mut s = segment(0, start, 4800.0, steering);
        s.dive_start_unix_s = T0;
        let r = replay(&s, &ground(), Forcing::None, kinematic(0.3)).unwrap();
        let g = geodesic::inverse(
            start.point().to_lonlat("a").unwrap(),
            r.predicted.to_lonlat("b").unwrap(),
        )
        .unwrap();
        let off = (g.azimuth1_rad.to_degrees() - heading_deg + 540.0).rem_euclid(360.0) - 180.0;
        assert!(off.abs() < 0.02, "heading {heading_deg}: flown {off} off");
        assert!((g.distance_m - 0.3 * 4800.0).abs() < 1.0, "{}", g.distance_m);
    }
}
