//! `glider-range audit` end to end on the real deployments in ../shared/data/glider (not
//! committed; skipped with a message without it): the per-deployment summary against the
//! committed expected values in tests/data/audit/expected.json (counts exact, errors and
//! speeds within [`TOLERANCE_M`] and [`TOLERANCE_MPS`]: the run is deterministic, the
//! tolerance only absorbs last-bit differences between platforms). Regenerate that file
//! with `GLIDER_AUDIT_BLESS=1 cargo test -p glider_cli --test audit`, only in a commit that
//! says why. A current written as a NetCDF file (uniform in space, growing in time) gives
//! through the importer exactly what the same field given to the engine at the same UTC
//! times gives; bad inputs fail by name.
//! (The segments themselves are checked against dbdreader in tests/gliderflight/check_audit.py.)

mod common;
use common::{glider_range, scratch};

use std::path::{Path, PathBuf};

use glider_core::foundation::geo::BoundingBox;
use glider_core::pipeline::field_audit::{Forcing, Ground, Segment, Vehicle, replay};
use glider_core::vehicle::flight::vehicle::FlightTier;
use netcdf_writer::{NcAttrValue, NcFileBuilder, NcWriteOptions};
use serde_json::{Value, json};

const TOLERANCE_M: f64 = 0.5;
const TOLERANCE_MPS: f64 = 1e-4;
/// The test file's northward current (m/s); the eastward one is [`EAST_AT`].
const NORTH_MPS: f32 = -0.05;

