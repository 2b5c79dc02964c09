//! The Validate tab's comparison over seeded oceans: the robust benchmark's families
//! (`glider_core::pipeline::families`) flown in the page, one ocean per call so the page can
//! spread the oceans over its worker pool, and the comparison of their results
//! (`glider_core::pipeline::comparison`, the `stats.json` of `glider-range bench`) computed
//! from each mission's metric values, the few numbers a worker sends back.

use glider_core::pipeline::benchmark::{Case, run_case};
use glider_core::pipeline::comparison::{Metric, MetricValues, compare_values};
use glider_core::pipeline::episode::Episode;
use glider_core::pipeline::families;
use glider_core::pipeline::stats::Bootstrap;
use glider_core::vehicle::mission::DivePreset;
use serde::Deserialize;
use serde_json::json;
use wasm_bindgen::prelude::*;

use crate::js;
use crate::studio::WebStudio;

/// One mission of a comparison as the page keeps it.
#[derive(Deserialize)]
struct Row {
    planner: String,
    seed: u64,
    values: Option<MetricValues>,
}

#[wasm_bindgen]
impl WebStudio {
    /// The seeded families' ids (`families::FAMILIES`) as JSON.
    pub fn families(&self) -> Result<String, JsError> {
        serde_json::to_string(&families::FAMILIES).map_err(js)
    }

    /// Flies each planner of `planners` (a JSON list of ids) on ocean `seed` of `family`, as
    /// `glider-range bench --preset robust` does (fixed dive; the planner given the seed
    /// derived from the ocean's): `[{planner, seed, values, fingerprint} | {planner, seed,
    /// error}]` as JSON, `values` the metrics in the comparison's order. A planner that
    /// cannot plan is an outcome with its reason, as in the benchmark.
    pub fn robust_ocean(
        &self,
        family: &str,
        seed: u32,
        planners: &str,
        forecast_error: f64,
    ) -> Result<String, JsError> {
        let ids: Vec<String> = serde_json::from_str(planners).map_err(js)?;
        let seed = u64::from(seed);
        let pack = families::build(family, seed, forecast_error, self.source()).map_err(js)?;
        let episode = Episode::from_pack(pack).map_err(js)?;
        let rows: Vec<_> = ids
            .iter()
            .map(|planner| {
                let case = Case {
                    episode: family,
                    planner,
                    seed: families::planner_seed(seed),
                    dive: DivePreset::Fixed,
                };
                match run_case(&episode, &case) {
                    Ok(r) => json!({ "planner": planner, "seed": seed, "values": Metric::values(&r), "fingerprint": r.fingerprint }),
                    Err(e) => json!({ "planner": planner, "seed": seed, "error": e.to_string() }),
                }
            })
            .collect();
        Ok(serde_json::Value::from(rows).to_string())
    }

    /// The comparison of `rows` (what [`WebStudio::robust_ocean`] gave, concatenated) on
    /// `family`, paired against `baseline`, with `resamples` bootstrap resamples from
    /// `bootstrap_seed`: the comparison `glider-range bench` writes to `stats.json`.
    pub fn compare_rows(
        &self,
        rows: &str,
        family: &str,
        baseline: &str,
        resamples: u32,
        bootstrap_seed: u32,
    ) -> Result<String, JsError> {
        let rows: Vec<Row> = serde_json::from_str(rows).map_err(js)?;
        let cases: Vec<(Case<'_>, MetricValues)> = rows
            .iter()
            .map(|r| {
                (
                    Case {
                        episode: family,
                        planner: &r.planner,
                        seed: r.seed,
                        dive: DivePreset::Fixed,
                    },
                    r.values.unwrap_or([None; 6]),
                )
            })
            .collect();
        let boot = Bootstrap {
            resamples: resamples.clamp(1, 100_000) as usize,
            seed: u64::from(bootstrap_seed),
            ..Bootstrap::default()
        };
        serde_json::to_string(&compare_values(&cases, baseline, &boot)).map_err(js)
    }
}
