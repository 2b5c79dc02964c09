//! Fixed scenes built from closed forms: the golden-image tests, the browser's comparison
//! with them, and the benchmarks all draw these, natively and in the page.
//!
//! The seabed is a continental slope (tanh from a 150 m shelf to 2,600 m), a Gaussian
//! seamount and an island; the track is a sawtooth of dives along a three-waypoint plan.

use crate::scene::{
    CurrentSlice, Curtain, FieldRole, FieldSlice, GridGeometry, MissionRun, ObservationPoint, Scene, Terrain,
    TrackPoint, Waypoint,
};

const LON0: f64 = -88.2;
const LAT0: f64 = 28.0;
const SPAN_DEG: f64 = 1.2;

/// Seabed depth of the fixture at (lon, lat), metres (negative on the island).
pub fn depth_at(lon_deg: f64, lat_deg: f64) -> f64 {
    let (u, v) = ((lon_deg - LON0) / SPAN_DEG, (lat_deg - LAT0) / SPAN_DEG);
    let slope = 150.0 + 1225.0 * (1.0 + ((0.55 - v) * 9.0 + 0.6 * (u * 6.0).sin()).tanh());
    let seamount = 1400.0 * (-((u - 0.3).powi(2) + (v - 0.25).powi(2)) / 0.006).exp();
    let island = 260.0 * (-((u - 0.78).powi(2) + (v - 0.82).powi(2)) / 0.002).exp();
    slope - seamount - island
}

fn grid(n: usize) -> GridGeometry {
    let d = SPAN_DEG / (n - 1) as f64;
    GridGeometry {
        lon0_deg: LON0,
        lat0_deg: LAT0,
        dlon_deg: d,
        dlat_deg: d * 0.8,
        nx: n,
        ny: n,
    }
}

/// An `n × n` fixture terrain.
pub fn terrain(n: usize) -> Terrain {
    let g = grid(n);
    let mut depth_m = Vec::with_capacity(n * n);
    for j in 0..n {
        for i in 0..n {
            depth_m.push(depth_at(g.lon0_deg + i as f64 * g.dlon_deg, g.lat0_deg + j as f64 * g.dlat_deg) as f32);
        }
    }
    Terrain { grid: g, depth_m }
}

/// Terrain only (257²).
pub fn terrain_only() -> Scene {
    Scene::new(terrain(257))
}

/// A run of `states` track points: sawtooth dives to 600 m (or 30 m above the seabed)
/// along the plan, one state per 60 s, an observation every fifth state.
pub fn run(states: usize) -> MissionRun {
    let waypoints = vec![
        Waypoint {
            lon_deg: -88.05,
            lat_deg: 28.15,
            radius_m: 2500.0,
        },
        Waypoint {
            lon_deg: -87.55,
            lat_deg: 28.35,
            radius_m: 2500.0,
        },
        Waypoint {
            lon_deg: -87.3,
            lat_deg: 28.75,
            radius_m: 2500.0,
        },
    ];
    let legs: Vec<f64> = waypoints
        .windows(2)
        .map(|w| (w[1].lon_deg - w[0].lon_deg).hypot(w[1].lat_deg - w[0].lat_deg))
        .collect();
    let total: f64 = legs.iter().sum();
    let mut track = Vec::with_capacity(states);
    for k in 0..states {
        let s = k as f64 / (states.max(2) - 1) as f64 * total;
        let (mut leg, mut along) = (0, s);
        while leg + 1 < legs.len() && along > legs[leg] {
            along -= legs[leg];
            leg += 1;
        }
        let f = (along / legs[leg]).clamp(0.0, 1.0);
        let (a, b) = (waypoints[leg], waypoints[leg + 1]);
        let (lon, lat) = (
            a.lon_deg + (b.lon_deg - a.lon_deg) * f,
            a.lat_deg + (b.lat_deg - a.lat_deg) * f,
        );
        // Current drift pushes the track a little off the straight legs.
        let lat = lat + 0.012 * (s * 9.0).sin();
        let bottom = (depth_at(lon, lat) - 30.0).clamp(0.0, 600.0);
        let phase = (s / total * 24.0).fract();
        let depth = bottom * (1.0 - (2.0 * phase - 1.0).abs());
        track.push(TrackPoint {
            t_s: k as f64 * 60.0,
            lon_deg: lon,
            lat_deg: lat,
            depth_m: depth,
        });
    }
    let observations = track
        .iter()
        .step_by(5)
        .map(|p| ObservationPoint {
            at: *p,
            value: 24.0 - p.depth_m / 60.0 + 2.0 * (p.lon_deg * 7.0).sin(),
        })
        .collect();
    let deploy = track.first().map(|p| [p.lon_deg, p.lat_deg]);
    let recover = track.last().map(|p| [p.lon_deg, p.lat_deg]);
    MissionRun {
        label: "fixture / glider-1".into(),
        waypoints,
        track,
        observations,
        deploy,
        recover,
    }
}

