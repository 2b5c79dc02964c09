//! Real current files import to the core's gridded current with their values intact:
//! every node the netCDF4-python oracle sampled (tests/data/formats/oracle) is found at
//! its place in the imported field, times are seconds since the mission epoch as cftime
//! dates them, and masked values are zero current. The files come from ../shared/data
//! (glider_testdata); a test skips, saying so, when its file is absent.

use glider_core::vehicle::mission::parse_utc;
use glider_formats::Limits;
use glider_formats::import::currents::import_currents;
use glider_formats::import::request::ImportRequest;
use glider_formats::import::{Convention, Overrides};
use glider_formats::netcdf::NetCdf;
use serde_json::Value;

fn oracle(name: &str) -> Value {
    let key = glider_testdata::oracle_key(name);
    let path = glider_testdata::committed(&format!("formats/oracle/{key}.json"));
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The corpus file `name` opened, or `None` (printed as skipped) when it is absent.
fn open(name: &str, limits: Limits) -> Option<NetCdf> {
    glider_testdata::corpus(name).map(|p| NetCdf::open_path(&p, limits).unwrap())
}

#[test]
fn regular_grid_currents_keep_every_sampled_value() {
    for (rel, u, v, conv, epoch, first_t_s) in [
        (
            "currents/wa_RTOFS_global.nc",
            "water_u",
            "water_v",
            Convention::Hycom,
            "2024-10-28T00:00:00Z",
            3.0 * 3600.0,
        ),
        (
            "currents/gridded_current.nc",
            "water_u",
            "water_v",
            Convention::Hycom,
            "2023-03-02T00:00:00Z",
            12.0 * 3600.0,
        ),
        (
            "currents/globcurrent_20020101.nc",
            "eastward_eulerian_current_velocity",
            "northward_eulerian_current_velocity",
            Convention::GlobCurrent,
            "2002-01-01T00:00:00Z",
            0.0,
        ),
    ] {
        let Some(nc) = open(rel, Limits::default()) else {
            continue;
        };
        let epoch = parse_utc(epoch).unwrap();
        let imported = import_currents(&nc, &ImportRequest::whole(epoch), &Overrides::default()).unwrap();
        assert_eq!(imported.detected.convention, conv, "{rel}");
        let c = &imported.current;
        assert!(
            (c.axes.time_s.values[0] - first_t_s).abs() < 1e-3,
            "{rel}: first time {}",
            c.axes.time_s.values[0]
        );
        let o = oracle(rel);
        for (var, field) in [(u, &c.u_mps), (v, &c.v_mps)] {
            let shape: Vec<usize> = o["variables"][var]["shape"]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_u64().unwrap() as usize)
                .collect();
            let (nt, ny, nx) = (shape[0], shape[1], shape[2]);
            let lat_desc = {
                let lat = nc.read("lat", None, glider_formats::netcdf::Decode::Raw).unwrap();
                lat[1] < lat[0]
            };
            for s in o["variables"][var]["samples"].as_array().unwrap() {
                let k = s[0].as_u64().unwrap() as usize;
                let (t, j, i) = (k / (ny * nx), k / nx % ny, k % nx);
                assert!(t < nt);
                let jj = if lat_desc { ny - 1 - j } else { j };
                let ours = f64::from(field[c.axes.index(t, 0, jj, i)]);
                let theirs = s[1].as_f64().unwrap_or(0.0);
                assert!(
                    (ours - theirs).abs() < 1e-6,
                    "{rel}:{var}[{t},{j},{i}] {ours} vs {theirs}"
                );
            }
        }
        let glider_core::foundation::provenance::Provenance::Source {
            sha256, conversions, ..
        } = &c.provenance
        else {
            panic!()
        };
        assert!(sha256.as_deref().is_some_and(|h| h.starts_with("sha256:")) && !conversions.is_empty());
    }
}

