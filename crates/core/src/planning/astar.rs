//! A* on the mission grid: 8-connected, geodesic edge lengths, integer costs.
//!
//! Written on flat arrays (g-costs, parents and passability indexed by cell) rather than
//! with the `pathfinding` crate, which hashes every node it touches: on a 1000 × 1000
//! grid the flat version is several times faster (BENCHMARKS.md). `pathfinding` stays
//! as the oracle in the tests, on the same grid and costs.
//!
//! Costs are integers (millimetre-scaled) so that both searches agree exactly and ties
//! break the same way on every platform: the open set orders by (f, cell index).
//! Edge lengths come from WGS84 geodesics between neighbouring cell centres, computed
//! once per row.

use crate::foundation::geo::{GeoPoint, LonLat, inverse, rad_from_deg};
use crate::foundation::grid::GridGeometry;
use crate::planning::open_set::OpenSet;

/// The eight neighbour offsets (di, dj), east first, anticlockwise.
pub const NEIGHBOURS: [(i32, i32); 8] = [(1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1), (1, -1)];

/// The mission grid as a search graph: which cells may be entered and how long each
/// edge is.
#[derive(Debug, Clone, PartialEq)]
pub struct SearchGrid {
    /// Horizontal geometry (cell centres are the grid nodes).
    pub geometry: GridGeometry,
    /// Whether each cell (row-major, longitude fastest) may be entered.
    pub passable: Vec<bool>,
    min_east_m: f64,
    min_north_m: f64,
    /// Unit (east, north) direction of each of the eight neighbour steps.
    pub directions: [[f64; 2]; 8],
    /// Geodesic length (m) of each of the eight steps from row j.
    steps: Vec<[f64; 8]>,
}

/// Where a search failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SearchError {
    /// The start or the goal is off the grid.
    OffGrid,
    /// The start or the goal cell cannot be entered.
    Blocked,
    /// No passable route joins them.
    NoRoute,
}

