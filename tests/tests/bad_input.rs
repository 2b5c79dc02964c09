//! Bad input gets a typed error that names the problem, never a panic; and the preflight
//! numbers agree with geographiclib.

use geographiclib_rs::{Geodesic, InverseGeodesic};
use glider_core::foundation::geo::GeoPoint;
use glider_core::pipeline::episode::{Episode, EpisodeError, PreflightError};
use glider_core::pipeline::run::{ExperimentError, RunOptions, run_plan, run_planner};
use glider_core::planning::planners::{Direct, Planner};
use glider_core::vehicle::mission::MissionError;
use glider_core::vehicle::plan::PlannerRef;
use glider_core::vehicle::plan::{FleetPlan, PlanError};

fn preflight_err(edit: impl FnOnce(&mut glider_core::vehicle::mission::MissionSpec)) -> PreflightError {
    let ep = glider_tests::csf();
    let mut m = ep.mission().clone();
    edit(&mut m);
    ep.preflight(&m).unwrap_err()
}

#[test]
fn preflight_reports_separation_and_lower_bound_like_geographiclib() {
    let ep = glider_tests::csf();
    let p = &ep.preflight(ep.mission()).unwrap()[0];
    let g = &ep.mission().fleet[0];
    let s12: f64 = Geodesic::wgs84().inverse(
        g.deployment.lat_deg,
        g.deployment.lon_deg,
        g.recovery.lat_deg,
        g.recovery.lon_deg,
    );
    assert!(
        (p.separation_km * 1000.0 - s12).abs() < 1e-3,
        "{} vs {s12}",
        p.separation_km
    );
    assert!((p.lower_bound_h - s12 / 0.42 / 3600.0).abs() < 1e-6);
    assert!((p.slack_h - (60.0 - p.lower_bound_h)).abs() < 1e-9);
}

#[test]
fn a_12_hour_horizon_is_refused_with_the_lower_bound() {
    let e = preflight_err(|m| m.clock.horizon_s = 12.0 * 3600.0);
    let PreflightError::HorizonTooShort {
        lower_bound_h,
        separation_km,
        ..
    } = &e
    else {
        panic!("{e}")
    };
    assert!(*lower_bound_h > 48.0 && *separation_km > 74.0);
    let msg = e.to_string();
    assert!(msg.contains("12.000 h") && msg.contains("lower bound"), "{msg}");
}

#[test]
fn non_finite_coordinates_name_the_field() {
    let e = preflight_err(|m| m.fleet[0].deployment.lon_deg = f64::NAN);
    assert!(
        matches!(&e, PreflightError::Mission(MissionError::BadPoint { field, .. }) if field == "fleet[0].deployment"),
        "{e}"
    );
    let e = preflight_err(|m| m.fleet[0].recovery.lat_deg = f64::INFINITY);
    assert!(e.to_string().contains("fleet[0].recovery"), "{e}");
}

#[test]
fn deployment_on_land_is_refused() {
    // North of Pensacola, where ETOPO5 has land; and north of the mission grid.
    for (p, expected) in [
        (GeoPoint::new(-87.70, 30.50), "on land"),
        (GeoPoint::new(-87.50, 30.70), "outside the bathymetry grid"),
    ] {
        let e = preflight_err(|m| m.fleet[0].deployment = p);
        match &e {
            PreflightError::PointNotInWater { which, class, .. } => {
                assert_eq!((*which, *class), ("deployment", expected))
            }
            other => panic!("unexpected {other}"),
        }
    }
}

#[test]
fn an_unknown_sensor_variable_is_refused() {
    let e = preflight_err(|m| m.observation.variable = "salinity".into());
    let msg = e.to_string();
    assert!(msg.contains("salinity") && msg.contains("temperature"), "{msg}");
}

#[test]
fn zero_or_negative_speed_and_an_empty_fleet_are_refused() {
    for speed in [0.0, -0.42, f64::NAN] {
        let e = preflight_err(|m| m.fleet[0].vehicle.speed_mps = speed);
        assert!(e.to_string().contains("fleet[0].vehicle.speed_mps"), "{e}");
    }
    let e = preflight_err(|m| m.fleet.clear());
    assert_eq!(e, PreflightError::Mission(MissionError::EmptyFleet));
}

