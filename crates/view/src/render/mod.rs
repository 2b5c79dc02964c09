//! The renderer's view and its public API: [`MissionView`] (device, target, pipelines and
//! the scene's GPU state), opening it offscreen or on a surface, settings, resizing,
//! setting a scene and camera presets. Native code renders offscreen and reads the pixels
//! back; the page renders to an OffscreenCanvas surface (`crate::web`, wasm32 only).
//!
//! The GPU resources and their uploads are in [`resources`]; one frame (uniform, overlay,
//! passes, readback, legend and picking) is in [`frame`].

use glam::Vec3;

use crate::camera::{Camera, Preset};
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
use resources::{texture_r, upload_geometry, upload_tile_mesh};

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
    segments: Option<wgpu::Buffer>,
    sprites: Option<wgpu::Buffer>,
    mesh: Option<(wgpu::Buffer, wgpu::Buffer)>,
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
    framing: Camera,
    last: FrameStats,
}

const MAX_TILES: u64 = (TRIANGLE_BUDGET / TILE_TRIANGLES) as u64 + 4;
const MAX_RECTS: u64 = 16;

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
        let framing = Camera::framing(Vec3::ZERO, [1.0, 1.0]);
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
            camera: framing,
            framing,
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
        self.settings = settings;
        if rebuild && let Some(st) = &mut self.state {
            st.geometry = Geometry::build(&st.scene, &self.settings, &st.terrain.frame);
            (st.segments, st.sprites, st.mesh) = upload_geometry(&self.device, &st.geometry);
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
    }

    /// Checks and uploads a scene. A new terrain gets its LOD pyramid built and the camera
    /// framed on it; a scene with the same terrain keeps both. On an error the previous
    /// scene stays.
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
        let (segments, sprites, mesh) = upload_geometry(&self.device, &geometry);
        if reframe {
            let (g, p) = (&scene.terrain.grid, &terrain.placement);
            let half = [p.dx_m * (g.nx - 1) as f32 / 2.0, p.dy_m * (g.ny - 1) as f32 / 2.0];
            self.framing = Camera::framing(
                Vec3::new(0.0, 0.0, -0.5 * terrain.max_depth_m * self.settings.exaggeration),
                half,
            );
            self.camera = self.framing;
        }
        self.state = Some(SceneGpu {
            scene,
            terrain,
            field_range,
            bind_group,
            geometry,
            segments,
            sprites,
            mesh,
        });
        Ok(())
    }

    /// Moves the camera to a preset view of the scene (reset is [`Preset::Oblique`]).
    pub fn preset(&mut self, preset: Preset) {
        let ex = self.settings.exaggeration;
        let track = self.state.as_ref().and_then(|st| {
            let run = st.scene.runs.first()?;
            let (a, b) = (run.track.first()?, run.track.get(run.track.len() / 4)?);
            let w = |p: &crate::scene::TrackPoint| {
                let [x, y] = st.terrain.frame.to_xy(p.lon_deg, p.lat_deg);
                Vec3::new(x as f32, y as f32, -p.depth_m as f32 * ex)
            };
            Some([w(a), w(b)])
        });
        self.camera.preset(preset, self.framing, track);
    }
}
