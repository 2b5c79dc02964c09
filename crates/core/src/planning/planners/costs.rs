//! What the A* planners see of the world, cell by cell, and their edge costs.
//!
//! Each cost is a rate per metre of track, at least 1 (see [`CostField`]), so the
//! search's straight-line heuristic stays admissible:
//!
//! * **bathymetry**: w = 1 + 20·\[depth < shallow threshold\] + 30 m / depth — strong
//!   shallow-water and inverse-depth penalties;
//! * **current**: 1 + 4·max(0, −c·ê)/U + 2·|c × ê|/U, with c the cell's permitted mean
//!   current, ê the direction of travel and U the through-water speed — opposing- and
//!   cross-current penalties;
//! * **time** (not in the design paper's table): seconds of travel per metre relative to
//!   still water, U / g with g = c·ê + √(U² − (c × ê)²) the ground speed when crabbing to
//!   hold the track over the mean current; edges the glider cannot hold cost 10⁶. Below 1
//!   where the current helps, so its heuristic scale is U / (U + max |c|);
//! * **science**: geodesic length − 3500·(V + 0.15σ) per grid step, made non-negative by
//!   adding 3500·max(V + 0.15σ) per step: a rate of 1 + 3500·(s_max − s)/Δ with s the
//!   cell's V + 0.15σ and Δ the mean grid step (m). Subtracting a reward per step and
//!   adding back its maximum changes no ranking between routes of the same length in
//!   steps, and keeps every rate ≥ 1.

use super::PlannerView;
use crate::planning::MIN_PLAN_WATER_M;
use crate::planning::astar::{CostField, SearchGrid};
use crate::vehicle::mission::GliderSpec;
use crate::world::bathymetry::PointClass;

/// Per-cell depth and the cells a glider may enter.
pub fn search_grid(view: &PlannerView<'_>, glider: &GliderSpec, allowed: Option<&[bool]>) -> (SearchGrid, Vec<f64>) {
    let geometry = *view.bathymetry.geometry();
    let min_water = glider.dive.min_altitude_m + MIN_PLAN_WATER_M;
    let mut depth = Vec::with_capacity(geometry.cells());
    let mut passable = Vec::with_capacity(geometry.cells());
    for j in 0..geometry.lat.len {
        for i in 0..geometry.lon.len {
            let d = f64::from(view.bathymetry.depth_m.at(i, j));
            let p = geometry.node(i, j).to_lonlat("grid node").ok();
            let open = p.is_some_and(|p| {
                matches!(
                    view.masks.classify_depth(p, d.is_finite().then_some(d)),
                    PointClass::Ocean | PointClass::Shallow
                )
            });
            let k = depth.len();
            passable.push(open && d >= min_water && allowed.is_none_or(|a| a[k]));
            depth.push(d);
        }
    }
    (SearchGrid::new(geometry, passable), depth)
}

/// Shallow-water and inverse-depth penalties.
#[derive(Debug, Clone)]
pub struct BathyCost {
    weight: Vec<f64>,
}

impl BathyCost {
    /// Weights from cell depths and the shallow threshold.
    pub fn new(depth_m: &[f64], shallow_threshold_m: f64) -> Self {
        let weight = depth_m
            .iter()
            .map(|&d| {
                let d = d.max(1.0);
                1.0 + if d < shallow_threshold_m { 20.0 } else { 0.0 } + 30.0 / d
            })
            .collect();
        Self { weight }
    }
}

impl CostField for BathyCost {
    #[inline]
    fn rate(&self, cell: usize, _dir: [f64; 2]) -> f64 {
        self.weight[cell]
    }
}

/// Opposing- and cross-current penalties from the permitted mean currents.
#[derive(Debug, Clone)]
pub struct CurrentCost {
    mean: Vec<[f64; 2]>,
    speed_mps: f64,
}

/// Mean current (u, v) per cell over the mission (start, middle, end) and the dive range
/// (surface, half, full turnaround depth where the water allows).
pub fn mean_currents(view: &PlannerView<'_>, glider: &GliderSpec, grid: &SearchGrid, depth_m: &[f64]) -> Vec<[f64; 2]> {
    let horizon = view.mission.clock.horizon_s;
    let times = [0.0, 0.5 * horizon, horizon];
    (0..grid.cells())
        .map(|c| {
            let Some(p) = grid.position(c).to_lonlat("cell").ok() else {
                return [0.0, 0.0];
            };
            let bottom = (depth_m[c] - glider.dive.min_altitude_m).clamp(0.0, glider.dive.target_depth_m);
            let depths = [0.0, 0.5 * bottom, bottom];
            let at: [(f64, f64); 9] = core::array::from_fn(|k| (depths[k % 3], times[k / 3]));
            let (mut u, mut v, mut n) = (0.0, 0.0, 0.0);
            for [a, b] in view.currents.velocity_column(p, at).into_iter().flatten() {
                u += a;
                v += b;
                n += 1.0;
            }
            if n > 0.0 { [u / n, v / n] } else { [0.0, 0.0] }
        })
        .collect()
}

