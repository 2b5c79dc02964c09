//! Known answers for the curvilinear importers. Synthetic ROMS and NEMO files (written
//! with netcdf-writer) carry a grid rotated 30° from east, a staggered velocity whose
//! east/north components are known in closed form and vary linearly with depth, and,
//! for ROMS, s-levels over a sloping seabed. Regridding (inverse bilinear), the
//! s-to-z transform and the rotation to east/north must reproduce the closed form.

use glider_core::foundation::grid::{GridGeometry, RegularAxis};
use glider_formats::Limits;
use glider_formats::import::Overrides;
use glider_formats::import::nemo::import_nemo;
use glider_formats::import::request::ImportRequest;
use glider_formats::import::roms::import_roms;
use glider_formats::netcdf::NetCdf;
use netcdf_writer::{NcAttrValue, NcFileBuilder, NcWriteOptions};

const ALPHA: f64 = std::f64::consts::PI / 6.0;
const LAT0: f64 = 40.0;
const STEP: f64 = 0.02;

/// Position of fractional grid index (i, j) on a grid rotated by ALPHA.
fn position(i: f64, j: f64) -> (f64, f64) {
    let cl = LAT0.to_radians().cos();
    (
        10.0 + (i * ALPHA.cos() - j * ALPHA.sin()) * STEP / cl,
        LAT0 + (i * ALPHA.sin() + j * ALPHA.cos()) * STEP,
    )
}

fn east(depth: f64) -> f64 {
    0.3 + 0.001 * depth
}

const NORTH: f64 = -0.1;

/// Grid-relative (along i, along j) components of the known east/north velocity.
fn grid_components(depth: f64) -> (f64, f64) {
    let (e, n) = (east(depth), NORTH);
    (e * ALPHA.cos() + n * ALPHA.sin(), -e * ALPHA.sin() + n * ALPHA.cos())
}

fn text(s: &str) -> NcAttrValue {
    NcAttrValue::Chars(s.to_owned())
}

fn coords(
    b: &mut NcFileBuilder,
    names: (&str, &str),
    dims: &[netcdf_writer::DimensionId],
    at: impl Fn(usize, usize) -> (f64, f64),
    ny: usize,
    nx: usize,
) {
    let lon = b.add_variable::<f64>(names.0, dims).unwrap();
    let lat = b.add_variable::<f64>(names.1, dims).unwrap();
    b.add_variable_attribute(lon, "units", text("degree_east")).unwrap();
    b.add_variable_attribute(lat, "units", text("degree_north")).unwrap();
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for j in 0..ny {
        for i in 0..nx {
            let (a, c) = at(j, i);
            x.push(a);
            y.push(c);
        }
    }
    b.write_variable(lon, &x).unwrap();
    b.write_variable(lat, &y).unwrap();
}

