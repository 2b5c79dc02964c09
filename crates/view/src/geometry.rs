//! CPU-side geometry of everything but the terrain: line segments (tracks, plan legs,
//! acceptance circles, current glyphs) and the dark edges under the wide ones, point
//! sprites (observations, waypoints, markers, the glider at the playback time), value
//! meshes (field slices, curtains) and screen overlays (legend ramps, scale bar). All in
//! world metres with z unexaggerated; the shaders apply the exaggeration, so changing it
//! rebuilds nothing.
//!
//! The executed track is a ribbon `track_width_px` wide with a dark edge 1.5 px each side
//! and round joins: a 1-pixel line disappears against a seabed of similar colour, the edge
//! keeps a bright ribbon readable on the light shelf and a dark one on the deep slope.
//! Plans are thinner dashed lines at the surface in the run's colour, so plan and track
//! never look alike.

use bytemuck::{Pod, Zeroable};

use crate::colormap::Colormap;
use crate::scene::{LocalFrame, Scene, TrackPoint};
use crate::settings::{FieldMode, TrackColour, ViewSettings};

/// One line segment, drawn as a screen-space quad.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, PartialEq)]
pub struct Segment {
    /// Start: x, y, z (metres) and time (s, or −1 when untimed).
    pub a: [f32; 4],
    /// End: x, y, z and time.
    pub b: [f32; 4],
    /// Colour at the start, RGBA.
    pub colour_a: [f32; 4],
    /// Colour at the end.
    pub colour_b: [f32; 4],
    /// Width in pixels; dash length in pixels (0: solid); 1 for round ends (joins of a
    /// polyline), 0 for square; unused.
    pub params: [f32; 4],
}

/// Dark edge of the track and plan lines, pixels each side.
pub const EDGE_PX: f32 = 1.5;
/// Colour of the edges (the sprites' rims use the same).
pub const EDGE_COLOUR: [f32; 4] = [0.04, 0.05, 0.08, 1.0];
/// Dash length of plan legs, pixels.
pub const PLAN_DASH_PX: f32 = 7.0;
/// The table that colours the track by depth.
pub const TRACK_DEPTH_MAP: Colormap = Colormap::Deep;

/// One point sprite.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, PartialEq)]
pub struct Sprite {
    /// Centre x, y, z and time (−1 when untimed).
    pub centre: [f32; 4],
    /// Fill colour.
    pub colour: [f32; 4],
    /// Diameter in pixels, shape (0 disc, 1 ring, 2 square), then unused.
    pub params: [f32; 4],
}

/// One vertex of a value mesh.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, PartialEq)]
pub struct ValueVertex {
    /// x, y, z and the value.
    pub pos: [f32; 4],
    /// Value range low, high, colour-map row, opacity.
    pub style: [f32; 4],
}

/// A screen rectangle in pixels, solid or a colour-map ramp.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, PartialEq)]
pub struct Rect {
    /// x0, y0, x1, y1 in pixels from the top left.
    pub rect: [f32; 4],
    /// Solid colour (ignored for a ramp).
    pub colour: [f32; 4],
    /// Colour-map row (−1 for solid), then unused.
    pub params: [f32; 4],
}

/// Everything but the terrain, ready to upload.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Geometry {
    /// The dark edges under the wide lines, drawn first without writing depth, so each
    /// line's fill covers its neighbours' edges at the joins.
    pub edges: Vec<Segment>,
    /// Lines: tracks, acceptance circles, current vectors.
    pub segments: Vec<Segment>,
    /// The plans' edges and dashes, drawn after the tracks: a plan over a track of the
    /// same colour still shows, its dark edges on the track's fill.
    pub plan_edges: Vec<Segment>,
    /// The plans' dashes.
    pub plans: Vec<Segment>,
    /// Sprites.
    pub sprites: Vec<Sprite>,
    /// Value mesh vertices.
    pub mesh_vertices: Vec<ValueVertex>,
    /// Value mesh triangles.
    pub mesh_indices: Vec<u32>,
}

