//! NEMO output to the core's gridded current. `uo` and `vo` sit on the U and V points of
//! a curvilinear (ORCA) grid, usually in separate files, each with its own `nav_lon` /
//! `nav_lat`; each is regridded from its own points to the mission grid, on NEMO's own z
//! levels (`depthu`, `depthv`). NEMO velocity follows the grid's i and j directions, so
//! it is rotated to east/north by the angle the U-point rows make with east, measured
//! from the coordinates (NEMO's `geo2ocean` does the same from its mesh).

use super::currents::ImportedCurrent;
use super::regrid::{check_cells, finish, grid_angle, place, read_grid, rotate, target_geometry};
use super::request::{ImportRequest, time_axis};
use super::{Convention, Detected, Overrides, SourceRecord};
use crate::cf::{self, AxisRole, ConventionError, find_dim_axes};
use crate::netcdf::{Decode, NetCdf};

fn pick(nc: &NetCdf, wanted: Option<&String>, names: &[&str]) -> Result<String, ConventionError> {
    if let Some(w) = wanted {
        nc.variable_info(w)?;
        return Ok(w.clone());
    }
    names
        .iter()
        .find(|n| nc.has_variable(n))
        .map(|n| (*n).to_owned())
        .ok_or_else(|| ConventionError::NotFound {
            file: nc.name().to_owned(),
            what: "NEMO velocity",
            hint: format!("looked for {}; name it with u or v", names.join(", ")),
        })
}

/// Depth levels (m, positive down) of a NEMO variable's vertical axis, and its index.
fn levels(nc: &NetCdf, var: &str) -> Result<(Option<usize>, Vec<f64>), ConventionError> {
    let axes = find_dim_axes(nc, var)?;
    let Some(k) = axes.iter().position(|a| a.role == AxisRole::Depth) else {
        return Ok((None, vec![0.0]));
    };
    let name = axes[k].coord.clone().unwrap_or_else(|| axes[k].dim.clone());
    let scale = cf::units(nc, &name).and_then(|u| cf::length_scale_m(&u)).unwrap_or(1.0);
    Ok((
        Some(k),
        nc.read(&name, None, Decode::Cf)?
            .into_iter()
            .map(|d| d * scale)
            .collect(),
    ))
}