/// CSF, its mission, and `direct`'s plan for its glider, to be spoilt by a test.
fn direct_plan() -> (
    Episode,
    glider_core::vehicle::mission::MissionSpec,
    glider_core::vehicle::plan::Plan,
) {
    let ep = glider_tests::csf();
    let mission = ep.mission().clone();
    let segments = ep.segmentation(&mission).unwrap();
    let plan = Direct
        .plan(&ep.planner_view(&mission, &segments), &mission.fleet[0], 0)
        .unwrap();
    (ep, mission, plan)
}

/// A hand-made plan's planner.
fn manual() -> PlannerRef {
    PlannerRef {
        id: "manual".into(),
        version: "1".into(),
        seed: 0,
    }
}

#[test]
fn a_plan_across_land_is_refused_by_default() {
    let (ep, mission, mut plan) = direct_plan();
    // A detour to a waypoint ashore, north of Pensacola.
    plan.waypoints.insert(
        1,
        glider_core::vehicle::plan::Waypoint {
            lon_deg: -87.70,
            lat_deg: 30.50,
            acceptance_radius_m: 500.0,
            dwell_s: 0.0,
        },
    );
    let who = manual();
    let e = run_plan(
        &ep,
        mission.clone(),
        FleetPlan {
            plans: vec![plan.clone()],
        },
        who.clone(),
        RunOptions::default(),
    )
    .expect_err("refused");
    assert!(
        matches!(
            e,
            ExperimentError::Plan(PlanError::WaypointNotInOcean {
                index: 1,
                ref class,
                ..
            }) if class == "on land"
        ),
        "{e}"
    );
    // Flown anyway, the crossing becomes a hard violation in the result.
    let flown = run_plan(
        &ep,
        mission,
        FleetPlan { plans: vec![plan] },
        who,
        RunOptions {
            check_plan: false,
            ..RunOptions::default()
        },
    )
    .unwrap();
    assert_eq!(flown.metrics.operational.hard_violations, 1);
    assert!(!flown.metrics.operational.recovered);
}

#[test]
fn an_absurd_acceptance_radius_is_refused_by_its_waypoint() {
    let (ep, mission, mut plan) = direct_plan();
    plan.waypoints[0].acceptance_radius_m = 1e308;
    let who = manual();
    // With the land and no-go check off too: that check is about where, not these values.
    for check_plan in [true, false] {
        let options = RunOptions {
            check_plan,
            ..RunOptions::default()
        };
        let fleet = FleetPlan {
            plans: vec![plan.clone()],
        };
        let e = run_plan(&ep, mission.clone(), fleet, who.clone(), options).unwrap_err();
        assert!(
            matches!(&e, ExperimentError::Plan(PlanError::BadWaypoint { index: 0, reason, .. })
                if reason == "acceptance_radius_m = 1e308 is over 100 km: the waypoint would count as reached from across the mission"),
            "{e}"
        );
    }
}

#[test]
fn corrupt_and_truncated_episodes_are_refused() {
    let text = glider_tests::CSF_PACK;
    assert!(matches!(
        Episode::from_json(&text[..text.len() / 2]),
        Err(EpisodeError::Parse(_))
    ));
    assert!(matches!(
        Episode::from_json("{\"format\": 7}"),
        Err(EpisodeError::Parse(_))
    ));
    let wrong = text.replacen("glider-range-episode/1", "glider-range-episode/99", 1);
    assert!(matches!(Episode::from_json(&wrong), Err(EpisodeError::Format(_))));
    // Absurd dimensions: a grid claiming far more cells than it carries.
    let absurd = text.replacen("\"len\":146", "\"len\":999999999", 1);
    let e = Episode::from_json(&absurd).unwrap_err();
    assert!(
        e.to_string().contains("cells") || e.to_string().contains("values"),
        "{e}"
    );
}