fn audit(paths: &[&Path], extra: &[&str], out: &Path) -> Value {
    let mut args: Vec<String> = vec!["audit".into()];
    args.extend(paths.iter().map(|p| p.display().to_string()));
    args.extend([
        "--out".into(),
        out.display().to_string(),
        "--resamples".into(),
        "1000".into(),
    ]);
    args.extend(extra.iter().map(|s| (*s).to_string()));
    let o = glider_range(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_str(&std::fs::read_to_string(out.join("audit.json")).unwrap()).unwrap()
}

/// What the expected file keeps of a deployment: counts, fitted speeds, per variant and
/// hypothesis the median error and the improved/worsened counts.
fn digest(d: &Value) -> Value {
    let s = &d["summary"];
    let mut medians = serde_json::Map::new();
    let mut pairs = serde_json::Map::new();
    for (variant, per) in s.as_object().unwrap() {
        if variant == "later-half" {
            for h in ["no-current", "persistence", "file"] {
                let k = &per[h]["kinematic_spread"];
                if !k.is_null() {
                    medians.insert(
                        format!("later-half-kinematic/{h}"),
                        json!({"n": k["n"], "median_m": k["median_m"]["estimate"]}),
                    );
                }
                let p = &per[h]["fitted_vs_kinematic"];
                if !p.is_null() {
                    pairs.insert(
                        format!("later-half/fitted-vs-kinematic/{h}"),
                        json!([p["improved"], p["worsened"], p["n"]]),
                    );
                }
            }
            continue;
        }
        for h in ["no-current", "persistence", "file"] {
            let sp = &per[h]["spread"];
            if !sp.is_null() {
                let m = &sp["median_m"];
                assert!(m["lo"].as_f64() <= m["estimate"].as_f64() && m["estimate"].as_f64() <= m["hi"].as_f64());
                medians.insert(
                    format!("{variant}/{h}"),
                    json!({"n": sp["n"], "median_m": m["estimate"]}),
                );
            }
        }
        for (pair, p) in per["paired"].as_object().unwrap() {
            if !p.is_null() {
                pairs.insert(
                    format!("{variant}/{pair}"),
                    json!([p["improved"], p["worsened"], p["n"]]),
                );
            }
        }
    }
    json!({
        "fixes": d["fixes"], "segments": d["segments"], "fit_segments": d["fit_segments"],
        "fitted_speed_mps": d["fitted_speed_mps"], "medians": medians, "paired": pairs,
    })
}

fn close(got: &Value, want: &Value, path: &str, tol: f64) {
    match (got, want) {
        (Value::Object(g), Value::Object(w)) => {
            let (mut gk, mut wk): (Vec<_>, Vec<_>) = (g.keys().collect(), w.keys().collect());
            gk.sort();
            wk.sort();
            assert_eq!(gk, wk, "{path}: keys");
            for (k, v) in w {
                let t = if k.contains("speed") { TOLERANCE_MPS } else { tol };
                close(&g[k], v, &format!("{path}/{k}"), t);
            }
        }
        (Value::Number(g), Value::Number(w)) if w.is_f64() => {
            let (g, w) = (g.as_f64().unwrap(), w.as_f64().unwrap());
            assert!((g - w).abs() <= tol, "{path}: {g} vs expected {w}");
        }
        _ => assert_eq!(got, want, "{path}"),
    }
}

#[test]
fn real_deployments_match_the_committed_summary() {
    let Some(glider) = glider_testdata::shared("glider/maria997") else {
        return;
    };
    let glider = glider.parent().unwrap().to_path_buf();
    let scratch = scratch("real");
    let runs: [(&str, Vec<PathBuf>, Vec<String>); 2] = [
        (
            "bc-and-east-florida",
            vec![
                glider.join("maria997"),
                glider.join("rosie713"),
                glider.join("bass-20160909T1733"),
            ],
            vec![],
        ),
        (
            "west-florida-2014",
            vec![glider.join("bass-20150407T1300")],
            vec![
                "--cache".into(),
                glider.join("bass-20160909T1733/cac").display().to_string(),
            ],
        ),
    ];
    let mut got = serde_json::Map::new();
    for (name, paths, extra) in &runs {
        let refs: Vec<&Path> = paths.iter().map(PathBuf::as_path).collect();
        let extra: Vec<&str> = extra.iter().map(String::as_str).collect();
        let report = audit(&refs, &extra, &scratch.join(name));
        assert!(report["ground"].as_str().unwrap().starts_with("open water"));
        for d in report["deployments"].as_array().unwrap() {
            got.insert(d["name"].as_str().unwrap().to_string(), digest(d));
        }
    }
    let expected_path = glider_testdata::repo_root().join("tests/data/audit/expected.json");
    let got = Value::Object(got);
    if std::env::var("GLIDER_AUDIT_BLESS").is_ok_and(|v| v == "1") {
        std::fs::write(&expected_path, serde_json::to_string_pretty(&got).unwrap() + "\n").unwrap();
    }
    let want: Value = serde_json::from_str(&std::fs::read_to_string(&expected_path).unwrap()).unwrap();
    close(&got, &want, "", TOLERANCE_M);
    let _ = std::fs::remove_dir_all(scratch);
}

/// Eastward current (m/s) at the file's two times: it grows through the two days, so a
/// replay that read the file at the wrong time would land elsewhere.
const EAST_AT: [f32; 2] = [0.1, 0.5];
const TIMES_S: [f64; 2] = [0.0, 172_800.0];
/// 2019-06-19T00:00:00Z, the file's epoch in the test.
const EPOCH_UNIX_S: f64 = 1_560_902_400.0;

/// A current uniform in space, eastward part growing in time, on a CF grid over the rosie713
/// dives, times in seconds since `epoch`.
fn uniform_current_file(epoch: &str) -> Vec<u8> {
    let lons = [-128.5, -128.4, -128.3, -128.2, -128.1];
    let lats = [51.5, 51.6, 51.7, 51.8];
    let depths = [0.0, 1000.0];
    let times = TIMES_S;
    let mut b = NcFileBuilder::new();
    let dims = [
        b.add_dimension("time", 2).unwrap(),
        b.add_dimension("depth", 2).unwrap(),
        b.add_dimension("lat", 4).unwrap(),
        b.add_dimension("lon", 5).unwrap(),
    ];
    let units = [
        format!("seconds since {epoch}"),
        "m".into(),
        "degrees_north".into(),
        "degrees_east".into(),
    ];
    let values: [&[f64]; 4] = [&times, &depths, &lats, &lons];
    for (k, name) in ["time", "depth", "lat", "lon"].iter().enumerate() {
        let v = b.add_variable::<f64>(*name, &[dims[k]]).unwrap();
        b.add_variable_attribute(v, "units", NcAttrValue::Chars(units[k].clone()))
            .unwrap();
        if *name == "depth" {
            b.add_variable_attribute(v, "positive", NcAttrValue::Chars("down".into()))
                .unwrap();
        }
        b.write_variable(v, values[k]).unwrap();
    }
    let (u, v) = field_values();
    for (name, values) in [("u", u), ("v", v)] {
        let id = b.add_variable::<f32>(name, &dims).unwrap();
        b.add_variable_attribute(id, "units", NcAttrValue::Chars("m/s".into()))
            .unwrap();
        b.write_variable(id, &values).unwrap();
    }
    b.to_vec(NcWriteOptions::classic()).unwrap().1
}

/// u and v in (time, depth, lat, lon) order, time slowest.
fn field_values() -> (Vec<f32>, Vec<f32>) {
    let per_time = 2 * 4 * 5;
    let u = (0..2 * per_time).map(|k| EAST_AT[k / per_time]).collect();
    (u, vec![NORTH_MPS; 2 * per_time])
}

/// The file's field built in memory, its times counted from [`EPOCH_UNIX_S`].
fn field_in_memory() -> glider_core::world::currents::GriddedCurrent {
    use glider_core::foundation::grid::{Axes4, GridGeometry, PointsAxis, RegularAxis, SupportPolicy};
    let geometry = GridGeometry {
        lon: RegularAxis::new("lon", -128.5, 0.1, 5).unwrap(),
        lat: RegularAxis::new("lat", 51.5, 0.1, 4).unwrap(),
    };
    let axes = Axes4 {
        time_s: PointsAxis::new("time", TIMES_S.to_vec()).unwrap(),
        depth_m: PointsAxis::new("depth", vec![0.0, 1000.0]).unwrap(),
        geometry,
    };
    let (u, v) = field_values();
    let provenance = glider_core::foundation::provenance::Provenance::generator("test", &EAST_AT);
    glider_core::world::currents::GriddedCurrent::new(axes, u, v, SupportPolicy::default(), provenance).unwrap()
}

#[test]
fn an_imported_current_is_the_same_current_given_to_the_engine_at_the_same_time() {
    let Some(rosie) = glider_testdata::shared("glider/rosie713") else {
        return;
    };
    let dir = scratch("file");
    let file = dir.join("uniform.nc");
    std::fs::write(&file, uniform_current_file("2019-06-19 00:00:00")).unwrap();
    let report = audit(&[&rosie], &["--currents", file.to_str().unwrap()], &dir.join("out"));
    let segments = report["segments"].as_array().unwrap();
    assert_eq!(segments.len(), 6);
    let ground = Ground::open_water(BoundingBox::new(-128.35, 51.55, -128.25, 51.7).unwrap(), 244.0).unwrap();
    let memory = field_in_memory();
    for s in segments {
        let seg: Segment = serde_json::from_value(s.clone()).unwrap();
        let direct = replay(
            &seg,
            &ground,
            Forcing::Field {
                field: &memory,
                epoch_unix_s: EPOCH_UNIX_S,
            },
            Vehicle {
                tier: FlightTier::Kinematic,
                speed_mps: None,
            },
        )
        .unwrap();
        let from_file = &s["replays"]["kinematic"]["file"];
        let lat = from_file["predicted_lat_deg"].as_f64().unwrap();
        let lon = from_file["predicted_lon_deg"].as_f64().unwrap();
        assert!(
            (lat - direct.predicted.lat_deg).abs() < 1e-7 && (lon - direct.predicted.lon_deg).abs() < 1e-7,
            "segment {}: file ({lat}, {lon}) vs direct ({}, {})",
            seg.index,
            direct.predicted.lat_deg,
            direct.predicted.lon_deg
        );
    }
    // A file of another year covers no segment: the hypothesis is left empty, not zero.
    std::fs::write(&file, uniform_current_file("2020-06-19 00:00:00")).unwrap();
    let report = audit(&[&rosie], &["--currents", file.to_str().unwrap()], &dir.join("late"));
    assert!(
        report["segments"]
            .as_array()
            .unwrap()
            .iter()
            .all(|s| s["replays"]["kinematic"]["file"].is_null())
    );
    let csv = std::fs::read_to_string(dir.join("late/audit.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "error_m_file").unwrap();
    assert!(csv.lines().skip(1).all(|l| l.split(',').nth(col) == Some("")), "{csv}");
    // ... and the report says why, with the file's times against the fixes'.
    let notes = report["notes"].as_array().unwrap();
    assert!(
        notes.iter().any(
            |n| n.as_str().is_some_and(|n| n.contains("uniform.nc forces no segment")
                && n.contains("(the file: 2020-06-19")
                && n.contains("the fixes: 2019-06-20"))
        ),
        "{notes:?}"
    );
    let _ = std::fs::remove_dir_all(dir);
}

/// pyglider's IOOS profile files of rosie713, cut from its timeseries of the same binaries
/// (an independent decode and segmentation), give the dives the Slocum audit finds: each
/// DAC dive lies between the Slocum segment's fixes (give or take the minute a late-logged
/// start fix is retimed by), within a minute and a half of its
/// dive and surfacing (the first profile file begins 11 min into the first dive), and
/// steers within a degree and a half of the Slocum `m_heading` mean where that steered.
#[test]
fn dac_profile_files_give_the_dives_the_slocum_binaries_give() {
    let Some(rosie) = glider_testdata::shared("glider/rosie713") else {
        return;
    };
    let dir = scratch("dac");
    let dac = audit(&[&rosie.join("L0-profiles")], &[], &dir.join("dac"));
    let slocum = audit(&[&rosie], &[], &dir.join("slocum"));
    let d = &dac["deployments"][0];
    assert_eq!(d["fix_source"], "file-positions");
    let notes = d["notes"].to_string();
    assert!(notes.contains("not GPS fixes") && notes.contains("read as radians") && notes.contains("no persistence"));
    let (a, b) = (
        dac["segments"].as_array().unwrap(),
        slocum["segments"].as_array().unwrap(),
    );
    assert_eq!(a.len(), 6);
    assert_eq!(b.len(), 6);
    let t = |v: &Value| v.as_f64().unwrap();
    for (k, (s, g)) in a.iter().zip(b).enumerate() {
        let (start, end) = (t(&s["start"]["t_unix_s"]), t(&s["end"]["t_unix_s"]));
        assert!(
            start >= t(&g["start"]["t_unix_s"]) - 60.0 && end <= t(&g["end"]["t_unix_s"]),
            "dive {k}"
        );
        assert!(end > t(&g["end"]["t_unix_s"]) - 90.0, "dive {k}: ends {end}");
        if k > 0 {
            assert!(
                (start - t(&g["dive_start_unix_s"])).abs() < 90.0,
                "dive {k}: starts {start}"
            );
        }
        assert_eq!(s["steering"]["source"], "measured-heading");
        if g["steering"]["source"] == "measured-heading" {
            let diff = (t(&s["steering"]["heading_deg"]) - t(&g["steering"]["heading_deg"])).abs();
            assert!(diff < 1.5, "dive {k}: heading differs by {diff} degrees");
        }
        assert!(s["replays"]["kinematic"]["persistence"].is_null());
    }
    let csv = std::fs::read_to_string(dir.join("dac/audit.csv")).unwrap();
    assert_eq!(csv.lines().count(), 7, "{csv}");
    // The folder holding both: the profiles are the binaries' dives again and are set
    // aside, the pyglider timeseries is not a DAC file and is skipped, both with a note.
    assert_eq!(slocum["deployments"].as_array().unwrap().len(), 1);
    let notes = slocum["notes"].to_string();
    assert!(
        notes.contains("dfo-rosie713-20190620T0636: the same dives as the Slocum deployment rosie_713-20190620T0623"),
        "{notes}"
    );
    assert!(
        notes.contains("not IOOS DAC files") && notes.contains("L0-timeseries"),
        "{notes}"
    );
    // A non-DAC NetCDF file named is an error naming it.
    let ts = rosie.join("L0-timeseries/dfo-rosie713-20190615.nc");
    let o = glider_range(&["audit", ts.to_str().unwrap(), "--out", dir.join("ts").to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("dfo-rosie713-20190615.nc"), "{err}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_missing_cache_and_a_truncated_file_are_named() {
    let Some(bass) = glider_testdata::shared("glider/bass-20150407T1300") else {
        return;
    };
    let dir = scratch("bad");
    let o = glider_range(&[
        "audit",
        bass.to_str().unwrap(),
        "--out",
        dir.join("o").to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("0b7d8ab7.cac") && err.contains("--cache"), "{err}");
    let sbd = bass.join("usf-bass-2014-048-1-0.sbd");
    let bytes = std::fs::read(&sbd).unwrap();
    let cut = dir.join("cut");
    std::fs::create_dir_all(&cut).unwrap();
    std::fs::write(cut.join("usf-bass-2014-048-1-0.sbd"), &bytes[..bytes.len() - 7]).unwrap();
    let o = glider_range(&["audit", cut.to_str().unwrap(), "--out", dir.join("o").to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("usf-bass-2014-048-1-0.sbd: truncated at byte"), "{err}");
    assert!(
        !err.contains("caches searched"),
        "a cut file is not a cache problem: {err}"
    );
    let o = glider_range(&[
        "audit",
        dir.join("nothing-here").to_str().unwrap(),
        "--out",
        dir.join("o").to_str().unwrap(),
    ]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("no such file or folder"));
    // One DAC profile holds no complete dive between fixes: the audit says so, not only an
    // empty table.
    if let Some(profile) = glider_testdata::shared("glider/profile.nc") {
        let report = audit(&[&profile], &[], &dir.join("one"));
        assert_eq!(report["segments"].as_array().map(Vec::len), Some(0));
        let notes = report["notes"].as_array().unwrap();
        assert!(
            notes
                .iter()
                .any(|n| n.as_str().is_some_and(|n| n.starts_with("no segment to audit"))),
            "{notes:?}"
        );
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn inspect_finds_a_cache_where_audit_does() {
    // rosie713's binaries are in realtime_raw/, their sensor lists in the glider's cac/
    // beside it: audit found them there, and inspect now looks in the same folders.
    let Some(rosie) = glider_testdata::shared("glider/rosie713") else {
        return;
    };
    let sbd = rosie.join("realtime_raw/rosie_713-2019-166-0-159.sbd");
    let o = glider_range(&["inspect", sbd.to_str().unwrap(), "--json"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{err}");
    let report: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(report["variables"]["m_depth"]["valid"].as_u64() > Some(0), "{report}");
    let given = glider_range(&[
        "inspect",
        sbd.to_str().unwrap(),
        "--json",
        "--cache",
        rosie.join("cac").to_str().unwrap(),
    ]);
    assert_eq!(given.stdout, o.stdout);
}
