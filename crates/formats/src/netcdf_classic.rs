//! NetCDF classic (CDF-1 and CDF-2) lon/lat grids read from an in-memory buffer with the
//! `netcdf3` crate (pure Rust, so it builds for wasm).
//!
//! Coordinates are found by CF conventions: a 1-D variable whose `standard_name` is
//! `longitude`/`latitude` or whose `units` are `degrees_east`/`degrees_north`, falling
//! back to the names `lon`/`lat`. Axes must be regular (to 1e-6 of a step); descending
//! latitude is flipped so grids always run south to north. `_FillValue` and
//! `missing_value` become NaN; `scale_factor`/`add_offset` are applied.

use std::io::Cursor;

use glider_core::grid::{Grid2, GridGeometry, RegularAxis};
use netcdf3::{DataSet, DataVector, FileReader};

use crate::FormatError;

/// A 2-D lon/lat grid read from a file, with what was found.
#[derive(Debug, Clone, PartialEq)]
pub struct LonLatGrid {
    /// The grid, south to north, west to east.
    pub grid: Grid2,
    /// Name of the variable read.
    pub variable: String,
    /// Its `units` attribute, if any.
    pub units: Option<String>,
}

fn attr_string(ds: &DataSet, var: &str, name: &str) -> Option<String> {
    ds.get_var_attr_as_string(var, name)
}

fn attr_f64(ds: &DataSet, var: &str, name: &str) -> Option<f64> {
    let a = ds.get_var_attr(var, name)?;
    match a.data_type() {
        netcdf3::DataType::F64 => a.get_f64()?.first().copied(),
        netcdf3::DataType::F32 => a.get_f32()?.first().map(|v| f64::from(*v)),
        netcdf3::DataType::I32 => a.get_i32()?.first().map(|v| f64::from(*v)),
        netcdf3::DataType::I16 => a.get_i16()?.first().map(|v| f64::from(*v)),
        netcdf3::DataType::I8 => a.get_i8()?.first().map(|v| f64::from(*v)),
        netcdf3::DataType::U8 => a.get_u8()?.first().map(|v| f64::from(*v)),
    }
}

fn as_f64(v: DataVector) -> Vec<f64> {
    match v {
        DataVector::I8(d) => d.into_iter().map(f64::from).collect(),
        DataVector::U8(d) => d.into_iter().map(f64::from).collect(),
        DataVector::I16(d) => d.into_iter().map(f64::from).collect(),
        DataVector::I32(d) => d.into_iter().map(f64::from).collect(),
        DataVector::F32(d) => d.into_iter().map(f64::from).collect(),
        DataVector::F64(d) => d,
    }
}

fn find_coordinate(ds: &DataSet, standard_name: &str, units: &str, fallback: &[&str]) -> Option<String> {
    let names = ds.get_var_names();
    let one_d = |n: &String| ds.get_var(n).is_some_and(|v| v.num_dims() == 1);
    names
        .iter()
        .filter(|n| one_d(n))
        .find(|n| attr_string(ds, n, "standard_name").as_deref() == Some(standard_name))
        .or_else(|| {
            names
                .iter()
                .filter(|n| one_d(n))
                .find(|n| attr_string(ds, n, "units").as_deref() == Some(units))
        })
        .or_else(|| {
            names
                .iter()
                .filter(|n| one_d(n))
                .find(|n| fallback.contains(&n.as_str()))
        })
        .cloned()
}

/// A regular axis from coordinate values, and whether it had to be reversed.
fn regular_axis(name: &'static str, values: &[f64]) -> Result<(RegularAxis, bool), FormatError> {
    if values.len() < 2 || values.iter().any(|v| !v.is_finite()) {
        return Err(FormatError::Irregular {
            axis: name,
            reason: "needs at least two finite coordinates".into(),
        });
    }
    let n = values.len();
    let descending = values[n - 1] < values[0];
    let (first, last) = if descending {
        (values[n - 1], values[0])
    } else {
        (values[0], values[n - 1])
    };
    let step = (last - first) / (n - 1) as f64;
    let ordered: Vec<f64> = if descending {
        values.iter().rev().copied().collect()
    } else {
        values.to_vec()
    };
    for (i, v) in ordered.iter().enumerate() {
        if (v - (first + i as f64 * step)).abs() > 1e-6 * step.abs() + 1e-9 {
            return Err(FormatError::Irregular {
                axis: name,
                reason: format!("coordinate {i} = {v} is off the regular spacing {step}"),
            });
        }
    }
    let axis = RegularAxis::new(name, first, step, n).map_err(FormatError::Grid)?;
    Ok((axis, descending))
}

