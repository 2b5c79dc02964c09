//! The flat-array A* against the `pathfinding` crate (same grid, same integer costs),
//! and the planners' routes against their contracts.

use glider_core::foundation::grid::{GridGeometry, RegularAxis};
use glider_core::foundation::rng::{Purpose, stream, uniform};
use glider_core::planning::astar::{CostField, Geodesic, NEIGHBOURS, SearchGrid, astar, edge_cost, string_pull};

/// A 120 × 90 grid with seeded random obstacles and a seeded random rate field.
fn grid(seed: u64) -> (SearchGrid, Vec<f64>) {
    let geometry = GridGeometry {
        lon: RegularAxis::new("lon", -88.6, 0.01, 120).unwrap(),
        lat: RegularAxis::new("lat", 29.0, 0.01, 90).unwrap(),
    };
    let mut rng = stream(seed, Purpose::Generator);
    let passable = (0..geometry.cells()).map(|_| uniform(&mut rng) > 0.25).collect();
    let rates = (0..geometry.cells()).map(|_| 1.0 + 3.0 * uniform(&mut rng)).collect();
    (SearchGrid::new(geometry, passable), rates)
}

struct Rates(Vec<f64>);

impl CostField for Rates {
    fn rate(&self, cell: usize, _dir: [f64; 2]) -> f64 {
        self.0[cell]
    }
}

fn oracle(g: &SearchGrid, cost: &impl CostField, start: usize, goal: usize) -> Option<u64> {
    let successors = |&c: &usize| {
        (0..8)
            .filter_map(|k| {
                g.neighbour(c, k)
                    .filter(|&n| g.passable[n])
                    .map(|n| (n, edge_cost(g, cost, c, n, k)))
            })
            .collect::<Vec<_>>()
    };
    pathfinding::prelude::dijkstra(&start, successors, |&c| c == goal).map(|(_, c)| c)
}

#[test]
fn astar_finds_the_same_optimal_cost_as_pathfinding() {
    let mut compared = 0;
    for seed in 1..=6 {
        let (mut g, rates) = grid(seed);
        let (start, goal) = (g.index(3, 4), g.index(115, 85));
        g.passable[start] = true;
        g.passable[goal] = true;
        let cost = Rates(rates);
        let ours = astar(&g, &cost, start, goal).ok().map(|p| p.cost);
        assert_eq!(ours, oracle(&g, &cost, start, goal), "seed {seed}");
        compared += usize::from(ours.is_some());
        let ours = astar(&g, &Geodesic, start, goal).ok();
        assert_eq!(
            ours.as_ref().map(|p| p.cost),
            oracle(&g, &Geodesic, start, goal),
            "seed {seed}, geodesic"
        );
        if let Some(p) = ours {
            // A valid 8-connected path through passable cells whose edges add up to the cost.
            assert_eq!((p.cells[0], *p.cells.last().unwrap()), (start, goal));
            let sum: u64 = p
                .cells
                .windows(2)
                .map(|w| {
                    let k = (0..8)
                        .find(|&k| g.neighbour(w[0], k) == Some(w[1]))
                        .expect("neighbours");
                    assert!(g.passable[w[1]]);
                    edge_cost(&g, &Geodesic, w[0], w[1], k)
                })
                .sum();
            assert_eq!(sum, p.cost);
        }
    }
    assert!(compared >= 4, "most seeded grids should connect start and goal");
}

#[test]
fn edge_lengths_are_geodesic() {
    use geographiclib_rs::{Geodesic as Karney, InverseGeodesic};
    let (g, _) = grid(1);
    let c = g.index(10, 20);
    for (k, (di, dj)) in NEIGHBOURS.iter().enumerate() {
        let n = g.neighbour(c, k).unwrap();
        let (a, b) = (g.position(c), g.position(n));
        let s: f64 = Karney::wgs84().inverse(a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg);
        assert!((g.step_length_m(c, k) - s).abs() < 1e-3, "direction ({di}, {dj})");
    }
}

#[test]
fn string_pulling_keeps_corners_only_where_needed() {
    let geometry = GridGeometry {
        lon: RegularAxis::new("lon", -88.0, 0.01, 60).unwrap(),
        lat: RegularAxis::new("lat", 29.0, 0.01, 40).unwrap(),
    };
    // A wall at column 30 with a gap at the top.
    let passable = (0..geometry.cells()).map(|c| c % 60 != 30 || c / 60 > 34).collect();
    let g = SearchGrid::new(geometry, passable);
    let (start, goal) = (g.index(5, 5), g.index(55, 5));
    let p = astar(&g, &Geodesic, start, goal).unwrap();
    let pulled = string_pull(&g, &Geodesic, &p.cells);
    assert!(pulled.len() >= 3 && pulled.len() <= 5, "{} waypoints", pulled.len());
    for w in pulled.windows(2) {
        assert!(g.line_of_sight(g.position(w[0]), g.position(w[1])));
    }
    // Open water all the way: only the two ends remain.
    let open = SearchGrid::new(geometry, vec![true; geometry.cells()]);
    let p = astar(&open, &Geodesic, start, goal).unwrap();
    assert_eq!(string_pull(&open, &Geodesic, &p.cells).len(), 2);
}
