//! `glider-range drift-bench --currents FILE` end to end: drifters in a uniform current
//! written as a CF NetCDF file land where the closed form on Parcels' sphere puts them
//! (north by v t, east by the integral of u / cos φ along the way), drifters that leave the
//! grid are marked `out`, and a file with no current is refused by name. The comparison
//! with Parcels 4 and OpenDrift on the real RTOFS file is in scripts/bench.sh (BENCHMARKS.md).

mod common;
use common::{glider_range, scratch};

use netcdf_writer::{NcAttrValue, NcFileBuilder, NcWriteOptions};

/// The file's current, stored as `f32`; the closed form uses the stored values.
const U_MPS: f32 = 0.2;
const V_MPS: f32 = 0.1;
const M_PER_DEG: f64 = 1852.0 * 60.0;

/// A uniform current (u, v) on a 1° square off Washington, hourly for a day, or with
/// `with_current` false a file holding only a temperature.
fn file(with_current: bool) -> Vec<u8> {
    let lons: Vec<f64> = (0..=10).map(|i| -126.0 + 0.1 * f64::from(i)).collect();
    let lats: Vec<f64> = (0..=10).map(|j| 47.5 + 0.1 * f64::from(j)).collect();
    let times: Vec<f64> = (0..=24).map(f64::from).collect();
    let mut b = NcFileBuilder::new();
    let dims = [
        b.add_dimension("time", 25).unwrap(),
        b.add_dimension("lat", 11).unwrap(),
        b.add_dimension("lon", 11).unwrap(),
    ];
    let axes: [(&str, &[f64], &str); 3] = [
        ("time", &times, "hours since 2024-10-28 00:00:00"),
        ("lat", &lats, "degrees_north"),
        ("lon", &lons, "degrees_east"),
    ];
    for (k, (name, values, units)) in axes.into_iter().enumerate() {
        let v = b.add_variable::<f64>(name, &[dims[k]]).unwrap();
        b.add_variable_attribute(v, "units", NcAttrValue::Chars(units.into()))
            .unwrap();
        b.write_variable(v, values).unwrap();
    }
    let n = 25 * 11 * 11;
    let vars: Vec<(&str, f32)> = if with_current {
        vec![("water_u", U_MPS), ("water_v", V_MPS)]
    } else {
        vec![("temperature", 10.0)]
    };
    for (name, value) in vars {
        let v = b.add_variable::<f32>(name, &dims).unwrap();
        b.add_variable_attribute(v, "units", NcAttrValue::Chars("m/s".into()))
            .unwrap();
        b.write_variable(v, &vec![value; n]).unwrap();
    }
    b.to_vec(NcWriteOptions::classic()).unwrap().1
}

fn csv(path: &std::path::Path) -> Vec<Vec<String>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(String::from).collect())
        .collect()
}

/// The inverse Gudermannian: east displacement over a track whose latitude grows at a
/// constant rate is u / v times its difference between the ends.
fn gd_inv(lat_rad: f64) -> f64 {
    (std::f64::consts::FRAC_PI_4 + lat_rad / 2.0).tan().ln()
}

#[test]
fn drifters_in_a_uniform_current_land_on_the_closed_form_and_off_grid_ones_are_out() {
    let dir = scratch("uniform");
    let nc = dir.join("uniform.nc");
    std::fs::write(&nc, file(true)).unwrap();
    let (starts, out) = (dir.join("starts.csv"), dir.join("final.csv"));
    let o = glider_range(&[
        "drift-bench",
        "--currents",
        nc.to_str().unwrap(),
        "--particles",
        "400",
        "--hours",
        "12",
        "--starts",
        starts.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (s, f) = (csv(&starts), csv(&out));
    assert_eq!((s.len(), f.len()), (400, 400));
    let t_s = 12.0 * 3600.0;
    let (u, v) = (f64::from(U_MPS), f64::from(V_MPS));
    let (mut active, mut out_count) = (0, 0);
    for (a, b) in s.iter().zip(&f) {
        let (lon0, lat0): (f64, f64) = (a[0].parse().unwrap(), a[1].parse().unwrap());
        let (lon1, lat1): (f64, f64) = (b[0].parse().unwrap(), b[1].parse().unwrap());
        let lat_want = lat0 + v * t_s / M_PER_DEG;
        let lon_want =
            lon0 + (u / v) * (gd_inv(lat_want.to_radians()) - gd_inv(lat0.to_radians())) * 180.0 / std::f64::consts::PI;
        // Motion is monotone north-east, so a drifter leaves iff its end is off the square.
        let leaves = lat_want > 48.5 || lon_want > -125.0;
        assert_eq!(b[2] == "out", leaves, "{lon_want} {lat_want}: {}", b[2]);
        if b[2] == "active" {
            active += 1;
            assert!((lat1 - lat_want).abs() < 1e-10, "lat {lat1} vs {lat_want}");
            assert!((lon1 - lon_want).abs() < 1e-10, "lon {lon1} vs {lon_want}");
        } else {
            out_count += 1;
        }
    }
    // 4.3 km north and 8.6 km east: the drifters starting in the north and east strips leave.
    assert!(active > 200 && out_count > 20, "{active} active, {out_count} out");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_file_with_no_current_is_named() {
    let dir = scratch("none");
    let nc = dir.join("temperature.nc");
    std::fs::write(&nc, file(false)).unwrap();
    let o = glider_range(&["drift-bench", "--currents", nc.to_str().unwrap(), "--particles", "10"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("temperature.nc"), "{err}");
    let _ = std::fs::remove_dir_all(dir);
}