/// Distinct run colours (Okabe–Ito, colour-blind safe).
pub const RUN_COLOURS: [[f32; 3]; 6] = [
    [0.90, 0.62, 0.0],
    [0.34, 0.71, 0.91],
    [0.0, 0.62, 0.45],
    [0.94, 0.89, 0.26],
    [0.0, 0.45, 0.70],
    [0.80, 0.47, 0.65],
];

fn rgba(c: [u8; 3], alpha: f32) -> [f32; 4] {
    [c[0] as f32 / 255.0, c[1] as f32 / 255.0, c[2] as f32 / 255.0, alpha]
}

fn unit(v: f64, lo: f64, hi: f64) -> f32 {
    if hi > lo {
        ((v - lo) / (hi - lo)).clamp(0.0, 1.0) as f32
    } else {
        0.5
    }
}

/// The depth range the track colours span: 0 to the deepest track point.
pub fn track_depth_range(scene: &Scene) -> (f64, f64) {
    let deepest = scene
        .runs
        .iter()
        .flat_map(|r| r.track.iter().map(|p| p.depth_m))
        .fold(0.0, f64::max);
    (0.0, deepest.max(1.0))
}

/// The range of every run's observed values: one colour scale for all runs.
pub fn observation_range(scene: &Scene) -> Option<(f64, f64)> {
    let values = scene.runs.iter().flat_map(|r| r.observations.iter().map(|o| o.value));
    values.filter(|v| v.is_finite()).fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((a, b)) => Some((a.min(v), b.max(v))),
    })
}

/// The range of a field's finite values.
pub fn value_range(values: impl Iterator<Item = f32>) -> Option<(f32, f32)> {
    values.filter(|v| v.is_finite()).fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((a, b)) => Some((a.min(v), b.max(v))),
    })
}

impl Geometry {
    /// Builds the geometry of `scene` as `settings` show it.
    pub fn build(scene: &Scene, settings: &ViewSettings, frame: &LocalFrame) -> Self {
        let mut g = Geometry::default();
        let width = settings.line_width_px;
        let track_width = settings.track_width_px;
        let at = |p: &TrackPoint| {
            let [x, y] = frame.to_xy(p.lon_deg, p.lat_deg);
            [x as f32, y as f32, -p.depth_m as f32, p.t_s as f32]
        };
        let (d_lo, d_hi) = track_depth_range(scene);
        let (t_lo, t_hi) = scene.time_span_s().unwrap_or((0.0, 1.0));
        let (o_lo, o_hi) = observation_range(scene).unwrap_or((0.0, 1.0));
        for (k, run) in scene.runs.iter().enumerate() {
            let run_rgb = RUN_COLOURS[k % RUN_COLOURS.len()];
            let colour = |p: &TrackPoint| match settings.track_colour {
                TrackColour::Depth => rgba(TRACK_DEPTH_MAP.at(unit(p.depth_m, d_lo, d_hi)), 1.0),
                TrackColour::Time => rgba(Colormap::Thermal.at(unit(p.t_s, t_lo, t_hi)), 1.0),
                TrackColour::Run => [run_rgb[0], run_rgb[1], run_rgb[2], 1.0],
            };
            for pair in run.track.windows(2) {
                g.wide(
                    Segment {
                        a: at(&pair[0]),
                        b: at(&pair[1]),
                        colour_a: colour(&pair[0]),
                        colour_b: colour(&pair[1]),
                        params: [track_width, 0.0, 1.0, 0.0],
                    },
                    EDGE_PX,
                );
            }
            if settings.show_plan {
                g.plan(run, frame, [run_rgb[0], run_rgb[1], run_rgb[2], 1.0], width);
            }
            if settings.show_observations {
                for o in &run.observations {
                    let c = Colormap::Thermal.at(unit(o.value, o_lo, o_hi));
                    g.sprites.push(Sprite {
                        centre: at(&o.at),
                        colour: rgba(c, 1.0),
                        params: [track_width, 0.0, 0.0, 0.0],
                    });
                }
            }
            let marker = |lonlat: [f64; 2], colour: [f32; 4]| {
                let [x, y] = frame.to_xy(lonlat[0], lonlat[1]);
                Sprite {
                    centre: [x as f32, y as f32, 0.0, -1.0],
                    colour,
                    params: [width * 6.0, 2.0, 0.0, 0.0],
                }
            };
            if let Some(d) = run.deploy {
                g.sprites.push(marker(d, [0.1, 0.85, 0.3, 1.0]));
            }
            if let Some(r) = run.recover {
                g.sprites.push(marker(r, [0.95, 0.2, 0.2, 1.0]));
            }
            if let Some(p) = settings.time_s.and_then(|t| position_at(&run.track, t, frame)) {
                g.sprites.push(Sprite {
                    centre: [p[0], p[1], p[2], -1.0],
                    colour: [1.0, 1.0, 1.0, 1.0],
                    params: [width * 4.0, 1.0, 0.0, 0.0],
                });
            }
        }
        if settings.show_currents {
            g.currents(scene, frame, width);
        }
        if settings.field_mode == FieldMode::Slice {
            g.field_slice(scene, settings, frame);
        }
        if settings.show_curtain {
            g.curtain(scene, settings, frame);
        }
        g
    }

