//! The renderer's view and its public API: [`MissionView`] (device, target, pipelines and
//! the scene's GPU state), opening it offscreen or on a surface, settings, resizing,
//! setting a scene and camera presets. Native code renders offscreen and reads the pixels
//! back; the page renders to an OffscreenCanvas surface (`crate::web`, wasm32 only).
//!
//! A camera left at a preset follows the scene: new runs, a new terrain, another
//! exaggeration or frame size frame that preset again, so the default view always shows
//! the mission just flown. Once the camera is moved it stays where it was put (only a new
//! terrain reframes it, with the last preset chosen).
//!
//! The GPU resources and their uploads are in [`resources`]; one frame (uniform, overlay,
//! passes, readback, legend and picking) is in [`frame`].

use glam::Vec3;

use crate::camera::{Camera, Framing, Preset};
use crate::geometry::{Geometry, Rect, value_range};
use crate::lod::{Placement, Pyramid, TILE_TRIANGLES, TRIANGLE_BUDGET};
#[cfg(not(target_arch = "wasm32"))]
use crate::pipelines::COLOUR_FORMAT;
use crate::pipelines::Pipelines;
use crate::scene::{LocalFrame, Scene};
use crate::settings::ViewSettings;
use crate::{Colormap, ViewError};

mod frame;
mod resources;

use frame::FrameUniform;
pub use frame::{FrameStats, Image};
use resources::{GeometryBuffers, texture_r, upload_geometry, upload_tile_mesh};

pub(crate) enum Target {
    #[cfg(not(target_arch = "wasm32"))]
    Offscreen(wgpu::Texture),
    #[cfg(target_arch = "wasm32")]
    Surface(wgpu::Surface<'static>, wgpu::SurfaceConfiguration),
}

/// What a terrain needs on the GPU: kept while only the runs or the field change.
struct TerrainGpu {
    frame: LocalFrame,
    pyramid: Pyramid,
    placement: Placement,
    heights: wgpu::TextureView,
    max_depth_m: f32,
    max_land_m: f32,
}

struct SceneGpu {
    scene: Scene,
    terrain: TerrainGpu,
    field_range: Option<(f32, f32)>,
    bind_group: wgpu::BindGroup,
    geometry: Geometry,
    buffers: GeometryBuffers,
}

/// The Mission View: owns the device, the target and the scene's GPU resources.
pub struct MissionView {
    device: wgpu::Device,
    queue: wgpu::Queue,
    adapter: String,
    target: Target,
    width: u32,
    height: u32,
    depth: wgpu::TextureView,
    pipes: Pipelines,
    uniform: wgpu::Buffer,
    cmaps: wgpu::TextureView,
    tile_mesh: (wgpu::Buffer, wgpu::Buffer, u32),
    tiles: wgpu::Buffer,
    rects: wgpu::Buffer,
    max_texture: u32,
    state: Option<SceneGpu>,
    settings: ViewSettings,
    /// The camera; move it freely, then call [`MissionView::render`].
    pub camera: Camera,
    /// The last preset chosen and the camera it gave: the camera is "at" the preset while
    /// it still equals that camera.
    preset: Option<(Preset, Camera)>,
    last: FrameStats,
}

const MAX_TILES: u64 = (TRIANGLE_BUDGET / TILE_TRIANGLES) as u64 + 4;
const MAX_RECTS: u64 = 64;

impl MissionView {
    /// A view that renders offscreen (native tests, figures, benchmarks): Vulkan first
    /// (lavapipe on a machine without a GPU), then GL.
    #[cfg(not(target_arch = "wasm32"))]
    pub async fn offscreen(width: u32, height: u32) -> Result<Self, ViewError> {
        // GL is only asked when there is no Vulkan adapter: probing EGL prints noise.
        let mut adapter = Err(ViewError::NoAdapter("no Vulkan or GL adapter".into()));
        for backends in [wgpu::Backends::VULKAN, wgpu::Backends::GL] {
            let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
            desc.backends = backends;
            let instance = wgpu::Instance::new(desc);
            adapter = instance
                .request_adapter(&wgpu::RequestAdapterOptions {
                    compatible_surface: None,
                    ..Default::default()
                })
                .await
                .map_err(|e| ViewError::NoAdapter(e.to_string()));
            if adapter.is_ok() {
                break;
            }
        }
        let adapter = adapter?;
        let (device, queue) = Self::device(&adapter).await?;
        let texture = Self::colour_texture(&device, width, height);
        Self::with_target(device, queue, &adapter, Target::Offscreen(texture), width, height)
    }

