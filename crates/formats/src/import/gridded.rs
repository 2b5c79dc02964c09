//! What every regular-grid import shares: variables on (time, depth, lat, lon), any of
//! time and depth absent, cut to the request's window (0..360 longitudes shifted, windows
//! across the antimeridian joined, descending latitudes and bottom-up depths flipped), with
//! times as seconds since the mission epoch, depths in metres positive down, each
//! variable's units converted by the caller's rule, and every step in the provenance.
//! Currents ([`super::currents`]) and scalar environment fields ([`super::scalar`]) are
//! thin layers over [`read_regular`].

use std::ops::Range;

use glider_core::foundation::grid::{Axes4, PointsAxis};

use super::checks::{regular_or_increasing, reverse_levels};
use super::request::{ImportRequest, time_axis};
use super::window::horizontal_window;
use super::{Detected, Overrides, SourceRecord};
use crate::cf::{self, AxisRole, ConventionError, find_dim_axes, regular_coords};
use crate::netcdf::{Decode, NetCdf};

/// Variables read onto one set of axes, with the provenance so far.
pub(crate) struct Regular {
    /// Time, depth and horizontal axes.
    pub axes: Axes4,
    /// One array per variable asked for, in [`Axes4::index`] order; NaN where masked.
    pub values: Vec<Vec<f32>>,
    /// Source record: file, hash, variables, attributes, window, conversions.
    pub rec: SourceRecord,
}

/// Units rule: for a variable and its `units` attribute, the scale and offset that take
/// its values to the core's units (`value * scale + offset`) and the conversion to record,
/// or an error naming units that do not fit.
pub(crate) type UnitsRule<'a> =
    dyn FnMut(&str, Option<&str>, &mut Detected) -> Result<(f64, f64, Option<String>), ConventionError> + 'a;