impl SearchGrid {
    /// A search grid over `geometry` with the given passability.
    pub fn new(geometry: GridGeometry, passable: Vec<bool>) -> Self {
        let (nx, ny) = (geometry.lon.len, geometry.lat.len);
        debug_assert_eq!(passable.len(), nx * ny);
        let node = |i: usize, j: usize| -> LonLat {
            let p = geometry.node(i, j);
            LonLat::new(rad_from_deg(p.lon_deg), rad_from_deg(p.lat_deg))
        };
        let len = |a: LonLat, b: LonLat| inverse(a, b).map_or(0.0, |g| g.distance_m);
        let i1 = 1.min(nx - 1);
        let east_m: Vec<f64> = (0..ny).map(|j| len(node(0, j), node(i1, j))).collect();
        let north_m: Vec<[f64; 2]> = (0..ny)
            .map(|j| {
                let j1 = (j + 1).min(ny - 1);
                [len(node(0, j), node(0, j1)), len(node(0, j), node(i1, j1))]
            })
            .collect();
        // The last row has no northward step (its entry is 0); a one-cell axis has none.
        let positive_min = |v: &mut dyn Iterator<Item = f64>| v.filter(|&x| x > 0.0).fold(f64::INFINITY, f64::min);
        let min_east_m = positive_min(&mut east_m.iter().copied());
        let min_north_m = positive_min(&mut north_m.iter().map(|s| s[0]));
        let (min_east_m, min_north_m) = (min_east_m.min(1e12), min_north_m.min(1e12));
        // Step directions at the middle row; they vary by a fraction of a degree across
        // a mission grid.
        let mid_j = ny / 2;
        let (ex, ey) = (
            east_m[mid_j].max(1e-9),
            north_m[mid_j.min(ny.saturating_sub(2))][0].max(1e-9),
        );
        let directions = NEIGHBOURS.map(|(di, dj)| {
            let (x, y) = (f64::from(di) * ex, f64::from(dj) * ey);
            let l = (x * x + y * y).sqrt();
            [x / l, y / l]
        });
        let steps = (0..ny)
            .map(|j| {
                NEIGHBOURS.map(|(di, dj)| match (di != 0, dj) {
                    (true, 0) => east_m[j],
                    (false, 1) => north_m[j][0],
                    (false, _) => north_m[j.saturating_sub(1)][0],
                    (true, 1) => north_m[j][1],
                    (true, _) => north_m[j.saturating_sub(1)][1],
                })
            })
            .collect();
        Self {
            geometry,
            passable,
            min_east_m,
            min_north_m,
            directions,
            steps,
        }
    }

    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.passable.len()
    }

    /// Cell index of (i lon, j lat).
    #[inline]
    pub fn index(&self, i: usize, j: usize) -> usize {
        j * self.geometry.lon.len + i
    }

    /// (i lon, j lat) of a cell.
    #[inline]
    pub fn coords(&self, cell: usize) -> (usize, usize) {
        (cell % self.geometry.lon.len, cell / self.geometry.lon.len)
    }

    /// Position of a cell centre.
    pub fn position(&self, cell: usize) -> GeoPoint {
        let (i, j) = self.coords(cell);
        self.geometry.node(i, j)
    }

    /// The cell nearest a position, if on the grid.
    pub fn cell_of(&self, p: LonLat) -> Option<usize> {
        self.geometry.nearest_node(p).map(|(i, j)| self.index(i, j))
    }

    /// The passable cell nearest `p` within `max_cells` rings, preferring the exact cell.
    pub fn nearest_passable(&self, p: LonLat, max_cells: usize) -> Option<usize> {
        let (i0, j0) = self.coords(self.cell_of(p)?);
        let (nx, ny) = (self.geometry.lon.len as i64, self.geometry.lat.len as i64);
        for r in 0..=max_cells as i64 {
            let mut best: Option<(i64, usize)> = None;
            for dj in -r..=r {
                for di in -r..=r {
                    if di.abs().max(dj.abs()) != r {
                        continue;
                    }
                    let (i, j) = (i0 as i64 + di, j0 as i64 + dj);
                    if i < 0 || j < 0 || i >= nx || j >= ny {
                        continue;
                    }
                    let c = self.index(i as usize, j as usize);
                    let d2 = di * di + dj * dj;
                    if self.passable[c] && best.is_none_or(|(b, bc)| (d2, c) < (b, bc)) {
                        best = Some((d2, c));
                    }
                }
            }
            if let Some((_, c)) = best {
                return Some(c);
            }
        }
        None
    }

    /// Geodesic length (m) of the step from `cell` in direction `k` of [`NEIGHBOURS`].
    #[inline]
    pub fn step_length_m(&self, cell: usize, k: usize) -> f64 {
        self.steps[cell / self.geometry.lon.len][k]
    }

    /// The neighbour of `cell` in direction `k`, if on the grid.
    #[inline]
    pub fn neighbour(&self, cell: usize, k: usize) -> Option<usize> {
        let (i, j) = self.coords(cell);
        let (di, dj) = NEIGHBOURS[k];
        let (i, j) = (i as i64 + i64::from(di), j as i64 + i64::from(dj));
        let (nx, ny) = (self.geometry.lon.len as i64, self.geometry.lat.len as i64);
        (i >= 0 && j >= 0 && i < nx && j < ny).then(|| self.index(i as usize, j as usize))
    }

    /// A lower bound (m) on the length of any path between two cells: the flat
    /// distance with the shortest east and north steps anywhere on the grid (every edge
    /// is at least that long, and the straight line is the shortest path in that flat
    /// metric), less 0.1 % for rounding.
    #[inline]
    pub fn lower_bound_m(&self, a: usize, b: usize) -> f64 {
        let ((ia, ja), (ib, jb)) = (self.coords(a), self.coords(b));
        let dx = ia.abs_diff(ib) as f64 * self.min_east_m;
        let dy = ja.abs_diff(jb) as f64 * self.min_north_m;
        0.999 * (dx * dx + dy * dy).sqrt()
    }

    /// Whether every sample along the straight segment between two positions falls in a
    /// passable cell (samples every quarter cell).
    pub fn line_of_sight(&self, a: GeoPoint, b: GeoPoint) -> bool {
        self.straight_cost(&Geodesic, a, b).is_some()
    }

    /// Cost (mm-scaled) of the straight segment from `a` to `b` under `cost`, sampled every
    /// quarter cell, or `None` if a sample leaves passable cells.
    pub fn straight_cost(&self, cost: &impl CostField, a: GeoPoint, b: GeoPoint) -> Option<f64> {
        let g = &self.geometry;
        let (pa, pb) = (a.to_lonlat("segment").ok()?, b.to_lonlat("segment").ok()?);
        let (dx, dy) = crate::foundation::geo::local_offset_m(pa, pb);
        let length = (dx * dx + dy * dy).sqrt();
        let dir = if length > 0.0 {
            [dx / length, dy / length]
        } else {
            [0.0, 0.0]
        };
        let steps = ((b.lon_deg - a.lon_deg).abs() / g.lon.step).max((b.lat_deg - a.lat_deg).abs() / g.lat.step);
        let n = ((4.0 * steps).ceil() as usize).max(1);
        let mut total = 0.0;
        for k in 0..=n {
            let f = k as f64 / n as f64;
            let p = GeoPoint::new(
                a.lon_deg + f * (b.lon_deg - a.lon_deg),
                a.lat_deg + f * (b.lat_deg - a.lat_deg),
            );
            let cell = self.cell_of(p.to_lonlat("segment").ok()?)?;
            if !self.passable[cell] {
                return None;
            }
            // Trapezoid weights: half at the two ends.
            let w = if k == 0 || k == n { 0.5 } else { 1.0 };
            total += w * cost.rate(cell, dir) * length / n as f64;
        }
        Some(total * 1000.0)
    }
}

