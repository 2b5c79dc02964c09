//! The built-in route planners beyond direct transit: the cross-shelf transect and the
//! three A* baselines (bathymetry-, current- and science-aware), as the design paper's
//! "Transparent Track A planner definitions" table describes them.

use serde::Serialize;

use super::costs::{
    BathyCost, Cost, CurrentCost, Route, ScienceCost, TimeCost, mean_currents, science_scores, search_grid,
};
use super::{Planner, PlannerError, PlannerView};
use crate::foundation::geo::{GeoPoint, LocalFrame};
use crate::foundation::rng::{Purpose, stream, uniform};
use crate::planning::astar::{SearchError, SearchGrid, astar, path_lengths_m, string_pull};
use crate::vehicle::mission::GliderSpec;
use crate::vehicle::plan::{Plan, PlanProvenance, Waypoint};

/// How far (cells) to look for open water around deployment and recovery.
const SNAP_CELLS: usize = 5;

fn no_route(planner: &str, glider: &GliderSpec, reason: impl Into<String>) -> PlannerError {
    PlannerError::NoRoute {
        planner: planner.to_owned(),
        glider: glider.id.clone(),
        reason: reason.into(),
    }
}

fn endpoints(planner: &str, grid: &SearchGrid, glider: &GliderSpec) -> Result<(usize, usize), PlannerError> {
    let snap = |p: GeoPoint, which: &str| {
        p.to_lonlat(which)
            .ok()
            .and_then(|q| grid.nearest_passable(q, SNAP_CELLS))
            .ok_or_else(|| {
                no_route(
                    planner,
                    glider,
                    format!("no open water within {SNAP_CELLS} cells of the {which} point"),
                )
            })
    };
    Ok((
        snap(glider.deployment, "deployment")?,
        snap(glider.recovery, "recovery")?,
    ))
}

fn plan(
    planner: &dyn Planner,
    glider: &GliderSpec,
    view: &PlannerView<'_>,
    inner: Vec<Waypoint>,
    seed: u64,
    params: impl Serialize,
) -> Plan {
    let defaults = &view.mission.waypoints;
    let mut waypoints = Vec::with_capacity(inner.len() + 2);
    waypoints.push(Waypoint::at(glider.deployment, defaults));
    waypoints.extend(inner);
    waypoints.push(Waypoint::at(glider.recovery, defaults));
    Plan {
        glider_id: glider.id.clone(),
        waypoints,
        provenance: PlanProvenance {
            planner: planner.id().to_owned(),
            version: planner.version().to_owned(),
            seed,
            params: serde_json::to_value(params).unwrap_or(serde_json::Value::Null),
        },
    }
}

/// Which A* cost a planner uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum AStarKind {
    /// Shallow-water and inverse-depth penalties.
    Bathymetry,
    /// Opposing- and cross-current penalties.
    Current,
    /// Sampling-value and uncertainty reward, five waypoints, 1800 s midpoint dwell.
    Science,
    /// Travel time over the mean currents (an addition to the paper's five).
    Time,
}

/// An A* baseline on the mission grid ([`super::costs`] documents the costs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AStar(pub AStarKind);

/// Science A*: intermediate waypoints kept along the route, and the dwell at the middle one.
pub const SCIENCE_WAYPOINTS: usize = 5;
/// Science A*: dwell at the middle intermediate waypoint (s).
pub const SCIENCE_DWELL_S: f64 = 1800.0;

impl AStar {
    /// The cost field this planner minimises for `glider`.
    pub fn cost(&self, view: &PlannerView<'_>, glider: &GliderSpec, grid: &SearchGrid, depth: &[f64]) -> Cost {
        match self.0 {
            AStarKind::Bathymetry => Cost::Bathymetry(BathyCost::new(depth, view.masks.spec().shallow_threshold_m)),
            AStarKind::Current => Cost::Current(CurrentCost::new(
                mean_currents(view, glider, grid, depth),
                glider.vehicle.speed_mps,
            )),
            AStarKind::Science => Cost::Science(ScienceCost::new(science_scores(view, glider, grid, depth), grid)),
            AStarKind::Time => Cost::Time(TimeCost::new(
                mean_currents(view, glider, grid, depth),
                glider.vehicle.speed_mps,
            )),
        }
    }

