//! Regular-grid ocean currents to the core's [`GriddedCurrent`]: CF
//! (`eastward_sea_water_velocity`), HYCOM/RTOFS (`water_u`/`water_v`, `depth`, `MT` or
//! `time`), Copernicus Marine (`uo`/`vo`) and GlobCurrent (`eastward_eulerian_...`).
//! Variables are (time, depth, lat, lon) with any of time and depth absent; a missing
//! axis becomes one level (constant in time, or a surface field applied at all depths),
//! and says so. Times become seconds since the mission epoch; depths metres positive
//! down; speeds m/s. Values masked in the file (land, below the seabed) become zero
//! current unless asked to stay missing, and the count is recorded.
//!
//! Staggered ROMS/CROCO and curvilinear NEMO grids have their own importers
//! ([`super::roms`], [`super::nemo`]); a file of either kind is refused here by name.

use std::ops::Range;

use glider_core::foundation::geo::BoundingBox;
use glider_core::foundation::grid::SupportPolicy;
use glider_core::world::currents::GriddedCurrent;

use super::gridded::{Regular, read_regular};
use super::{Convention, Detected, Overrides, SourceRecord};
use crate::cf::{self, ConventionError, TimeUnits};
use crate::netcdf::{Decode, NetCdf};

/// What part of a current file to import, and how.
#[derive(Debug, Clone, PartialEq)]
pub struct CurrentRequest {
    /// Geographic window (the whole grid if `None`).
    pub bbox: Option<BoundingBox>,
    /// The mission epoch (Unix seconds, UTC) that times are counted from.
    pub epoch_unix_s: i64,
    /// Seconds since the epoch to cover (one time step of margin is added each side);
    /// all times if `None`.
    pub time_window_s: Option<(f64, f64)>,
    /// Deepest level needed (m); the first level at or below it is kept. All if `None`.
    pub max_depth_m: Option<f64>,
    /// What sampling outside the imported support does.
    pub policy: SupportPolicy,
    /// Masked values become 0 m/s (`true`, the default) or stay missing.
    pub missing_as_zero: bool,
    /// Grid that curvilinear files (ROMS, NEMO) are regridded onto; by default a regular
    /// grid over the box (or the file) at the file's own spacing.
    pub target: Option<glider_core::foundation::grid::GridGeometry>,
    /// Depths (m) that s-coordinate files are interpolated to; by default standard
    /// levels down to the deepest seabed in the window.
    pub depths_m: Option<Vec<f64>>,
}

impl CurrentRequest {
    /// The whole file, counted from `epoch_unix_s`, clamped outside, masked values zero.
    pub fn whole(epoch_unix_s: i64) -> Self {
        Self {
            bbox: None,
            epoch_unix_s,
            time_window_s: None,
            max_depth_m: None,
            policy: SupportPolicy::default(),
            missing_as_zero: true,
            target: None,
            depths_m: None,
        }
    }
}

/// Currents read from a file, with what was detected.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedCurrent {
    /// The field, with provenance.
    pub current: GriddedCurrent,
    /// Convention, variables, axes and reasons.
    pub detected: Detected,
}

const PAIRS: [(&str, &str, Convention); 6] = [
    ("water_u", "water_v", Convention::Hycom),
    ("uo", "vo", Convention::Copernicus),
    (
        "eastward_eulerian_current_velocity",
        "northward_eulerian_current_velocity",
        Convention::GlobCurrent,
    ),
    ("u", "v", Convention::Cf),
    ("ugos", "vgos", Convention::Copernicus),
    ("east_vel", "north_vel", Convention::Cf),
];