/// Reads `vars` (the same dimensions each) for the request; `what` names the data in
/// messages (`currents`, `the field`).
pub(crate) fn read_regular(
    nc: &NetCdf,
    vars: &[String],
    req: &ImportRequest,
    ov: &Overrides,
    det: &mut Detected,
    what: &str,
    units_rule: &mut UnitsRule,
) -> Result<Regular, ConventionError> {
    let first = vars.first().cloned().unwrap_or_default();
    let axes = find_dim_axes(nc, &first)?;
    for v in &vars[1..] {
        if nc.variable_info(v)?.dims != nc.variable_info(&first)?.dims {
            return Err(ConventionError::Unsupported {
                file: nc.name().to_owned(),
                construct: format!("`{first}` and `{v}` on different grids"),
                reason: "a staggered grid needs the ROMS importer".into(),
            });
        }
    }
    let n = axes.len();
    let role_at = |k: usize| axes.get(k).map(|a| a.role);
    let missing = |axis| ConventionError::MissingCoordinate {
        file: nc.name().to_owned(),
        variable: first.clone(),
        axis,
        looked_for: "standard_name, units, axis or the usual names",
    };
    if n < 2 || role_at(n - 1) != Some(AxisRole::Lon) || role_at(n - 2) != Some(AxisRole::Lat) {
        let found: Vec<String> = axes.iter().map(|a| format!("{} ({:?})", a.dim, a.role)).collect();
        return Err(ConventionError::Unsupported {
            file: nc.name().to_owned(),
            construct: format!("`{first}` with dimensions {}", found.join(", ")),
            reason: format!("{what} need (time, depth, lat, lon) in that order, time and depth optional"),
        });
    }
    let outer = &axes[..n - 2];
    let time_ax = outer.iter().position(|a| a.role == AxisRole::Time);
    let depth_ax = outer.iter().position(|a| a.role == AxisRole::Depth);
    if let Some(a) = outer
        .iter()
        .find(|a| a.len > 1 && !matches!(a.role, AxisRole::Time | AxisRole::Depth))
    {
        return Err(ConventionError::Unsupported {
            file: nc.name().to_owned(),
            construct: format!("dimension `{}` of `{first}`", a.dim),
            reason: format!("it is neither time nor depth ({})", a.reason),
        });
    }
    for a in &axes {
        det.choose(
            &format!("{:?}", a.role).to_lowercase(),
            a.coord.clone().unwrap_or_else(|| a.dim.clone()),
            &a.reason,
        );
    }
    let mut rec = SourceRecord {
        source: nc.name().to_owned(),
        sha256: Some(nc.sha256()?),
        variables: vars.to_vec(),
        window: req.bbox,
        ..SourceRecord::default()
    };

    let coord = |k: usize| {
        axes[k]
            .coord
            .clone()
            .ok_or_else(|| missing(if k == n - 1 { "longitude" } else { "latitude" }))
    };
    let (lon_name, lat_name) = (coord(n - 1)?, coord(n - 2)?);
    let lon = regular_coords(nc, &lon_name, "longitude", &nc.read(&lon_name, None, Decode::Cf)?)?;
    let lat = regular_coords(nc, &lat_name, "latitude", &nc.read(&lat_name, None, Decode::Cf)?)?;
    let win = horizontal_window(nc, lon, lat, req.bbox.as_ref())?;

    // Time: seconds since the mission epoch.
    let mut ranges: Vec<Range<u64>> = outer.iter().map(|a| 0..a.len).collect();
    let time_s = match time_ax {
        None => {
            det.warnings
                .push(format!("`{first}` has no time axis; the field is constant in time"));
            vec![0.0]
        }
        Some(k) => {
            let name = outer[k].coord.clone().ok_or_else(|| missing("time"))?;
            let (t, r) = time_axis(nc, &name, req, ov, &mut rec)?;
            ranges[k] = r.start as u64..r.end as u64;
            t
        }
    };
    // Depth: metres, positive down.
    let (depth_m, depth_reversed) = match depth_ax {
        None => {
            det.warnings.push(format!(
                "`{first}` has no depth axis; the surface field applies at every depth"
            ));
            (vec![0.0], false)
        }
        Some(k) => {
            let name = outer[k].coord.clone().ok_or_else(|| missing("depth"))?;
            let units = cf::units(nc, &name).unwrap_or_else(|| "m".into());
            let scale = cf::length_scale_m(&units).ok_or_else(|| ConventionError::Units {
                file: nc.name().to_owned(),
                variable: name.clone(),
                units: units.clone(),
                expected: "a length (m)",
            })?;
            let up = ov.positive_up.or_else(|| cf::positive_up(nc, &name)).unwrap_or(false);
            let sign = if up { -scale } else { scale };
            let mut z: Vec<f64> = nc.read(&name, None, Decode::Cf)?.iter().map(|&d| d * sign).collect();
            let reversed = z.len() > 1 && z[1] < z[0];
            if reversed {
                z.reverse();
            }
            regular_or_increasing(nc, &name, "depth", &z)?;
            let keep = req
                .max_depth_m
                .map_or(z.len(), |m| z.iter().position(|&d| d >= m).map_or(z.len(), |i| i + 1));
            let r = if reversed { z.len() - keep..z.len() } else { 0..keep };
            ranges[k] = r.start as u64..r.end as u64;
            rec.conversion(format!(
                "depth `{name}` in {units}, positive {} , to metres positive down",
                if up { "up" } else { "down" }
            ));
            (z[..keep].to_vec(), reversed)
        }
    };

    let mut values = Vec::with_capacity(vars.len());
    for var in vars {
        let (scale, offset, conversion) = units_rule(var, cf::units(nc, var).as_deref(), det)?;
        rec.cf_attributes(nc, var);
        let mut v = win.read(nc, var, &ranges, Decode::Cf)?;
        if depth_reversed {
            reverse_levels(&mut v, &ranges, depth_ax, win.geometry.cells());
        }
        if scale != 1.0 || offset != 0.0 {
            #[allow(clippy::cast_possible_truncation)]
            v.iter_mut().for_each(|x| *x = (f64::from(*x) * scale + offset) as f32);
        }
        if let Some(c) = conversion {
            rec.conversion(c);
        }
        values.push(v);
    }
    if win.lat_descending {
        rec.conversion("latitude reversed to run south to north");
    }
    if win.lon_shift_deg != 0.0 {
        rec.conversion(format!("longitude shifted by {} degrees", win.lon_shift_deg));
    }
    let grid_err = |e: glider_core::foundation::grid::GridError| ConventionError::Unsupported {
        file: nc.name().to_owned(),
        construct: format!("{what} grid"),
        reason: e.to_string(),
    };
    let axes = Axes4 {
        time_s: PointsAxis::new("time", time_s).map_err(grid_err)?,
        depth_m: PointsAxis::new("depth", depth_m).map_err(grid_err)?,
        geometry: win.geometry,
    };
    Ok(Regular { axes, values, rec })
}
