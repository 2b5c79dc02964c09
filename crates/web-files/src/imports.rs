//! Files the user drops on the page (relief, currents, science fields, plans), imported
//! with `glider_formats` as `glider-range episode import` and `run --plan` import them, so
//! the page and the CLI read them the same way. What an import needs of the experiment
//! beyond its spec (the mission grid currents are cut to, the base's science units) the
//! science worker answers (`WebStudio::import_context`), so this module holds no episode.

use glider_core::foundation::canonical::to_canonical_json;
use glider_core::pipeline::experiment::ExperimentSpec;
use glider_formats::Limits;
use glider_formats::import::request::ImportRequest;
use glider_formats::import::{import_currents_any, import_relief_any};
use glider_formats::netcdf::NetCdf;
use serde_json::json;
use wasm_bindgen::prelude::*;

use crate::js;

fn parse_spec(text: &str) -> Result<ExperimentSpec, JsError> {
    ExperimentSpec::from_json(text).map_err(js)
}

/// What to cut from a dropped file: the spec's window and horizon, counted from its start.
fn request_for(spec: &ExperimentSpec) -> Result<ImportRequest, JsError> {
    let epoch = glider_core::vehicle::mission::parse_utc(&spec.mission.clock.start_utc)
        .ok_or_else(|| js("the mission start time is not RFC 3339"))?;
    Ok(ImportRequest::for_mission(
        spec.region.domain,
        spec.mission.clock.horizon_s,
        epoch,
        None,
    ))
}

/// What the importer detected, one line per choice and warning, for the tab to show.
fn detected_lines(first: String, d: &glider_formats::import::Detected) -> Vec<String> {
    let mut lines = vec![first];
    lines.extend(
        d.choices
            .iter()
            .map(|c| format!("{} = {} ({})", c.role, c.chosen, c.reason)),
    );
    lines.extend(d.warnings.iter().map(|w| format!("warning: {w}")));
    lines
}

/// Imports a relief (NetCDF elevation/depth or GeoTIFF/COG) from a dropped file:
/// `{relief, detected}` as JSON, `relief` ready for the spec's `region.relief`.
#[wasm_bindgen(js_name = importRelief)]
pub fn import_relief(name: &str, bytes: Vec<u8>) -> Result<String, JsError> {
    let source = std::sync::Arc::new(glider_formats::source::BytesSource::new(bytes));
    let b = import_relief_any(
        name,
        source,
        None,
        &Default::default(),
        "dropped in the page",
        Limits::default(),
    )
    .map_err(js)?;
    Ok(json!({
        "geometry": b.bathymetry.geometry(),
        "convention": format!("{:?}", b.detected.convention),
        "relief": b.bathymetry,
    })
    .to_string())
}

/// Imports relief from a Cloud-Optimized GeoTIFF on a web server (GEBCO and others
/// publish relief this way), read through `read(offset, length)`, which the worker
/// answers with synchronous HTTP `Range` requests: only the spec's window is fetched, at
/// the coarsest overview no coarser than the spec's grid. `{relief, geometry,
/// bytes_fetched, requests, file_bytes}` as JSON, `relief` ready for `region.relief`.
#[wasm_bindgen(js_name = importReliefRange)]
pub fn import_relief_range(name: &str, len: f64, read: js_sys::Function, spec: &str) -> Result<String, JsError> {
    let spec = parse_spec(spec)?;
    let counted = std::sync::Arc::new(glider_formats::source::CountingSource::new(
        crate::files::JsRangeSource::source(len, read, true)?,
    ));
    let tiff = glider_formats::geotiff::GeoTiff::open(name, counted.clone(), Limits::default()).map_err(js)?;
    let target = glider_formats::import::raster::Target::Native {
        bbox: Some(spec.region.domain),
        resolution_deg: Some(spec.region.resolution_deg),
    };
    let b = glider_formats::import::raster::import_geotiff_bathymetry(
        &tiff,
        target,
        &Default::default(),
        "read from a URL in the page",
    )
    .map_err(js)?;
    Ok(json!({
        "geometry": b.bathymetry.geometry(),
        "relief": b.bathymetry,
        "bytes_fetched": counted.bytes_read(),
        "requests": counted.requests(),
        "file_bytes": glider_formats::source::RangeSource::len(&*counted),
    })
    .to_string())
}

