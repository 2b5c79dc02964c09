//! `glider-range episode import` end to end: a HYCOM-style NetCDF current written here
//! with a closed-form field is imported into the CSF episode, a mission is flown on it,
//! and the executed states report exactly the file's current where they were, while the
//! file's name, SHA-256 and conversions travel into `result.json`.

mod common;
use common::{scratch, succeeds as cli};

use std::path::Path;
use std::process::Command;

use netcdf_writer::{NcAttrValue, NcFileBuilder, NcWriteOptions};
use sha2::{Digest, Sha256};

/// Eastward current (m/s): linear in longitude, so bilinear interpolation is exact.
fn east(lon_deg: f64) -> f64 {
    0.02 + 0.05 * (lon_deg + 88.2)
}

const NORTH: f64 = -0.05;

fn text(s: &str) -> NcAttrValue {
    NcAttrValue::Chars(s.to_owned())
}

/// Coordinate variables (name, dimension, values, units); depths are positive down.
fn coordinates(b: &mut NcFileBuilder, axes: [(&str, netcdf_writer::DimensionId, &[f64], &str); 4]) {
    for (name, dim, values, units) in axes {
        let v = b.add_variable::<f64>(name, &[dim]).unwrap();
        b.add_variable_attribute(v, "units", text(units)).unwrap();
        if units == "m" {
            b.add_variable_attribute(v, "positive", text("down")).unwrap();
        }
        b.write_variable(v, values).unwrap();
    }
}

/// HYCOM's layout: water_u/water_v (MT, depth, lat, lon), MT in days since 1900-12-31.
fn hycom_file() -> Vec<u8> {
    let lons: Vec<f64> = (0..=16).map(|i| -88.2 + 0.1 * f64::from(i)).collect();
    let lats: Vec<f64> = (0..=20).map(|j| 29.0 + 0.1 * f64::from(j)).collect();
    let depths = [0.0, 50.0, 500.0, 3000.0];
    // 2024-06-01 is day 45078 since 1900-12-31; four days cover the 60 h mission.
    let days = [45078.0, 45079.0, 45080.0, 45081.0];
    let mut b = NcFileBuilder::new();
    let t = b.add_dimension("MT", days.len() as u64).unwrap();
    let z = b.add_dimension("Depth", depths.len() as u64).unwrap();
    let y = b.add_dimension("Latitude", lats.len() as u64).unwrap();
    let x = b.add_dimension("Longitude", lons.len() as u64).unwrap();
    coordinates(
        &mut b,
        [
            ("MT", t, &days[..], "days since 1900-12-31 00:00:00"),
            ("Depth", z, &depths[..], "m"),
            ("Latitude", y, &lats[..], "degrees_north"),
            ("Longitude", x, &lons[..], "degrees_east"),
        ],
    );
    let n = days.len() * depths.len() * lats.len() * lons.len();
    let u: Vec<f32> = (0..n).map(|k| east(lons[k % lons.len()]) as f32).collect();
    let v = vec![NORTH as f32; n];
    for (name, values, sn) in [
        ("water_u", u, "eastward_sea_water_velocity"),
        ("water_v", v, "northward_sea_water_velocity"),
    ] {
        let id = b.add_variable::<f32>(name, &[t, z, y, x]).unwrap();
        b.add_variable_attribute(id, "units", text("m/s")).unwrap();
        b.add_variable_attribute(id, "standard_name", text(sn)).unwrap();
        b.add_variable_attribute(id, "_FillValue", NcAttrValue::Floats(vec![1.267_650_6e30]))
            .unwrap();
        b.write_variable(id, &values).unwrap();
    }
    b.to_vec(NcWriteOptions::classic()).unwrap().1
}

/// Runs the CLI expecting it to fail; its stderr.
fn cli_fails(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_glider-range"))
        .args(args)
        .output()
        .unwrap();
    assert!(!out.status.success(), "{args:?} succeeded");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Flies the reference mission (direct planner, seed 1, fixed dive) on `episode` into
/// `run` and returns its result.json.
fn fly(episode: &Path, run: &Path) -> serde_json::Value {
    cli(&[
        "run",
        "--episode",
        episode.to_str().unwrap(),
        "--planner",
        "direct",
        "--seed",
        "1",
        "--dive",
        "fixed",
        "--out",
        run.to_str().unwrap(),
    ]);
    serde_json::from_str(&std::fs::read_to_string(run.join("result.json")).unwrap()).unwrap()
}

/// The named columns of every row of an artifact CSV.
fn columns(path: &Path, names: &[&str]) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let at: Vec<usize> = names
        .iter()
        .map(|n| header.iter().position(|h| h == n).unwrap())
        .collect();
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            at.iter().map(|&k| f[k].to_owned()).collect()
        })
        .collect()
}