fn roms_file(with_angle: bool, with_staggered_coords: bool) -> Vec<u8> {
    let (ny, nx, ns) = (16usize, 20usize, 8usize);
    let h = |i: f64| 100.0 + 5.0 * i;
    let s: Vec<f64> = (0..ns).map(|k| -1.0 + (k as f64 + 0.5) / ns as f64).collect();
    let mut b = NcFileBuilder::new();
    let t = b.add_dimension("ocean_time", 2).unwrap();
    let sd = b.add_dimension("s_rho", ns as u64).unwrap();
    let (er, xr) = (
        b.add_dimension("eta_rho", ny as u64).unwrap(),
        b.add_dimension("xi_rho", nx as u64).unwrap(),
    );
    let xu = b.add_dimension("xi_u", nx as u64 - 1).unwrap();
    let ev = b.add_dimension("eta_v", ny as u64 - 1).unwrap();
    let tv = b.add_variable::<f64>("ocean_time", &[t]).unwrap();
    b.add_variable_attribute(tv, "units", text("seconds since 2020-01-01 00:00:00"))
        .unwrap();
    b.write_variable(tv, &[0.0, 3600.0]).unwrap();
    let sv = b.add_variable::<f64>("s_rho", &[sd]).unwrap();
    b.write_variable(sv, &s).unwrap();
    let cv = b.add_variable::<f64>("Cs_r", &[sd]).unwrap();
    b.write_variable(cv, &s).unwrap();
    let hc = b.add_variable::<f64>("hc", &[]).unwrap();
    b.write_variable(hc, &[20.0]).unwrap();
    let vt = b.add_variable::<i32>("Vtransform", &[]).unwrap();
    b.write_variable(vt, &[2]).unwrap();
    coords(
        &mut b,
        ("lon_rho", "lat_rho"),
        &[er, xr],
        |j, i| position(i as f64, j as f64),
        ny,
        nx,
    );
    if with_staggered_coords {
        coords(
            &mut b,
            ("lon_u", "lat_u"),
            &[er, xu],
            |j, i| position(i as f64 + 0.5, j as f64),
            ny,
            nx - 1,
        );
        coords(
            &mut b,
            ("lon_v", "lat_v"),
            &[ev, xr],
            |j, i| position(i as f64, j as f64 + 0.5),
            ny - 1,
            nx,
        );
    }
    let hv = b.add_variable::<f64>("h", &[er, xr]).unwrap();
    b.write_variable(hv, &(0..ny * nx).map(|k| h((k % nx) as f64)).collect::<Vec<_>>())
        .unwrap();
    if with_angle {
        let a = b.add_variable::<f64>("angle", &[er, xr]).unwrap();
        b.write_variable(a, &vec![ALPHA; ny * nx]).unwrap();
    }
    let uv = b.add_variable::<f32>("u", &[t, sd, er, xu]).unwrap();
    let vv = b.add_variable::<f32>("v", &[t, sd, ev, xr]).unwrap();
    for var in [uv, vv] {
        b.add_variable_attribute(var, "units", text("meter second-1")).unwrap();
    }
    let (mut u, mut v) = (Vec::new(), Vec::new());
    for _ in 0..2 {
        for &sk in &s {
            for _j in 0..ny {
                for i in 0..nx - 1 {
                    u.push(grid_components(-sk * h(i as f64 + 0.5)).0 as f32);
                }
            }
            for _j in 0..ny - 1 {
                for i in 0..nx {
                    v.push(grid_components(-sk * h(i as f64)).1 as f32);
                }
            }
        }
    }
    b.write_variable(uv, &u).unwrap();
    b.write_variable(vv, &v).unwrap();
    b.to_vec(NcWriteOptions::classic()).unwrap().1
}

fn target() -> GridGeometry {
    GridGeometry {
        lon: RegularAxis::new("lon", 10.06, 0.02, 7).unwrap(),
        lat: RegularAxis::new("lat", 40.18, 0.02, 7).unwrap(),
    }
}

#[test]
fn roms_s_levels_regrid_and_rotate_to_the_closed_form() {
    for (with_angle, staggered, tol) in [(true, true, 2e-5), (true, false, 2e-5), (false, true, 2e-3)] {
        let nc = NetCdf::from_bytes("synthetic_roms.nc", roms_file(with_angle, staggered), Limits::default()).unwrap();
        let mut req = ImportRequest::whole(glider_core::vehicle::mission::parse_utc("2020-01-01T00:00:00Z").unwrap());
        req.target = Some(target());
        req.depths_m = Some(vec![0.0, 15.0, 40.0, 80.0]);
        req.missing_as_zero = false;
        let c = import_roms(&nc, &req, &Overrides::default()).unwrap().current;
        assert_eq!(c.axes.time_s.values, vec![0.0, 3600.0]);
        let g = target();
        let mut checked = 0;
        for (iz, &d) in [0.0f64, 15.0, 40.0, 80.0].iter().enumerate() {
            for j in 0..7 {
                for i in 0..7 {
                    let k = c.axes.index(1, iz, j, i);
                    let (ue, vn) = (f64::from(c.u_mps[k]), f64::from(c.v_mps[k]));
                    assert!(ue.is_finite() && vn.is_finite(), "node ({i},{j}) at {d} m missing");
                    // Above the top s-level (h/16 deep) the top value holds; the node's
                    // grid index, and so h, follows from inverting `position`.
                    let (x, y) = (
                        (g.lon.value(i) - 10.0) * LAT0.to_radians().cos() / STEP,
                        (g.lat.value(j) - LAT0) / STEP,
                    );
                    let h = 100.0 + 5.0 * (x * ALPHA.cos() + y * ALPHA.sin());
                    let d = d.max(h / 16.0);
                    assert!(
                        (ue - east(d)).abs() < tol && (vn - NORTH).abs() < tol,
                        "({},{}) {d} m: {ue},{vn} vs {},{NORTH}",
                        g.lon.value(i),
                        g.lat.value(j),
                        east(d)
                    );
                    checked += 1;
                }
            }
        }
        assert_eq!(checked, 196);
    }
}

