//! What an A* planner derives from its view, kept for the next plan made on the same
//! view: per-cell cost inputs and whole routes.
//!
//! The mean currents take nine current samples per cell of the mission grid and the
//! science scores three samples of two fields; on the paper's episodes they are most of
//! a plan's time. They depend on the view and on the glider's dive limits (the depths
//! averaged over); a route depends on the view, the planner's cost, the glider and the
//! cells its segment allows. None depends on the planner's seed, so a batch that plans
//! several seeds and planners of one episode and dive policy on one view
//! ([`crate::pipeline::flights`]) computes each once. A [`CostMemo`] belongs to one view
//! (its keys leave the view out) and gives what computing again would: the same
//! function, its answer kept. A view without one computes every time.

use std::sync::Mutex;

use super::costs::{Route, mean_currents, science_scores};
use super::{PlannerError, PlannerView};
use crate::planning::astar::SearchGrid;
use crate::vehicle::mission::GliderSpec;

/// Mean currents and science scores computed on one view, by dive limits, and routes by
/// planner, glider and allowed cells. Only the core makes one
/// ([`crate::pipeline::flights::plan_group`], one per view it builds), so a view from
/// elsewhere carries none.
#[derive(Debug)]
pub struct CostMemo {
    currents: Mutex<Vec<(Limits, Vec<[f64; 2]>)>>,
    science: Mutex<Vec<(Limits, Vec<f64>)>>,
    routes: Mutex<Vec<(RouteKey, Route)>>,
}

/// What a route depends on beyond the view.
#[derive(Debug, PartialEq)]
struct RouteKey {
    /// The A* planner's id, which names its cost.
    planner: &'static str,
    glider: GliderSpec,
    allowed: Option<Vec<bool>>,
}

/// A glider's minimum altitude and turnaround depth (their bits): what the per-cell
/// averages depend on beyond the view.
type Limits = [u64; 2];

fn limits(glider: &GliderSpec) -> Limits {
    [
        glider.dive.min_altitude_m.to_bits(),
        glider.dive.target_depth_m.to_bits(),
    ]
}

/// `compute()`, or the value kept under `key` in `memo`.
fn kept<K: PartialEq, T: Clone>(memo: &Mutex<Vec<(K, T)>>, key: K, compute: impl FnOnce() -> T) -> T {
    if let Ok(kept) = memo.lock()
        && let Some((_, v)) = kept.iter().find(|(k, _)| *k == key)
    {
        return v.clone();
    }
    let v = compute();
    if let Ok(mut kept) = memo.lock() {
        kept.push((key, v.clone()));
    }
    v
}

impl CostMemo {
    /// An empty memo, for one view.
    pub(crate) fn new() -> Self {
        Self {
            currents: Mutex::new(Vec::new()),
            science: Mutex::new(Vec::new()),
            routes: Mutex::new(Vec::new()),
        }
    }
}

/// `route()`, the route of the A* planner `planner` (its id) for `glider` within `allowed`,
/// through the view's memo, if it has one (a route not found is not kept).
pub(super) fn memo_route(
    view: &PlannerView<'_>,
    planner: &'static str,
    glider: &GliderSpec,
    allowed: Option<&[bool]>,
    route: impl FnOnce() -> Result<Route, PlannerError>,
) -> Result<Route, PlannerError> {
    let Some(m) = view.memo else {
        return route();
    };
    let key = RouteKey {
        planner,
        glider: glider.clone(),
        allowed: allowed.map(<[bool]>::to_vec),
    };
    if let Ok(kept) = m.routes.lock()
        && let Some((_, r)) = kept.iter().find(|(k, _)| *k == key)
    {
        return Ok(r.clone());
    }
    let r = route()?;
    if let Ok(mut kept) = m.routes.lock() {
        kept.push((key, r.clone()));
    }
    Ok(r)
}

/// [`mean_currents`] through the view's memo, if it has one; `grid` and `depth_m` must be
/// [`super::costs::search_grid`]'s for this view, as every A* planner's are (the memo
/// keys on the dive limits only).
pub(super) fn memo_mean_currents(
    view: &PlannerView<'_>,
    glider: &GliderSpec,
    grid: &SearchGrid,
    depth_m: &[f64],
) -> Vec<[f64; 2]> {
    match view.memo {
        Some(m) => kept(&m.currents, limits(glider), || {
            mean_currents(view, glider, grid, depth_m)
        }),
        None => mean_currents(view, glider, grid, depth_m),
    }
}

/// [`science_scores`] through the view's memo, if it has one; `grid` and `depth_m` as for
/// [`memo_mean_currents`].
pub(super) fn memo_science_scores(
    view: &PlannerView<'_>,
    glider: &GliderSpec,
    grid: &SearchGrid,
    depth_m: &[f64],
) -> Vec<f64> {
    match view.memo {
        Some(m) => kept(&m.science, limits(glider), || {
            science_scores(view, glider, grid, depth_m)
        }),
        None => science_scores(view, glider, grid, depth_m),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::episode::Episode;
    use crate::planning::planners::costs::search_grid;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// Kept values are the computed ones, per dive limits: a deeper turnaround depth
    /// is its own entry.
    #[test]
    fn kept_values_are_computed_per_dive_limits() {
        let episode = Episode::from_json(include_str!("../../../../../episodes/csf/episode.json")).unwrap();
        let mission = episode.mission().clone();
        let segments = episode.segmentation(&mission).unwrap();
        let memo = CostMemo::new();
        let view = PlannerView {
            memo: Some(&memo),
            ..episode.planner_view(&mission, &segments)
        };
        let glider = &mission.fleet[0];
        let (grid, depth) = search_grid(&view, glider, None);
        let mut deeper = glider.clone();
        deeper.dive.target_depth_m *= 2.0;
        for g in [glider, &deeper, glider, &deeper] {
            assert_eq!(
                memo_mean_currents(&view, g, &grid, &depth),
                mean_currents(&view, g, &grid, &depth)
            );
            assert_eq!(
                memo_science_scores(&view, g, &grid, &depth),
                science_scores(&view, g, &grid, &depth)
            );
        }
        assert_ne!(
            mean_currents(&view, glider, &grid, &depth),
            mean_currents(&view, &deeper, &grid, &depth)
        );
        assert_eq!(memo.currents.lock().unwrap().len(), 2);
        assert_eq!(memo.science.lock().unwrap().len(), 2);
    }

    /// A route kept for one seed is the route of another: the plans through a memo equal
    /// the plans without one, and each planner's route is searched once.
    #[test]
    fn kept_routes_give_the_plans_searched_again() {
        use crate::planning::planners::{Planner, by_id};
        let episode = Episode::from_json(include_str!("../../../../../episodes/csf/episode.json")).unwrap();
        let mission = episode.mission().clone();
        let segments = episode.segmentation(&mission).unwrap();
        let memo = CostMemo::new();
        let plain = episode.planner_view(&mission, &segments);
        let kept = PlannerView {
            memo: Some(&memo),
            ..plain
        };
        let glider = &mission.fleet[0];
        for id in ["science-astar", "current-astar"] {
            let planner: Box<dyn Planner> = by_id(id).unwrap();
            for seed in [1, 2, 3] {
                assert_eq!(
                    planner.plan(&kept, glider, seed).unwrap(),
                    planner.plan(&plain, glider, seed).unwrap()
                );
            }
        }
        assert_eq!(memo.routes.lock().unwrap().len(), 2);
    }
}