impl CurrentCost {
    /// Penalties for a glider of `speed_mps` over per-cell mean currents.
    pub fn new(mean: Vec<[f64; 2]>, speed_mps: f64) -> Self {
        Self { mean, speed_mps }
    }
}

impl CostField for CurrentCost {
    #[inline]
    fn rate(&self, cell: usize, e: [f64; 2]) -> f64 {
        let c = self.mean[cell];
        let along = c[0] * e[0] + c[1] * e[1];
        let cross = (c[0] * e[1] - c[1] * e[0]).abs();
        1.0 + (4.0 * (-along).max(0.0) + 2.0 * cross) / self.speed_mps
    }
}

/// Travel time over the mean currents, relative to still water.
#[derive(Debug, Clone)]
pub struct TimeCost {
    mean: Vec<[f64; 2]>,
    speed_mps: f64,
    min_rate: f64,
}

impl TimeCost {
    /// Travel time for a glider of `speed_mps` over per-cell mean currents.
    pub fn new(mean: Vec<[f64; 2]>, speed_mps: f64) -> Self {
        let fastest = mean
            .iter()
            .map(|c| (c[0] * c[0] + c[1] * c[1]).sqrt())
            .fold(0.0, f64::max);
        Self {
            mean,
            speed_mps,
            min_rate: speed_mps / (speed_mps + fastest),
        }
    }
}

impl CostField for TimeCost {
    #[inline]
    fn rate(&self, cell: usize, e: [f64; 2]) -> f64 {
        let c = self.mean[cell];
        let cross = c[0] * e[1] - c[1] * e[0];
        let held = self.speed_mps * self.speed_mps - cross * cross;
        let ground = c[0] * e[0] + c[1] * e[1] + held.max(0.0).sqrt();
        if held > 0.0 && ground > 1e-3 {
            self.speed_mps / ground
        } else {
            1e6
        }
    }

    fn min_rate(&self) -> f64 {
        self.min_rate
    }
}

/// Reward for sampling value and prior uncertainty, as a non-negative surcharge.
#[derive(Debug, Clone)]
pub struct ScienceCost {
    score: Vec<f64>,
    max_score: f64,
    per_metre: f64,
}

/// V + 0.15σ per cell, averaged over the dive range at the analysis time.
pub fn science_scores(view: &PlannerView<'_>, glider: &GliderSpec, grid: &SearchGrid, depth_m: &[f64]) -> Vec<f64> {
    let t = view.objective.lattice.time_s;
    let roles = view.sampling_value.paired(view.uncertainty);
    (0..grid.cells())
        .map(|c| {
            let Some(p) = grid.position(c).to_lonlat("cell").ok() else {
                return 0.0;
            };
            let bottom = (depth_m[c] - glider.dive.min_altitude_m).clamp(0.0, glider.dive.target_depth_m);
            let (mut s, mut n) = (0.0, 0.0);
            for [v, sigma] in roles
                .sample_column(p, [(0.0, t), (0.5 * bottom, t), (bottom, t)])
                .into_iter()
                .flatten()
            {
                s += v + 0.15 * sigma;
                n += 1.0;
            }
            if n > 0.0 { s / n } else { 0.0 }
        })
        .collect()
}

impl ScienceCost {
    /// The 3500-per-step reward over per-cell scores on `grid`.
    pub fn new(score: Vec<f64>, grid: &SearchGrid) -> Self {
        let max_score = score.iter().copied().fold(0.0, f64::max);
        let step = 0.5 * (grid.step_length_m(0, 0) + grid.step_length_m(0, 2));
        Self {
            score,
            max_score,
            per_metre: 3500.0 / step,
        }
    }
}

impl CostField for ScienceCost {
    #[inline]
    fn rate(&self, cell: usize, _dir: [f64; 2]) -> f64 {
        1.0 + self.per_metre * (self.max_score - self.score[cell])
    }
}

/// The cost field of one A* planner.
#[derive(Debug, Clone)]
pub enum Cost {
    /// Bathymetry A*.
    Bathymetry(BathyCost),
    /// Current A*.
    Current(CurrentCost),
    /// Science A*.
    Science(ScienceCost),
    /// Fastest A*.
    Time(TimeCost),
}

impl CostField for Cost {
    #[inline]
    fn rate(&self, cell: usize, dir: [f64; 2]) -> f64 {
        match self {
            Self::Bathymetry(c) => c.rate(cell, dir),
            Self::Current(c) => c.rate(cell, dir),
            Self::Science(c) => c.rate(cell, dir),
            Self::Time(c) => c.rate(cell, dir),
        }
    }

    fn min_rate(&self) -> f64 {
        match self {
            Self::Time(c) => c.min_rate(),
            _ => 1.0,
        }
    }
}

/// A found A* route: the search grid, the cost it minimised and the cells.
#[derive(Debug, Clone)]
pub struct Route {
    /// The grid searched.
    pub grid: SearchGrid,
    /// The cost field.
    pub cost: Cost,
    /// Cells from deployment to recovery.
    pub cells: Vec<usize>,
}
