//! The deployment rules on hand-made sensor series (the real files are checked against
//! dbdreader in tests/gliderflight/check_audit.py).

use super::*;

fn series(v: &[(f64, f64)]) -> Series {
    Series(v.to_vec())
}

fn nav() -> Navigation {
    Navigation {
        depth: series(&[
            (0.0, 0.0),
            (100.0, 0.5),
            (200.0, 10.0),
            (1500.0, 60.0),
            (2900.0, 8.0),
            (3000.0, 0.2),
            (3100.0, 30.0),
        ]),
        fixes: vec![],
        waypoints: vec![],
        c_heading: Series::default(),
        m_heading: Series::default(),
        water: vec![],
    }
}

#[test]
fn a_waypoint_switch_mid_dive_gives_both_waypoints_in_order() {
    let mut n = nav();
    n.waypoints = vec![
        (50.0, 48.6, -123.5),
        (60.0, 48.6, -123.5),
        (1200.0, 48.7, -123.4),
        (5000.0, 49.0, -123.0),
    ];
    let Some(Steering::Waypoints { points }) = n.steering(200.0, 2900.0, f64::NEG_INFINITY) else {
        panic!("waypoint steering expected");
    };
    assert_eq!(points, vec![GeoPoint::new(-123.5, 48.6), GeoPoint::new(-123.4, 48.7)]);
}

#[test]
fn commanded_heading_is_weighted_by_how_long_it_was_held() {
    let mut n = nav();
    n.c_heading = series(&[(0.0, 0.0), (1000.0, core::f64::consts::FRAC_PI_2)]);
    n.m_heading = series(&[(500.0, 3.0)]);
    let Some(Steering::Heading { heading_deg, source }) = n.steering(0.0, 4000.0, f64::NEG_INFINITY) else {
        panic!("heading steering expected");
    };
    assert_eq!(source, SteeringSource::CommandedHeading);
    assert!(
        (heading_deg - libm::atan2(3.0, 1.0).to_degrees()).abs() < 1e-9,
        "{heading_deg}"
    );
}

#[test]
fn measured_heading_is_the_fallback_and_wraps_north() {
    let mut n = nav();
    n.m_heading = series(&[(300.0, rad(350.0)), (400.0, rad(10.0)), (5000.0, rad(180.0))]);
    let Some(Steering::Heading { heading_deg, source }) = n.steering(200.0, 2900.0, f64::NEG_INFINITY) else {
        panic!("heading steering expected");
    };
    assert_eq!(source, SteeringSource::MeasuredHeading);
    assert!(heading_deg.min(360.0 - heading_deg) < 1e-9, "{heading_deg}");
    assert!(
        nav().steering(200.0, 2900.0, f64::NEG_INFINITY).is_none(),
        "no steering at all: no segment"
    );
}

/// A glider's files of two deployments are read together: a waypoint or commanded heading
/// the earlier one logged is not in force in the later one (the 2016 bass dives were once
/// steered by a 2014 `c_heading`).
#[test]
fn commands_of_an_earlier_deployment_are_not_in_force() {
    let mut n = nav();
    n.waypoints = vec![(-9e7, 27.0, -83.0)];
    n.c_heading = series(&[(-9e7, 1.0)]);
    n.m_heading = series(&[(300.0, rad(90.0))]);
    let since = -DEPLOYMENT_GAP_S;
    let Some(Steering::Heading { heading_deg, source }) = n.steering(200.0, 2900.0, since) else {
        panic!("heading steering expected");
    };
    assert_eq!(source, SteeringSource::MeasuredHeading);
    assert!((heading_deg - 90.0).abs() < 1e-9);
    // Without the bound the stale waypoint would steer.
    assert!(matches!(
        n.steering(200.0, 2900.0, f64::NEG_INFINITY),
        Some(Steering::Waypoints { .. })
    ));
    // A waypoint logged within the deployment, before the dive, is in force.
    n.waypoints.push((100.0, 48.7, -123.4));
    let Some(Steering::Waypoints { points }) = n.steering(200.0, 2900.0, since) else {
        panic!("waypoint steering expected");
    };
    assert_eq!(points, vec![GeoPoint::new(-123.4, 48.7)]);
}

fn rad(deg: f64) -> f64 {
    deg.to_radians()
}

fn fix(t: f64, lat: f64) -> Fix {
    Fix {
        t_unix_s: t,
        lat_deg: lat,
        lon_deg: -123.5,
    }
}

