//! A batch as Parquet tables (`bench` writes them into `parquet/` unless `--no-parquet`),
//! typed and columnar for pandas, polars, DuckDB and Spark: `missions` (one row per
//! mission: its case, digests, planner and headline metrics), `plans` (one row per
//! waypoint), `trajectories` (one row per glider per output step, as `trajectory.csv`),
//! `observations` (one row per scheduled observation, as `observations.csv`) and `metrics`
//! (long form: one row per mission, glider — empty for the fleet — and metric, every
//! numeric or boolean metric of `result.json`). Every table carries `mission`, the row's
//! index in `missions`, to join on; `missions.fingerprint` ties a row to its artifacts.
//! Written with arrow-rs (`parquet`, snappy), the reference implementation's Rust port.

use std::path::Path;
use std::sync::Arc;

use anyhow::{Context, Result};
use arrow_array::builder::{BooleanBuilder, Float64Builder, StringBuilder, UInt8Builder, UInt32Builder, UInt64Builder};
use arrow_array::{ArrayRef, RecordBatch};
use glider_core::pipeline::artifact::MissionResult;
use glider_core::pipeline::benchmark::Case;
use glider_core::pipeline::closed_loop::ReplanCounts;
use parquet::arrow::ArrowWriter;
use parquet::basic::Compression;
use parquet::file::properties::WriterProperties;

/// The folder `bench` writes the tables into.
pub const PARQUET_DIR: &str = "parquet";

/// The snake_case name serde gives an enum value (`surface`, `underway`, `pass`).
fn name_of(v: impl serde::Serialize) -> String {
    serde_json::to_value(v)
        .ok()
        .and_then(|v| v.as_str().map(str::to_owned))
        .unwrap_or_default()
}

/// Columns under construction, in order.
#[derive(Default)]
struct Table {
    columns: Vec<(&'static str, ArrayRef)>,
}

impl Table {
    fn push(mut self, name: &'static str, array: ArrayRef) -> Self {
        self.columns.push((name, array));
        self
    }

    fn write(self, path: &Path) -> Result<()> {
        let batch = RecordBatch::try_from_iter(self.columns).context("building a Parquet table")?;
        let file = std::fs::File::create(path).with_context(|| format!("creating {}", path.display()))?;
        let props = WriterProperties::builder().set_compression(Compression::SNAPPY).build();
        let mut w = ArrowWriter::try_new(file, batch.schema(), Some(props))?;
        w.write(&batch)?;
        w.close()?;
        Ok(())
    }
}

fn strings<'a>(values: impl Iterator<Item = &'a str>) -> ArrayRef {
    let mut b = StringBuilder::new();
    values.for_each(|v| b.append_value(v));
    Arc::new(b.finish())
}

fn floats(values: impl Iterator<Item = Option<f64>>) -> ArrayRef {
    let mut b = Float64Builder::new();
    values.for_each(|v| b.append_option(v));
    Arc::new(b.finish())
}

fn u32s(values: impl Iterator<Item = u32>) -> ArrayRef {
    let mut b = UInt32Builder::new();
    values.for_each(|v| b.append_value(v));
    Arc::new(b.finish())
}

fn index(k: usize) -> u32 {
    u32::try_from(k).unwrap_or(u32::MAX)
}

