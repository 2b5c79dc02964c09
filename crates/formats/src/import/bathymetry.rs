//! Relief and bathymetry grids (ETOPO, GEBCO, GMT, CF `sea_floor_depth_below_sea_level`)
//! to the core's [`Bathymetry`]: depth in metres, positive down, negative on land.
//!
//! The variable is the one named, else the first 2-D lat/lon variable whose standard
//! name or name says relief. Its sign comes from CF `positive`, then the standard name
//! (`sea_floor_depth...` is down, `altitude`/`height` up), then the name (`elevation`,
//! `z`, `topo` up; `depth`, `h` down); a guess is reported as a warning.

use glider_core::foundation::geo::BoundingBox;
use glider_core::foundation::grid::Grid2;
use glider_core::world::bathymetry::Bathymetry;

use super::window::horizontal_window;
use super::{Convention, Detected, Overrides, SourceRecord};
use crate::cf::{self, AxisRole, ConventionError, find_dim_axes, regular_coords};
use crate::netcdf::{Decode, NetCdf};

/// Bathymetry read from a file, with what was detected.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedBathymetry {
    /// Depth grid (m, positive down) with its provenance.
    pub bathymetry: Bathymetry,
    /// Convention, variables and reasons.
    pub detected: Detected,
}

const DEPTH_STANDARD_NAMES: [&str; 3] = [
    "sea_floor_depth_below_sea_level",
    "sea_floor_depth",
    "sea_floor_depth_below_geoid",
];
const HEIGHT_STANDARD_NAMES: [&str; 4] = [
    "altitude",
    "surface_altitude",
    "height_above_mean_sea_level",
    "height_above_reference_ellipsoid",
];
const UP_NAMES: [&str; 8] = [
    "elevation",
    "z",
    "topo",
    "topography",
    "rose",
    "band1",
    "altitude",
    "height",
];
const DOWN_NAMES: [&str; 5] = ["depth", "h", "deptho", "bathymetry", "bathy"];

fn short(name: &str) -> String {
    name.rsplit('/').next().unwrap_or(name).to_ascii_lowercase()
}

fn is_lat_lon(nc: &NetCdf, var: &str) -> bool {
    find_dim_axes(nc, var).is_ok_and(|a| a.len() == 2 && a[0].role == AxisRole::Lat && a[1].role == AxisRole::Lon)
}

/// Picks the relief variable and says why.
fn pick_variable(nc: &NetCdf, ov: &Overrides, det: &mut Detected) -> Result<String, ConventionError> {
    if let Some(v) = &ov.variable {
        nc.variable_info(v)?;
        det.choose("variable", v, "override");
        return Ok(v.clone());
    }
    let vars = nc.variables()?;
    let two_d: Vec<&str> = vars
        .iter()
        .filter(|v| v.numeric && v.dims.len() == 2)
        .map(|v| v.path.as_str())
        .collect();
    let gridded: Vec<&str> = two_d.iter().copied().filter(|v| is_lat_lon(nc, v)).collect();
    let by_sn = gridded.iter().find(|v| {
        let sn = cf::standard_name(nc, v).unwrap_or_default();
        DEPTH_STANDARD_NAMES.contains(&sn.as_str()) || HEIGHT_STANDARD_NAMES.contains(&sn.as_str())
    });
    let by_name = || {
        gridded
            .iter()
            .find(|v| UP_NAMES.contains(&short(v).as_str()) || DOWN_NAMES.contains(&short(v).as_str()))
    };
    let (v, why) = match by_sn {
        Some(v) => (*v, "standard_name"),
        None => (
            *by_name().ok_or_else(|| ConventionError::NotFound {
                file: nc.name().to_owned(),
                what: "relief or depth variable",
                hint: format!(
                    "2-D variables: {}; name one with `variable`",
                    if two_d.is_empty() {
                        "none".to_owned()
                    } else {
                        two_d.join(", ")
                    }
                ),
            })?,
            "name",
        ),
    };
    det.choose("variable", v, why);
    Ok(v.to_owned())
}

/// Whether the variable is height (up) rather than depth, and why.
fn sign(nc: &NetCdf, var: &str, ov: &Overrides, det: &mut Detected) -> bool {
    if let Some(up) = ov.positive_up {
        det.choose("positive", if up { "up" } else { "down" }, "override");
        return up;
    }
    if let Some(up) = nc
        .attr_text(var, "positive")
        .and_then(|p| match p.to_ascii_lowercase().as_str() {
            "up" => Some(true),
            "down" => Some(false),
            _ => None,
        })
    {
        det.choose("positive", if up { "up" } else { "down" }, "attribute positive");
        return up;
    }
    let sn = cf::standard_name(nc, var).unwrap_or_default();
    if DEPTH_STANDARD_NAMES.contains(&sn.as_str()) {
        det.choose("positive", "down", format!("standard_name {sn}"));
        return false;
    }
    if HEIGHT_STANDARD_NAMES.contains(&sn.as_str()) {
        det.choose("positive", "up", format!("standard_name {sn}"));
        return true;
    }
    let up = !DOWN_NAMES.contains(&short(var).as_str());
    det.choose(
        "positive",
        if up { "up" } else { "down" },
        format!("name `{}`", short(var)),
    );
    det.warnings.push(format!(
        "`{var}` does not say which way it points; read as {} from its name (override with positive_up)",
        if up {
            "height, positive up"
        } else {
            "depth, positive down"
        }
    ));
    up
}

