//! A run's executed trajectory as a CF discrete-sampling-geometry file (`trajectory.nc`,
//! CF-1.8 `featureType = "trajectory"`, NetCDF classic), for xarray, netCDF4-python, MATLAB
//! and the glider tools that read IOOS glider DAC files: every integration-step state of
//! every glider of the fleet (the dive/climb detail of `track.csv`), one trajectory per
//! glider in the contiguous ragged-array representation (`rowSize` counts each glider's
//! points on the `obs` dimension). Names follow the IOOS glider DAC where one fits (`time`,
//! `lat`, `lon`, `depth`, `trajectory`); the run's fingerprint, episode and planner are
//! global attributes. The checksummed bundle stays the record of the run: this file is a
//! copy in another format, outside the manifest. Written with `netcdf-writer`, behind this
//! crate's `netcdf-write` feature (the CLI and Python turn it on), so the page's wasm
//! carries no writer.

use glider_core::pipeline::artifact::MissionResult;
use glider_core::vehicle::engine::State;
use netcdf_writer::{DimensionId, NcAttrValue, NcFileBuilder, NcWriteOptions, VariableId};

/// Why the file could not be written (the writer's own refusal: a dimension or variable
/// it cannot hold).
#[derive(Debug, thiserror::Error)]
#[error("writing {TRAJECTORY_NETCDF_FILE}: {0}")]
pub struct TrajectoryNetcdfError(#[from] netcdf_writer::Error);

/// File name in a run's output folder.
pub const TRAJECTORY_NETCDF_FILE: &str = "trajectory.nc";

/// A double variable: name, attributes, value of a state.
type F64Var = (&'static str, &'static [(&'static str, &'static str)], fn(&State) -> f64);
/// A float variable: name, standard name, units, long name, value of a state (if any).
type F32Var = (
    &'static str,
    &'static str,
    &'static str,
    &'static str,
    fn(&State) -> Option<f64>,
);

/// Fill value of the float variables (an absent altitude or current).
const FILL: f32 = 9.969_21e36;

fn text(s: &str) -> NcAttrValue {
    NcAttrValue::Chars(s.to_owned())
}

fn attrs(b: &mut NcFileBuilder, v: VariableId, list: &[(&str, &str)]) -> Result<(), TrajectoryNetcdfError> {
    for (k, value) in list {
        b.add_variable_attribute(v, *k, text(value))?;
    }
    Ok(())
}

/// The run's trajectory as NetCDF classic bytes.
pub fn write_trajectory_netcdf(r: &MissionResult) -> Result<Vec<u8>, TrajectoryNetcdfError> {
    let mut b = NcFileBuilder::new();
    let start = r.mission.clock.start_utc.replace('T', " ").replace('Z', "");
    for (k, v) in [
        ("Conventions", "CF-1.8"),
        ("featureType", "trajectory"),
        ("title", "glider-range executed trajectory"),
        (
            "source",
            "glider-range: the current-advected executed trajectory, every integration step",
        ),
        ("fingerprint", r.fingerprint.as_str()),
        ("episode_id", r.episode.id.as_str()),
        ("episode_digest", r.episode.digest.as_str()),
        ("planner", r.planner.id.as_str()),
        ("planner_version", r.planner.version.as_str()),
        ("time_coverage_start", r.mission.clock.start_utc.as_str()),
    ] {
        b.add_attribute(k, text(v))?;
    }
    // No clock time in it: the same run writes the same bytes.
    b.add_attribute(
        "history",
        text(&format!("glider-range {} run", env!("CARGO_PKG_VERSION"))),
    )?;
    b.add_attribute("planner_seed", NcAttrValue::Doubles(vec![r.planner.seed as f64]))?;
    let runs = &r.runs;
    let id_len = runs.iter().map(|g| g.glider_id.len()).max().unwrap_or(1).max(1);
    let n_obs: usize = runs.iter().map(|g| g.track.len()).sum();
    let traj: DimensionId = b.add_dimension("trajectory", runs.len() as u64)?;
    let strlen = b.add_dimension("name_strlen", id_len as u64)?;
    let obs = b.add_dimension("obs", n_obs as u64)?;

    let id = b.add_char_variable("trajectory", &[traj, strlen])?;
    attrs(&mut b, id, &[("cf_role", "trajectory_id"), ("long_name", "glider id")])?;
    let mut ids = vec![0u8; runs.len() * id_len];
    for (k, g) in runs.iter().enumerate() {
        ids[k * id_len..k * id_len + g.glider_id.len()].copy_from_slice(g.glider_id.as_bytes());
    }
    b.write_char_variable(id, &ids)?;
    let rows = b.add_variable::<i32>("rowSize", &[traj])?;
    attrs(
        &mut b,
        rows,
        &[
            ("sample_dimension", "obs"),
            ("long_name", "number of points of this glider's trajectory"),
        ],
    )?;
    let counts: Vec<i32> = runs
        .iter()
        .map(|g| i32::try_from(g.track.len()).unwrap_or(i32::MAX))
        .collect();
    b.write_variable(rows, &counts)?;

    let states = || runs.iter().flat_map(|g| &g.track);
    let time_units = format!("seconds since {start}");
    let f64s: [F64Var; 4] = [
        (
            "time",
            &[
                ("standard_name", "time"),
                ("units", ""),
                ("calendar", "standard"),
                ("axis", "T"),
            ],
            |s| s.t_s,
        ),
        (
            "lat",
            &[("standard_name", "latitude"), ("units", "degrees_north"), ("axis", "Y")],
            |s| s.lat_deg,
        ),
        (
            "lon",
            &[("standard_name", "longitude"), ("units", "degrees_east"), ("axis", "X")],
            |s| s.lon_deg,
        ),
        (
            "depth",
            &[
                ("standard_name", "depth"),
                ("units", "m"),
                ("positive", "down"),
                ("axis", "Z"),
            ],
            |s| s.depth_m,
        ),
    ];
    for (name, list, get) in f64s {
        let v = b.add_variable::<f64>(name, &[obs])?;
        for (k, value) in list {
            let value = if *k == "units" && name == "time" {
                time_units.as_str()
            } else {
                value
            };
            b.add_variable_attribute(v, *k, text(value))?;
        }
        b.write_variable(v, &states().map(get).collect::<Vec<f64>>())?;
    }
    let f32s: [F32Var; 4] = [
        (
            "heading",
            "platform_orientation",
            "degree",
            "heading, clockwise from true north",
            |s| Some(s.heading_deg),
        ),
        (
            "altitude",
            "height_above_sea_floor",
            "m",
            "height above the seabed",
            |s| s.altitude_m,
        ),
        (
            "u",
            "eastward_sea_water_velocity",
            "m s-1",
            "eastward current at the glider",
            |s| s.current_u_mps,
        ),
        (
            "v",
            "northward_sea_water_velocity",
            "m s-1",
            "northward current at the glider",
            |s| s.current_v_mps,
        ),
    ];
    for (name, standard, units, long, get) in f32s {
        let v = b.add_variable::<f32>(name, &[obs])?;
        attrs(
            &mut b,
            v,
            &[
                ("standard_name", standard),
                ("units", units),
                ("long_name", long),
                ("coordinates", "time lat lon depth"),
            ],
        )?;
        b.add_variable_attribute(v, "_FillValue", NcAttrValue::Floats(vec![FILL]))?;
        let values: Vec<f32> = states()
            .map(|s| get(s).filter(|x| x.is_finite()).map_or(FILL, |x| x as f32))
            .collect();
        b.write_variable(v, &values)?;
    }
    Ok(b.to_vec(NcWriteOptions::classic())?.1)
}
