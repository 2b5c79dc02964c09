//! A* on a 1000 × 1000 grid (0.005°, about 500 km square at 29°N), corner to corner,
//! ours against `pathfinding::astar` with the same successors, integer costs and
//! heuristic. Two cost fields: plain geodesic length with 20 % seeded obstacles (the
//! heuristic is tight), and seeded random rates 1–4 per cell (the heuristic is loose,
//! so the search floods much of the grid). Run with `cargo bench -p glider_core --bench astar`.

use criterion::{Criterion, criterion_group, criterion_main};
use glider_core::foundation::grid::{GridGeometry, RegularAxis};
use glider_core::foundation::rng::{Purpose, stream, uniform};
use glider_core::planning::astar::{CostField, Geodesic, SearchGrid, astar, edge_cost};
use std::hint::black_box;

struct Rates(Vec<f64>);

impl CostField for Rates {
    fn rate(&self, cell: usize, _dir: [f64; 2]) -> f64 {
        self.0[cell]
    }
}

fn grid() -> (SearchGrid, Vec<f64>) {
    let n = 1000;
    let geometry = GridGeometry {
        lon: RegularAxis::new("lon", -90.0, 0.005, n).unwrap(),
        lat: RegularAxis::new("lat", 26.0, 0.005, n).unwrap(),
    };
    let mut rng = stream(7, Purpose::Generator);
    let mut passable: Vec<bool> = (0..n * n).map(|_| uniform(&mut rng) > 0.2).collect();
    passable[0] = true;
    passable[n * n - 1] = true;
    let rates = (0..n * n).map(|_| 1.0 + 3.0 * uniform(&mut rng)).collect();
    (SearchGrid::new(geometry, passable), rates)
}

fn theirs(g: &SearchGrid, cost: &impl CostField, start: usize, goal: usize) -> Option<u64> {
    let successors = |&c: &usize| {
        (0..8)
            .filter_map(|k| {
                g.neighbour(c, k)
                    .filter(|&n| g.passable[n])
                    .map(|n| (n, edge_cost(g, cost, c, n, k)))
            })
            .collect::<Vec<_>>()
    };
    let h = |&c: &usize| (g.lower_bound_m(c, goal) * 1000.0).floor() as u64;
    pathfinding::prelude::astar(&start, successors, h, |&c| c == goal).map(|(_, c)| c)
}

fn benches(c: &mut Criterion) {
    let (g, rates) = grid();
    let (start, goal) = (0, g.cells() - 1);
    let rates = Rates(rates);
    assert_eq!(
        astar(&g, &Geodesic, start, goal).ok().map(|p| p.cost),
        theirs(&g, &Geodesic, start, goal)
    );
    assert_eq!(
        astar(&g, &rates, start, goal).ok().map(|p| p.cost),
        theirs(&g, &rates, start, goal)
    );
    let mut group = c.benchmark_group("astar_1000x1000");
    group.sample_size(10);
    group.bench_function("ours/geodesic", |b| {
        b.iter(|| astar(black_box(&g), &Geodesic, start, goal).unwrap().cost)
    });
    group.bench_function("pathfinding/geodesic", |b| {
        b.iter(|| theirs(black_box(&g), &Geodesic, start, goal).unwrap())
    });
    group.bench_function("ours/random_rates", |b| {
        b.iter(|| astar(black_box(&g), &rates, start, goal).unwrap().cost)
    });
    group.bench_function("pathfinding/random_rates", |b| {
        b.iter(|| theirs(black_box(&g), &rates, start, goal).unwrap())
    });
    group.finish();
}

// criterion_group! generates an undocumented function.
#[allow(missing_docs)]
mod group {
    use super::*;
    criterion_group!(astar_benches, benches);
}
criterion_main!(group::astar_benches);