    /// A line with its dark edge, `edge_px` wider each side, under it.
    fn wide(&mut self, line: Segment, edge_px: f32) {
        self.edges.push(edge(line, edge_px));
        self.segments.push(line);
    }

    fn plan(&mut self, run: &crate::scene::MissionRun, frame: &LocalFrame, colour: [f32; 4], width: f32) {
        let xy = |lon: f64, lat: f64| {
            let [x, y] = frame.to_xy(lon, lat);
            [x as f32, y as f32, 0.0, -1.0]
        };
        for pair in run.waypoints.windows(2) {
            let (a, b) = (
                xy(pair[0].lon_deg, pair[0].lat_deg),
                xy(pair[1].lon_deg, pair[1].lat_deg),
            );
            // Dashed and thinner than the track, with a thin edge of its own: the plan is
            // an intention at the surface, the track what happened below it.
            let dash = Segment {
                a,
                b,
                colour_a: colour,
                colour_b: colour,
                params: [width * 0.8, PLAN_DASH_PX, 0.0, 0.0],
            };
            self.plan_edges.push(edge(dash, 1.0));
            self.plans.push(dash);
        }
        for w in &run.waypoints {
            let c = xy(w.lon_deg, w.lat_deg);
            self.sprites.push(Sprite {
                centre: c,
                colour,
                params: [width * 3.0, 1.0, 0.0, 0.0],
            });
            let r = w.radius_m as f32;
            let n = 48;
            for k in 0..n {
                let (a0, a1) = (
                    k as f32 / n as f32 * std::f32::consts::TAU,
                    (k + 1) as f32 / n as f32 * std::f32::consts::TAU,
                );
                let p = |a: f32| [c[0] + r * a.sin(), c[1] + r * a.cos(), 0.0, -1.0];
                self.segments.push(Segment {
                    a: p(a0),
                    b: p(a1),
                    colour_a: colour,
                    colour_b: colour,
                    params: [width * 0.5, 0.0, 0.0, 0.0],
                });
            }
        }
    }

