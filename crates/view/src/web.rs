//! wasm-bindgen API of the Mission View, used by the page's `view-worker.js`: a
//! [`WebView`] renders to an OffscreenCanvas with WebGPU or WebGL2. It is a wasm module of
//! its own (`pkg-view/`) so the page's start-up never loads wgpu; the worker loads it when
//! the view is first shown. Scenes arrive as JSON plus typed arrays for the big grids.
//! Errors become `JsError` here, once.

use serde::Deserialize;
use wasm_bindgen::prelude::*;

use crate::render::Target;
use crate::scene::{
    CurrentSlice, Curtain, FieldRole, FieldSlice, GridGeometry, MissionRun, ObservationPoint, Scene, Terrain,
    TrackPoint, Waypoint,
};
use crate::{Colormap, FieldMode, MissionView, Preset, TrackColour, ViewError, ViewSettings, fixtures};

fn js(e: impl std::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

#[derive(Deserialize)]
struct GridWire {
    lon0_deg: f64,
    lat0_deg: f64,
    dlon_deg: f64,
    dlat_deg: f64,
    nx: usize,
    ny: usize,
}

impl From<GridWire> for GridGeometry {
    fn from(g: GridWire) -> Self {
        GridGeometry {
            lon0_deg: g.lon0_deg,
            lat0_deg: g.lat0_deg,
            dlon_deg: g.dlon_deg,
            dlat_deg: g.dlat_deg,
            nx: g.nx,
            ny: g.ny,
        }
    }
}

#[derive(Deserialize)]
struct CurtainWire {
    label: String,
    path: Vec<[f64; 2]>,
    depths_m: Vec<f64>,
}

#[derive(Deserialize)]
struct RunWire {
    label: String,
    #[serde(default)]
    waypoints: Vec<[f64; 3]>,
    /// [t_s, lon, lat, depth_m] per state.
    #[serde(default)]
    track: Vec<[f64; 4]>,
    /// [t_s, lon, lat, depth_m, value] per observation.
    #[serde(default)]
    observations: Vec<[f64; 5]>,
    deploy: Option<[f64; 2]>,
    recover: Option<[f64; 2]>,
}

#[derive(Deserialize)]
#[serde(default)]
struct SettingsWire {
    exaggeration: f32,
    terrain_colormap: String,
    hillshade: bool,
    contour_interval_m: f32,
    field_mode: String,
    field_colormap: String,
    show_currents: bool,
    show_plan: bool,
    show_observations: bool,
    show_curtain: bool,
    track_colour: String,
    time_s: Option<f64>,
    line_width_px: f32,
    track_width_px: f32,
    frame_legend: bool,
}

impl Default for SettingsWire {
    fn default() -> Self {
        let d = ViewSettings::default();
        SettingsWire {
            exaggeration: d.exaggeration,
            terrain_colormap: d.terrain_colormap.name().into(),
            hillshade: d.hillshade,
            contour_interval_m: d.contour_interval_m,
            field_mode: "off".into(),
            field_colormap: d.field_colormap.name().into(),
            show_currents: d.show_currents,
            show_plan: d.show_plan,
            show_observations: d.show_observations,
            show_curtain: d.show_curtain,
            track_colour: "run".into(),
            time_s: None,
            line_width_px: d.line_width_px,
            track_width_px: d.track_width_px,
            frame_legend: d.frame_legend,
        }
    }
}

/// The Mission View on an OffscreenCanvas.
#[wasm_bindgen]
pub struct WebView {
    view: MissionView,
    done: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
}

#[wasm_bindgen]
impl WebView {
    /// Opens a view on `canvas` with `backend` "webgpu" or "webgl2".
    pub async fn create(canvas: web_sys::OffscreenCanvas, backend: String) -> Result<WebView, JsError> {
        let (w, h) = (canvas.width().max(1), canvas.height().max(1));
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
        desc.backends = match backend.as_str() {
            "webgpu" => wgpu::Backends::BROWSER_WEBGPU,
            "webgl2" => wgpu::Backends::GL,
            other => return Err(js(format!("unknown backend {other:?}: use webgpu or webgl2"))),
        };
        let instance = wgpu::Instance::new(desc);
        let surface = instance
            .create_surface(wgpu::SurfaceTarget::OffscreenCanvas(canvas))
            .map_err(js)?;
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions {
                compatible_surface: Some(&surface),
                ..Default::default()
            })
            .await
            .map_err(|e| js(ViewError::NoAdapter(format!("{backend}: {e}"))))?;
        let (device, queue) = MissionView::device(&adapter).await.map_err(js)?;
        let mut config = surface
            .get_default_config(&adapter, w, h)
            .ok_or_else(|| js("the canvas cannot be drawn by this adapter"))?;
        // The colour tables hold display values already: draw to a non-sRGB format.
        let caps = surface.get_capabilities(&adapter);
        if let Some(f) = caps.formats.iter().find(|f| !f.is_srgb()) {
            config.format = *f;
        }
        surface.configure(&device, &config);
        let view =
            MissionView::with_target(device, queue, &adapter, Target::Surface(surface, config), w, h).map_err(js)?;
        Ok(WebView { view, done: None })
    }

    /// The adapter's name and backend.
    pub fn adapter(&self) -> String {
        self.view.adapter().to_owned()
    }

    /// Resizes the drawing buffer.
    pub fn resize(&mut self, width: u32, height: u32) {
        self.view.resize(width, height);
    }

    /// Starts a new scene from a mission grid: `grid` is JSON
    /// `{lon0_deg, lat0_deg, dlon_deg, dlat_deg, nx, ny}`, `depth_m` row-major.
    pub fn set_terrain(&mut self, grid: &str, depth_m: Vec<f32>) -> Result<(), JsError> {
        let grid: GridWire = serde_json::from_str(grid).map_err(|e| js(format!("terrain grid: {e}")))?;
        let terrain = Terrain {
            grid: grid.into(),
            depth_m,
        };
        self.view.set_scene(Scene::new(terrain)).map_err(js)
    }

    /// A field slice: `meta` is `{role, label, grid, depth_m, t_s}`; None clears it.
    pub fn set_field(&mut self, meta: Option<String>, values: Vec<f32>) -> Result<(), JsError> {
        let mut scene = self.scene()?;
        scene.field = match meta {
            None => None,
            Some(meta) => {
                let v: serde_json::Value = serde_json::from_str(&meta).map_err(|e| js(format!("field: {e}")))?;
                let grid: GridWire =
                    serde_json::from_value(v["grid"].clone()).map_err(|e| js(format!("field grid: {e}")))?;
                let role = match v["role"].as_str().unwrap_or("sampling_value") {
                    "prior" => FieldRole::Prior,
                    "uncertainty" => FieldRole::Uncertainty,
                    "reference" => FieldRole::Reference,
                    _ => FieldRole::SamplingValue,
                };
                Some(FieldSlice {
                    role,
                    label: v["label"].as_str().unwrap_or("field").to_owned(),
                    grid: grid.into(),
                    depth_m: v["depth_m"].as_f64().unwrap_or(0.0),
                    t_s: v["t_s"].as_f64().unwrap_or(0.0),
                    values,
                })
            }
        };
        self.view.set_scene(scene).map_err(js)
    }

    /// Current vectors: JSON `{depth_m, t_s, vectors: [[lon, lat, u, v], …]}`; "null" clears.
    pub fn set_currents(&mut self, json: &str) -> Result<(), JsError> {
        let mut scene = self.scene()?;
        let v: serde_json::Value = serde_json::from_str(json).map_err(|e| js(format!("currents: {e}")))?;
        scene.currents = if v.is_null() {
            None
        } else {
            let vectors: Vec<[f64; 4]> =
                serde_json::from_value(v["vectors"].clone()).map_err(|e| js(format!("current vectors: {e}")))?;
            Some(CurrentSlice {
                depth_m: v["depth_m"].as_f64().unwrap_or(0.0),
                t_s: v["t_s"].as_f64().unwrap_or(0.0),
                vectors,
            })
        };
        self.view.set_scene(scene).map_err(js)
    }

    /// A curtain along a track: `meta` is `{label, path: [[lon, lat], …], depths_m: […]}`,
    /// `values` one column of `depths_m.len()` per path point (NaN where none); None clears it.
    pub fn set_curtain(&mut self, meta: Option<String>, values: Vec<f32>) -> Result<(), JsError> {
        let mut scene = self.scene()?;
        scene.curtain = match meta {
            None => None,
            Some(meta) => {
                let w: CurtainWire = serde_json::from_str(&meta).map_err(|e| js(format!("curtain: {e}")))?;
                Some(Curtain {
                    label: w.label,
                    path: w.path,
                    depths_m: w.depths_m,
                    values,
                })
            }
        };
        self.view.set_scene(scene).map_err(js)
    }

    /// The runs to draw: JSON array of `{label, waypoints: [[lon, lat, radius_m]],
    /// track: [[t_s, lon, lat, depth_m]], observations: [[t_s, lon, lat, depth_m, value]],
    /// deploy: [lon, lat], recover: [lon, lat]}`; `observed` names the observations'
    /// values with their unit for the legend ("observed value" without it).
    pub fn set_runs(&mut self, json: &str, observed: Option<String>) -> Result<(), JsError> {
        let mut scene = self.scene()?;
        scene.observed_label = observed.unwrap_or_else(|| "observed value".into());
        let runs: Vec<RunWire> = serde_json::from_str(json).map_err(|e| js(format!("runs: {e}")))?;
        let point = |p: [f64; 4]| TrackPoint {
            t_s: p[0],
            lon_deg: p[1],
            lat_deg: p[2],
            depth_m: p[3],
        };
        scene.runs = runs
            .into_iter()
            .map(|r| MissionRun {
                label: r.label,
                waypoints: r
                    .waypoints
                    .iter()
                    .map(|w| Waypoint {
                        lon_deg: w[0],
                        lat_deg: w[1],
                        radius_m: w[2],
                    })
                    .collect(),
                track: r.track.into_iter().map(point).collect(),
                observations: r
                    .observations
                    .iter()
                    .map(|o| ObservationPoint {
                        at: point([o[0], o[1], o[2], o[3]]),
                        value: o[4],
                    })
                    .collect(),
                deploy: r.deploy,
                recover: r.recover,
            })
            .collect();
        self.view.set_scene(scene).map_err(js)
    }

    /// Loads a fixed scene (see `glider_view::fixtures::by_name`): the browser test draws
    /// the same scenes as the native golden images.
    pub fn load_fixture(&mut self, name: &str) -> Result<(), JsError> {
        let scene = fixtures::by_name(name).ok_or_else(|| js(format!("unknown fixture {name:?}")))?;
        self.view.set_scene(scene).map_err(js)
    }

    /// Display settings as JSON (any subset of the fields of `ViewSettings`).
    pub fn set_settings(&mut self, json: &str) -> Result<(), JsError> {
        let w: SettingsWire = serde_json::from_str(json).map_err(|e| js(format!("view settings: {e}")))?;
        let field_mode = match w.field_mode.as_str() {
            "off" => FieldMode::Off,
            "drape" => FieldMode::Drape,
            "slice" => FieldMode::Slice,
            other => return Err(js(format!("unknown field mode {other:?}: use off, drape or slice"))),
        };
        let track_colour = match w.track_colour.as_str() {
            "depth" => TrackColour::Depth,
            "time" => TrackColour::Time,
            "run" => TrackColour::Run,
            other => return Err(js(format!("unknown track colour {other:?}: use depth, time or run"))),
        };
        self.view.set_settings(ViewSettings {
            exaggeration: w.exaggeration,
            terrain_colormap: Colormap::from_name(&w.terrain_colormap).map_err(js)?,
            hillshade: w.hillshade,
            contour_interval_m: w.contour_interval_m,
            field_mode,
            field_colormap: Colormap::from_name(&w.field_colormap).map_err(js)?,
            show_currents: w.show_currents,
            show_plan: w.show_plan,
            show_observations: w.show_observations,
            show_curtain: w.show_curtain,
            track_colour,
            time_s: w.time_s,
            line_width_px: w.line_width_px,
            track_width_px: w.track_width_px,
            frame_legend: w.frame_legend,
        });
        Ok(())
    }

    /// Orbits by the given angles (radians).
    pub fn orbit(&mut self, d_heading_rad: f32, d_elevation_rad: f32) {
        self.view.camera.orbit(d_heading_rad, d_elevation_rad);
    }

    /// Pans by fractions of the view.
    pub fn pan(&mut self, right_frac: f32, up_frac: f32) {
        self.view.camera.pan(right_frac, up_frac);
    }

    /// Zooms by `factor` (> 1 closer).
    pub fn zoom(&mut self, factor: f32) {
        self.view.camera.zoom(factor);
    }

    /// A preset view by name: "mission" (the default; also "reset"), "top", "oblique",
    /// "side" or "along".
    pub fn preset(&mut self, name: &str) -> Result<(), JsError> {
        let preset = Preset::from_name(name).ok_or_else(|| {
            let names: Vec<&str> = Preset::ALL.iter().map(|p| p.name()).collect();
            js(format!("unknown view {name:?}: use {} or reset", names.join(", ")))
        })?;
        self.view.preset(preset);
        Ok(())
    }

    /// The camera as JSON: `{preset, heading_deg (0 to 360, clockwise from north),
    /// elevation_deg, distance_m, target}`, where
    /// `preset` is the preset the camera is at, or null once it has been moved.
    pub fn camera(&self) -> String {
        let c = &self.view.camera;
        serde_json::json!({
            "preset": self.view.active_preset().map(Preset::name),
            "heading_deg": c.heading_rad.rem_euclid(std::f32::consts::TAU).to_degrees(),
            "elevation_deg": c.elevation_rad.to_degrees(),
            "distance_m": c.distance_m,
            "target": c.target.to_array(),
        })
        .to_string()
    }

    /// Draws a frame; returns `{draw_calls, triangles, tiles}` as JSON.
    pub fn render(&mut self) -> Result<String, JsError> {
        let s = self.view.render().map_err(js)?;
        Ok(serde_json::json!({ "draw_calls": s.draw_calls, "triangles": s.triangles, "tiles": s.tiles }).to_string())
    }

    /// Starts waiting for the GPU to finish the frames submitted so far (benchmarks).
    pub fn request_done(&mut self) {
        self.done = Some(self.view.work_done_flag());
    }

    /// Whether the GPU has finished the frames submitted before [`WebView::request_done`];
    /// call it from a loop that yields to the browser between calls.
    pub fn work_done(&self) -> bool {
        self.view.poll();
        self.done
            .as_ref()
            .is_none_or(|d| d.load(std::sync::atomic::Ordering::Acquire))
    }

    /// What is under pixel (px, py), as JSON, or "null".
    pub fn pick(&self, px: f32, py: f32) -> String {
        match self.view.pick(px, py) {
            None => "null".into(),
            Some(p) => serde_json::json!({
                "kind": p.kind, "lon_deg": p.lon_deg, "lat_deg": p.lat_deg, "depth_m": p.depth_m,
                "t_s": p.t_s, "value": p.value, "run": p.run,
            })
            .to_string(),
        }
    }

    /// The legend of the current frame as JSON: `{bars: [{layer, title, colormap, lo, hi, ticks:
    /// [{value, label, at}], stops: ["#rrggbb", …]}], runs: [{label, colour}], track_colour,
    /// land, scale_m, scale_px, frame: [width, height], preset, time_span_s}`, with `at` the
    /// tick's place along its bar (0 left to 1 right); "null" before a scene.
    pub fn legend(&self) -> String {
        let hex = |c: [u8; 3]| format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2]);
        match self.view.legend() {
            None => "null".into(),
            Some(l) => {
                let bars: Vec<serde_json::Value> = l
                    .bars
                    .iter()
                    .map(|b| {
                        let ticks: Vec<serde_json::Value> = b
                            .ticks
                            .iter()
                            .zip(&b.labels)
                            .map(|(v, label)| serde_json::json!({ "value": v, "label": label, "at": b.fraction(*v) }))
                            .collect();
                        let stops: Vec<String> = b.stops(16).into_iter().map(hex).collect();
                        serde_json::json!({
                            "layer": b.layer, "title": b.title, "colormap": b.colormap.name(), "lo": b.lo, "hi": b.hi,
                            "ticks": ticks, "stops": stops,
                        })
                    })
                    .collect();
                let runs: Vec<serde_json::Value> = l
                    .runs
                    .iter()
                    .map(|r| serde_json::json!({ "label": r.label, "colour": hex(r.colour) }))
                    .collect();
                let track = match l.track_colour {
                    TrackColour::Depth => "depth",
                    TrackColour::Time => "time",
                    TrackColour::Run => "run",
                };
                let (w, h) = self.view.size();
                serde_json::json!({
                    "bars": bars, "runs": runs, "track_colour": track, "land": l.land,
                    "scale_m": l.scale.metres, "scale_px": l.scale.pixels, "frame": [w, h],
                    "preset": self.view.active_preset().map(Preset::name),
                    "time_span_s": self.view.scene().and_then(|s| s.time_span_s()),
                })
                .to_string()
            }
        }
    }
}

impl WebView {
    /// A copy of the scene drawn, to change one layer of.
    fn scene(&self) -> Result<Scene, JsError> {
        self.view.scene().cloned().ok_or_else(|| js(ViewError::NoScene))
    }
}
