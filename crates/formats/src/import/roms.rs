//! ROMS and CROCO output to the core's gridded current: u and v on their staggered
//! points (`lon_u`/`lat_u`, `lon_v`/`lat_v`, or midway between rho points where the file
//! omits them) are each regridded horizontally to the mission grid, s-levels become depth
//! through `h`, `zeta`, `s_rho`, `Cs_r` and `hc` under `Vtransform` 1 or 2, values are
//! interpolated linearly to z levels, and grid-relative velocity is rotated to east/north
//! by `angle` (or the angle the rho grid itself makes with east).
//!
//! Vertical transforms (ROMS wiki, "Vertical S-coordinate"), depth positive down = -z:
//! * Vtransform 1: `z0 = hc·s + (h − hc)·C`, `z = z0 + ζ·(1 + z0/h)`;
//! * Vtransform 2: `z0 = (hc·s + h·C)/(hc + h)`, `z = ζ + (ζ + h)·z0`.
//!
//! Above the top s-level the top value holds; below the bottom one the current is
//! missing (the seabed), which the request turns to zero by default.

use super::currents::ImportedCurrent;
use super::curvilinear::CurvilinearGrid;
use super::regrid::{
    Placement, check_cells, finish, grid_angle, place, read_grid, rotate, standard_depths, target_geometry,
};
use super::request::{ImportRequest, time_axis};
use super::{Convention, Detected, Overrides, SourceRecord};
use crate::cf::{self, ConventionError, find_dim_axes};
use crate::netcdf::{Decode, NetCdf};

/// Depth (m, positive down) of s-level `s` with stretching `c` under `vtransform`.
///
/// ```
/// use glider_formats::import::roms::s_level_depth_m;
/// // At the bottom (s = C = -1) both transforms give the seabed; at the top, the surface.
/// assert!((s_level_depth_m(2, -1.0, -1.0, 20.0, 500.0, 0.0) - 500.0).abs() < 1e-9);
/// assert!((s_level_depth_m(1, 0.0, 0.0, 20.0, 500.0, 0.3) + 0.3).abs() < 1e-9);
/// ```
pub fn s_level_depth_m(vtransform: i32, s: f64, c: f64, hc: f64, h: f64, zeta: f64) -> f64 {
    let z = if vtransform == 2 {
        let z0 = (hc * s + h * c) / (hc + h);
        zeta + (zeta + h) * z0
    } else {
        let z0 = hc * s + (h - hc) * c;
        z0 + zeta * (1.0 + z0 / h)
    };
    -z
}

/// Linear interpolation of a column (levels from the bottom up) to one depth.
fn column_at(depths: &[f64], values: &[f32], d: f64) -> f32 {
    let n = depths.len();
    if n == 0 || !depths.iter().all(|x| x.is_finite()) {
        return f32::NAN;
    }
    if d <= depths[n - 1] {
        return values[n - 1];
    }
    if d > depths[0] {
        return f32::NAN;
    }
    for k in 0..n - 1 {
        let (a, b) = (depths[k], depths[k + 1]);
        if d <= a && d >= b {
            let w = if a > b { (a - d) / (a - b) } else { 0.0 };
            #[allow(clippy::cast_possible_truncation)]
            return ((1.0 - w) * f64::from(values[k]) + w * f64::from(values[k + 1])) as f32;
        }
    }
    f32::NAN
}