#[test]
fn segments_need_a_dive_and_persistence_is_the_previous_report() {
    let mut n = nav();
    n.depth = series(&[
        (10.0, 0.0),
        (50.0, 20.0),
        (90.0, 0.0),
        (130.0, 0.0),
        (150.0, 1.0),
        (200.0, 30.0),
        (300.0, 0.0),
        (400.0, 25.0),
        (500.0, 0.0),
    ]);
    n.m_heading = series(&[(50.0, 1.0), (200.0, 1.0), (400.0, 1.0)]);
    // Reported at 105 (after the first dive), at 180 (logged mid-dive: a value from a
    // surfacing, never from this dive), at 320 (after the second), at 510 (the third's own).
    n.water = vec![
        (105.0, 0.1, 0.0),
        (180.0, 0.15, 0.0),
        (320.0, 0.2, 0.0),
        (510.0, 0.3, 0.0),
    ];
    let fixes = [
        fix(0.0, 48.6),
        fix(100.0, 48.61),
        fix(120.0, 48.62),
        fix(310.0, 48.63),
        fix(505.0, 48.64),
    ];
    let s = segments("d", &fixes, &n);
    assert_eq!(s.len(), 3, "the 100-120 s pair has no dive");
    assert_eq!(
        (s[1].start.t_unix_s, s[1].end.t_unix_s, s[1].dive_start_unix_s),
        (120.0, 310.0, 200.0)
    );
    assert_eq!(s[0].persistence_mps, None, "a deployment's first segment has none");
    assert_eq!(
        s[1].persistence_mps,
        Some([0.15, 0.0]),
        "the last logged before the dive's last deep sample"
    );
    assert_eq!(s[2].persistence_mps, Some([0.2, 0.0]), "never the segment's own (0.3)");
    assert_eq!(s[1].max_depth_m, 30.0);
}

#[test]
fn glider_names_come_from_file_names() {
    assert_eq!(glider_name("usf-bass-2014-048-1-0.sbd"), "usf-bass");
    assert_eq!(glider_name("dir/rosie_713-2019-166-0-156.sbd"), "rosie_713");
    assert_eq!(glider_name("maria-997-2022-164-7-0.sbd"), "maria-997");
    assert_eq!(stamp(1_655_231_388.8), "20220614T1829");
}

#[test]
fn fix_csvs_read_the_tamu_layout_and_headed_files() {
    let tamu = "GERG,unit_307,\"-93.4882,29.1417,0\",-93.4882,29.1417,0.0,0.0,0.0,2014/07/11 19:38:13\n";
    let f = read_fix_csv("t.csv", tamu).unwrap();
    assert_eq!(
        (f[0].lat_deg, f[0].lon_deg, f[0].t_unix_s),
        (29.1417, -93.4882, 1_405_107_493.0)
    );
    let headed = "Latitude,longitude,time\n29.5,-93.0,2014-07-11T20:00:00Z\n29.4,-93.1,1405100000\n";
    let f = read_fix_csv("h.csv", headed).unwrap();
    assert_eq!(f.len(), 2);
    assert_eq!(f[0].t_unix_s, 1_405_100_000.0, "sorted by time");
    let e = read_fix_csv("h.csv", "lat,lon,time\n95,0,0\n").unwrap_err();
    assert!(
        e.to_string().contains("h.csv line 2") && e.to_string().contains("not on Earth"),
        "{e}"
    );
    let erddap = "trajectory,glider,platform,wmo,instrument,project,institution,source,time,latitude,longitude\n\
        ,,,,,,,,UTC,degrees_north,degrees_east\n\
        t1,ru29,p,,i,pr,in,s,2014-01-01T09:42:00Z,40.1,-72.3\n";
    let f = read_fix_csv("e.csv", erddap).unwrap();
    assert_eq!(
        (f.len(), f[0].lat_deg),
        (1, 40.1),
        "eleven columns, the units row skipped"
    );
    let e = read_fix_csv("h.csv", "lat,lon,time\n29,-93,NaN\n").unwrap_err();
    assert!(e.to_string().contains("`NaN` is not a time"), "{e}");
    let e = read_fix_csv("h.csv", "lat,lon\n").unwrap_err();
    assert!(e.to_string().contains("no time/time_utc/timestamp column"), "{e}");
}

#[test]
fn science_files_alone_are_refused_by_name() {
    let e = read_slocum_deployments(&[("a.tbd".into(), vec![1, 2, 3])], &|_| None).unwrap_err();
    assert_eq!(e, DeploymentError::NoFlightFiles(1));
    let e = read_slocum_deployments(&[("a.sbd".into(), b"junk".to_vec())], &|_| None).unwrap_err();
    assert!(matches!(e, DeploymentError::Slocum(SlocumError::NotDbd { .. })), "{e}");
}

#[test]
fn a_fix_logged_at_depth_is_a_repeat_or_the_surfacing_logged_late() {
    let depth = series(&[
        (0.0, 0.0),
        (50.0, 0.3),
        (100.0, 0.1),
        (160.0, 8.0),
        (400.0, 0.2),
        (460.0, 12.0),
    ]);
    let pairs = [
        (10.0, 48.60, -123.5),
        // Logged at 8 m with a new position: the fix taken before the dive, timed at 100 s.
        (160.0, 48.61, -123.5),
        (400.0, 48.62, -123.5),
        // Logged at 12 m repeating the last position: no fix.
        (460.0, 48.62, -123.5),
        (470.0, 95.0, -123.5),
    ];
    let f = surface_fixes(&pairs, &depth);
    let got: Vec<(f64, f64)> = f.iter().map(|x| (x.t_unix_s, x.lat_deg)).collect();
    assert_eq!(got, vec![(10.0, 48.60), (100.0, 48.61), (400.0, 48.62)]);
}