#[test]
fn misspelt_episode_members_are_refused_by_path() {
    let mut pack: serde_json::Value = serde_json::from_str(glider_tests::CSF_PACK).unwrap();
    pack["mission"]["observation"]["noise_sd"] = 0.05.into();
    let e = Episode::from_json(&pack.to_string()).unwrap_err();
    assert!(
        matches!(&e, EpisodeError::UnknownField { path, expected }
            if path == "mission.observation.noise_sd" && expected.contains("`noise_std`")),
        "{e:?}"
    );
    assert!(
        e.to_string().contains("`mission.observation.noise_sd` is not a field"),
        "{e}"
    );
    let mut pack: serde_json::Value = serde_json::from_str(glider_tests::CSF_PACK).unwrap();
    pack["mission"]["fleet"][0]["vehicle"]["speeed_mps"] = 0.3.into();
    let e = Episode::from_json(&pack.to_string()).unwrap_err();
    assert!(
        matches!(&e, EpisodeError::UnknownField { path, .. } if path == "mission.fleet[0].vehicle.speeed_mps"),
        "{e:?}"
    );
    // Inside internally tagged enums too, where `serde` buffers the members first: the
    // currents' generator and a variant with no fields of its own.
    let mut pack: serde_json::Value = serde_json::from_str(glider_tests::CSF_PACK).unwrap();
    pack["currents"] = serde_json::json!({"mode": "analytic", "field": {"generator": "uniform", "u_mps": 0.1, "v_mps": 0.0, "w_mps": 1.0}});
    let e = Episode::from_json(&pack.to_string()).unwrap_err();
    assert!(
        matches!(&e, EpisodeError::UnknownField { path, .. } if path == "currents.field.w_mps"),
        "{e:?}"
    );
    pack["currents"] = serde_json::json!({"mode": "off", "field": {}});
    let e = Episode::from_json(&pack.to_string()).unwrap_err();
    assert!(
        matches!(&e, EpisodeError::UnknownField { path, expected } if path == "currents.field" && expected == "there are no fields"),
        "{e:?}"
    );
    // A value of the wrong shape is named by its path too.
    let mut pack: serde_json::Value = serde_json::from_str(glider_tests::CSF_PACK).unwrap();
    pack["mission"]["clock"]["horizon_s"] = "long".into();
    let e = Episode::from_json(&pack.to_string()).unwrap_err().to_string();
    assert!(e.contains("`mission.clock.horizon_s`"), "{e}");
}

#[test]
fn unknown_planner_lists_the_available_ones() {
    let e = glider_core::planning::planners::by_id("teleport").err().unwrap();
    assert!(e.to_string().contains("teleport") && e.to_string().contains("direct"));
    let ep = glider_tests::csf();
    assert!(run_planner(&ep, &Direct, 1, RunOptions::default()).is_ok());
}

#[test]
fn truncated_and_corrupt_netcdf_are_refused() {
    let read = |name: &str, bytes: &[u8]| {
        glider_formats::read_bathymetry(name, bytes.to_vec(), &Default::default(), "").map(|_| ())
    };
    let bytes = glider_tests::GOM_ETOPO5;
    let e = read("cut.nc", &bytes[..bytes.len() / 3]).unwrap_err();
    assert!(
        e.to_string().contains("cut.nc") && e.to_string().contains("elevation"),
        "{e}"
    );
    let mut bad = bytes.to_vec();
    bad[0] = b'X';
    let e = read("magic.nc", &bad).unwrap_err();
    assert!(e.to_string().contains("magic.nc"), "{e}");
    // A header claiming 2^30 latitudes: the variables' data would overlap, which
    // netCDF-C rejects too; refused before anything is allocated.
    let mut huge = bytes.to_vec();
    let at = huge.windows(8).position(|w| w == b"lat\0\0\0\0\x9d").unwrap() + 4;
    huge[at..at + 4].copy_from_slice(&(1u32 << 30).to_be_bytes());
    let e = read("huge.nc", &huge).unwrap_err();
    assert!(
        e.to_string().contains("huge.nc") && e.to_string().contains("corrupt header"),
        "{e}"
    );
    let ov = glider_formats::import::Overrides {
        variable: Some("salinity".into()),
        ..Default::default()
    };
    let e = glider_formats::read_bathymetry("gom_etopo5.nc", bytes.to_vec(), &ov, "").unwrap_err();
    assert!(
        e.to_string().contains("salinity") && e.to_string().contains("elevation"),
        "{e}"
    );
}

/// Regression: `inspect` once described a NetCDF-4 file cut short as an empty file with a
/// note (and the CLI exited 0); a truncated file is an error that says so.
#[test]
fn inspect_refuses_a_truncated_netcdf4_file() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/formats/conformance/gom_etopo5_nc4.nc");
    let bytes = std::fs::read(path).unwrap();
    for cut in [3000, bytes.len() / 2, bytes.len() - 100] {
        let err =
            glider_formats::inspect::inspect_bytes("cut.nc", bytes[..cut].to_vec(), glider_formats::Limits::default())
                .expect_err("a truncated file is refused");
        let text = err.to_string();
        assert!(text.contains("cut.nc") && text.contains("truncated"), "{cut}: {text}");
    }
}