/// Writes the five tables of `rows` into `dir`.
pub fn write_tables(dir: &Path, rows: &[(Case<'_>, &MissionResult)]) -> Result<()> {
    crate::exit::create_out_dir(dir)?;
    missions(rows).write(&dir.join("missions.parquet"))?;
    plans(rows).write(&dir.join("plans.parquet"))?;
    trajectories(rows).write(&dir.join("trajectories.parquet"))?;
    observations(rows).write(&dir.join("observations.parquet"))?;
    metrics(rows)?.write(&dir.join("metrics.parquet"))?;
    Ok(())
}

fn missions(rows: &[(Case<'_>, &MissionResult)]) -> Table {
    let counts: Vec<ReplanCounts> = rows.iter().map(|(_, r)| ReplanCounts::of(r)).collect();
    let (mut seed, mut completed, mut recovered, mut timed_out) = (
        UInt64Builder::new(),
        BooleanBuilder::new(),
        BooleanBuilder::new(),
        BooleanBuilder::new(),
    );
    for ((c, r), n) in rows.iter().zip(&counts) {
        seed.append_value(c.seed);
        completed.append_value(r.metrics.operational.completed);
        recovered.append_value(r.metrics.operational.recovered);
        timed_out.append_value(n.timed_out);
    }
    let o = |f: fn(&MissionResult) -> Option<f64>| floats(rows.iter().map(|(_, r)| f(r)));
    Table::default()
        .push("mission", u32s((0..rows.len()).map(index)))
        .push("episode", strings(rows.iter().map(|(c, _)| c.episode)))
        .push(
            "episode_digest",
            strings(rows.iter().map(|(_, r)| r.episode.digest.as_str())),
        )
        .push("planner", strings(rows.iter().map(|(c, _)| c.planner)))
        .push(
            "planner_version",
            strings(rows.iter().map(|(_, r)| r.planner.version.as_str())),
        )
        .push("seed", Arc::new(seed.finish()))
        .push("dive", strings(rows.iter().map(|(c, _)| c.dive.name())))
        .push("gliders", u32s(rows.iter().map(|(_, r)| index(r.runs.len()))))
        .push(
            "executed_distance_km",
            o(|r| Some(r.metrics.operational.executed_distance_km)),
        )
        .push("duration_h", o(|r| Some(r.metrics.operational.duration_h)))
        .push("completed", Arc::new(completed.finish()))
        .push("recovered", Arc::new(recovered.finish()))
        .push("recovery_time_h", o(|r| r.metrics.operational.recovery_time_h))
        .push(
            "hard_violations",
            u32s(rows.iter().map(|(_, r)| r.metrics.operational.hard_violations)),
        )
        .push("skill", o(|r| r.metrics.science.skill))
        .push("rmse_prior", o(|r| Some(r.metrics.science.rmse_prior)))
        .push("rmse_post", o(|r| Some(r.metrics.science.rmse_post)))
        .push("replans", u32s(counts.iter().map(|n| index(n.replans))))
        .push("planner_timed_out", Arc::new(timed_out.finish()))
        .push("fingerprint", strings(rows.iter().map(|(_, r)| r.fingerprint.as_str())))
}

fn plans(rows: &[(Case<'_>, &MissionResult)]) -> Table {
    let wps: Vec<(usize, &str, usize, &glider_core::vehicle::plan::Waypoint)> = rows
        .iter()
        .enumerate()
        .flat_map(|(m, (_, r))| {
            r.plan.plans.iter().flat_map(move |p| {
                p.waypoints
                    .iter()
                    .enumerate()
                    .map(move |(k, w)| (m, p.glider_id.as_str(), k, w))
            })
        })
        .collect();
    Table::default()
        .push("mission", u32s(wps.iter().map(|w| index(w.0))))
        .push("glider_id", strings(wps.iter().map(|w| w.1)))
        .push("waypoint", u32s(wps.iter().map(|w| index(w.2))))
        .push("lon_deg", floats(wps.iter().map(|w| Some(w.3.lon_deg))))
        .push("lat_deg", floats(wps.iter().map(|w| Some(w.3.lat_deg))))
        .push(
            "acceptance_radius_m",
            floats(wps.iter().map(|w| Some(w.3.acceptance_radius_m))),
        )
        .push("dwell_s", floats(wps.iter().map(|w| Some(w.3.dwell_s))))
}

fn trajectories(rows: &[(Case<'_>, &MissionResult)]) -> Table {
    let states: Vec<(usize, &str, &glider_core::vehicle::engine::State)> = rows
        .iter()
        .enumerate()
        .flat_map(|(m, (_, r))| {
            r.runs
                .iter()
                .flat_map(move |g| g.states.iter().map(move |s| (m, g.glider_id.as_str(), s)))
        })
        .collect();
    let f = |get: fn(&glider_core::vehicle::engine::State) -> Option<f64>| floats(states.iter().map(|s| get(s.2)));
    let phase: Vec<String> = states.iter().map(|s| name_of(s.2.phase)).collect();
    let status: Vec<String> = states.iter().map(|s| name_of(s.2.status)).collect();
    Table::default()
        .push("mission", u32s(states.iter().map(|s| index(s.0))))
        .push("glider_id", strings(states.iter().map(|s| s.1)))
        .push("t_s", f(|s| Some(s.t_s)))
        .push("lon_deg", f(|s| Some(s.lon_deg)))
        .push("lat_deg", f(|s| Some(s.lat_deg)))
        .push("depth_m", f(|s| Some(s.depth_m)))
        .push("heading_deg", f(|s| Some(s.heading_deg)))
        .push("altitude_m", f(|s| s.altitude_m))
        .push("current_u_mps", f(|s| s.current_u_mps))
        .push("current_v_mps", f(|s| s.current_v_mps))
        .push("phase", strings(phase.iter().map(String::as_str)))
        .push("status", strings(status.iter().map(String::as_str)))
        .push("waypoint", u32s(states.iter().map(|s| index(s.2.waypoint))))
}

fn observations(rows: &[(Case<'_>, &MissionResult)]) -> Table {
    let obs: Vec<(usize, &glider_core::science::observe::Observation)> = rows
        .iter()
        .enumerate()
        .flat_map(|(m, (_, r))| r.observations.iter().map(move |o| (m, o)))
        .collect();
    let mut flag = UInt8Builder::new();
    obs.iter().for_each(|o| flag.append_value(o.1.qc_flag));
    let qc: Vec<String> = obs.iter().map(|o| name_of(o.1.qc)).collect();
    Table::default()
        .push("mission", u32s(obs.iter().map(|o| index(o.0))))
        .push("glider_id", strings(obs.iter().map(|o| o.1.glider_id.as_str())))
        .push("t_s", floats(obs.iter().map(|o| Some(o.1.t_s))))
        .push("lon_deg", floats(obs.iter().map(|o| Some(o.1.lon_deg))))
        .push("lat_deg", floats(obs.iter().map(|o| Some(o.1.lat_deg))))
        .push("depth_m", floats(obs.iter().map(|o| Some(o.1.depth_m))))
        .push("value", floats(obs.iter().map(|o| o.1.value)))
        .push("qc_flag", Arc::new(flag.finish()))
        .push("qc", strings(qc.iter().map(String::as_str)))
}

/// Every numeric or boolean field of a metrics object, in its JSON order (sorted keys).
fn flatten(v: &serde_json::Value) -> Vec<(String, f64)> {
    v.as_object()
        .map(|o| {
            o.iter()
                .filter_map(|(k, v)| match v {
                    serde_json::Value::Number(n) => Some((k.clone(), n.as_f64()?)),
                    serde_json::Value::Bool(b) => Some((k.clone(), f64::from(u8::from(*b)))),
                    _ => None,
                })
                .collect()
        })
        .unwrap_or_default()
}

fn metrics(rows: &[(Case<'_>, &MissionResult)]) -> Result<Table> {
    let mut long: Vec<(usize, String, String, f64)> = Vec::new();
    for (m, (_, r)) in rows.iter().enumerate() {
        for (k, v) in flatten(&serde_json::to_value(&r.metrics)?) {
            long.push((m, String::new(), k, v));
        }
        for g in &r.per_glider {
            for (k, v) in flatten(&serde_json::to_value(g)?) {
                long.push((m, g.glider_id.clone(), k, v));
            }
        }
    }
    Ok(Table::default()
        .push("mission", u32s(long.iter().map(|l| index(l.0))))
        .push("glider_id", strings(long.iter().map(|l| l.1.as_str())))
        .push("metric", strings(long.iter().map(|l| l.2.as_str())))
        .push("value", floats(long.iter().map(|l| Some(l.3)))))
}
