//! Hover picking: what is under a pixel (a track state, an observation, or the seabed,
//! with lon, lat, depth, time and value), and the seabed height the camera presets frame.

use glam::Vec3;

use crate::camera::Camera;
use crate::lod::{Placement, Pyramid};
use crate::scene::{LocalFrame, Scene};

/// What a pick hit.
#[derive(Clone, Debug, PartialEq)]
pub struct Pick {
    /// "seabed", "track" or "observation".
    pub kind: &'static str,
    /// Longitude, degrees east.
    pub lon_deg: f64,
    /// Latitude, degrees north.
    pub lat_deg: f64,
    /// Depth, metres: the seabed's or the glider's.
    pub depth_m: f64,
    /// Time since the epoch, for track states and observations.
    pub t_s: Option<f64>,
    /// Observed value, or the field's value on the seabed when a field is set.
    pub value: Option<f64>,
    /// The run's label, for track states and observations.
    pub run: Option<String>,
}

/// Height (z up, unexaggerated) of the terrain at world (x, y), bilinear; None outside.
pub(crate) fn height_at(p: &Pyramid, at: &Placement, x: f32, y: f32) -> Option<f32> {
    let (gx, gy) = ((x - at.x0_m) / at.dx_m, (y - at.y0_m) / at.dy_m);
    if !(gx >= 0.0 && gy >= 0.0 && gx <= (p.nx - 1) as f32 && gy <= (p.ny - 1) as f32) {
        return None;
    }
    let (i, j) = ((gx as usize).min(p.nx - 2), (gy as usize).min(p.ny - 2));
    let (fx, fy) = (gx - i as f32, gy - j as f32);
    let z = &p.levels[0].z_m;
    let v = |di: usize, dj: usize| z[(j + dj) * p.nx + i + di];
    Some((v(0, 0) * (1.0 - fx) + v(1, 0) * fx) * (1.0 - fy) + (v(0, 1) * (1.0 - fx) + v(1, 1) * fx) * fy)
}

/// Where the ray first meets the seabed: marched at half a cell, then bisected.
fn ray_terrain(p: &Pyramid, at: &Placement, origin: Vec3, dir: Vec3) -> Option<Vec3> {
    let below = |q: Vec3| height_at(p, at, q.x, q.y).map(|h| q.z <= h * at.exaggeration);
    let step = 0.5 * at.dx_m.min(at.dy_m);
    let extent = ((p.nx as f32 * at.dx_m).hypot(p.ny as f32 * at.dy_m) + origin.length()) * 2.0;
    let mut prev = 0.0f32;
    let mut t = 0.0f32;
    let steps = ((extent / step) as usize).min(200_000);
    for _ in 0..steps {
        t += step;
        if below(origin + dir * t) == Some(true) {
            let (mut lo, mut hi) = (prev, t);
            for _ in 0..24 {
                let mid = 0.5 * (lo + hi);
                if below(origin + dir * mid) == Some(true) {
                    hi = mid
                } else {
                    lo = mid
                }
            }
            return Some(origin + dir * hi);
        }
        prev = t;
    }
    None
}