#[test]
fn a_truncated_dac_profile_is_named_truncated_not_a_file_without_glider_variables() {
    let path = glider_testdata::or_skip!(glider_testdata::shared("glider/profile.nc"));
    let bytes = std::fs::read(path).unwrap();
    let whole =
        glider_formats::netcdf::NetCdf::from_bytes("profile.nc", bytes.clone(), glider_formats::Limits::default())
            .unwrap();
    glider_formats::import::glider_dac::import_glider_dac(&whole).expect("the whole profile reads");
    let half = bytes.len() / 2;
    let err =
        glider_formats::netcdf::NetCdf::from_bytes("cut.nc", bytes[..half].to_vec(), glider_formats::Limits::default())
            .map_err(|e| e.to_string())
            .and_then(|nc| {
                glider_formats::import::glider_dac::import_glider_dac(&nc)
                    .map(drop)
                    .map_err(|e| e.to_string())
            })
            .expect_err("a cut profile is refused");
    assert!(err.contains("cut.nc") && err.contains("truncated"), "{err}");
    assert!(!err.contains("no glider time/lat/lon"), "{err}");
}

/// An 80-byte classic file whose header declares a 2^31-element variable is named truncated
/// (not described with a note), and infinite statistics print as such in JSON.
#[test]
fn a_classic_header_claiming_more_data_than_the_file_holds_is_truncated() {
    fn name(out: &mut Vec<u8>, s: &str) {
        out.extend((s.len() as i32).to_be_bytes());
        out.extend(s.as_bytes());
        out.extend(std::iter::repeat_n(0u8, (4 - s.len() % 4) % 4));
    }
    let be = |v: i32| v.to_be_bytes();
    let mut h = b"CDF\x01".to_vec();
    h.extend(be(0)); // numrecs
    h.extend(be(10));
    h.extend(be(1)); // one dimension
    name(&mut h, "x");
    h.extend(be(i32::MAX));
    h.extend(be(0));
    h.extend(be(0)); // no global attributes
    h.extend(be(11));
    h.extend(be(1)); // one variable
    name(&mut h, "v");
    h.extend(be(1));
    h.extend(be(0)); // over dimension 0
    h.extend(be(0));
    h.extend(be(0)); // no attributes
    h.extend(be(5)); // float
    h.extend(be(i32::MAX & !3)); // vsize
    let begin = h.len() as i32 + 4;
    h.extend(be(begin));
    assert_eq!(h.len(), 80);
    let e = glider_formats::inspect::inspect_bytes("big.nc", h, Default::default()).unwrap_err();
    assert!(
        e.to_string().contains("big.nc: the file is truncated (80 bytes)") && e.to_string().contains("`v`"),
        "{e}"
    );
}

/// A file of no known format says what it holds (its first bytes, or that it is empty) and
/// which formats would have been read.
#[test]
fn an_unknown_or_empty_file_is_named_for_what_it_is() {
    let inspect = |bytes: &[u8]| {
        glider_formats::inspect::inspect_bytes("x.bin", bytes.to_vec(), Default::default())
            .unwrap_err()
            .to_string()
    };
    let e = inspect(b"");
    assert!(e.starts_with("x.bin: unknown format (the file is empty)"), "{e}");
    let e = inspect(b"hello, glider");
    assert!(e.contains("(first bytes 68656c6c6f2c20676c69)"), "{e}");
    assert!(e.contains("GeoTIFF or a Slocum binary"), "{e}");
}

/// A seeded family refuses a forecast error level outside 0–10, NaN included, in every door
/// (the CLI's bench checked it; Python flew `-1`), and a family without a forecast too.
#[test]
fn a_familys_forecast_error_level_is_checked() {
    use glider_core::pipeline::families::build;
    let bathymetry = glider_tests::gom_bathymetry();
    for (family, e) in [
        ("csf-forecast", -1.0),
        ("dse-forecast", f64::NAN),
        ("csf-seeded", 1e6),
        ("csf-forecast", f64::INFINITY),
    ] {
        let err = build(family, 1, e, &bathymetry).expect_err("refused").to_string();
        assert!(
            err.contains(&format!("forecast error level {e} must be between 0 and 10")),
            "{family} {e}: {err}"
        );
    }
    build("csf-forecast", 1, 0.0, &bathymetry).expect("a perfect forecast");
    build("csf-forecast", 1, 10.0, &bathymetry).expect("the largest level");
}