/// A staggered grid midway between rho points along one axis (for files without
/// `lon_u`/`lat_u` or `lon_v`/`lat_v`).
fn midway(nc: &NetCdf, along_xi: bool) -> Result<CurvilinearGrid, ConventionError> {
    let shape = nc.variable_info("lon_rho")?.shape();
    let (ny, nx) = (shape[0] as usize, shape[1] as usize);
    let x = nc.read("lon_rho", None, Decode::Unpack)?;
    let y = nc.read("lat_rho", None, Decode::Unpack)?;
    let (my, mx) = if along_xi { (ny, nx - 1) } else { (ny - 1, nx) };
    let mut lon = Vec::with_capacity(my * mx);
    let mut lat = Vec::with_capacity(my * mx);
    for j in 0..my {
        for i in 0..mx {
            let (a, b) = (j * nx + i, if along_xi { j * nx + i + 1 } else { (j + 1) * nx + i });
            lon.push(0.5 * (x[a] + x[b]));
            lat.push(0.5 * (y[a] + y[b]));
        }
    }
    CurvilinearGrid::new(lon, lat, my, mx).map_err(|reason| ConventionError::Unsupported {
        file: nc.name().to_owned(),
        construct: "staggered grid".into(),
        reason,
    })
}

fn scalar(nc: &NetCdf, name: &str) -> Option<f64> {
    nc.read(name, None, Decode::Unpack).ok()?.first().copied()
}

/// Reads one horizontal field over a placement's window, with `lead` indices in front.
fn read_plane(
    nc: &NetCdf,
    var: &str,
    lead: &[u64],
    p: &Placement,
    decode: Decode,
) -> Result<Vec<f32>, ConventionError> {
    let mut w: Vec<std::ops::Range<u64>> = lead.iter().map(|&i| i..i + 1).collect();
    w.push(p.rows.clone());
    w.push(p.cols.clone());
    Ok(nc.read_f32(var, Some(&w), decode)?)
}