    fn currents(&mut self, scene: &Scene, frame: &LocalFrame, width: f32) {
        let Some(slice) = &scene.currents else { return };
        if slice.vectors.is_empty() {
            return;
        }
        let g = &scene.terrain.grid;
        let area = (g.dlon_deg * (g.nx - 1) as f64 * frame.m_per_deg_lon)
            * (g.dlat_deg * (g.ny - 1) as f64 * frame.m_per_deg_lat);
        let spacing = (area / slice.vectors.len() as f64).sqrt() as f32;
        let top = slice
            .vectors
            .iter()
            .map(|v| v[2].hypot(v[3]))
            .fold(0.0, f64::max)
            .max(1e-6) as f32;
        let z = -slice.depth_m as f32;
        for v in &slice.vectors {
            let [x, y] = frame.to_xy(v[0], v[1]);
            let (x, y) = (x as f32, y as f32);
            let speed = (v[2].hypot(v[3])) as f32;
            let len = 0.85 * spacing * speed / top;
            let (dx, dy) = (v[2] as f32 / speed.max(1e-9) * len, v[3] as f32 / speed.max(1e-9) * len);
            let colour = rgba(Colormap::Speed.at(speed / top), 1.0);
            let tip = [x + dx, y + dy, z, -1.0];
            let seg = |a: [f32; 4], b: [f32; 4]| Segment {
                a,
                b,
                colour_a: colour,
                colour_b: colour,
                params: [width * 0.7, 0.0, 0.0, 0.0],
            };
            self.segments.push(seg([x, y, z, -1.0], tip));
            // Arrow head: two barbs at ±150° from the shaft, a third of its length.
            for side in [-1.0f32, 1.0] {
                let (s, c) = (side * 2.618f32).sin_cos();
                let (bx, by) = ((dx * c - dy * s) * 0.33, (dx * s + dy * c) * 0.33);
                self.segments.push(seg(tip, [tip[0] + bx, tip[1] + by, z, -1.0]));
            }
        }
    }

    fn field_slice(&mut self, scene: &Scene, settings: &ViewSettings, frame: &LocalFrame) {
        let Some(field) = &scene.field else { return };
        let Some((lo, hi)) = value_range(field.values.iter().copied()) else {
            return;
        };
        let g = &field.grid;
        let base = self.mesh_vertices.len() as u32;
        let row = settings.field_colormap.row() as f32;
        for j in 0..g.ny {
            for i in 0..g.nx {
                let [x, y] = frame.to_xy(g.lon0_deg + i as f64 * g.dlon_deg, g.lat0_deg + j as f64 * g.dlat_deg);
                let v = field.values[j * g.nx + i];
                self.mesh_vertices.push(ValueVertex {
                    pos: [x as f32, y as f32, -field.depth_m as f32, v],
                    style: [lo, hi, row, 0.85],
                });
            }
        }
        for j in 0..g.ny - 1 {
            for i in 0..g.nx - 1 {
                let k = |di: usize, dj: usize| (j + dj) * g.nx + i + di;
                let corners = [k(0, 0), k(1, 0), k(1, 1), k(0, 1)];
                if corners.iter().all(|&c| field.values[c].is_finite()) {
                    let [a, b, c, d] = corners.map(|c| base + c as u32);
                    self.mesh_indices.extend_from_slice(&[a, b, c, a, c, d]);
                }
            }
        }
    }

    fn curtain(&mut self, scene: &Scene, settings: &ViewSettings, frame: &LocalFrame) {
        let Some(c) = &scene.curtain else { return };
        let Some((lo, hi)) = value_range(c.values.iter().copied()) else {
            return;
        };
        let (nc, nd) = (c.path.len(), c.depths_m.len());
        if nc < 2 || nd < 2 {
            return;
        }
        let base = self.mesh_vertices.len() as u32;
        let row = settings.field_colormap.row() as f32;
        for (col, p) in c.path.iter().enumerate() {
            let [x, y] = frame.to_xy(p[0], p[1]);
            for (r, d) in c.depths_m.iter().enumerate() {
                let v = c.values[col * nd + r];
                self.mesh_vertices.push(ValueVertex {
                    pos: [x as f32, y as f32, -*d as f32, v],
                    style: [lo, hi, row, 0.9],
                });
            }
        }
        for col in 0..nc - 1 {
            for r in 0..nd - 1 {
                let k = |dc: usize, dr: usize| (col + dc) * nd + r + dr;
                let corners = [k(0, 0), k(1, 0), k(1, 1), k(0, 1)];
                if corners.iter().all(|&q| c.values[q].is_finite()) {
                    let [a, b, cc, d] = corners.map(|q| base + q as u32);
                    self.mesh_indices.extend_from_slice(&[a, b, cc, a, cc, d]);
                }
            }
        }
    }
}