/// Imports currents from a dropped NetCDF/HDF5 file — regular grids (CF, HYCOM/RTOFS,
/// Copernicus, GlobCurrent), ROMS/CROCO or NEMO, as `glider-range episode import`
/// reads them — cut to the spec's window and horizon, curvilinear models regridded
/// onto its mission grid. A NEMO model whose v is in a separate V-point file takes it
/// as `v_name`/`v_bytes`; `grid` is the mission grid's geometry (JSON). Returns `{field, lines}` as JSON, `field` ready for
/// `currents.field`.
#[wasm_bindgen(js_name = importCurrents)]
pub fn import_currents(
    name: &str,
    bytes: Vec<u8>,
    spec: &str,
    grid: &str,
    v_name: Option<String>,
    v_bytes: Option<Vec<u8>>,
) -> Result<String, JsError> {
    let spec = parse_spec(spec)?;
    let grid: glider_core::foundation::grid::GridGeometry = serde_json::from_str(grid).map_err(js)?;
    let req = ImportRequest {
        target: Some(grid),
        ..request_for(&spec)?
    };
    let nc = NetCdf::from_bytes(name, bytes, Limits::default()).map_err(js)?;
    let v_nc = match (v_name, v_bytes) {
        (Some(n), Some(b)) => Some(NetCdf::from_bytes(&n, b, Limits::default()).map_err(js)?),
        _ => None,
    };
    let imported = import_currents_any(&nc, v_nc.as_ref(), &req, &Default::default()).map_err(js)?;
    let d = &imported.detected;
    let lines = detected_lines(format!("{name} read as {:?}", d.convention), d);
    Ok(json!({ "field": imported.current, "lines": lines }).to_string())
}

/// Imports a scalar field from a dropped NetCDF/HDF5 file for `role`, cut to the spec's
/// window and horizon: the hidden `reference` or the `prior` (temperature, salinity, …;
/// CF, HYCOM, Copernicus; converted to the base environment's units), the
/// `uncertainty` (a spread in those units) or the `sampling_value` (a 0–1 score), each
/// found as `glider-range episode import` finds it (`units`: the base environment's): `{field, lines}` as JSON, `field`
/// ready for `science.<role>`.
#[wasm_bindgen(js_name = importScience)]
pub fn import_science(name: &str, bytes: Vec<u8>, spec: &str, units: &str, role: &str) -> Result<String, JsError> {
    use glider_formats::import::scalar::{SideRole, import_scalar, import_side_role};
    let spec = parse_spec(spec)?;
    let req = ImportRequest {
        missing_as_zero: false,
        ..request_for(&spec)?
    };
    let nc = NetCdf::from_bytes(name, bytes, Limits::default()).map_err(js)?;
    let ov = Default::default();
    let s = match role {
        "reference" | "prior" => import_scalar(&nc, &req, &ov, Some(units)),
        "uncertainty" => import_side_role(&nc, &req, &ov, SideRole::Uncertainty, units),
        "sampling_value" => import_side_role(&nc, &req, &ov, SideRole::SamplingValue, units),
        other => {
            return Err(js(format!(
                "`{other}` is not a science role to import (reference, prior, uncertainty, sampling_value)"
            )));
        }
    }
    .map_err(js)?;
    let lines = detected_lines(
        format!("{name} read as {:?}, in {}", s.detected.convention, s.units),
        &s.detected,
    );
    Ok(json!({ "field": { "field": s.field, "provenance": s.provenance }, "lines": lines }).to_string())
}

/// Reads a plan file (plan.json, GeoJSON LineString, CSV) for the spec's first
/// glider: the `FleetPlan` as JSON, or the line or vertex that is wrong.
#[wasm_bindgen(js_name = importPlan)]
pub fn import_plan(name: &str, bytes: &[u8], spec: &str) -> Result<String, JsError> {
    let spec = parse_spec(spec)?;
    let first = spec.mission.fleet.first().map(|g| g.id.clone()).unwrap_or_default();
    let plan = glider_formats::plan_import::read_plan(name, bytes, &first, &spec.mission.waypoints).map_err(js)?;
    to_canonical_json(&plan).map_err(js)
}
