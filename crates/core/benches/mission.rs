//! The reference mission end to end (CSF, direct planner, seed 1, fixed dive: 60 h,
//! 121 output states, 7200 integration steps, observation and evaluation), and its
//! parts. Run with `cargo bench -p glider_core --bench mission`; see BENCHMARKS.md.

use criterion::{Criterion, criterion_group, criterion_main};
use glider_core::pipeline::episode::Episode;
use glider_core::pipeline::run::{RunOptions, run_planner};
use glider_core::planning::planners::Direct;
use glider_core::science::{evaluate, observe};
use glider_core::vehicle::engine::{World, run_fleet};
use glider_core::vehicle::mission::DivePreset;
use std::hint::black_box;

const PACK: &str = include_str!("../../../episodes/csf/episode.json");

fn benches(c: &mut Criterion) {
    let episode = Episode::from_json(PACK).unwrap();
    let options = RunOptions {
        dive: Some(DivePreset::Fixed),
        ..RunOptions::default()
    };
    c.bench_function("reference_mission", |b| {
        b.iter(|| {
            run_planner(black_box(&episode), &Direct, 1, options)
                .unwrap()
                .fingerprint
        })
    });
    let result = run_planner(&episode, &Direct, 1, options).unwrap();
    let world = World {
        bathymetry: episode.bathymetry(),
        masks: episode.masks(),
        currents: episode.currents(),
        mission: &result.mission,
    };
    c.bench_function("engine_only", |b| {
        b.iter(|| run_fleet(black_box(world), &result.plan).unwrap())
    });
    c.bench_function("observe_and_evaluate", |b| {
        b.iter(|| {
            let obs = observe::observe(&result.runs, &result.mission.observation, episode.environment());
            evaluate::evaluate(episode.environment(), episode.bathymetry(), &obs)
        })
    });
    c.bench_function("export_artifacts", |b| b.iter(|| result.export().unwrap()));
    c.bench_function("load_episode", |b| {
        b.iter(|| Episode::from_json(black_box(PACK)).unwrap())
    });
}

// criterion_group! generates an undocumented function.
#[allow(missing_docs)]
mod group {
    use super::*;
    criterion_group! {
        name = mission;
        config = Criterion::default().sample_size(30);
        targets = benches
    }
}
criterion_main!(group::mission);
