//! Per-cell cost inputs an A* planner derives from its view, kept for the next plan made
//! on the same view.
//!
//! The mean currents take nine current samples per cell of the mission grid and the
//! science scores three samples of two fields; on the paper's episodes they are most of
//! a plan's time. They depend on the view and on the glider's dive limits (the depths
//! averaged over), not on the planner's seed, so a batch that plans several seeds and
//! planners of one episode and dive policy on one view ([`crate::pipeline::flights`])
//! computes each once. A [`CostMemo`] belongs to one view (it is keyed by the dive
//! limits only) and gives what computing the values again would: the same function, its
//! answer kept. A view without one computes every time.

use std::sync::Mutex;

use super::PlannerView;
use super::costs::{mean_currents, science_scores};
use crate::planning::astar::SearchGrid;
use crate::vehicle::mission::GliderSpec;

/// Mean currents and science scores computed on one view, by dive limits.
#[derive(Debug, Default)]
pub struct CostMemo {
    currents: Mutex<Vec<(Limits, Vec<[f64; 2]>)>>,
    science: Mutex<Vec<(Limits, Vec<f64>)>>,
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
fn kept<T: Clone>(memo: &Mutex<Vec<(Limits, T)>>, key: Limits, compute: impl FnOnce() -> T) -> T {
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
    pub fn new() -> Self {
        Self::default()
    }
}

/// [`mean_currents`] through the view's memo, if it has one.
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

/// [`science_scores`] through the view's memo, if it has one.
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
}
