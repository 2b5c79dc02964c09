//! Which dimension of a variable is longitude, latitude, depth or time, found from its
//! coordinate variable by CF attributes first and names last, with the reason recorded;
//! and the checks that make a coordinate usable as a regular axis.

use super::{ConventionError, standard_name, units};
use crate::netcdf::{Decode, NetCdf};

/// The role a dimension plays.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum AxisRole {
    /// Degrees east.
    Lon,
    /// Degrees north.
    Lat,
    /// A vertical length coordinate (depth or height).
    Depth,
    /// An ocean sigma/s coordinate (ROMS `s_rho`), converted to depth through `h`.
    Sigma,
    /// Time.
    Time,
    /// Anything else (an index dimension such as ROMS `xi_rho`).
    Other,
}

/// One dimension of a data variable and what it was found to be.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DimAxis {
    /// Dimension name.
    pub dim: String,
    /// Its length.
    pub len: u64,
    /// What it is.
    pub role: AxisRole,
    /// The coordinate variable that says so, if any.
    pub coord: Option<String>,
    /// Why: the attribute or name that decided.
    pub reason: String,
}

const LON_UNITS: [&str; 6] = [
    "degrees_east",
    "degree_east",
    "degree_e",
    "degrees_e",
    "degreee",
    "degreese",
];
const LAT_UNITS: [&str; 6] = [
    "degrees_north",
    "degree_north",
    "degree_n",
    "degrees_n",
    "degreen",
    "degreesn",
];

fn lower(s: Option<String>) -> String {
    s.unwrap_or_default().to_ascii_lowercase()
}

/// The role of a 1-D coordinate variable, and why.
pub fn coordinate_role(nc: &NetCdf, coord: &str) -> Option<(AxisRole, String)> {
    let sn = lower(standard_name(nc, coord));
    let u = lower(units(nc, coord));
    let axis = lower(nc.attr_text(coord, "axis"));
    let name = coord.rsplit('/').next().unwrap_or(coord).to_ascii_lowercase();
    let by = |role, why: String| Some((role, why));
    match sn.as_str() {
        "longitude" | "grid_longitude" => return by(AxisRole::Lon, "standard_name longitude".into()),
        "latitude" | "grid_latitude" => return by(AxisRole::Lat, "standard_name latitude".into()),
        "time" => return by(AxisRole::Time, "standard_name time".into()),
        "depth" | "height" | "altitude" | "sea_water_depth" => {
            return by(AxisRole::Depth, format!("standard_name {sn}"));
        }
        s if s.starts_with("ocean_s_coordinate") || s.starts_with("ocean_sigma") => {
            return by(AxisRole::Sigma, format!("standard_name {sn}"));
        }
        _ => {}
    }
    if LON_UNITS.contains(&u.as_str()) {
        return by(AxisRole::Lon, format!("units {u}"));
    }
    if LAT_UNITS.contains(&u.as_str()) {
        return by(AxisRole::Lat, format!("units {u}"));
    }
    if u.contains(" since ") {
        return by(AxisRole::Time, format!("units `{u}`"));
    }
    match axis.as_str() {
        "x" if u.starts_with("degree") => return by(AxisRole::Lon, "axis X in degrees".into()),
        "y" if u.starts_with("degree") => return by(AxisRole::Lat, "axis Y in degrees".into()),
        "z" => return by(AxisRole::Depth, "axis Z".into()),
        "t" => return by(AxisRole::Time, "axis T".into()),
        _ => {}
    }
    if nc.attr_text(coord, "positive").is_some() && super::length_scale_m(&u).is_some() {
        return by(AxisRole::Depth, "positive attribute with length units".into());
    }
    let geographic_unitless = u.is_empty() || u.starts_with("degree");
    match name.as_str() {
        "lon" | "longitude" | "long" | "nav_lon" | "lon_rho" if geographic_unitless => {
            by(AxisRole::Lon, format!("name `{name}`"))
        }
        "lat" | "latitude" | "nav_lat" | "lat_rho" if geographic_unitless => {
            by(AxisRole::Lat, format!("name `{name}`"))
        }
        "time" | "mt" | "time_counter" | "ocean_time" | "scrum_time" | "t" => {
            by(AxisRole::Time, format!("name `{name}`"))
        }
        "depth"
        | "depthu"
        | "depthv"
        | "deptht"
        | "depthw"
        | "z"
        | "lev"
        | "level"
        | "zlev"
        | "depth_below_surface" => by(AxisRole::Depth, format!("name `{name}`")),
        "s_rho" | "s_w" => by(AxisRole::Sigma, format!("name `{name}` (ROMS)")),
        // GMT writes geographic grids with bare `x`/`y`; accepted only when the values
        // could be degrees, and reported as an assumption.
        "x" | "y" if geographic_unitless => {
            let values = nc.read(coord, None, Decode::Raw).ok()?;
            let limit = if name == "x" { 360.0 } else { 90.0 };
            if values.iter().all(|v| v.is_finite() && v.abs() <= limit) {
                let role = if name == "x" { AxisRole::Lon } else { AxisRole::Lat };
                by(
                    role,
                    format!("name `{name}` with values in degree range (assumed; no units)"),
                )
            } else {
                None
            }
        }
        _ => None,
    }
}