/// The dark edge of `line`: the same segment `edge_px` wider each side.
fn edge(line: Segment, edge_px: f32) -> Segment {
    let mut params = line.params;
    params[0] += 2.0 * edge_px;
    Segment {
        colour_a: EDGE_COLOUR,
        colour_b: EDGE_COLOUR,
        params,
        ..line
    }
}

/// Where a track is at `t_s` (world metres, z unexaggerated), linear between states.
pub fn position_at(track: &[TrackPoint], t_s: f64, frame: &LocalFrame) -> Option<[f32; 3]> {
    let world = |p: &TrackPoint| {
        let [x, y] = frame.to_xy(p.lon_deg, p.lat_deg);
        [x, y, -p.depth_m]
    };
    let i = track.partition_point(|p| p.t_s <= t_s);
    let (a, b) = match (i.checked_sub(1).and_then(|k| track.get(k)), track.get(i)) {
        (Some(a), Some(b)) => (a, b),
        (Some(a), None) => (a, a),
        (None, Some(b)) => (b, b),
        (None, None) => return None,
    };
    let w = if b.t_s > a.t_s {
        ((t_s - a.t_s) / (b.t_s - a.t_s)).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (pa, pb) = (world(a), world(b));
    Some([0, 1, 2].map(|k| (pa[k] + (pb[k] - pa[k]) * w) as f32))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures;

    #[test]
    fn the_track_is_a_wide_edged_ribbon_and_the_plan_a_thinner_dashed_line() {
        let scene = fixtures::terrain_and_track();
        let frame = LocalFrame::for_grid(&scene.terrain.grid);
        let settings = ViewSettings::default();
        let g = Geometry::build(&scene, &settings, &frame);
        let states = scene.runs[0].track.len();
        let track = &g.segments[..states - 1];
        assert!(
            track
                .iter()
                .all(|s| s.params[0] == settings.track_width_px && s.params[2] == 1.0)
        );
        assert!(settings.track_width_px >= 3.0, "wide enough to read at any zoom");
        // Each track segment has its edge, 1.5 px wider each side and dark.
        assert_eq!(g.edges.len(), states - 1);
        assert!(
            g.edges
                .iter()
                .all(|e| e.params[0] == settings.track_width_px + 2.0 * EDGE_PX && e.colour_a == EDGE_COLOUR)
        );
        // By run by default: the run's own colour, as the legend shows it.
        let orange = [RUN_COLOURS[0][0], RUN_COLOURS[0][1], RUN_COLOURS[0][2], 1.0];
        assert!(track.iter().all(|s| s.colour_a == orange));
        let legs = scene.runs[0].waypoints.len() - 1;
        assert_eq!((g.plans.len(), g.plan_edges.len()), (legs, legs));
        assert!(
            g.plans
                .iter()
                .all(|p| p.params[1] == PLAN_DASH_PX && p.params[0] < settings.track_width_px)
        );
        assert!(
            g.sprites.iter().all(|s| s.params[1] != 0.0),
            "no observation dots by default"
        );
        let with_dots = Geometry::build(
            &scene,
            &ViewSettings {
                show_observations: true,
                ..settings
            },
            &frame,
        );
        let dots = with_dots.sprites.iter().filter(|s| s.params[1] == 0.0).count();
        assert_eq!(dots, scene.runs[0].observations.len());
    }

    #[test]
    fn one_observation_scale_for_every_run() {
        let mut scene = fixtures::terrain_and_track();
        let mut second = scene.runs[0].clone();
        for o in &mut second.observations {
            o.value += 100.0;
        }
        scene.runs.push(second);
        let (lo, hi) = observation_range(&scene).unwrap();
        let first = scene.runs[0].observations.iter().map(|o| o.value);
        assert_eq!(lo, first.fold(f64::INFINITY, f64::min));
        assert!(hi > 100.0, "the second run's values are on the same scale");
    }
}