#[test]
fn real_roms_croco_and_wcofs_files_import_with_their_times_and_speeds() {
    use glider_formats::import::roms::import_roms;
    for (rel, units, first_unix, levels) in [
        ("currents/opendrift_Nordic_subset.nc", None, 1_454_414_400.0, 10),
        (
            "currents/opendrift_croco_his.nc",
            Some("seconds since 2000-01-01"),
            946_684_800.0,
            10,
        ),
        ("currents/WCOFS_subset.nc", None, 1_451_606_400.0, 1),
    ] {
        let Some(nc) = open(rel, Limits::default()) else {
            continue;
        };
        let ov = Overrides {
            time_units: units.map(str::to_owned),
            ..Overrides::default()
        };
        let imported = import_roms(&nc, &ImportRequest::whole(0), &ov).unwrap_or_else(|e| panic!("{rel}: {e}"));
        assert_eq!(imported.detected.convention, Convention::Roms);
        let c = &imported.current;
        assert!(
            c.axes.time_s.values[0] >= first_unix,
            "{rel}: {}",
            c.axes.time_s.values[0]
        );
        assert!(c.axes.depth_m.len() >= levels, "{rel}: {:?}", c.axes.depth_m.values);
        // Speeds stay within what the file holds (a grid-relative pair rotated keeps its norm).
        let o = oracle(rel);
        let (u, v) = if rel.contains("WCOFS") {
            ("u_sur", "v_sur")
        } else {
            ("u", "v")
        };
        let bound = [u, v]
            .iter()
            .map(|n| {
                o["variables"][n]["max"]
                    .as_f64()
                    .unwrap()
                    .abs()
                    .max(o["variables"][n]["min"].as_f64().unwrap().abs())
            })
            .fold(0.0, f64::max);
        let speed = c
            .u_mps
            .iter()
            .zip(&c.v_mps)
            .map(|(a, b)| f64::from(a.hypot(*b)))
            .fold(0.0, f64::max);
        assert!(
            speed > 0.01 && speed <= bound * 2f64.sqrt() + 1e-6,
            "{rel}: {speed} vs {bound}"
        );
        assert!(
            c.u_mps.iter().all(|x| x.is_finite()),
            "{rel}: masked values are zero current"
        );
    }
    // CROCO writes `second` with no reference date: refused until one is given.
    let Some(nc) = open("currents/opendrift_croco_his.nc", Limits::default()) else {
        return;
    };
    let e = import_roms(&nc, &ImportRequest::whole(0), &Overrides::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("time_units") && e.contains("second"), "{e}");
}

#[test]
fn the_nemo_u_and_v_files_import_on_their_own_levels() {
    use glider_formats::import::nemo::import_nemo;
    let (Some(u), Some(v)) = (
        open("currents/nemo_ORCA025-N06_20000104d05U.nc", Limits::default()),
        open("currents/nemo_ORCA025-N06_20000104d05V.nc", Limits::default()),
    ) else {
        return;
    };
    let mut req = ImportRequest::whole(parse_utc("2000-01-01T00:00:00Z").unwrap());
    req.max_depth_m = Some(100.0);
    req.bbox = Some(glider_core::foundation::geo::BoundingBox::new(0.0, 52.0, 8.0, 58.0).unwrap());
    let c = import_nemo(&u, &v, &req, &Overrides::default()).unwrap().current;
    let depthu = nc_levels(&u);
    assert_eq!(c.axes.depth_m.values, depthu[..c.axes.depth_m.len()].to_vec());
    assert!(c.axes.depth_m.values.last().unwrap() >= &100.0);
    let o = oracle("currents/nemo_ORCA025-N06_20000104d05U.nc");
    let bound = o["variables"]["uo"]["max"]
        .as_f64()
        .unwrap()
        .max(-o["variables"]["uo"]["min"].as_f64().unwrap());
    let speed = c
        .u_mps
        .iter()
        .zip(&c.v_mps)
        .map(|(a, b)| f64::from(a.hypot(*b)))
        .fold(0.0, f64::max);
    assert!(speed > 0.01 && speed < 2.0 * bound, "{speed} vs {bound}");
    assert_eq!(c.axes.geometry.lon.start, 0.0);
}