    /// Runs the search with this planner's cost.
    pub fn route(
        &self,
        view: &PlannerView<'_>,
        glider: &GliderSpec,
        allowed: Option<&[bool]>,
    ) -> Result<Route, PlannerError> {
        let (grid, depth) = search_grid(view, glider, allowed);
        let (start, goal) = endpoints(self.id(), &grid, glider)?;
        let cost = self.cost(view, glider, &grid, &depth);
        match astar(&grid, &cost, start, goal) {
            Ok(path) => Ok(Route {
                grid,
                cost,
                cells: path.cells,
            }),
            Err(SearchError::NoRoute) => Err(no_route(
                self.id(),
                glider,
                "open water does not connect deployment and recovery",
            )),
            Err(e) => Err(no_route(self.id(), glider, format!("{e:?}"))),
        }
    }
}

/// Intermediate waypoints along a route: the string-pulled corners (bathymetry and
/// current A*), or `SCIENCE_WAYPOINTS` points evenly spaced by length with the legs
/// between them string-pulled (science A*). String pulling keeps a corner wherever the
/// straight shortcut would leave open water or cost more than the route it replaces.
fn waypoints_along(kind: AStarKind, route: &Route, view: &PlannerView<'_>) -> Vec<Waypoint> {
    let (grid, path) = (&route.grid, &route.cells[..]);
    let defaults = &view.mission.waypoints;
    let at = |cell: usize, dwell_s: f64| Waypoint {
        dwell_s,
        ..Waypoint::at(grid.position(cell), defaults)
    };
    let corners = |from: usize, to: usize| -> Vec<usize> {
        let pulled = string_pull(grid, &route.cost, &path[from..=to]);
        pulled[1..pulled.len().saturating_sub(1)].to_vec()
    };
    match kind {
        AStarKind::Bathymetry | AStarKind::Current | AStarKind::Time => {
            corners(0, path.len() - 1).into_iter().map(|c| at(c, 0.0)).collect()
        }
        AStarKind::Science => {
            let lengths = path_lengths_m(grid, path);
            let total = *lengths.last().unwrap_or(&0.0);
            let mut marks = vec![0];
            for k in 1..=SCIENCE_WAYPOINTS {
                let target = total * k as f64 / (SCIENCE_WAYPOINTS + 1) as f64;
                let idx = lengths.partition_point(|&l| l < target).min(path.len() - 1);
                marks.push(idx.max(*marks.last().unwrap_or(&0)));
            }
            marks.push(path.len() - 1);
            let mut out = Vec::new();
            for (n, w) in marks.windows(2).enumerate() {
                out.extend(corners(w[0], w[1]).into_iter().map(|c| at(c, 0.0)));
                if n < SCIENCE_WAYPOINTS {
                    let dwell = if n + 1 == SCIENCE_WAYPOINTS.div_ceil(2) {
                        SCIENCE_DWELL_S
                    } else {
                        0.0
                    };
                    out.push(at(path[w[1]], dwell));
                }
            }
            out
        }
    }
}