/// What is under pixel (px, py): the nearest track state or observation (when shown)
/// within 8 pixels and in front of the seabed, else the seabed.
#[allow(clippy::too_many_arguments)]
pub(crate) fn pick(
    scene: &Scene,
    frame: &LocalFrame,
    pyramid: &Pyramid,
    at: &Placement,
    camera: &Camera,
    px: f32,
    py: f32,
    width: u32,
    height: u32,
    observations: bool,
) -> Option<Pick> {
    let (w, h) = (width as f32, height as f32);
    let (origin, dir) = camera.ray(px, py, w, h);
    let hit = ray_terrain(pyramid, at, origin, dir);
    let hit_distance = hit.map_or(f32::INFINITY, |q| (q - origin).length());
    let world = |lon: f64, lat: f64, depth: f64| {
        let [x, y] = frame.to_xy(lon, lat);
        Vec3::new(x as f32, y as f32, -depth as f32 * at.exaggeration)
    };
    let mut best: Option<(f32, Pick)> = None;
    for run in &scene.runs {
        let states = run.track.iter().map(|p| (p, None, "track"));
        // Hidden observations are not picked: the pointer reads out what it is over.
        let shown = if observations { &run.observations[..] } else { &[] };
        let obs = shown.iter().map(|o| (&o.at, Some(o.value), "observation"));
        for (p, value, kind) in states.chain(obs) {
            let q = world(p.lon_deg, p.lat_deg, p.depth_m);
            let Some([sx, sy]) = camera.to_pixel(q, w, h) else {
                continue;
            };
            // Observations win ties: they are drawn over the track.
            let d = (sx - px).hypot(sy - py) - if value.is_some() { 1.0 } else { 0.0 };
            if d <= 8.0 && (q - origin).length() <= hit_distance * 1.001 && best.as_ref().is_none_or(|b| d < b.0) {
                let pick = Pick {
                    kind,
                    lon_deg: p.lon_deg,
                    lat_deg: p.lat_deg,
                    depth_m: p.depth_m,
                    t_s: Some(p.t_s),
                    value,
                    run: Some(run.label.clone()),
                };
                best = Some((d, pick));
            }
        }
    }
    if let Some((_, p)) = best {
        return Some(p);
    }
    let q = hit?;
    let [lon_deg, lat_deg] = frame.to_lonlat(q.x as f64, q.y as f64);
    let depth_m = -height_at(pyramid, at, q.x, q.y)? as f64;
    let value = scene.field.as_ref().and_then(|f| {
        let g = &f.grid;
        let (i, j) = (
            ((lon_deg - g.lon0_deg) / g.dlon_deg).round(),
            ((lat_deg - g.lat0_deg) / g.dlat_deg).round(),
        );
        let ok = i >= 0.0 && j >= 0.0 && (i as usize) < g.nx && (j as usize) < g.ny;
        ok.then(|| f.values[j as usize * g.nx + i as usize] as f64)
            .filter(|v| v.is_finite())
    });
    Some(Pick {
        kind: "seabed",
        lon_deg,
        lat_deg,
        depth_m,
        t_s: None,
        value,
        run: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{GridGeometry, MissionRun, Terrain, TrackPoint};

    fn setup(depth: f32) -> (Scene, LocalFrame, Pyramid, Placement) {
        let grid = GridGeometry {
            lon0_deg: -88.0,
            lat0_deg: 28.0,
            dlon_deg: 0.01,
            dlat_deg: 0.01,
            nx: 101,
            ny: 101,
        };
        let scene = Scene::new(Terrain {
            grid: grid.clone(),
            depth_m: vec![depth; 101 * 101],
        });
        let frame = LocalFrame::for_grid(&grid);
        let [x0, y0] = frame.to_xy(-88.0, 28.0);
        let at = Placement {
            x0_m: x0 as f32,
            y0_m: y0 as f32,
            dx_m: (0.01 * frame.m_per_deg_lon) as f32,
            dy_m: (0.01 * frame.m_per_deg_lat) as f32,
            exaggeration: 10.0,
        };
        let z: Vec<f32> = scene.terrain.depth_m.iter().map(|d| -d).collect();
        (scene, frame, Pyramid::build(101, 101, &z), at)
    }

    #[test]
    fn a_flat_seabed_is_picked_at_its_depth_under_the_centre() {
        let (scene, frame, pyr, at) = setup(500.0);
        let cam = Camera {
            target: Vec3::new(0.0, 0.0, -5000.0),
            heading_rad: 0.3,
            elevation_rad: 0.8,
            distance_m: 60_000.0,
        };
        let p = pick(&scene, &frame, &pyr, &at, &cam, 400.0, 300.0, 800, 600, true).unwrap();
        assert_eq!(p.kind, "seabed");
        assert!((p.depth_m - 500.0).abs() < 1e-3, "{p:?}");
        // The camera looks at (0, 0, −5000) = the seabed at the centre (500 m × 10).
        assert!(
            (p.lon_deg - -87.5).abs() < 1e-3 && (p.lat_deg - 28.5).abs() < 1e-3,
            "{p:?}"
        );
    }

    #[test]
    fn a_track_state_under_the_cursor_wins_over_the_seabed() {
        let (mut scene, frame, pyr, at) = setup(1000.0);
        scene.runs.push(MissionRun {
            label: "run-a".into(),
            track: vec![TrackPoint {
                t_s: 3600.0,
                lon_deg: -87.5,
                lat_deg: 28.5,
                depth_m: 200.0,
            }],
            ..MissionRun::default()
        });
        let cam = Camera {
            target: Vec3::new(0.0, 0.0, -2000.0),
            heading_rad: 0.0,
            elevation_rad: 1.2,
            distance_m: 30_000.0,
        };
        let [sx, sy] = cam.to_pixel(Vec3::new(0.0, 0.0, -2000.0), 800.0, 600.0).unwrap();
        let p = pick(&scene, &frame, &pyr, &at, &cam, sx + 3.0, sy, 800, 600, true).unwrap();
        assert_eq!(
            (p.kind, p.t_s, p.depth_m, p.run.as_deref()),
            ("track", Some(3600.0), 200.0, Some("run-a"))
        );
        let far = pick(&scene, &frame, &pyr, &at, &cam, sx + 40.0, sy, 800, 600, true).unwrap();
        assert_eq!(far.kind, "seabed");
        // An observation there wins while observations are shown, and is not read out hidden.
        let state = scene.runs[0].track[0];
        scene.runs[0]
            .observations
            .push(crate::scene::ObservationPoint { at: state, value: 21.5 });
        let shown = pick(&scene, &frame, &pyr, &at, &cam, sx + 3.0, sy, 800, 600, true).unwrap();
        assert_eq!((shown.kind, shown.value), ("observation", Some(21.5)));
        let hidden = pick(&scene, &frame, &pyr, &at, &cam, sx + 3.0, sy, 800, 600, false).unwrap();
        assert_eq!(hidden.kind, "track");
    }
}