/// Finds the u/v pair: override, CF standard names, then the names conventions use.
fn pick_pair(nc: &NetCdf, ov: &Overrides, det: &mut Detected) -> Result<(String, String), ConventionError> {
    if let (Some(u), Some(v)) = (&ov.u, &ov.v) {
        nc.variable_info(u)?;
        nc.variable_info(v)?;
        det.choose("u", u, "override");
        det.choose("v", v, "override");
        return Ok((u.clone(), v.clone()));
    }
    let vars = nc.variables()?;
    let by_sn = |want: &[&str]| {
        vars.iter()
            .filter(|v| v.numeric && v.dims.len() >= 2)
            .find(|v| cf::standard_name(nc, &v.path).is_some_and(|sn| want.contains(&sn.as_str())))
            .map(|v| v.path.clone())
    };
    let u = by_sn(&[
        "eastward_sea_water_velocity",
        "surface_eastward_sea_water_velocity",
        "sea_water_x_velocity",
    ]);
    let v = by_sn(&[
        "northward_sea_water_velocity",
        "surface_northward_sea_water_velocity",
        "sea_water_y_velocity",
    ]);
    if let (Some(u), Some(v)) = (u, v) {
        let conv = PAIRS
            .iter()
            .find(|p| p.0 == u.rsplit('/').next().unwrap_or(&u))
            .map_or(Convention::Cf, |p| p.2);
        det.convention = conv;
        det.choose("u", &u, "standard_name eastward_sea_water_velocity");
        det.choose("v", &v, "standard_name northward_sea_water_velocity");
        return Ok((u, v));
    }
    for (u, v, conv) in PAIRS {
        if nc.has_variable(u) && nc.has_variable(v) {
            det.convention = conv;
            det.choose("u", u, format!("name `{u}` ({conv:?})"));
            det.choose("v", v, format!("name `{v}` ({conv:?})"));
            return Ok((u.to_owned(), v.to_owned()));
        }
    }
    Err(ConventionError::NotFound {
        file: nc.name().to_owned(),
        what: "eastward/northward current variables",
        hint: "name them with u and v (standard_name eastward_sea_water_velocity, water_u, uo, ...)".into(),
    })
}

/// Index range of sorted `values` covering `lo..=hi` with one point of margin.
fn cover(values: &[f64], lo: f64, hi: f64) -> Range<usize> {
    let first = values.iter().rposition(|&t| t <= lo).unwrap_or(0);
    let last = values.iter().position(|&t| t >= hi).unwrap_or(values.len() - 1);
    first..(last.max(first) + 1)
}

/// Reads a regular-grid current.
pub fn import_currents(nc: &NetCdf, req: &CurrentRequest, ov: &Overrides) -> Result<ImportedCurrent, ConventionError> {
    refuse_unstructured(nc)?;
    if nc.has_variable("lon_rho") || nc.has_variable("nav_lon") {
        let which = if nc.has_variable("lon_rho") {
            "ROMS/CROCO staggered grid"
        } else {
            "NEMO curvilinear grid"
        };
        return Err(ConventionError::Unsupported {
            file: nc.name().to_owned(),
            construct: which.into(),
            reason: "use the ROMS or NEMO importer, which regrids to the mission grid".into(),
        });
    }
    let mut det = Detected::new(ov.convention.unwrap_or(Convention::Cf));
    let (u, v) = pick_pair(nc, ov, &mut det)?;
    let speed =
        |var: &str, units: Option<&str>, det: &mut Detected| -> Result<(f64, f64, Option<String>), ConventionError> {
            let scale = match units {
                Some(s) => cf::speed_scale_mps(s).ok_or_else(|| ConventionError::Units {
                    file: nc.name().to_owned(),
                    variable: var.to_owned(),
                    units: s.to_owned(),
                    expected: "a speed (m/s, cm/s, knots)",
                })?,
                None => {
                    det.warnings.push(format!("`{var}` has no units; read as m/s"));
                    1.0
                }
            };
            Ok((
                scale,
                0.0,
                (scale != 1.0).then(|| format!("`{var}` times {scale} to m/s")),
            ))
        };
    let Regular { axes, values, mut rec } =
        read_regular(nc, &[u.clone(), v.clone()], req, ov, &mut det, "currents", &mut {
            speed
        })?;
    let [mut uu, mut vv]: [Vec<f32>; 2] = values.try_into().unwrap_or_default();
    let masked = uu.iter().chain(&vv).filter(|x| x.is_nan()).count();
    if masked == uu.len() + vv.len() {
        return Err(ConventionError::AllFill {
            file: nc.name().to_owned(),
            variable: format!("{u}, {v}"),
        });
    }
    if req.missing_as_zero && masked > 0 {
        uu.iter_mut()
            .chain(vv.iter_mut())
            .filter(|x| x.is_nan())
            .for_each(|x| *x = 0.0);
        rec.conversion(format!("{masked} masked values (land, below the seabed) set to 0 m/s"));
    }
    let current =
        GriddedCurrent::new(axes, uu, vv, req.policy, rec.provenance()).map_err(|e| ConventionError::Unsupported {
            file: nc.name().to_owned(),
            construct: "current grid".into(),
            reason: e.to_string(),
        })?;
    Ok(ImportedCurrent { current, detected: det })
}