impl Planner for AStar {
    fn id(&self) -> &'static str {
        match self.0 {
            AStarKind::Bathymetry => "bathy-astar",
            AStarKind::Current => "current-astar",
            AStarKind::Science => "science-astar",
            AStarKind::Time => "fastest-astar",
        }
    }

    fn version(&self) -> &'static str {
        "1"
    }

    fn description(&self) -> &'static str {
        match self.0 {
            AStarKind::Bathymetry => "A* on geodesic cost plus strong shallow-water and inverse-depth penalties.",
            AStarKind::Current => {
                "A* on geodesic cost plus opposing- and cross-current penalties from the mean currents."
            }
            AStarKind::Science => {
                "A* on geodesic cost minus 3500 (V + 0.15 σ) toward sampling value and uncertainty; five waypoints, 1800 s dwell at the middle one."
            }
            AStarKind::Time => {
                "A* on travel time through the water plus the mean currents (an addition to the paper's five)."
            }
        }
    }

    fn seeded(&self) -> bool {
        false
    }

    fn plan(&self, view: &PlannerView<'_>, glider: &GliderSpec, seed: u64) -> Result<Plan, PlannerError> {
        let route = self.route(view, glider, view.allowed_for(&glider.id))?;
        let inner = waypoints_along(self.0, &route, view);
        let grid = &route.grid;
        Ok(plan(
            self,
            glider,
            view,
            inner,
            seed,
            serde_json::json!({ "cost": self.0, "grid_cells": grid.cells() }),
        ))
    }
}

/// Cross-shelf transect: three intermediate waypoints at a quarter, half and three
/// quarters of the deployment–recovery line, displaced across it alternately left and
/// right by seeded distances of 3 to 8 km (the first side is seeded too), each pulled
/// back toward the line in 10 % steps until it and its legs lie in open water.
#[derive(Debug, Clone, Copy, Default)]
pub struct Transect;

impl Planner for Transect {
    fn id(&self) -> &'static str {
        "transect"
    }

    fn version(&self) -> &'static str {
        "1"
    }

    fn description(&self) -> &'static str {
        "Cross-shelf transect: waypoints at a quarter, half and three quarters of the way, 3 to 8 km to alternate sides (seeded)."
    }

    fn plan(&self, view: &PlannerView<'_>, glider: &GliderSpec, seed: u64) -> Result<Plan, PlannerError> {
        let (grid, _) = search_grid(view, glider, view.allowed_for(&glider.id));
        let (dep, rec) = (
            glider.deployment.to_lonlat("deployment"),
            glider.recovery.to_lonlat("recovery"),
        );
        let (Ok(dep), Ok(rec)) = (dep, rec) else {
            return Err(no_route(
                self.id(),
                glider,
                "deployment or recovery is not a valid position",
            ));
        };
        let frame = LocalFrame::new(dep);
        let (rx, ry) = frame.to_local(rec);
        let len = (rx * rx + ry * ry).sqrt();
        let (nx, ny) = (-ry / len, rx / len); // left of the track
        let mut rng = stream(seed, Purpose::Planner);
        let first_side = if uniform(&mut rng) < 0.5 { 1.0 } else { -1.0 };
        let mut inner = Vec::new();
        let mut offsets_m = Vec::new();
        let mut prev = glider.deployment;
        for k in 1..=3 {
            let f = k as f64 / 4.0;
            let side = if k % 2 == 1 { first_side } else { -first_side };
            let offset = 3000.0 + 5000.0 * uniform(&mut rng);
            let point = |scale: f64| -> GeoPoint {
                let (x, y) = (f * rx + side * scale * offset * nx, f * ry + side * scale * offset * ny);
                frame.from_local(x, y).to_geo()
            };
            let chosen = (0..=10)
                .map(|s| 1.0 - 0.1 * s as f64)
                .map(|scale| (scale, point(scale)))
                .find(|(_, p)| {
                    let cell = p.to_lonlat("transect").ok().and_then(|q| grid.cell_of(q));
                    cell.is_some_and(|c| grid.passable[c]) && grid.line_of_sight(prev, *p)
                });
            let Some((scale, p)) = chosen else {
                return Err(no_route(
                    self.id(),
                    glider,
                    format!("no open water near transect point {k}"),
                ));
            };
            offsets_m.push(side * scale * offset);
            inner.push(Waypoint::at(p, &view.mission.waypoints));
            prev = p;
        }
        Ok(plan(
            self,
            glider,
            view,
            inner,
            seed,
            serde_json::json!({ "cross_track_offsets_m": offsets_m }),
        ))
    }
}