    pub(crate) async fn device(adapter: &wgpu::Adapter) -> Result<(wgpu::Device, wgpu::Queue), ViewError> {
        // The adapter's own limits: WebGL2's defaults cap textures at 2048, too small for
        // a 4096² terrain.
        let limits = adapter.limits();
        adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("mission-view"),
                required_limits: limits,
                ..Default::default()
            })
            .await
            .map_err(|e| ViewError::Device(e.to_string()))
    }

    pub(crate) fn with_target(
        device: wgpu::Device,
        queue: wgpu::Queue,
        adapter: &wgpu::Adapter,
        target: Target,
        width: u32,
        height: u32,
    ) -> Result<Self, ViewError> {
        let format = match &target {
            #[cfg(not(target_arch = "wasm32"))]
            Target::Offscreen(_) => COLOUR_FORMAT,
            #[cfg(target_arch = "wasm32")]
            Target::Surface(_, config) => config.format,
        };
        let pipes = Pipelines::new(&device, format);
        let uniform = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("frame-uniform"),
            size: size_of::<FrameUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let cmaps = texture_r(
            &device,
            &queue,
            "colour-maps",
            wgpu::TextureFormat::Rgba8Unorm,
            256,
            Colormap::ALL.len() as u32,
            &crate::colormap::texture_bytes(),
            4,
        );
        let tile_mesh = upload_tile_mesh(&device);
        let dynamic = |label, size| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        };
        let tiles = dynamic("tiles", MAX_TILES * 16);
        let rects = dynamic("rects", MAX_RECTS * size_of::<Rect>() as u64);
        let info = adapter.get_info();
        let max_texture = device.limits().max_texture_dimension_2d;
        Ok(MissionView {
            depth: Self::depth_texture(&device, width, height),
            device,
            queue,
            adapter: format!("{} ({:?})", info.name, info.backend),
            target,
            width,
            height,
            pipes,
            uniform,
            cmaps: cmaps.create_view(&Default::default()),
            tile_mesh,
            tiles,
            rects,
            max_texture,
            state: None,
            settings: ViewSettings::default(),
            camera: Camera::framing(Vec3::ZERO, [1.0, 1.0]),
            preset: None,
            last: FrameStats::default(),
        })
    }

    /// The adapter's name and backend, e.g. "llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan)".
    pub fn adapter(&self) -> &str {
        &self.adapter
    }

    /// The frame size in pixels.
    pub fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// Counts of the last frame.
    pub fn last_frame(&self) -> FrameStats {
        self.last
    }

    /// The scene drawn, if one is set.
    pub fn scene(&self) -> Option<&Scene> {
        self.state.as_ref().map(|s| &s.scene)
    }

    /// The display settings.
    pub fn settings(&self) -> ViewSettings {
        self.settings
    }

    /// Changes the display settings (brought into range first).
    pub fn set_settings(&mut self, settings: ViewSettings) {
        let settings = settings.sanitised();
        let rebuild = settings != self.settings;
        let reframe = settings.exaggeration != self.settings.exaggeration;
        self.settings = settings;
        if rebuild && let Some(st) = &mut self.state {
            st.geometry = Geometry::build(&st.scene, &self.settings, &st.terrain.frame);
            st.buffers = upload_geometry(&self.device, &st.geometry);
        }
        if reframe {
            self.follow_preset();
        }
    }

    /// Resizes the frame.
    pub fn resize(&mut self, width: u32, height: u32) {
        let (width, height) = (width.clamp(1, self.max_texture), height.clamp(1, self.max_texture));
        self.width = width;
        self.height = height;
        self.depth = Self::depth_texture(&self.device, width, height);
        match &mut self.target {
            #[cfg(not(target_arch = "wasm32"))]
            Target::Offscreen(t) => *t = Self::colour_texture(&self.device, width, height),
            #[cfg(target_arch = "wasm32")]
            Target::Surface(surface, config) => {
                config.width = width;
                config.height = height;
                surface.configure(&self.device, config);
            }
        }
        self.follow_preset();
    }

    /// Checks and uploads a scene. A new terrain gets its LOD pyramid built and the camera
    /// framed on it; a scene with the same terrain keeps the pyramid and a camera the user
    /// moved, while a camera still at a preset frames the new scene. On an error the
    /// previous scene stays.
    pub fn set_scene(&mut self, scene: Scene) -> Result<(), ViewError> {
        scene.check()?;
        // The same terrain (new runs, a new field) keeps its pyramid, texture and camera.
        let reframe = self.state.as_ref().is_none_or(|st| st.scene.terrain != scene.terrain);
        let built = if reframe {
            Some(self.terrain_gpu(&scene.terrain)?)
        } else {
            None
        };
        let field_range = scene.field.as_ref().and_then(|f| value_range(f.values.iter().copied()));
        let field = self.field_texture(scene.field.as_ref())?;
        // Nothing can fail from here: only now is the previous scene replaced.
        let terrain = match (built, self.state.take()) {
            (Some(t), _) => t,
            (None, Some(st)) => st.terrain,
            (None, None) => self.terrain_gpu(&scene.terrain)?,
        };
        let bind_group = self.pipes.bind_group(
            &self.device,
            &self.uniform,
            &terrain.heights,
            &self.cmaps,
            &field.create_view(&Default::default()),
        );
        let geometry = Geometry::build(&scene, &self.settings, &terrain.frame);
        let buffers = upload_geometry(&self.device, &geometry);
        let follow = reframe || self.active_preset().is_some();
        self.state = Some(SceneGpu {
            scene,
            terrain,
            field_range,
            bind_group,
            geometry,
            buffers,
        });
        if follow {
            self.preset(self.preset.map_or(Preset::Mission, |(p, _)| p));
        }
        Ok(())
    }

    /// Moves the camera to a preset view of the scene ("reset" is [`Preset::Mission`],
    /// where a new view starts).
    pub fn preset(&mut self, preset: Preset) {
        let framing = self.state.as_ref().map(|st| framing(st, self.settings.exaggeration));
        let aspect = self.width as f32 / self.height as f32;
        self.camera = Camera::for_preset(preset, &framing.unwrap_or_default(), aspect);
        self.preset = Some((preset, self.camera));
    }

    /// The preset the camera is at, None once it has been moved.
    pub fn active_preset(&self) -> Option<Preset> {
        self.preset.filter(|(_, c)| *c == self.camera).map(|(p, _)| p)
    }

    /// The side view's section cut, while the camera is at [`Preset::Side`].
    pub(crate) fn section_cut(&self) -> Option<[f32; 3]> {
        let st = self.state.as_ref()?;
        (self.active_preset() == Some(Preset::Side))
            .then(|| Camera::section_cut(&framing(st, self.settings.exaggeration)))
            .flatten()
    }

    /// Frames the preset again if the camera is still at it (the scene or frame changed).
    fn follow_preset(&mut self) {
        if let Some(p) = self.active_preset() {
            self.preset(p);
        }
    }
}