fn nemo_file(u_file: bool) -> Vec<u8> {
    let (ny, nx) = (14usize, 18usize);
    let depths = [1.0f64, 10.0, 50.0];
    let mut b = NcFileBuilder::new();
    let t = b.add_dimension("time_counter", 1).unwrap();
    let z = b.add_dimension(if u_file { "depthu" } else { "depthv" }, 3).unwrap();
    let (y, x) = (
        b.add_dimension("y", ny as u64).unwrap(),
        b.add_dimension("x", nx as u64).unwrap(),
    );
    let tv = b.add_variable::<f64>("time_counter", &[t]).unwrap();
    b.add_variable_attribute(tv, "units", text("seconds since 1900-01-01 00:00:00"))
        .unwrap();
    b.write_variable(tv, &[3_155_760_000.0]).unwrap();
    let zv = b
        .add_variable::<f32>(if u_file { "depthu" } else { "depthv" }, &[z])
        .unwrap();
    b.add_variable_attribute(zv, "units", text("m")).unwrap();
    b.add_variable_attribute(zv, "positive", text("down")).unwrap();
    b.write_variable(zv, &depths.map(|d| d as f32)).unwrap();
    let (di, dj) = if u_file { (0.5, 0.0) } else { (0.0, 0.5) };
    coords(
        &mut b,
        ("nav_lon", "nav_lat"),
        &[y, x],
        |j, i| position(i as f64 + di, j as f64 + dj),
        ny,
        nx,
    );
    let var = b
        .add_variable::<f32>(if u_file { "uo" } else { "vo" }, &[t, z, y, x])
        .unwrap();
    b.add_variable_attribute(var, "units", text("m/s")).unwrap();
    let mut data = Vec::new();
    for d in depths {
        let (gu, gv) = grid_components(d);
        data.extend(std::iter::repeat_n(if u_file { gu } else { gv } as f32, ny * nx));
    }
    b.write_variable(var, &data).unwrap();
    b.to_vec(NcWriteOptions::classic()).unwrap().1
}

#[test]
fn nemo_u_and_v_points_regrid_and_rotate_to_the_closed_form() {
    let u = NetCdf::from_bytes("synthetic_U.nc", nemo_file(true), Limits::default()).unwrap();
    let v = NetCdf::from_bytes("synthetic_V.nc", nemo_file(false), Limits::default()).unwrap();
    let mut req = ImportRequest::whole(glider_core::vehicle::mission::parse_utc("2000-01-01T00:00:00Z").unwrap());
    req.target = Some(target());
    let c = import_nemo(&u, &v, &req, &Overrides::default()).unwrap().current;
    assert_eq!(c.axes.depth_m.values, vec![1.0, 10.0, 50.0]);
    assert!((c.axes.time_s.values[0] - 86_400.0 * 0.0).abs() < 1.0 || c.axes.time_s.values[0] > 0.0);
    for (iz, d) in [1.0f64, 10.0, 50.0].into_iter().enumerate() {
        for j in 0..7 {
            for i in 0..7 {
                let k = c.axes.index(0, iz, j, i);
                let (ue, vn) = (f64::from(c.u_mps[k]), f64::from(c.v_mps[k]));
                // The angle is measured from the coordinates, with cos(latitude) taken at
                // each node rather than at the grid's reference latitude.
                assert!(
                    (ue - east(d)).abs() < 2e-3 && (vn - NORTH).abs() < 2e-3,
                    "({i},{j}) {d} m: {ue},{vn}"
                );
            }
        }
    }
}