#[test]
fn an_imported_hycom_current_drives_the_mission_and_its_provenance_reaches_the_result() {
    let dir = scratch("episode-import");
    let file = dir.join("hycom_gulf.nc");
    let bytes = hycom_file();
    std::fs::write(&file, &bytes).unwrap();
    let episode = dir.join("episode");
    let said = cli(&[
        "episode",
        "import",
        "csf-hycom",
        "--base",
        "csf",
        "--currents",
        file.to_str().unwrap(),
        "--notes",
        "synthetic HYCOM layout, closed-form field",
        "--out",
        episode.to_str().unwrap(),
    ]);
    assert!(said.contains("as Hycom") && said.contains("water_u"), "{said}");
    let run = dir.join("run");
    let result = fly(&episode, &run);
    assert_eq!(
        result["metrics"]["recovered"], true,
        "the mission flies on the imported current"
    );
    let currents = result["sources"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["role"] == "currents")
        .expect("the currents' provenance is in result.json");
    let p = &currents["provenance"];
    assert_eq!(p["source"], "hycom_gulf.nc");
    assert_eq!(p["sha256"], format!("sha256:{}", hex::encode(Sha256::digest(&bytes))));
    assert_eq!(p["notes"], "synthetic HYCOM layout, closed-form field");
    assert!(p["window"].is_object(), "{p}");
    // Every executed state reports the file's current at its own position.
    let mut checked = 0;
    for f in columns(
        &run.join("trajectory.csv"),
        &["lon_deg", "current_u_mps", "current_v_mps"],
    ) {
        let (x, cu, cv): (f64, f64, f64) = (f[0].parse().unwrap(), f[1].parse().unwrap(), f[2].parse().unwrap());
        assert!((cu - east(x)).abs() < 1e-6, "u {cu} at lon {x}, expected {}", east(x));
        assert!((cv - NORTH).abs() < 1e-6, "v {cv}");
        checked += 1;
    }
    assert!(checked >= 100, "{checked} states");
}

