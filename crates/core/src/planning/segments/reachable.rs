//! The reachable region: cells through which a glider can still get from deployment to
//! recovery within the horizon, by travel-time Dijkstra forward from deployment and
//! backward from recovery over the mean currents.
//!
//! Ground speed along an edge of direction ê, crabbing to hold the track, is
//! c·ê + √(U² − (c × ê)²) with U the through-water speed scaled by the fraction of time
//! submerged (surface time gives no headway); an edge the glider cannot hold is closed.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use super::{mean_current, open_water};
use crate::foundation::geo::rad_from_deg;
use crate::foundation::grid::GridGeometry;
use crate::planning::MIN_PLAN_WATER_M;
use crate::planning::astar::{NEIGHBOURS, SearchGrid};
use crate::vehicle::mission::{GliderSpec, MissionSpec};
use crate::world::bathymetry::{Bathymetry, OperationalMasks};
use crate::world::currents::CurrentModel;

/// Travel times (ms) from `source` to every cell, over edges costed by `cost(from, to, k, len)`.
fn dijkstra(grid: &SearchGrid, source: usize, cost: impl Fn(usize, usize, usize, f64) -> Option<u64>) -> Vec<u64> {
    let mut t = vec![u64::MAX; grid.cells()];
    let mut open = BinaryHeap::new();
    t[source] = 0;
    open.push(Reverse((0u64, source)));
    while let Some(Reverse((tc, cell))) = open.pop() {
        if tc > t[cell] {
            continue;
        }
        for k in 0..8 {
            let Some(next) = grid.neighbour(cell, k) else { continue };
            if !grid.passable[next] {
                continue;
            }
            let Some(dt) = cost(cell, next, k, grid.step_length_m(cell, k)) else {
                continue;
            };
            let tn = tc.saturating_add(dt);
            if tn < t[next] {
                t[next] = tn;
                open.push(Reverse((tn, next)));
            }
        }
    }
    t
}

/// The reachable mask for one glider.
pub(super) fn mask(
    geometry: &GridGeometry,
    bathy: &Bathymetry,
    masks: &OperationalMasks,
    currents: &CurrentModel,
    mission: &MissionSpec,
    glider: &GliderSpec,
) -> Vec<bool> {
    let horizon = mission.clock.horizon_s;
    let min_water = glider.dive.min_altitude_m + MIN_PLAN_WATER_M;
    let mut passable = Vec::with_capacity(geometry.cells());
    let mut current = Vec::with_capacity(geometry.cells());
    for j in 0..geometry.lat.len {
        for i in 0..geometry.lon.len {
            let d = f64::from(bathy.depth_m.at(i, j));
            let p = geometry.node(i, j).to_lonlat("cell");
            passable.push(p.as_ref().is_ok_and(|p| open_water(masks, *p, d)) && d >= min_water);
            current.push(p.map_or([0.0, 0.0], |p| mean_current(currents, p, horizon)));
        }
    }
    let grid = SearchGrid::new(*geometry, passable);
    let duty =
        glider.dive.surface_interval_s / (glider.dive.surface_interval_s + glider.dive.surface_duration_s).max(1e-9);
    let speed = glider.vehicle.speed_mps * duty;
    let mid = rad_from_deg(0.5 * (geometry.lat.start + geometry.lat.end()));
    let (e, n) = crate::foundation::geo::metres_per_rad(mid);
    let (ex, ny) = (rad_from_deg(geometry.lon.step) * e, rad_from_deg(geometry.lat.step) * n);
    let dirs = NEIGHBOURS.map(|(di, dj)| {
        let (x, y) = (f64::from(di) * ex, f64::from(dj) * ny);
        let l = (x * x + y * y).sqrt();
        [x / l, y / l]
    });
    let edge_ms = |from: usize, to: usize, k: usize, len: f64| {
        let c = [
            0.5 * (current[from][0] + current[to][0]),
            0.5 * (current[from][1] + current[to][1]),
        ];
        let d = dirs[k];
        let cross = c[0] * d[1] - c[1] * d[0];
        let held = speed * speed - cross * cross;
        let ground = c[0] * d[0] + c[1] * d[1] + held.max(0.0).sqrt();
        (held > 0.0 && ground > 1e-3).then(|| (len / ground * 1000.0).round() as u64)
    };
    let start = glider
        .deployment
        .to_lonlat("deployment")
        .ok()
        .and_then(|p| grid.nearest_passable(p, 5));
    let goal = glider
        .recovery
        .to_lonlat("recovery")
        .ok()
        .and_then(|p| grid.nearest_passable(p, 5));
    let (Some(start), Some(goal)) = (start, goal) else {
        return vec![false; geometry.cells()];
    };
    let forward = dijkstra(&grid, start, edge_ms);
    // Backward from recovery: the edge into `to` is flown from `to` to `from`'s side, so
    // reverse the direction (k + 4 is the opposite neighbour).
    let backward = dijkstra(&grid, goal, |from, to, k, len| edge_ms(to, from, (k + 4) % 8, len));
    let budget = (horizon * 1000.0) as u64;
    forward
        .iter()
        .zip(&backward)
        .map(|(&f, &b)| f.saturating_add(b) <= budget)
        .collect()
}