/// Reads bathymetry over `bbox` (the whole grid if `None`).
///
/// ```
/// use glider_formats::{Limits, import::{Overrides, bathymetry::import_bathymetry}, netcdf::NetCdf};
/// use glider_core::foundation::geo::{BoundingBox, GeoPoint};
/// let bytes = std::fs::read(concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/gom_etopo5.nc")).unwrap();
/// let nc = NetCdf::from_bytes("gom_etopo5.nc", bytes, Limits::default()).unwrap();
/// let bbox = BoundingBox::new(-89.0, 28.0, -87.0, 30.0).unwrap();
/// let b = import_bathymetry(&nc, Some(&bbox), &Overrides::default(), "").unwrap();
/// // The ETOPO5 node at 88.5 W, 28.5 N lies on the continental slope.
/// let depth = b.bathymetry.depth_at(GeoPoint::new(-88.5, 28.5).to_lonlat("p").unwrap()).unwrap();
/// assert!(depth > 500.0 && depth < 3000.0);
/// ```
pub fn import_bathymetry(
    nc: &NetCdf,
    bbox: Option<&BoundingBox>,
    ov: &Overrides,
    notes: &str,
) -> Result<ImportedBathymetry, ConventionError> {
    super::checks::refuse_unstructured(nc)?;
    let mut det = Detected::new(Convention::Relief);
    let var = pick_variable(nc, ov, &mut det)?;
    let axes = find_dim_axes(nc, &var)?;
    let missing = |axis| ConventionError::MissingCoordinate {
        file: nc.name().to_owned(),
        variable: var.clone(),
        axis,
        looked_for: "standard_name, units degrees_east/north, axis X/Y, or the names lon/lat/x/y",
    };
    if axes.len() != 2 {
        return Err(ConventionError::Unsupported {
            file: nc.name().to_owned(),
            construct: format!("{}-D relief variable `{var}`", axes.len()),
            reason: "bathymetry needs a 2-D (lat, lon) grid".into(),
        });
    }
    let lat_ax = axes
        .iter()
        .find(|a| a.role == AxisRole::Lat)
        .ok_or_else(|| missing("latitude"))?;
    let lon_ax = axes
        .iter()
        .find(|a| a.role == AxisRole::Lon)
        .ok_or_else(|| missing("longitude"))?;
    if axes[0].role != AxisRole::Lat {
        return Err(ConventionError::Unsupported {
            file: nc.name().to_owned(),
            construct: format!("`{var}` stored (lon, lat)"),
            reason: "rows must be latitudes; transpose the file (ncpdq -a lat,lon)".into(),
        });
    }
    let (lon_name, lat_name) = (
        lon_ax.coord.clone().unwrap_or_default(),
        lat_ax.coord.clone().unwrap_or_default(),
    );
    det.choose("lon", &lon_name, &lon_ax.reason);
    det.choose("lat", &lat_name, &lat_ax.reason);
    let lon = regular_coords(nc, &lon_name, "longitude", &nc.read(&lon_name, None, Decode::Cf)?)?;
    let lat = regular_coords(nc, &lat_name, "latitude", &nc.read(&lat_name, None, Decode::Cf)?)?;
    let win = horizontal_window(nc, lon, lat, bbox)?;
    let up = sign(nc, &var, ov, &mut det);
    let units = cf::units(nc, &var);
    let scale = match units.as_deref() {
        Some(u) => cf::length_scale_m(u).ok_or_else(|| ConventionError::Units {
            file: nc.name().to_owned(),
            variable: var.clone(),
            units: u.to_owned(),
            expected: "a length (m, km, ft, fathoms)",
        })?,
        None => {
            det.warnings.push(format!("`{var}` has no units; read as metres"));
            1.0
        }
    };
    let mut values = win.read(nc, &var, &[], Decode::Cf)?;
    if values.iter().all(|v| v.is_nan()) {
        return Err(ConventionError::AllFill {
            file: nc.name().to_owned(),
            variable: var.clone(),
        });
    }
    let factor = if up { -scale } else { scale };
    #[allow(clippy::cast_possible_truncation)]
    let factor32 = factor as f32;
    values.iter_mut().for_each(|v| *v *= factor32);

    let mut rec = SourceRecord {
        source: nc.name().to_owned(),
        sha256: Some(nc.sha256()?),
        variables: vec![var.clone()],
        window: bbox.copied(),
        notes: notes.to_owned(),
        ..SourceRecord::default()
    };
    rec.cf_attributes(nc, &var);
    rec.conversion(format!("CF decode of `{var}` (fill/missing to NaN, scale/offset)"));
    if win.lat_descending {
        rec.conversion("latitude reversed to run south to north");
    }
    if win.lon_shift_deg != 0.0 {
        rec.conversion(format!("longitude shifted by {} degrees", win.lon_shift_deg));
    }
    rec.conversion(if up {
        format!("height negated to depth (positive down), times {scale} m per unit")
    } else {
        format!("depth times {scale} m per unit")
    });
    let grid = Grid2::new("bathymetry", win.geometry, values).map_err(|e| ConventionError::Unsupported {
        file: nc.name().to_owned(),
        construct: format!("grid of `{var}`"),
        reason: e.to_string(),
    })?;
    let bathymetry = Bathymetry::new(grid, rec.provenance()).map_err(|e| ConventionError::Unsupported {
        file: nc.name().to_owned(),
        construct: format!("bathymetry from `{var}`"),
        reason: e.to_string(),
    })?;
    Ok(ImportedBathymetry {
        bathymetry,
        detected: det,
    })
}