#[test]
fn an_import_that_puts_the_deployment_outside_the_file_is_refused_by_name() {
    // A real current file off Washington State, far from the Gulf (../shared/data).
    let rtofs = glider_testdata::or_skip!(glider_testdata::shared("currents/wa_RTOFS_global.nc"));
    let dir = scratch("episode-import-bad");
    let wrong = dir.join("wrong_region.nc");
    std::fs::copy(rtofs, &wrong).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_glider-range"))
        .args(["episode", "import", "x", "--currents", wrong.to_str().unwrap(), "--out"])
        .arg(dir.join("out"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(err.contains("wrong_region.nc"), "{err}");
    assert!(!dir.join("out/episode.json").exists(), "nothing is written");
}

#[test]
fn a_relief_read_with_its_sign_flipped_puts_the_deployment_on_land_and_is_refused() {
    // The Gulf ETOPO5 grid (../shared/data) is positive down; read as positive up its sea
    // is land, and the base's own deployment point with it.
    let etopo = glider_testdata::or_skip!(glider_testdata::shared("bathymetry/gom_etopo5.nc"));
    let dir = scratch("episode-import-flipped");
    let run = |positive_up: &str, out: &str| {
        Command::new(env!("CARGO_BIN_EXE_glider-range"))
            .args([
                "episode",
                "import",
                "x",
                "--bathymetry",
                etopo.to_str().unwrap(),
                "--positive-up",
                positive_up,
                "--out",
            ])
            .arg(dir.join(out))
            .output()
            .unwrap()
    };
    let out = run("false", "flipped");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("deployment point (-87.25000, 29.93000) is on land"),
        "{err}"
    );
    assert!(!dir.join("flipped/episode.json").exists(), "nothing is written");
    let out = run("true", "right");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(dir.join("right/episode.json").exists());
}

/// Sea temperature in kelvin, linear in longitude and depth so interpolation is exact.
fn temperature_k(lon_deg: f64, depth_m: f64) -> f64 {
    300.15 + 0.5 * (lon_deg + 88.0) - 0.02 * depth_m
}

/// A CF file holding one variable `name` (time, depth, lat, lon) with `attributes`, on a
/// 0.05° grid over the CSF window, at `depths` and `days` (since the mission's start day),
/// its value `f(lon, depth)`.
fn cf_field_file(
    name: &str,
    attributes: &[(&str, &str)],
    depths: &[f64],
    days: &[f64],
    f: impl Fn(f64, f64) -> f64,
) -> Vec<u8> {
    let lons: Vec<f64> = (0..=30).map(|i| -88.2 + 0.05 * f64::from(i)).collect();
    let lats: Vec<f64> = (0..=36).map(|j| 29.0 + 0.05 * f64::from(j)).collect();
    let mut b = NcFileBuilder::new();
    let t = b.add_dimension("time", days.len() as u64).unwrap();
    let z = b.add_dimension("depth", depths.len() as u64).unwrap();
    let y = b.add_dimension("lat", lats.len() as u64).unwrap();
    let x = b.add_dimension("lon", lons.len() as u64).unwrap();
    coordinates(
        &mut b,
        [
            ("time", t, days, "days since 2024-06-01 00:00:00"),
            ("depth", z, depths, "m"),
            ("lat", y, &lats[..], "degrees_north"),
            ("lon", x, &lons[..], "degrees_east"),
        ],
    );
    let mut values = Vec::new();
    for _ in days {
        for &d in depths {
            for _ in &lats {
                for &l in &lons {
                    values.push(f(l, d) as f32);
                }
            }
        }
    }
    let id = b.add_variable::<f32>(name, &[t, z, y, x]).unwrap();
    for &(key, value) in attributes {
        b.add_variable_attribute(id, key, text(value)).unwrap();
    }
    b.write_variable(id, &values).unwrap();
    b.to_vec(NcWriteOptions::classic()).unwrap().1
}

/// A CF file: sea_water_temperature (time, depth, lat, lon) in K, time in days.
fn cf_temperature_file() -> Vec<u8> {
    cf_field_file(
        "thetao_k",
        &[("units", "K"), ("standard_name", "sea_water_temperature")],
        &[0.0, 10.0, 50.0, 100.0, 200.0, 1000.0],
        &[0.0, 1.0, 2.0, 3.0],
        temperature_k,
    )
}

#[test]
fn an_imported_temperature_becomes_the_hidden_reference_the_glider_observes() {
    let dir = scratch("episode-import-reference");
    let file = dir.join("model_temperature.nc");
    std::fs::write(&file, cf_temperature_file()).unwrap();
    let episode = dir.join("episode");
    let said = cli(&[
        "episode",
        "import",
        "csf-model",
        "--reference",
        file.to_str().unwrap(),
        "--out",
        episode.to_str().unwrap(),
    ]);
    assert!(said.contains("standard_name sea_water_temperature"), "{said}");
    let run = dir.join("run");
    let result = fly(&episode, &run);
    // The CSF sensor is noiseless: every accepted observation is the imported field, in
    // degC, at the executed position and depth.
    let mut checked = 0;
    for f in columns(&run.join("observations.csv"), &["lon_deg", "depth_m", "value", "qc"]) {
        if f[3] != "pass" {
            continue;
        }
        let (x, d, v): (f64, f64, f64) = (f[0].parse().unwrap(), f[1].parse().unwrap(), f[2].parse().unwrap());
        let expected = temperature_k(x, d) - 273.15;
        assert!(
            (v - expected).abs() < 1e-3,
            "observed {v} at lon {x}, depth {d}; the file says {expected}"
        );
        checked += 1;
    }
    assert!(checked >= 100, "{checked} observations");
    let env = result["sources"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["role"] == "environment")
        .unwrap();
    let text = env["provenance"].to_string();
    assert!(
        text.contains("reference imported") && text.contains("model_temperature.nc") && text.contains("kelvin to degC"),
        "{text}"
    );
}

/// An uncertainty in kelvin is a spread, never offset by 273.15; a sampling value has no
/// units; both replace the base's, and a file with neither variable is refused naming the
/// names it looked for.
#[test]
fn uncertainty_and_sampling_value_import_beside_the_reference() {
    let dir = scratch("episode-import-roles");
    let (reference, sigma, value) = (dir.join("t.nc"), dir.join("sigma.nc"), dir.join("value.nc"));
    std::fs::write(&reference, cf_temperature_file()).unwrap();
    std::fs::write(
        &sigma,
        cf_field_file("sigma", &[("units", "K")], &[0.0, 200.0], &[0.0, 3.0], |_, _| 0.4),
    )
    .unwrap();
    std::fs::write(
        &value,
        cf_field_file("sampling_value", &[], &[0.0, 200.0], &[0.0, 3.0], |lon, _| {
            if lon > -87.6 { 1.0 } else { 0.0 }
        }),
    )
    .unwrap();
    let episode = dir.join("episode");
    let said = cli(&[
        "episode",
        "import",
        "csf-roles",
        "--reference",
        reference.to_str().unwrap(),
        "--uncertainty",
        sigma.to_str().unwrap(),
        "--sampling-value",
        value.to_str().unwrap(),
        "--out",
        episode.to_str().unwrap(),
    ]);
    assert!(
        said.contains("uncertainty") && said.contains("sampling value"),
        "{said}"
    );
    let pack: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(episode.join("episode.json")).unwrap()).unwrap();
    let env = &pack["environment"];
    let finite = |role: &str| -> Vec<f64> {
        env[role]["field"]["values"]
            .as_array()
            .unwrap()
            .iter()
            .filter_map(serde_json::Value::as_f64)
            .collect()
    };
    assert!(
        finite("uncertainty").iter().all(|v| (v - 0.4).abs() < 1e-6),
        "a spread in K is the same in degC"
    );
    let sv = finite("sampling_value");
    assert!(sv.contains(&1.0) && sv.contains(&0.0) && sv.iter().all(|v| *v == 0.0 || *v == 1.0));
    assert!(env["provenance"].to_string().contains("sampling value imported"));
    // The temperature file has neither an uncertainty nor a sampling value variable.
    let err = cli_fails(&[
        "episode",
        "import",
        "csf-bad",
        "--uncertainty",
        reference.to_str().unwrap(),
        "--out",
        dir.join("bad").to_str().unwrap(),
    ]);
    assert!(err.contains("uncertainty, sigma, std, error"), "{err}");
}
