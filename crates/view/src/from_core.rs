//! Scenes from the core's frozen objects: the mission grid of an episode, and the plans,
//! executed tracks and observations of a scored [`MissionResult`]. Only copies leave the
//! core; nothing here can reach the hidden reference.

use glider_core::pipeline::artifact::MissionResult;
use glider_core::world::bathymetry::Bathymetry;

use crate::scene::{GridGeometry, MissionRun, ObservationPoint, Scene, Terrain, TrackPoint, Waypoint};

/// The terrain of a mission grid.
pub fn terrain(bathymetry: &Bathymetry) -> Terrain {
    let g = bathymetry.geometry();
    Terrain {
        grid: GridGeometry {
            lon0_deg: g.lon.start,
            lat0_deg: g.lat.start,
            dlon_deg: g.lon.step,
            dlat_deg: g.lat.step,
            nx: g.lon.len,
            ny: g.lat.len,
        },
        depth_m: bathymetry.depth_m.values.clone(),
    }
}

/// The scene of a result over its episode's mission grid: one [`MissionRun`] per glider,
/// with its plan, integration-step track, valid observations, deployment and (when the
/// glider was recovered) recovery position.
pub fn scene(bathymetry: &Bathymetry, result: &MissionResult) -> Scene {
    let mut scene = Scene::new(terrain(bathymetry));
    for run in &result.runs {
        let plan = result.plan.plans.iter().find(|p| p.glider_id == run.glider_id);
        let glider = result.mission.fleet.iter().find(|g| g.id == run.glider_id);
        let waypoints = plan
            .map(|p| {
                p.waypoints
                    .iter()
                    .map(|w| Waypoint {
                        lon_deg: w.lon_deg,
                        lat_deg: w.lat_deg,
                        radius_m: w.acceptance_radius_m,
                    })
                    .collect()
            })
            .unwrap_or_default();
        let track = run
            .track
            .iter()
            .map(|s| TrackPoint {
                t_s: s.t_s,
                lon_deg: s.lon_deg,
                lat_deg: s.lat_deg,
                depth_m: s.depth_m,
            })
            .collect();
        let observations = result
            .observations
            .iter()
            .filter(|o| o.glider_id == run.glider_id)
            .filter_map(|o| {
                o.value.map(|value| ObservationPoint {
                    at: TrackPoint {
                        t_s: o.t_s,
                        lon_deg: o.lon_deg,
                        lat_deg: o.lat_deg,
                        depth_m: o.depth_m,
                    },
                    value,
                })
            })
            .collect();
        scene.runs.push(MissionRun {
            label: format!("{} / {}", result.planner.id, run.glider_id),
            waypoints,
            track,
            observations,
            deploy: glider.map(|g| [g.deployment.lon_deg, g.deployment.lat_deg]),
            recover: run
                .summary
                .recovered
                .then(|| run.track.last().map(|s| [s.lon_deg, s.lat_deg]))
                .flatten(),
        });
    }
    scene
}
