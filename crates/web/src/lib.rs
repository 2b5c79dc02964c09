//! # glider_web
//!
//! The wasm-bindgen surface of glider-range: thin newtypes over core types, called from
//! the page's Web Workers (and from node for benchmarks). Errors become `JsError` here,
//! once, with the core's message.

use glider_core::foundation::canonical::to_canonical_json;
use glider_core::pipeline::artifact::MissionResult;
use glider_core::pipeline::episode::Episode;
use glider_core::pipeline::frozen;
use glider_core::pipeline::run::{RunOptions, run_planner};
use glider_core::planning::planners;
use glider_core::science::environment::osse::Generators;
use glider_core::vehicle::mission::DivePreset;
use wasm_bindgen::prelude::*;

mod robust;
mod studio;
mod summary;
pub use studio::{WebExperiment, WebStudio};

fn js(e: impl core::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

/// An `Error` with the core's message and a `code` the page acts on by kind rather than
/// by words (docs/page.md lists the codes): `plan-crossing` for a plan refused for where
/// it goes.
fn coded(e: impl core::fmt::Display, code: &str) -> JsValue {
    let error = js_sys::Error::new(&e.to_string());
    // Setting a property on a fresh Error cannot fail; the message stands either way.
    let _ = js_sys::Reflect::set(&error, &JsValue::from_str("code"), &JsValue::from_str(code));
    error.into()
}

/// Built-in episode `id`, built from the embedded relief as `glider-range episode build`
/// builds it (the committed pack, bit for bit: `glider_formats`' builtin test).
fn builtin_episode(id: &str) -> Result<Episode, JsError> {
    let relief = glider_formats::builtin::source_relief().map_err(js)?;
    Episode::from_pack(frozen::build(id, &relief).map_err(js)?).map_err(js)
}

fn options(dive: Option<String>) -> Result<RunOptions, JsError> {
    let dive = match dive.as_deref() {
        None | Some("") => None,
        Some(d) => Some(d.parse::<DivePreset>().map_err(js)?),
    };
    Ok(RunOptions {
        dive,
        ..RunOptions::default()
    })
}

/// A loaded, validated episode, for node benchmarks and scripts; the page works through
/// [`WebStudio`] and experiment specs.
#[wasm_bindgen]
pub struct WebEpisode(Episode);

#[wasm_bindgen]
impl WebEpisode {
    /// Parses an `episode.json`.
    #[wasm_bindgen(constructor)]
    pub fn new(json: &str) -> Result<WebEpisode, JsError> {
        Episode::from_json(json).map(Self).map_err(js)
    }

    /// The default built-in episode (CSF), built from the embedded relief.
    pub fn builtin() -> Result<WebEpisode, JsError> {
        builtin_episode(frozen::EPISODES[0]).map(Self)
    }

    /// Runs the reference mission (direct planner, seed 1, fixed dive) `n` times and
    /// returns the last fingerprint: the workload of the wasm-versus-native benchmark.
    pub fn bench_reference_mission(&self, n: u32) -> Result<String, JsError> {
        let options = RunOptions {
            dive: Some(DivePreset::Fixed),
            ..RunOptions::default()
        };
        let mut fingerprint = String::new();
        for _ in 0..n {
            fingerprint = run_planner(&self.0, &planners::Direct, 1, options)
                .map_err(js)?
                .fingerprint;
        }
        Ok(fingerprint)
    }
}

/// A mission result and its artifacts.
#[wasm_bindgen]
pub struct WebResult(pub(crate) MissionResult);

#[wasm_bindgen]
impl WebResult {
    /// Scientific fingerprint.
    pub fn fingerprint(&self) -> String {
        self.0.fingerprint.clone()
    }

    /// Fleet metrics as JSON.
    pub fn metrics(&self) -> Result<String, JsError> {
        to_canonical_json(&self.0.metrics).map_err(js)
    }

    /// Names of the artifact files, in export order.
    pub fn file_names(&self) -> Result<Vec<String>, JsError> {
        Ok(self
            .0
            .export()
            .map_err(js)?
            .into_iter()
            .map(|f| f.name.to_owned())
            .collect())
    }

    /// Contents of one artifact file.
    pub fn file(&self, name: &str) -> Result<String, JsError> {
        let files = self.0.export().map_err(js)?;
        let f = files
            .into_iter()
            .find(|f| f.name == name)
            .ok_or_else(|| js(format!("no artifact named `{name}`")))?;
        String::from_utf8(f.bytes).map_err(js)
    }
}

/// Reads an artifact bundle back and checks it (manifest, fingerprint, episode digest,
/// report); returns `{episode, title, fingerprint, metrics}` as JSON, or why not.
#[wasm_bindgen(js_name = verifyBundle)]
pub fn verify_bundle(name: &str, bytes: &[u8]) -> Result<String, JsError> {
    let b = glider_formats::bundle::read_bundle(name, bytes).map_err(js)?;
    let summary = serde_json::json!({
        "episode": b.episode.id(),
        "title": b.episode.pack().title,
        "fingerprint": b.result.fingerprint,
        "metrics": b.result.metrics,
    });
    Ok(summary.to_string())
}

/// Two bundles, verified, and their difference table as one zip
/// (`glider_formats::comparison`, the bytes `glider-range compare` writes).
#[wasm_bindgen(js_name = comparisonZip)]
pub fn comparison_zip(a_name: &str, a: &[u8], b_name: &str, b: &[u8]) -> Result<Vec<u8>, JsError> {
    glider_formats::comparison::write_comparison(a_name, a, b_name, b).map_err(js)
}

/// The built-in planners, from the core's registry: a JSON array of
/// `{id, version, description}`, for the page's planner list.
#[wasm_bindgen]
pub fn planners() -> String {
    let list: Vec<_> = planners::built_in()
        .iter()
        .map(|p| serde_json::json!({"id": p.id(), "version": p.version(), "description": p.description()}))
        .collect();
    serde_json::Value::Array(list).to_string()
}

/// The OSSE generators the Science tab offers, from the core's registry: a JSON array of
/// `{name, description, schema}` (the parameters' JSON Schema, for the form).
#[wasm_bindgen]
pub fn science_generators() -> String {
    let list: Vec<_> = Generators::built_in()
        .iter()
        .map(|g| serde_json::json!({"name": g.name(), "description": g.description(), "schema": g.params_schema()}))
        .collect();
    serde_json::Value::Array(list).to_string()
}

/// The analytic current generators the Currents tab offers (preset names), as JSON.
#[wasm_bindgen]
pub fn current_generators() -> String {
    serde_json::json!(glider_core::pipeline::experiment::CURRENT_PRESETS).to_string()
}

/// The 54-mission benchmark on the built-in episodes, built once so that timing
/// [`WebBenchmark::run`] measures the missions only.
#[wasm_bindgen]
pub struct WebBenchmark(Vec<(&'static str, Episode)>);

#[wasm_bindgen]
impl WebBenchmark {
    /// Builds the built-in episodes from the embedded relief.
    #[wasm_bindgen(constructor)]
    pub fn new() -> Result<WebBenchmark, JsError> {
        frozen::EPISODES
            .iter()
            .map(|id| Ok((*id, builtin_episode(id)?)))
            .collect::<Result<_, JsError>>()
            .map(Self)
    }

    /// Runs every mission and returns one line per mission,
    /// `episode planner seed dive fingerprint`, the golden list's format.
    pub fn run(&self) -> Result<String, JsError> {
        let episodes: Vec<(&str, &Episode)> = self.0.iter().map(|(id, e)| (*id, e)).collect();
        let results = glider_core::pipeline::benchmark::run_matrix(&episodes, &[1, 2, 3]).map_err(js)?;
        Ok(glider_core::pipeline::benchmark::fingerprint_lines(&results))
    }

    /// Missions in the matrix (54 for the two embedded episodes and seeds 1, 2, 3).
    pub fn mission_count(&self) -> usize {
        let ids: Vec<&str> = self.0.iter().map(|(id, _)| *id).collect();
        glider_core::pipeline::benchmark::matrix(&ids, &[1, 2, 3]).len()
    }

    /// Runs missions `start..end` of the matrix, in its run order, and returns their lines
    /// as [`WebBenchmark::run`] does: a pool of workers splits the matrix this way and
    /// concatenates the parts in order.
    pub fn run_range(&self, start: usize, end: usize) -> Result<String, JsError> {
        let ids: Vec<&str> = self.0.iter().map(|(id, _)| *id).collect();
        let cases = glider_core::pipeline::benchmark::matrix(&ids, &[1, 2, 3]);
        let part = cases.get(start..end.min(cases.len())).ok_or_else(|| {
            js(format!(
                "missions {start}..{end} are outside the {} of the matrix",
                cases.len()
            ))
        })?;
        let mut results = Vec::with_capacity(part.len());
        for case in part {
            let (_, episode) = self
                .0
                .iter()
                .find(|(id, _)| *id == case.episode)
                .ok_or_else(|| js(format!("no episode `{}`", case.episode)))?;
            results.push((
                *case,
                glider_core::pipeline::benchmark::run_case(episode, case).map_err(js)?,
            ));
        }
        Ok(glider_core::pipeline::benchmark::fingerprint_lines(&results))
    }
}

/// Runs a Slocum flight model (`steady` or `dynamic`) on a CSV record
/// (`time_s,pressure_bar,pitch_rad,buoyancy_change_cc,density_kgm3`) with a params.json in
/// the gliderflight reference layout; returns the CSV `t,u,w,U,alpha,pitch,ww,depth`.
#[wasm_bindgen]
pub fn flight_run(model: &str, input_csv: &str, params_json: &str) -> Result<String, JsError> {
    let (kind, record, params) = flight_inputs(model, input_csv, params_json)?;
    let (out, _) = glider_core::vehicle::flight::run(kind, &record, &params, None).map_err(js)?;
    Ok(glider_formats::flight_csv::write_result(&out))
}

/// Runs a flight model `n` times (parsing once) and returns the sha256 of the last
/// output's CSV (written once, after the runs): the workload of the wasm-versus-native flight benchmark.
#[wasm_bindgen]
pub fn flight_bench(model: &str, input_csv: &str, params_json: &str, n: u32) -> Result<String, JsError> {
    let (kind, record, params) = flight_inputs(model, input_csv, params_json)?;
    let mut last = None;
    for _ in 0..n {
        last = Some(
            glider_core::vehicle::flight::run(kind, &record, &params, None)
                .map_err(js)?
                .0,
        );
    }
    let csv = last
        .map(|r| glider_formats::flight_csv::write_result(&r))
        .unwrap_or_default();
    Ok(glider_core::foundation::canonical::sha256_hex(csv.as_bytes()))
}

type FlightInputs = (
    glider_core::vehicle::flight::ModelKind,
    glider_core::vehicle::flight::FlightRecord,
    glider_core::vehicle::flight::FlightParams,
);

fn flight_inputs(model: &str, input_csv: &str, params_json: &str) -> Result<FlightInputs, JsError> {
    let kind = glider_core::vehicle::flight::ModelKind::parse(model).map_err(js)?;
    let record = glider_formats::flight_csv::read_record(input_csv).map_err(js)?;
    let params = glider_core::vehicle::flight::FlightParams::from_json(params_json).map_err(js)?;
    Ok((kind, record, params))
}