/// A cost per metre of track. An edge costs its geodesic length times the mean of the
/// rates at its two cells along its direction, in millimetres. The heuristic is the
/// straight-line lower bound times [`CostField::min_rate`], so that must not exceed any
/// rate.
pub trait CostField {
    /// Cost per metre at `cell` for travel in the unit direction `dir` (east, north).
    fn rate(&self, cell: usize, dir: [f64; 2]) -> f64;

    /// A lower bound on every rate (1 for costs that only add penalties to length).
    fn min_rate(&self) -> f64 {
        1.0
    }
}

/// Plain geodesic length.
#[derive(Debug, Clone, Copy, Default)]
pub struct Geodesic;

impl CostField for Geodesic {
    #[inline]
    fn rate(&self, _cell: usize, _dir: [f64; 2]) -> f64 {
        1.0
    }
}

/// Integer cost (mm-scaled) of the edge from `from` to `to` in direction `k`.
#[inline]
pub fn edge_cost(grid: &SearchGrid, cost: &impl CostField, from: usize, to: usize, k: usize) -> u64 {
    let dir = grid.directions[k];
    let len = grid.step_length_m(from, k);
    round_u64(len * 1000.0 * 0.5 * (cost.rate(from, dir) + cost.rate(to, dir)))
}

/// A found path: cells from start to goal and its total cost.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Path {
    /// Cells, start first.
    pub cells: Vec<usize>,
    /// Sum of edge costs.
    pub cost: u64,
}

/// Cheapest path from `start` to `goal` over passable cells.
///
/// The heuristic is consistent (each edge costs at least its flat lower-bound length,
/// with a 0.1 % margin far above the millimetre rounding), so the first time a cell is
/// popped its cost is final and it is closed. Among entries of equal f the latest pushed
/// is popped first ([`OpenSet`]), which decides between equal-cost paths.
pub fn astar(grid: &SearchGrid, cost: &impl CostField, start: usize, goal: usize) -> Result<Path, SearchError> {
    let n = grid.cells();
    if start >= n || goal >= n {
        return Err(SearchError::OffGrid);
    }
    if !grid.passable[start] || !grid.passable[goal] {
        return Err(SearchError::Blocked);
    }
    let (nx, ny) = (grid.geometry.lon.len, grid.geometry.lat.len);
    let (gi, gj) = grid.coords(goal);
    let scale = 0.999 * 1000.0 * cost.min_rate();
    let squared = |d: usize, step: f64| (d as f64 * step) * (d as f64 * step);
    let east2: Vec<f64> = (0..nx)
        .map(|i| squared(i.abs_diff(gi), scale * grid.min_east_m))
        .collect();
    let north2: Vec<f64> = (0..ny)
        .map(|j| squared(j.abs_diff(gj), scale * grid.min_north_m))
        .collect();
    let h = |i: usize, j: usize| (east2[i] + north2[j]).sqrt() as u64;
    // One byte per cell of a grid with a one-cell border: nonzero where a cell may not be
    // entered (the border, impassable, closed), so neighbours need no bounds checks.
    let w = nx + 2;
    let mut shut = vec![1u8; w * (ny + 2)];
    for (row, passable) in shut[w + 1..].chunks_mut(w).zip(grid.passable.chunks(nx)) {
        for (s, &p) in row.iter_mut().zip(passable) {
            *s = u8::from(!p);
        }
    }
    let offsets = NEIGHBOURS.map(|(di, dj)| di as isize + dj as isize * nx as isize);
    let bordered = NEIGHBOURS.map(|(di, dj)| di as isize + dj as isize * w as isize);
    let mut g = vec![u64::MAX; n];
    let mut parent = vec![u32::MAX; n];
    // Entries carry (j << 32 | i), so a pop needs no division.
    let mut open = OpenSet::new();
    g[start] = 0;
    let (si, sj) = grid.coords(start);
    open.push(h(si, sj), ((sj as u64) << 32) | si as u64);
    while let Some((_, ij)) = open.pop() {
        let (i, j) = ((ij & 0xffff_ffff) as usize, (ij >> 32) as usize);
        let (cell, at) = (j * nx + i, (j + 1) * w + i + 1);
        if shut[at] != 0 {
            continue;
        }
        shut[at] = 1;
        if cell == goal {
            let mut cells = vec![goal];
            let mut c = goal;
            while c != start {
                c = parent[c] as usize;
                cells.push(c);
            }
            cells.reverse();
            return Ok(Path { cells, cost: g[goal] });
        }
        let gc = g[cell];
        let lengths = grid.steps[j].map(|l| l * 1000.0 * 0.5);
        for k in 0..8 {
            if shut[(at as isize + bordered[k]) as usize] != 0 {
                continue;
            }
            let next = (cell as isize + offsets[k]) as usize;
            let dir = grid.directions[k];
            let tentative = gc.saturating_add(round_u64(lengths[k] * (cost.rate(cell, dir) + cost.rate(next, dir))));
            if tentative < g[next] {
                g[next] = tentative;
                parent[next] = cell as u32;
                let (di, dj) = NEIGHBOURS[k];
                let (ni, nj) = (i.wrapping_add_signed(di as isize), j.wrapping_add_signed(dj as isize));
                open.push(tentative.saturating_add(h(ni, nj)), ((nj as u64) << 32) | ni as u64);
            }
        }
    }
    Err(SearchError::NoRoute)
}