/// Reads NEMO currents from the U-point file and the V-point file (the same file if it
/// holds both) onto the mission grid.
pub fn import_nemo(
    u_nc: &NetCdf,
    v_nc: &NetCdf,
    req: &ImportRequest,
    ov: &Overrides,
) -> Result<ImportedCurrent, ConventionError> {
    let mut det = Detected::new(Convention::Nemo);
    let u = pick(u_nc, ov.u.as_ref(), &["uo", "vozocrtx", "uos", "sozocrtx"])?;
    let v = pick(v_nc, ov.v.as_ref(), &["vo", "vomecrty", "vos", "somecrty"])?;
    det.choose("u", format!("{}:{u}", u_nc.name()), "NEMO name");
    det.choose("v", format!("{}:{v}", v_nc.name()), "NEMO name");
    let coords = |nc: &NetCdf| -> Result<(String, String), ConventionError> {
        for (x, y) in [("nav_lon", "nav_lat"), ("glamu", "gphiu"), ("longitude", "latitude")] {
            if nc.has_variable(x) && nc.has_variable(y) && nc.variable_info(x)?.dims.len() == 2 {
                return Ok((x.into(), y.into()));
            }
        }
        Err(ConventionError::MissingCoordinate {
            file: nc.name().to_owned(),
            variable: "nav_lon".into(),
            axis: "longitude",
            looked_for: "2-D nav_lon/nav_lat",
        })
    };
    let (ux, uy) = coords(u_nc)?;
    let (vx, vy) = coords(v_nc)?;
    let gu = read_grid(u_nc, &ux, &uy)?;
    let gv = read_grid(v_nc, &vx, &vy)?;
    let target = target_geometry(req, &gu, u_nc)?;
    let plane = target.cells();
    let (pu, pv) = (place(&gu, &target, u_nc, "U")?, place(&gv, &target, v_nc, "V")?);

    let (zu_ax, zu) = levels(u_nc, &u)?;
    let (zv_ax, zv) = levels(v_nc, &v)?;
    if zu.len() != zv.len() || zu.iter().zip(&zv).any(|(a, b)| (a - b).abs() > 1e-3 * a.abs().max(1.0)) {
        return Err(ConventionError::Unsupported {
            file: format!("{} + {}", u_nc.name(), v_nc.name()),
            construct: "U and V files on different depth levels".into(),
            reason: format!("{} and {} levels", zu.len(), zv.len()),
        });
    }
    let keep = req.max_depth_m.map_or(zu.len(), |m| {
        zu.iter().position(|&d| d >= m).map_or(zu.len(), |i| i + 1)
    });
    let depths = zu[..keep].to_vec();

    let mut rec = SourceRecord {
        source: if u_nc.name() == v_nc.name() {
            u_nc.name().to_owned()
        } else {
            format!("{} + {}", u_nc.name(), v_nc.name())
        },
        sha256: Some(if u_nc.name() == v_nc.name() {
            u_nc.sha256()?
        } else {
            format!("{} + {}", u_nc.sha256()?, v_nc.sha256()?)
        }),
        variables: vec![u.clone(), v.clone()],
        window: req.bbox,
        ..SourceRecord::default()
    };
    rec.conversion(format!(
        "regridded U and V points separately to {}x{} nodes at {:.4} degrees (inverse bilinear)",
        target.lon.len, target.lat.len, target.lon.step
    ));

    // Angle of the grid's i direction from east, from the U-point coordinates.
    let lon = u_nc.read_f32(&ux, Some(&[pu.rows.clone(), pu.cols.clone()]), Decode::Unpack)?;
    let lat = u_nc.read_f32(&uy, Some(&[pu.rows.clone(), pu.cols.clone()]), Decode::Unpack)?;
    let angle = grid_angle(&lon, &lat, (pu.cols.end - pu.cols.start) as usize);
    let angle = pu.sample(&gu, &angle);
    let cos_a: Vec<f32> = angle.iter().map(|&a| libm::cosf(a)).collect();
    let sin_a: Vec<f32> = angle.iter().map(|&a| libm::sinf(a)).collect();
    rec.conversion("rotated from grid (i, j) to east/north by the U-row angle");

    let axes = find_dim_axes(u_nc, &u)?;
    let t_ax = axes.iter().position(|a| a.role == AxisRole::Time);
    let (time_s, trange) = match t_ax {
        Some(k) => {
            let name = axes[k].coord.clone().unwrap_or_else(|| axes[k].dim.clone());
            det.choose("time", &name, &axes[k].reason);
            time_axis(u_nc, &name, req, ov, &mut rec)?
        }
        None => (vec![0.0], 0..1),
    };
    let scale = |nc: &NetCdf, var: &str| cf::units(nc, var).and_then(|s| cf::speed_scale_mps(&s)).unwrap_or(1.0) as f32;
    let (su, sv) = (scale(u_nc, &u), scale(v_nc, &v));
    let read = |nc: &NetCdf, var: &str, t: usize, z: usize, z_ax: Option<usize>, p: &super::regrid::Placement| {
        let info = nc.variable_info(var)?;
        let n = info.dims.len();
        let mut win: Vec<std::ops::Range<u64>> = Vec::with_capacity(n);
        for (k, _) in info.dims.iter().enumerate().take(n - 2) {
            let i = if Some(k) == z_ax {
                z
            } else if Some(k) == t_ax {
                t
            } else {
                0
            } as u64;
            win.push(i..i + 1);
        }
        win.push(p.rows.clone());
        win.push(p.cols.clone());
        Ok::<Vec<f32>, ConventionError>(nc.read_f32(var, Some(&win), Decode::Cf)?)
    };
    check_cells(
        u_nc,
        "regridded current",
        time_s.len() as u128 * depths.len() as u128 * plane as u128,
    )?;
    let mut out_u = Vec::with_capacity(time_s.len() * depths.len() * plane);
    let mut out_v = Vec::with_capacity(out_u.capacity());
    for t in trange {
        for z in 0..depths.len() {
            out_u.extend(
                pu.sample(&gu, &read(u_nc, &u, t, z, zu_ax, &pu)?)
                    .iter()
                    .map(|x| x * su),
            );
            out_v.extend(
                pv.sample(&gv, &read(v_nc, &v, t, z, zv_ax, &pv)?)
                    .iter()
                    .map(|x| x * sv),
            );
        }
    }
    rotate(&mut out_u, &mut out_v, &cos_a, &sin_a, plane);
    let current = finish(u_nc, req, target, (time_s, depths), out_u, out_v, rec)?;
    Ok(ImportedCurrent { current, detected: det })
}
