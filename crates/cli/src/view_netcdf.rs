//! The gridded fields of the sealed planner view as a CF NetCDF classic file
//! (`planner-view.nc`, written by `planner-view` beside `planner-view.json`), for planners
//! that read NetCDF (xarray, netCDF4-python, MATLAB): the mission grid's seabed depth and
//! cell classes on (lat, lon), and the prior, its uncertainty and the sampling value on
//! (time, depth, lat, lon) of their own axes. The JSON file stays the view of record (its
//! digest is in the global attribute `planner_view_digest`); the currents, segments and
//! mission are in the JSON only. Written with `netcdf-writer`, as the tests' NetCDF
//! fixtures are; it lives in the CLI so that the page's wasm does not carry a writer.

use glider_core::foundation::grid::{Axes4, GridGeometry, RegularAxis};
use glider_core::planning::sealed::{CELL_CLASSES, SealedView};
use glider_core::science::environment::ScalarField;
use netcdf_writer::{DimensionId, NcAttrValue, NcFileBuilder, NcWriteOptions};

/// File name of the NetCDF copy in `--out`.
pub const VIEW_NETCDF_FILE: &str = "planner-view.nc";

/// Fill value of the float variables (NaN in the view: missing data).
const FILL: f32 = 9.969_21e36;

fn text(s: &str) -> NcAttrValue {
    NcAttrValue::Chars(s.to_owned())
}

fn axis_values(a: &RegularAxis) -> Vec<f64> {
    (0..a.len).map(|i| a.value(i)).collect()
}

fn coordinate(
    b: &mut NcFileBuilder,
    name: &str,
    values: &[f64],
    attrs: &[(&str, &str)],
) -> anyhow::Result<DimensionId> {
    let d = b.add_dimension(name, values.len() as u64)?;
    let v = b.add_variable::<f64>(name, &[d])?;
    for (k, value) in attrs {
        b.add_variable_attribute(v, *k, text(value))?;
    }
    b.write_variable(v, values)?;
    Ok(d)
}

/// (lat, lon) dimensions of `g`, named with `suffix`.
fn horizontal(b: &mut NcFileBuilder, g: &GridGeometry, suffix: &str) -> anyhow::Result<[DimensionId; 2]> {
    let lat = coordinate(
        b,
        &format!("lat{suffix}"),
        &axis_values(&g.lat),
        &[("units", "degrees_north"), ("standard_name", "latitude")],
    )?;
    let lon = coordinate(
        b,
        &format!("lon{suffix}"),
        &axis_values(&g.lon),
        &[("units", "degrees_east"), ("standard_name", "longitude")],
    )?;
    Ok([lat, lon])
}

fn floats(values: &[f32]) -> Vec<f32> {
    values.iter().map(|v| if v.is_finite() { *v } else { FILL }).collect()
}

/// The view's gridded fields as NetCDF classic bytes.
pub fn write_view_netcdf(view: &SealedView) -> anyhow::Result<Vec<u8>> {
    let mut b = NcFileBuilder::new();
    for (k, v) in [
        ("Conventions", "CF-1.8"),
        ("title", "glider-range sealed planner view: gridded fields"),
        ("planner_view_format", view.format.as_str()),
        ("planner_view_digest", view.digest.as_str()),
        (
            "source",
            "glider-range planner-view; the JSON planner-view.json is the view of record",
        ),
    ] {
        b.add_attribute(k, text(v))?;
    }
    let grid = view.bathymetry.depth_m.geometry;
    let [lat, lon] = horizontal(&mut b, &grid, "")?;
    let depth = b.add_variable::<f32>("seabed_depth", &[lat, lon])?;
    for (k, v) in [
        ("units", "m"),
        ("positive", "down"),
        ("standard_name", "sea_floor_depth_below_sea_surface"),
        ("long_name", "seabed depth of the mission grid (negative on land)"),
    ] {
        b.add_variable_attribute(depth, k, text(v))?;
    }
    b.add_variable_attribute(depth, "_FillValue", NcAttrValue::Floats(vec![FILL]))?;
    b.write_variable(depth, &floats(&view.bathymetry.depth_m.values))?;
    let class = b.add_variable::<i8>("cell_class", &[lat, lon])?;
    b.add_variable_attribute(class, "long_name", text("class of each mission-grid node"))?;
    b.add_variable_attribute(
        class,
        "flag_values",
        NcAttrValue::Bytes((0..CELL_CLASSES.len() as i8).collect()),
    )?;
    b.add_variable_attribute(class, "flag_meanings", text(&CELL_CLASSES.join(" ")))?;
    let codes: Vec<i8> = view.cell_class.iter().map(|&c| c as i8).collect();
    b.write_variable(class, &codes)?;

    let time_units = format!(
        "seconds since {}",
        view.mission.clock.start_utc.replace('T', " ").replace('Z', "")
    );
    let mut axes_written: Vec<(Axes4, [DimensionId; 4])> = Vec::new();
    for (name, field, long_name) in [
        ("prior", &view.prior, "planner prior"),
        (
            "uncertainty",
            &view.uncertainty,
            "prior uncertainty (standard deviation)",
        ),
        ("sampling_value", &view.sampling_value, "sampling value"),
    ] {
        let dims = match axes_written.iter().find(|(a, _)| *a == field.field.axes) {
            Some((_, d)) => *d,
            None => {
                let suffix = if axes_written.is_empty() {
                    String::new()
                } else {
                    format!("_{name}")
                };
                let a = &field.field.axes;
                let t = coordinate(
                    &mut b,
                    &format!("time{suffix}"),
                    &a.time_s.values,
                    &[
                        ("units", &time_units),
                        ("standard_name", "time"),
                        ("calendar", "standard"),
                    ],
                )?;
                let z = coordinate(
                    &mut b,
                    &format!("depth{suffix}"),
                    &a.depth_m.values,
                    &[("units", "m"), ("positive", "down"), ("standard_name", "depth")],
                )?;
                let [y, x] = if a.geometry == grid {
                    [lat, lon]
                } else {
                    horizontal(&mut b, &a.geometry, &format!("_field{suffix}"))?
                };
                axes_written.push((a.clone(), [t, z, y, x]));
                [t, z, y, x]
            }
        };
        scalar(&mut b, name, field, long_name, &view.units, dims)?;
    }
    Ok(b.to_vec(NcWriteOptions::classic())?.1)
}

fn scalar(
    b: &mut NcFileBuilder,
    name: &str,
    field: &ScalarField,
    long_name: &str,
    units: &str,
    dims: [DimensionId; 4],
) -> anyhow::Result<()> {
    let v = b.add_variable::<f32>(name, &dims)?;
    let units = if name == "sampling_value" { "1" } else { units };
    b.add_variable_attribute(v, "long_name", text(long_name))?;
    b.add_variable_attribute(v, "units", text(units))?;
    b.add_variable_attribute(v, "_FillValue", NcAttrValue::Floats(vec![FILL]))?;
    b.write_variable(v, &floats(&field.field.values))?;
    Ok(())
}