/// Most track states a framing looks at: enough to find a track's extent and the seabed
/// under it, few enough to reframe on every scene change.
const FRAMING_SAMPLES: usize = 256;

/// What the presets of `st` frame, at exaggeration `ex`.
fn framing(st: &SceneGpu, ex: f32) -> Framing {
    let (t, p) = (&st.terrain, &st.terrain.placement);
    let (x0, y0) = (p.x0_m, p.y0_m);
    let (x1, y1) = (
        x0 + p.dx_m * (t.pyramid.nx - 1) as f32,
        y0 + p.dy_m * (t.pyramid.ny - 1) as f32,
    );
    let corners = |[xa, ya, xb, yb]: [f32; 4], z0: f32, z1: f32| {
        let mut v = Vec::with_capacity(8);
        for (x, y) in [(xa, ya), (xb, ya), (xa, yb), (xb, yb)] {
            v.extend([Vec3::new(x, y, z0), Vec3::new(x, y, z1)]);
        }
        v
    };
    let placement = Placement { exaggeration: ex, ..*p };
    let seabed = |x: f32, y: f32| crate::pick::height_at(&t.pyramid, &placement, x, y).map(|h| h * ex);
    let world = |lon: f64, lat: f64, depth_m: f64| {
        let [x, y] = t.frame.to_xy(lon, lat);
        Vec3::new(x as f32, y as f32, -depth_m as f32 * ex)
    };
    // Plans (with their acceptance circles), tracks, deployments and recoveries.
    let mut mission: Vec<Vec3> = Vec::new();
    for run in &st.scene.runs {
        for w in &run.waypoints {
            let c = world(w.lon_deg, w.lat_deg, 0.0);
            let r = w.radius_m as f32;
            mission.extend([c - Vec3::new(r, r, 0.0), c + Vec3::new(r, r, 0.0)]);
        }
        let stride = run.track.len().div_ceil(FRAMING_SAMPLES).max(1);
        mission.extend(
            run.track
                .iter()
                .step_by(stride)
                .map(|q| world(q.lon_deg, q.lat_deg, q.depth_m)),
        );
        mission.extend(run.deploy.iter().chain(&run.recover).map(|d| world(d[0], d[1], 0.0)));
    }
    let mission = if mission.is_empty() {
        Vec::new()
    } else {
        // The mission's box, widened by a quarter (at least 3 km) each side so the seabed
        // around it shows, kept on the terrain, from the surface to the seabed under the
        // mission (not the deepest seabed in the box: at a high exaggeration a slope beside
        // the track would make the box a deep well and push the track to the frame's edge).
        let (lo, hi) = mission
            .iter()
            .fold((mission[0], mission[0]), |(lo, hi), q| (lo.min(*q), hi.max(*q)));
        let grow = ((hi - lo).truncate().max_element() * 0.25).max(3_000.0);
        let [xa, ya] = [(lo.x - grow).max(x0), (lo.y - grow).max(y0)];
        let [xb, yb] = [(hi.x + grow).min(x1), (hi.y + grow).min(y1)];
        let floor = mission.iter().filter_map(|q| seabed(q.x, q.y)).fold(lo.z, f32::min);
        corners([xa, ya, xb, yb], hi.z.max(0.0), floor)
    };
    let first = st.scene.runs.iter().find(|r| r.track.len() >= 2);
    let section = first.map_or_else(Vec::new, |run| {
        let stride = run.track.len().div_ceil(FRAMING_SAMPLES).max(1);
        let mut v = Vec::new();
        for q in run.track.iter().step_by(stride) {
            let at = world(q.lon_deg, q.lat_deg, q.depth_m);
            v.extend([at, Vec3::new(at.x, at.y, 0.0)]);
            v.extend(seabed(at.x, at.y).map(|z| Vec3::new(at.x, at.y, z)));
        }
        v
    });
    let track_end = |run: &crate::scene::MissionRun, k: usize| {
        let q = &run.track[k];
        world(q.lon_deg, q.lat_deg, q.depth_m)
    };
    // The section runs deployment → recovery; before a run, first → last waypoint.
    let planned = st.scene.runs.iter().find(|r| r.waypoints.len() >= 2).map(|r| {
        let (a, b) = (&r.waypoints[0], &r.waypoints[r.waypoints.len() - 1]);
        [world(a.lon_deg, a.lat_deg, 0.0), world(b.lon_deg, b.lat_deg, 0.0)]
    });
    Framing {
        terrain: corners([x0, y0, x1, y1], t.max_land_m * ex, -t.max_depth_m * ex),
        mission,
        section,
        ends: first
            .map(|r| [track_end(r, 0), track_end(r, r.track.len() - 1)])
            .or(planned),
        first_quarter: first.map(|r| [track_end(r, 0), track_end(r, r.track.len() / 4)]),
    }
}