/// `x.round() as u64`, bit for bit, without the libm call `round` is on baseline x86-64
/// and in wasm: below 2^52 the fraction `x - trunc(x)` is exact.
#[inline]
fn round_u64(x: f64) -> u64 {
    if (0.0..4_503_599_627_370_496.0).contains(&x) {
        let t = x as i64;
        (t + i64::from(x - t as f64 >= 0.5)) as u64
    } else {
        x.round() as u64
    }
}

/// The fewest waypoints that follow `path` with straight legs that stay in open water
/// and cost no more than 0.5 % above the path they replace: from each kept cell, the
/// farthest later cell satisfying both is kept next. Legs are costed by sampling the
/// rate every quarter cell along the straight line.
pub fn string_pull(grid: &SearchGrid, cost: &impl CostField, path: &[usize]) -> Vec<usize> {
    let mut out = Vec::new();
    let Some(&first) = path.first() else { return out };
    let mut along = Vec::with_capacity(path.len());
    along.push(0u64);
    for w in path.windows(2) {
        let k = (0..8).find(|&k| grid.neighbour(w[0], k) == Some(w[1])).unwrap_or(0);
        along.push(along.last().copied().unwrap_or(0) + edge_cost(grid, cost, w[0], w[1], k));
    }
    out.push(first);
    let mut k = 0;
    while k + 1 < path.len() {
        let from = grid.position(path[k]);
        let mut next = k + 1;
        for m in (k + 2..path.len()).rev() {
            let budget = 1.005 * (along[m] - along[k]) as f64;
            if grid
                .straight_cost(cost, from, grid.position(path[m]))
                .is_some_and(|c| c <= budget)
            {
                next = m;
                break;
            }
        }
        out.push(path[next]);
        k = next;
    }
    out
}

/// Cumulative geodesic-step length (m) along a path, for spacing waypoints.
pub fn path_lengths_m(grid: &SearchGrid, path: &[usize]) -> Vec<f64> {
    let mut acc = Vec::with_capacity(path.len());
    let mut total = 0.0;
    acc.push(0.0);
    for w in path.windows(2) {
        let k = (0..8).find(|&k| grid.neighbour(w[0], k) == Some(w[1])).unwrap_or(0);
        total += grid.step_length_m(w[0], k);
        acc.push(total);
    }
    acc
}

#[cfg(test)]
mod tests {
    use super::round_u64;

    #[test]
    fn round_u64_is_round_as_u64() {
        let half_below = 0.5f64.next_down();
        let big = 4_503_599_627_370_496.0f64;
        let mut xs = vec![
            0.0,
            -0.0,
            0.5,
            half_below,
            1.5,
            2.5,
            2.5f64.next_down(),
            2.5f64.next_up(),
            -0.4,
            -0.5,
            -3.7,
        ];
        xs.extend([
            big,
            big.next_down(),
            big.next_down() - 0.5,
            big + 1.0,
            1.8e19,
            1.9e19,
            1e300,
        ]);
        xs.extend([
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MIN_POSITIVE,
            123_456.499_999_999_99,
        ]);
        xs.extend((0..10_000).map(|k| k as f64 * 0.123_456_789 + 0.5));
        for x in xs {
            assert_eq!(round_u64(x), x.round() as u64, "{x:e}");
        }
    }
}
