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

use glider_core::world::currents::GriddedCurrent;

use super::checks::refuse_unstructured;
use super::gridded::{Regular, read_regular};
use super::request::ImportRequest;
use super::{Convention, Detected, Overrides};
use crate::cf::{self, ConventionError};
use crate::netcdf::NetCdf;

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
        hint: "none has a known name or standard_name (eastward_sea_water_velocity, water_u, uo, ...): name them (`--u` and `--v` on the command line)".into(),
    })
}

/// Reads a regular-grid current.
pub fn import_currents(nc: &NetCdf, req: &ImportRequest, ov: &Overrides) -> Result<ImportedCurrent, ConventionError> {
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