/// Terrain and one run (the golden "terrain + trajectory" scene).
pub fn terrain_and_track() -> Scene {
    let mut scene = terrain_only();
    scene.runs.push(run(1200));
    scene
}

/// Terrain, a run, a sampling-value field, current vectors and a curtain along the track.
pub fn fields() -> Scene {
    let mut scene = terrain_and_track();
    let n = 61;
    let g = GridGeometry {
        lon0_deg: LON0,
        lat0_deg: LAT0,
        dlon_deg: SPAN_DEG / (n - 1) as f64,
        dlat_deg: SPAN_DEG * 0.8 / (n - 1) as f64,
        nx: n,
        ny: n,
    };
    let value = |lon: f64, lat: f64| {
        let (u, v) = ((lon - LON0) / SPAN_DEG, (lat - LAT0) / SPAN_DEG);
        (-(((u - 0.55).powi(2) + (v - 0.45).powi(2)) / 0.04)).exp() as f32
    };
    let mut values = Vec::with_capacity(n * n);
    for j in 0..n {
        for i in 0..n {
            let (lon, lat) = (g.lon0_deg + i as f64 * g.dlon_deg, g.lat0_deg + j as f64 * g.dlat_deg);
            values.push(if depth_at(lon, lat) < 0.0 {
                f32::NAN
            } else {
                value(lon, lat)
            });
        }
    }
    scene.field = Some(FieldSlice {
        role: FieldRole::SamplingValue,
        label: "sampling value (1)".into(),
        grid: g,
        depth_m: 300.0,
        t_s: 0.0,
        values,
    });
    let mut vectors = Vec::new();
    for j in 0..12 {
        for i in 0..12 {
            let (lon, lat) = (
                LON0 + (i as f64 + 0.5) / 12.0 * SPAN_DEG,
                LAT0 + (j as f64 + 0.5) / 12.0 * SPAN_DEG * 0.8,
            );
            // A clockwise eddy around the seamount.
            let (dx, dy) = (lon - (LON0 + 0.3 * SPAN_DEG), lat - (LAT0 + 0.25 * SPAN_DEG));
            let r2 = dx * dx + dy * dy;
            let s = 0.6 * (-r2 / 0.08).exp() + 0.05;
            vectors.push([lon, lat, s * dy / r2.sqrt().max(1e-6), -s * dx / r2.sqrt().max(1e-6)]);
        }
    }
    scene.currents = Some(CurrentSlice {
        depth_m: 0.0,
        t_s: 0.0,
        vectors,
    });
    let track = &scene.runs[0].track;
    let path: Vec<[f64; 2]> = track.iter().step_by(40).map(|p| [p.lon_deg, p.lat_deg]).collect();
    let depths_m: Vec<f64> = (0..16).map(|k| k as f64 * 40.0).collect();
    let mut curtain = Vec::with_capacity(path.len() * depths_m.len());
    for p in &path {
        for d in &depths_m {
            let ok = *d <= depth_at(p[0], p[1]);
            curtain.push(if ok {
                (24.0 - d / 60.0 + 2.0 * (p[0] * 7.0).sin()) as f32
            } else {
                f32::NAN
            });
        }
    }
    scene.curtain = Some(Curtain {
        label: "temperature (°C)".into(),
        path,
        depths_m,
        values: curtain,
    });
    scene
}

/// The benchmark scene: an `n × n` terrain and a run of `states` states.
pub fn benchmark(n: usize, states: usize) -> Scene {
    let mut scene = Scene::new(terrain(n));
    scene.runs.push(run(states));
    scene
}

/// A fixture by name: "terrain", "trajectory", "fields", or "bench-N" (N² terrain, 10,000 states).
pub fn by_name(name: &str) -> Option<Scene> {
    match name {
        "terrain" => Some(terrain_only()),
        "trajectory" => Some(terrain_and_track()),
        "fields" => Some(fields()),
        _ => {
            let n: usize = name.strip_prefix("bench-")?.parse().ok()?;
            (2..=crate::scene::MAX_TERRAIN_SIDE)
                .contains(&n)
                .then(|| benchmark(n, 10_000))
        }
    }
}