struct Meta {
    lon_name: String,
    lat_name: String,
    fill: Option<f64>,
    missing: Option<f64>,
    scale: f64,
    offset: f64,
    units: Option<String>,
}

/// Reads the 2-D variable `variable` (dimensions lat, lon) from a classic NetCDF buffer.
pub fn read_lonlat_grid(name: &str, bytes: &[u8], variable: &str) -> Result<LonLatGrid, FormatError> {
    // `netcdf3` does not export its `SeekRead` trait; the box coerces at the call.
    let mut reader =
        FileReader::open_seek_read(name, Box::new(Cursor::new(bytes.to_vec()))).map_err(|e| FormatError::NetCdf {
            file: name.to_owned(),
            reason: format!("{e:?}"),
        })?;
    let meta = {
        let ds = reader.data_set();
        let lon_name = find_coordinate(ds, "longitude", "degrees_east", &["lon", "longitude", "x"])
            .ok_or(FormatError::MissingCoordinate("longitude"))?;
        let lat_name = find_coordinate(ds, "latitude", "degrees_north", &["lat", "latitude", "y"])
            .ok_or(FormatError::MissingCoordinate("latitude"))?;
        let var = ds.get_var(variable).ok_or_else(|| FormatError::UnknownVariable {
            variable: variable.to_owned(),
            available: ds.get_var_names(),
        })?;
        let dims = var.dim_names();
        let lon_dim = ds
            .get_var(&lon_name)
            .map(|v| v.dim_names()[0].clone())
            .unwrap_or_default();
        let lat_dim = ds
            .get_var(&lat_name)
            .map(|v| v.dim_names()[0].clone())
            .unwrap_or_default();
        if dims != [lat_dim.clone(), lon_dim.clone()] {
            return Err(FormatError::Shape {
                variable: variable.to_owned(),
                dims,
                expected: format!("({lat_dim}, {lon_dim})"),
            });
        }
        Meta {
            lon_name,
            lat_name,
            fill: attr_f64(ds, variable, "_FillValue"),
            missing: attr_f64(ds, variable, "missing_value"),
            scale: attr_f64(ds, variable, "scale_factor").unwrap_or(1.0),
            offset: attr_f64(ds, variable, "add_offset").unwrap_or(0.0),
            units: attr_string(ds, variable, "units"),
        }
    };
    // `netcdf3` allocates a variable's full length before reading it; a corrupt header
    // claiming billions of values must not get that far.
    {
        let ds = reader.data_set();
        for v in [meta.lon_name.as_str(), meta.lat_name.as_str(), variable] {
            let claimed = ds
                .get_var(v)
                .map_or(0u128, |var| var.len() as u128 * var.data_type().size_of() as u128);
            if claimed > bytes.len() as u128 {
                return Err(FormatError::NetCdf {
                    file: name.to_owned(),
                    reason: format!(
                        "variable `{v}` claims {claimed} bytes but the file holds {}",
                        bytes.len()
                    ),
                });
            }
        }
    }
    let read = |r: &mut FileReader, v: &str| {
        r.read_var(v).map(as_f64).map_err(|e| FormatError::NetCdf {
            file: name.to_owned(),
            reason: format!("{v}: {e:?}"),
        })
    };
    let lon = read(&mut reader, &meta.lon_name)?;
    let lat = read(&mut reader, &meta.lat_name)?;
    let raw = read(&mut reader, variable)?;
    let (lon_axis, lon_desc) = regular_axis("lon", &lon)?;
    let (lat_axis, lat_desc) = regular_axis("lat", &lat)?;
    let Meta {
        fill,
        missing,
        scale,
        offset,
        units,
        ..
    } = meta;
    let (nx, ny) = (lon_axis.len, lat_axis.len);
    let mut values = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        let src_j = if lat_desc { ny - 1 - j } else { j };
        for i in 0..nx {
            let src_i = if lon_desc { nx - 1 - i } else { i };
            let v = raw[src_j * nx + src_i];
            let is_missing = Some(v) == fill || Some(v) == missing || !v.is_finite();
            values.push(if is_missing {
                f32::NAN
            } else {
                (v * scale + offset) as f32
            });
        }
    }
    let grid = Grid2::new(
        variable,
        GridGeometry {
            lon: lon_axis,
            lat: lat_axis,
        },
        values,
    )
    .map_err(FormatError::Grid)?;
    Ok(LonLatGrid {
        grid,
        variable: variable.to_owned(),
        units,
    })
}