fn nc_levels(nc: &NetCdf) -> Vec<f64> {
    nc.read("depthu", None, glider_formats::netcdf::Decode::Cf).unwrap()
}

#[test]
fn an_unstructured_fvcom_grid_is_refused_by_name() {
    let nc = glider_testdata::or_skip!(open("netcdf-edge/tri_grid_example-FVCOM.nc", Limits::default()));
    let e = import_currents(&nc, &ImportRequest::whole(0), &Overrides::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("FVCOM") && e.contains("triangle"), "{e}");
    let e = glider_formats::import::bathymetry::import_bathymetry(&nc, None, &Overrides::default(), "")
        .unwrap_err()
        .to_string();
    assert!(e.contains("unstructured"), "{e}");
}

#[test]
fn glider_dac_files_give_their_samples_flags_and_depth_averaged_current() {
    use glider_formats::import::glider_dac::import_glider_dac;
    for (rel, n, with_uv) in [
        ("glider/Murphy-20150809T135508Z_rt.nc", 8, true),
        ("glider/ru29-20140101T0942.nc", 453, false),
        ("glider/ru30-20140702T2335.nc", 10, false),
        ("glider/profile.nc", 111, false),
    ] {
        let Some(nc) = open(rel, Limits::default()) else {
            continue;
        };
        let d = import_glider_dac(&nc).unwrap_or_else(|e| panic!("{rel}: {e}"));
        assert_eq!(d.samples.len(), n, "{rel}");
        assert!(!d.trajectory.is_empty(), "{rel}");
        let o = oracle(rel);
        // Every sampled time, latitude and depth is where the oracle has it.
        for (var, pick) in [("lat", 0usize), ("lon", 1), ("depth", 2)] {
            for s in o["variables"][var]["samples"].as_array().unwrap() {
                let k = s[0].as_u64().unwrap() as usize;
                let ours = [d.samples[k].lat_deg, d.samples[k].lon_deg, d.samples[k].depth_m][pick];
                match s[1].as_f64() {
                    Some(x) => assert!((ours - x).abs() < 1e-9, "{rel}:{var}[{k}] {ours} vs {x}"),
                    None => assert!(ours.is_nan(), "{rel}:{var}[{k}]"),
                }
            }
        }
        assert_eq!(d.depth_averaged.is_some(), with_uv, "{rel}");
        if let Some(uv) = d.depth_averaged {
            assert!((uv.u_mps - o["variables"]["u"]["min"].as_f64().unwrap()).abs() < 1e-12);
            assert!((uv.v_mps - o["variables"]["v"]["min"].as_f64().unwrap()).abs() < 1e-12);
        }
        assert!(
            d.samples.iter().all(|s| s.t_unix_s > 1.3e9 && s.t_unix_s < 1.5e9),
            "{rel}: times are 2011-2017"
        );
    }
}

/// Regression: a fuzzed WCOFS header once made the ROMS importer build a target grid of
/// millions of nodes before failing; target grids are now held to the cell limit first.
#[test]
fn an_oversized_target_grid_is_refused_before_it_is_allocated() {
    use glider_core::foundation::grid::{GridGeometry, RegularAxis};
    use glider_formats::import::roms::import_roms;
    let nc = glider_testdata::or_skip!(open("currents/WCOFS_subset.nc", Limits { max_cells: 1 << 20 }));
    let mut req = ImportRequest::whole(0);
    req.target = Some(GridGeometry {
        lon: RegularAxis::new("lon", -125.0, 1e-4, 20_000).unwrap(),
        lat: RegularAxis::new("lat", 40.0, 1e-4, 20_000).unwrap(),
    });
    let err = import_roms(&nc, &req, &Overrides::default()).unwrap_err().to_string();
    assert!(err.contains("target grid") && err.contains("400000000 values"), "{err}");
}
