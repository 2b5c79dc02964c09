//! CF conventions over an open NetCDF file: which dimension is longitude, latitude,
//! depth or time, how coordinates are spaced, and the units and sign conventions that
//! turn stored numbers into the core's frame (metres positive down, seconds since the
//! mission epoch, degrees east in −180..180 or continuous across a seam).
//!
//! Detection follows CF where the file is CF (`standard_name`, `axis`, `units`,
//! `positive`) and falls back, in a fixed and reported order, to what real non-CF files
//! carry: a `Unit` attribute (GlobCurrent), units in `long_name` (RTOFS), axis names
//! only (`lon`, `MT`, `depthu`), or units only (`XAXLEVITR` with `degrees_east`).

pub mod axes;
pub mod time;

pub use axes::{AxisRole, DimAxis, RegularCoords, find_dim_axes, regular_coords};
pub use time::{Calendar, TimeUnits};

use crate::netcdf::{NetCdf, NetCdfError};

/// Errors applying conventions to a file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConventionError {
    /// Reading the file failed.
    #[error(transparent)]
    NetCdf(#[from] NetCdfError),
    /// Reading a raster failed.
    #[error(transparent)]
    GeoTiff(#[from] crate::geotiff::GeoTiffError),
    /// No coordinate could be found for an axis the import needs.
    #[error("{file}: no {axis} coordinate for `{variable}` (looked for {looked_for})")]
    MissingCoordinate {
        /// File name.
        file: String,
        /// Data variable.
        variable: String,
        /// Axis wanted.
        axis: &'static str,
        /// What was tried.
        looked_for: &'static str,
    },
    /// Coordinates are not strictly monotonic.
    #[error("{file}: {axis} coordinate `{variable}` is not monotonic: {reason}")]
    NonMonotonic {
        /// File name.
        file: String,
        /// Coordinate variable.
        variable: String,
        /// Axis.
        axis: &'static str,
        /// Where it breaks.
        reason: String,
    },
    /// Coordinates are monotonic but not evenly spaced where a regular grid is needed.
    #[error("{file}: {axis} coordinate `{variable}` is not evenly spaced: {reason}")]
    Irregular {
        /// File name.
        file: String,
        /// Coordinate variable.
        variable: String,
        /// Axis.
        axis: &'static str,
        /// Where it breaks.
        reason: String,
    },
    /// A variable holds no valid value in the window.
    #[error("{file}: `{variable}` has no valid values in the window (all fill or missing)")]
    AllFill {
        /// File name.
        file: String,
        /// Variable.
        variable: String,
    },
    /// Units that cannot be converted to what the import needs.
    #[error("{file}: `{variable}` has units `{units}`; expected {expected}")]
    Units {
        /// File name.
        file: String,
        /// Variable.
        variable: String,
        /// Units found.
        units: String,
        /// What would have worked.
        expected: &'static str,
    },
    /// A time coordinate whose units or calendar cannot be read.
    #[error("{file}: time `{variable}`: {reason}")]
    Time {
        /// File name.
        file: String,
        /// Variable.
        variable: String,
        /// What is wrong.
        reason: String,
    },
    /// A construct the importers cannot use, named.
    #[error("{file}: {construct} cannot be imported: {reason}")]
    Unsupported {
        /// File name.
        file: String,
        /// The construct (compound type, unstructured grid, ...).
        construct: String,
        /// Why, and what would work.
        reason: String,
    },
    /// The requested window does not overlap the data.
    #[error("{file}: the window {window} does not overlap the data ({extent})")]
    OutsideWindow {
        /// File name.
        file: String,
        /// Window asked for.
        window: String,
        /// What the file covers.
        extent: String,
    },
    /// The variables the import needs are not in the file.
    #[error("{file}: no {what} found; {hint}")]
    NotFound {
        /// File name.
        file: String,
        /// What was looked for.
        what: &'static str,
        /// What the file has, or how to name it.
        hint: String,
    },
}

/// A variable's units, from `units` or the spellings non-CF files use (`Unit`, `UNITS`),
/// or the parenthesised tail of `long_name` (`"eastward_sea_water_velocity (m/s) "`).
pub fn units(nc: &NetCdf, variable: &str) -> Option<String> {
    for attr in ["units", "Unit", "unit", "UNITS", "Units"] {
        if let Some(u) = nc.attr_text(variable, attr).filter(|u| !u.is_empty()) {
            return Some(u);
        }
    }
    let long = nc.attr_text(variable, "long_name")?;
    let open = long.rfind('(')?;
    let close = long[open..].find(')')? + open;
    Some(long[open + 1..close].trim().to_owned()).filter(|u| !u.is_empty())
}

/// The `standard_name`, or a CF standard name written as the `long_name` (RTOFS).
pub fn standard_name(nc: &NetCdf, variable: &str) -> Option<String> {
    nc.attr_text(variable, "standard_name").or_else(|| {
        let long = nc.attr_text(variable, "long_name")?;
        let first = long.split_whitespace().next()?;
        (first.contains('_') && first.chars().all(|c| c.is_ascii_lowercase() || c == '_')).then(|| first.to_owned())
    })
}

/// Metres per unit of a length unit, if it is one.
pub fn length_scale_m(units: &str) -> Option<f64> {
    match units.trim().to_ascii_lowercase().as_str() {
        "m" | "meter" | "meters" | "metre" | "metres" => Some(1.0),
        "km" | "kilometer" | "kilometers" | "kilometre" | "kilometres" => Some(1000.0),
        "cm" | "centimeter" | "centimeters" => Some(0.01),
        "ft" | "feet" | "foot" => Some(0.3048),
        "fathom" | "fathoms" => Some(1.8288),
        _ => None,
    }
}

/// Metres per second per unit of a speed unit, if it is one.
pub fn speed_scale_mps(units: &str) -> Option<f64> {
    // ROMS writes `meter second-1`; UDUNITS spellings reduce to the short forms.
    let u = units
        .trim()
        .to_ascii_lowercase()
        .replace("meters", "m")
        .replace("metres", "m")
        .replace("meter", "m")
        .replace("seconds", "s")
        .replace("second", "s")
        .replace(' ', "");
    match u.as_str() {
        "m/s" | "ms-1" | "m.s-1" | "ms^-1" | "m*s-1" | "meter/second" | "meters/second" | "meterspersecond"
        | "metres/second" => Some(1.0),
        "cm/s" | "cms-1" | "cm.s-1" | "centimeters/second" => Some(0.01),
        "knots" | "knot" | "kt" | "kn" => Some(1852.0 / 3600.0),
        _ => None,
    }
}

/// Which way a vertical coordinate or a relief variable points: `true` for up.
/// CF `positive` wins; otherwise height-like names and standard names point up.
pub fn positive_up(nc: &NetCdf, variable: &str) -> Option<bool> {
    if let Some(p) = nc.attr_text(variable, "positive") {
        return match p.to_ascii_lowercase().as_str() {
            "up" => Some(true),
            "down" => Some(false),
            _ => None,
        };
    }
    let sn = standard_name(nc, variable).unwrap_or_default();
    if sn.contains("height") || sn.contains("altitude") || sn == "surface_altitude" {
        return Some(true);
    }
    if sn.contains("depth") {
        return Some(false);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_spellings_of_real_files_convert() {
        assert_eq!(speed_scale_mps("m s-1"), Some(1.0));
        assert_eq!(speed_scale_mps("m/s"), Some(1.0));
        assert_eq!(speed_scale_mps("cm/s"), Some(0.01));
        assert_eq!(speed_scale_mps("meter second-1"), Some(1.0));
        assert_eq!(speed_scale_mps("degC"), None);
        assert_eq!(length_scale_m("meters"), Some(1.0));
        assert_eq!(length_scale_m("km"), Some(1000.0));
        assert_eq!(length_scale_m("degrees_east"), None);
    }
}