/// Refuses unstructured (FVCOM, UGRID) meshes, which need a regular or curvilinear grid.
pub(crate) fn refuse_unstructured(nc: &NetCdf) -> Result<(), ConventionError> {
    let dims = nc.dimensions().unwrap_or_default();
    let has_dim = |n: &str| dims.iter().any(|(d, _)| d == n);
    let ugrid = nc
        .variables()
        .unwrap_or_default()
        .iter()
        .any(|v| nc.attr_text(&v.path, "cf_role").as_deref() == Some("mesh_topology"));
    if (has_dim("node") && has_dim("nele") && nc.has_variable("nv")) || ugrid {
        return Err(ConventionError::Unsupported {
            file: nc.name().to_owned(),
            construct: if ugrid { "a UGRID unstructured mesh".into() } else { "an unstructured FVCOM triangle grid (node, nele, nv)".into() },
            reason: "the range needs a regular or curvilinear grid; interpolate it to one first (e.g. with pyfvcom or xESMF)".into(),
        });
    }
    Ok(())
}

/// Times of a coordinate in seconds since the mission epoch, and the index range the
/// request covers; the units and calendar go into the provenance.
pub(crate) fn time_axis(
    nc: &NetCdf,
    name: &str,
    req: &CurrentRequest,
    ov: &Overrides,
    rec: &mut SourceRecord,
) -> Result<(Vec<f64>, Range<usize>), ConventionError> {
    let time_err = |reason: String| ConventionError::Time {
        file: nc.name().to_owned(),
        variable: name.to_owned(),
        reason,
    };
    let units = ov
        .time_units
        .clone()
        .or_else(|| cf::units(nc, name))
        .ok_or_else(|| time_err("no units; give time_units such as `hours since 2024-01-01`".into()))?;
    let calendar = ov.calendar.clone().or_else(|| nc.attr_text(name, "calendar"));
    let tu = TimeUnits::parse(&units, calendar.as_deref()).map_err(|e| {
        time_err(format!(
            "{e}; give time_units such as `seconds since 2016-01-01` if the file lacks a reference date"
        ))
    })?;
    let raw = nc.read(name, None, Decode::Cf)?;
    let mut t = Vec::with_capacity(raw.len());
    for &x in &raw {
        t.push(tu.to_unix_s(x).map_err(time_err)? - req.epoch_unix_s as f64);
    }
    regular_or_increasing(nc, name, "time", &t)?;
    let r = req.time_window_s.map_or(0..t.len(), |(a, b)| cover(&t, a, b));
    rec.attribute(name, "units", Some(units.clone()));
    rec.attribute(name, "calendar", calendar);
    rec.conversion(format!(
        "time `{units}` to seconds since the mission epoch (Unix {})",
        req.epoch_unix_s
    ));
    Ok((t[r.clone()].to_vec(), r))
}

/// Strictly increasing, or an error naming where it is not.
pub(crate) fn regular_or_increasing(
    nc: &NetCdf,
    var: &str,
    axis: &'static str,
    values: &[f64],
) -> Result<(), ConventionError> {
    for (i, w) in values.windows(2).enumerate() {
        if w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater) {
            return Err(ConventionError::NonMonotonic {
                file: nc.name().to_owned(),
                variable: var.to_owned(),
                axis,
                reason: format!("value {} ({}) does not follow value {i} ({})", i + 1, w[1], w[0]),
            });
        }
    }
    Ok(())
}

/// Reverses the depth levels of (time, depth, plane) data read from a file stored
/// bottom-up.
pub(crate) fn reverse_levels(values: &mut [f32], ranges: &[Range<u64>], depth_ax: Option<usize>, plane: usize) {
    let Some(k) = depth_ax else { return };
    let nz = (ranges[k].end - ranges[k].start) as usize;
    let block = nz * plane;
    for chunk in values.chunks_mut(block) {
        for z in 0..nz / 2 {
            let (a, b) = (z * plane, (nz - 1 - z) * plane);
            for c in 0..plane {
                chunk.swap(a + c, b + c);
            }
        }
    }
}