/// Reads ROMS or CROCO currents onto the mission grid.
pub fn import_roms(nc: &NetCdf, req: &ImportRequest, ov: &Overrides) -> Result<ImportedCurrent, ConventionError> {
    let mut det = Detected::new(Convention::Roms);
    if !nc.has_variable("lon_rho") || !nc.has_variable("lat_rho") {
        return Err(ConventionError::NotFound {
            file: nc.name().to_owned(),
            what: "ROMS rho-point coordinates (lon_rho, lat_rho)",
            hint: "this does not look like ROMS or CROCO output".into(),
        });
    }
    let four_d = |n: &str| nc.variable_info(n).is_ok_and(|v| v.dims.len() == 4);
    let (u, v) = match (&ov.u, &ov.v) {
        (Some(u), Some(v)) => (u.clone(), v.clone()),
        _ if four_d("u") && four_d("v") => ("u".into(), "v".into()),
        _ if nc.has_variable("u_sur") && nc.has_variable("v_sur") => ("u_sur".into(), "v_sur".into()),
        _ if nc.has_variable("ubar") && nc.has_variable("vbar") => {
            det.warnings
                .push("only depth-averaged ubar/vbar found; applied at every depth".into());
            ("ubar".into(), "vbar".into())
        }
        _ => {
            return Err(ConventionError::NotFound {
                file: nc.name().to_owned(),
                what: "ROMS velocity (u/v, u_sur/v_sur or ubar/vbar)",
                hint: "name the variables with u and v".into(),
            });
        }
    };
    det.choose("u", &u, "ROMS name");
    det.choose("v", &v, "ROMS name");
    let three_d = nc.variable_info(&u)?.dims.len() == 4;
    let mut rec = SourceRecord {
        source: nc.name().to_owned(),
        sha256: Some(nc.sha256()?),
        variables: vec![u.clone(), v.clone()],
        window: req.bbox,
        ..SourceRecord::default()
    };
    let rho = read_grid(nc, "lon_rho", "lat_rho")?;
    let rho_shape = nc.variable_info("lon_rho")?.shape();
    let mut grid_for = |var: &str, lon: &str, lat: &str, along_xi: bool| -> Result<CurvilinearGrid, ConventionError> {
        let shape = nc.variable_info(var)?.shape();
        let hshape = &shape[shape.len() - 2..];
        let own = (nc.has_variable(lon) && nc.has_variable(lat) && nc.variable_info(lon)?.shape() == hshape)
            .then(|| read_grid(nc, lon, lat).ok())
            .flatten();
        if let Some(g) = own {
            return Ok(g);
        }
        let (ny, nx) = (rho_shape[0], rho_shape[1]);
        match (hshape[0], hshape[1]) {
            (a, b) if a == ny && b == nx => {
                det.warnings.push(format!(
                    "`{var}` has the rho grid's shape and no usable `{lon}`; taken at rho points (up to half a cell off)"
                ));
                read_grid(nc, "lon_rho", "lat_rho")
            }
            (a, b) if (along_xi && a == ny && b + 1 == nx) || (!along_xi && a + 1 == ny && b == nx) => {
                midway(nc, along_xi)
            }
            (a, b) => Err(ConventionError::Unsupported {
                file: nc.name().to_owned(),
                construct: format!("`{var}` on a {a}x{b} grid"),
                reason: format!("it matches neither `{lon}` nor the {ny}x{nx} rho grid"),
            }),
        }
    };
    let (gu, gv) = (
        grid_for(&u, "lon_u", "lat_u", true)?,
        grid_for(&v, "lon_v", "lat_v", false)?,
    );
    let target = target_geometry(req, &rho, nc)?;
    let plane = target.cells();
    let (pu, pv, pr) = (
        place(&gu, &target, nc, "u")?,
        place(&gv, &target, nc, "v")?,
        place(&rho, &target, nc, "rho")?,
    );
    rec.conversion(format!(
        "regridded from the curvilinear ROMS grid to {}x{} nodes at {:.4} degrees (inverse bilinear)",
        target.lon.len, target.lat.len, target.lon.step
    ));

    // Grid angle at the target nodes.
    let angle = if nc.has_variable("angle") {
        det.choose("angle", "angle", "ROMS grid angle");
        pr.sample(&rho, &read_plane(nc, "angle", &[], &pr, Decode::Unpack)?)
    } else {
        det.choose("angle", "(from lon_rho/lat_rho)", "no angle variable");
        let lon = read_plane(nc, "lon_rho", &[], &pr, Decode::Unpack)?;
        let lat = read_plane(nc, "lat_rho", &[], &pr, Decode::Unpack)?;
        let a = grid_angle(&lon, &lat, (pr.cols.end - pr.cols.start) as usize);
        pr.sample(&rho, &a)
    };
    let cos_a: Vec<f32> = angle.iter().map(|&a| libm::cosf(a)).collect();
    let sin_a: Vec<f32> = angle.iter().map(|&a| libm::sinf(a)).collect();
    rec.conversion("rotated from grid (xi, eta) to east/north by the grid angle");

    let axes = find_dim_axes(nc, &u)?;
    let time_coord = axes[0].coord.clone().unwrap_or_else(|| axes[0].dim.clone());
    det.choose("time", &time_coord, &axes[0].reason);
    let (time_s, trange) = time_axis(nc, &time_coord, req, ov, &mut rec)?;

    let scale = |var: &str, det: &mut Detected| -> Result<f32, ConventionError> {
        match cf::units(nc, var) {
            Some(s) => cf::speed_scale_mps(&s)
                .map(|x| x as f32)
                .ok_or_else(|| ConventionError::Units {
                    file: nc.name().to_owned(),
                    variable: var.to_owned(),
                    units: s,
                    expected: "a speed (m/s)",
                }),
            None => {
                det.warnings.push(format!("`{var}` has no units; read as m/s"));
                Ok(1.0)
            }
        }
    };
    let (su, sv) = (scale(&u, &mut det)?, scale(&v, &mut det)?);

    let (depths, mut out_u, mut out_v);
    if three_d {
        let s_name = if nc.has_variable("s_rho") { "s_rho" } else { "sc_r" };
        let s = nc.read(s_name, None, Decode::Unpack)?;
        let c_name = ["Cs_r", "Cs_rho"]
            .into_iter()
            .find(|n| nc.has_variable(n))
            .ok_or_else(|| ConventionError::NotFound {
                file: nc.name().to_owned(),
                what: "s-coordinate stretching curve (Cs_r or Cs_rho)",
                hint: "a 3-D ROMS file needs Cs_r, s_rho, hc and h".into(),
            })?;
        let c = nc.read(c_name, None, Decode::Unpack)?;
        let hc = scalar(nc, "hc").unwrap_or(0.0);
        let vt = scalar(nc, "Vtransform").map_or_else(
            || {
                det.warnings.push("no Vtransform; ROMS's default 1 assumed".into());
                1
            },
            |x| x.round() as i32,
        );
        det.choose(
            "vertical",
            format!("Vtransform {vt}, hc {hc} m, {} s-levels", s.len()),
            "ROMS attributes",
        );
        let h = pr.sample(&rho, &read_plane(nc, "h", &[], &pr, Decode::Unpack)?);
        let deepest = h
            .iter()
            .filter(|x| x.is_finite())
            .fold(0.0f64, |m, &x| m.max(f64::from(x)));
        depths = req
            .depths_m
            .clone()
            .unwrap_or_else(|| standard_depths(req.max_depth_m.map_or(deepest, |m| m.min(deepest))));
        rec.conversion(format!(
            "s-levels to {} z levels (Vtransform {vt}), linear in depth",
            depths.len()
        ));
        let ns = s.len();
        check_cells(
            nc,
            "regridded current",
            time_s.len() as u128 * depths.len() as u128 * plane as u128,
        )?;
        (out_u, out_v) = (
            Vec::with_capacity(time_s.len() * depths.len() * plane),
            Vec::with_capacity(time_s.len() * depths.len() * plane),
        );
        for t in trange.clone() {
            let zeta = if nc.has_variable("zeta") {
                pr.sample(&rho, &read_plane(nc, "zeta", &[t as u64], &pr, Decode::Cf)?)
            } else {
                vec![0.0; plane]
            };
            let mut lu = Vec::with_capacity(ns);
            let mut lv = Vec::with_capacity(ns);
            for k in 0..ns {
                lu.push(pu.sample(&gu, &read_plane(nc, &u, &[t as u64, k as u64], &pu, Decode::Cf)?));
                lv.push(pv.sample(&gv, &read_plane(nc, &v, &[t as u64, k as u64], &pv, Decode::Cf)?));
            }
            let mut zu = vec![0.0f32; depths.len() * plane];
            let mut zv = vec![0.0f32; depths.len() * plane];
            for node in 0..plane {
                let hh = f64::from(h[node]);
                let ze = if zeta[node].is_finite() {
                    f64::from(zeta[node])
                } else {
                    0.0
                };
                let col: Vec<f64> = (0..ns).map(|k| s_level_depth_m(vt, s[k], c[k], hc, hh, ze)).collect();
                let cu: Vec<f32> = (0..ns).map(|k| lu[k][node]).collect();
                let cv: Vec<f32> = (0..ns).map(|k| lv[k][node]).collect();
                for (iz, &d) in depths.iter().enumerate() {
                    zu[iz * plane + node] = column_at(&col, &cu, d) * su;
                    zv[iz * plane + node] = column_at(&col, &cv, d) * sv;
                }
            }
            out_u.extend(zu);
            out_v.extend(zv);
        }
    } else {
        depths = vec![0.0];
        (out_u, out_v) = (Vec::new(), Vec::new());
        for t in trange {
            out_u.extend(
                pu.sample(&gu, &read_plane(nc, &u, &[t as u64], &pu, Decode::Cf)?)
                    .iter()
                    .map(|x| x * su),
            );
            out_v.extend(
                pv.sample(&gv, &read_plane(nc, &v, &[t as u64], &pv, Decode::Cf)?)
                    .iter()
                    .map(|x| x * sv),
            );
        }
        det.warnings
            .push(format!("`{u}` is a single level; applied at every depth"));
    }
    rotate(&mut out_u, &mut out_v, &cos_a, &sin_a, plane);
    let current = finish(nc, req, target, (time_s, depths), out_u, out_v, rec)?;
    Ok(ImportedCurrent { current, detected: det })
}