/// The role of each dimension of `variable`, from the coordinate variable of the same
/// name (in the variable's group or the root) where there is one.
pub fn find_dim_axes(nc: &NetCdf, variable: &str) -> Result<Vec<DimAxis>, ConventionError> {
    let info = nc.variable_info(variable)?;
    let group = variable
        .rsplit_once('/')
        .map(|(g, _)| format!("{g}/"))
        .unwrap_or_default();
    let mut out = Vec::with_capacity(info.dims.len());
    for (dim, len) in info.dims {
        let candidates = [format!("{group}{dim}"), dim.clone()];
        let coord = candidates.into_iter().find(|c| {
            nc.variable_info(c)
                .is_ok_and(|v| v.numeric && v.dims.len() == 1 && v.dims[0].0 == dim)
        });
        let found = coord.as_deref().and_then(|c| coordinate_role(nc, c));
        let (role, reason) = found.unwrap_or_else(|| match dim.to_ascii_lowercase().as_str() {
            "time" | "mt" | "time_counter" | "ocean_time" => (AxisRole::Time, format!("dimension name `{dim}`")),
            _ => (AxisRole::Other, "no coordinate variable or recognised name".into()),
        });
        out.push(DimAxis {
            dim,
            len,
            role,
            coord,
            reason,
        });
    }
    Ok(out)
}

/// A coordinate made regular: start and step after putting it in increasing order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegularCoords {
    /// First coordinate, after reordering.
    pub start: f64,
    /// Spacing (positive).
    pub step: f64,
    /// Number of points.
    pub len: usize,
    /// Whether the file stores them decreasing (latitude north to south, say).
    pub descending: bool,
}

/// Checks that coordinates are finite, strictly monotonic and evenly spaced (to a
/// thousandth of a step, which float32 coordinates need), naming the first break.
pub fn regular_coords(
    nc: &NetCdf,
    variable: &str,
    axis: &'static str,
    values: &[f64],
) -> Result<RegularCoords, ConventionError> {
    let nonmono = |reason: String| ConventionError::NonMonotonic {
        file: nc.name().to_owned(),
        variable: variable.to_owned(),
        axis,
        reason,
    };
    if let Some(i) = values.iter().position(|v| !v.is_finite()) {
        return Err(nonmono(format!("value {i} is {} (fill or NaN)", values[i])));
    }
    if values.len() < 2 {
        return Err(ConventionError::Irregular {
            file: nc.name().to_owned(),
            variable: variable.to_owned(),
            axis,
            reason: format!("{} point(s); a grid axis needs at least two", values.len()),
        });
    }
    let descending = values[1] < values[0];
    for (i, w) in values.windows(2).enumerate() {
        if w[1] == w[0] {
            return Err(nonmono(format!("values {i} and {} are both {}", i + 1, w[0])));
        }
        if (w[1] < w[0]) != descending {
            return Err(nonmono(format!(
                "direction changes at value {} ({} after {})",
                i + 1,
                w[1],
                w[0]
            )));
        }
    }
    let n = values.len();
    let (first, last) = if descending {
        (values[n - 1], values[0])
    } else {
        (values[0], values[n - 1])
    };
    let step = (last - first) / (n - 1) as f64;
    for k in 0..n {
        let v = if descending { values[n - 1 - k] } else { values[k] };
        let expected = first + k as f64 * step;
        if (v - expected).abs() > 1e-3 * step + 1e-6 * v.abs() {
            return Err(ConventionError::Irregular {
                file: nc.name().to_owned(),
                variable: variable.to_owned(),
                axis,
                reason: format!("point {k} is {v}, regular spacing {step} puts it at {expected}"),
            });
        }
    }
    Ok(RegularCoords {
        start: first,
        step,
        len: n,
        descending,
    })
}
