//! One frame and what is read from it: the frame uniform the shaders share, the overlay
//! (the legend's colour ramps with tick marks and the scale bar, when drawn into the
//! frame), the tile selection and the passes ([`MissionView::render`]), the offscreen
//! readback and GPU-completion waits, and the legend and pick the page labels the frame with.

use bytemuck::{Pod, Zeroable};
use glam::Vec3;

use super::{MAX_TILES, MissionView, SceneGpu, Target};
use crate::camera::FOV_Y_RAD;
use crate::geometry::Rect;
use crate::legend::{Legend, Ranges, ScaleBar, scale_bar};
use crate::lod::{LodView, Placement, TILE_CELLS, TILE_TRIANGLES};
use crate::settings::FieldMode;
use crate::{Colormap, ViewError};

/// Where the in-frame legend puts its first ramp, pixels from the top left, and the
/// height and spacing of the ramps.
const RAMP_AT: f32 = 12.0;
const RAMP_HEIGHT: f32 = 10.0;
const RAMP_PITCH: f32 = 22.0;

/// Counts for one frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FrameStats {
    /// Draw calls issued.
    pub draw_calls: u32,
    /// Triangles submitted.
    pub triangles: u64,
    /// Terrain tiles drawn.
    pub tiles: u32,
}

/// An RGBA8 image read back from an offscreen frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Rows top first, 4 bytes per pixel.
    pub rgba: Vec<u8>,
}

#[cfg(not(target_arch = "wasm32"))]
impl Image {
    /// The image as PNG bytes (8-bit RGBA), what the golden images and figures are.
    pub fn to_png(&self) -> Result<Vec<u8>, ViewError> {
        let mut bytes = Vec::new();
        let mut enc = png::Encoder::new(&mut bytes, self.width, self.height);
        enc.set_color(png::ColorType::Rgba);
        enc.set_depth(png::BitDepth::Eight);
        enc.write_header()
            .and_then(|mut w| w.write_image_data(&self.rgba))
            .map_err(|e| ViewError::Encode(e.to_string()))?;
        Ok(bytes)
    }
}

/// The frame uniform, laid out as `Frame` in `shaders/common.wgsl` (which names the rows).
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub(super) struct FrameUniform {
    view_proj: [[f32; 4]; 4],
    rows: [[f32; 4]; 10],
}

impl MissionView {
    fn uniform(&self, st: &SceneGpu) -> FrameUniform {
        let s = &self.settings;
        let aspect = self.width as f32 / self.height as f32;
        let eye = self.camera.eye();
        let p = &st.terrain.placement;
        let (field_xy, field_n) = match (&st.scene.field, st.field_range) {
            (Some(f), Some((lo, hi))) => {
                let [x, y] = st.terrain.frame.to_xy(f.grid.lon0_deg, f.grid.lat0_deg);
                let (dx, dy) = (
                    f.grid.dlon_deg * st.terrain.frame.m_per_deg_lon,
                    f.grid.dlat_deg * st.terrain.frame.m_per_deg_lat,
                );
                (
                    [x as f32, y as f32, dx as f32, dy as f32],
                    [f.grid.nx as f32, f.grid.ny as f32, lo, hi],
                )
            }
            _ => ([0.0, 0.0, 1.0, 1.0], [2.0, 2.0, 0.0, 1.0]),
        };
        let drape = (s.field_mode == FieldMode::Drape && st.field_range.is_some()) as u8 as f32;
        let topo = (s.terrain_colormap == Colormap::Topo) as u8 as f32;
        let depth_hi = if topo > 0.5 {
            st.terrain.max_depth_m.max(st.terrain.max_land_m)
        } else {
            st.terrain.max_depth_m
        };
        let time = s.time_s.map_or(f32::MAX, |t| t as f32);
        let sun = Vec3::new(-0.5, 0.5, std::f32::consts::FRAC_1_SQRT_2).normalize();
        FrameUniform {
            view_proj: self.camera.view_proj(aspect).to_cols_array_2d(),
            rows: [
                [eye.x, eye.y, eye.z, s.exaggeration],
                [self.width as f32, self.height as f32, time, 0.0],
                [p.x0_m, p.y0_m, p.dx_m, p.dy_m],
                [
                    st.terrain.pyramid.nx as f32,
                    st.terrain.pyramid.ny as f32,
                    0.5 * p.dx_m.max(p.dy_m) * s.exaggeration.sqrt(),
                    0.0,
                ],
                [0.0, depth_hi, s.contour_interval_m, s.hillshade as u8 as f32],
                [
                    s.terrain_colormap.row() as f32,
                    s.field_colormap.row() as f32,
                    drape,
                    topo,
                ],
                field_xy,
                field_n,
                [sun.x, sun.y, sun.z, 0.45],
                self.section_cut().map_or([0.0; 4], |[a, b, c]| [a, b, c, 1.0]),
            ],
        }
    }

    fn ranges(st: &SceneGpu) -> Ranges {
        Ranges {
            max_depth_m: st.terrain.max_depth_m,
            max_land_m: st.terrain.max_land_m,
            field: st.field_range,
        }
    }

    /// The in-frame legend, in pixels: each colour bar's ramp with a tick mark under each
    /// tick (top left), and the scale bar (bottom left). Empty when the page draws them.
    fn overlay(&self, st: &SceneGpu) -> Vec<Rect> {
        if !self.settings.frame_legend {
            return Vec::new();
        }
        let bar = scale_bar(&self.camera, self.width, self.height);
        let (w, h) = (self.width as f32, self.height as f32);
        let frame_colour = [0.05, 0.06, 0.09, 0.9];
        let white = [0.95, 0.95, 0.95, 1.0];
        let solid = |rect: [f32; 4], colour: [f32; 4]| Rect {
            rect,
            colour,
            params: [-1.0; 4],
        };
        let mut rects = Vec::new();
        let bars = crate::legend::colour_bars(&st.scene, &self.settings, &Self::ranges(st));
        let (x0, x1) = (RAMP_AT, RAMP_AT + (w * 0.25).min(180.0));
        for (k, b) in bars.iter().enumerate() {
            let y0 = RAMP_AT + k as f32 * RAMP_PITCH;
            let y1 = y0 + RAMP_HEIGHT;
            rects.push(solid([x0 - 2.0, y0 - 2.0, x1 + 2.0, y1 + 6.0], frame_colour));
            rects.push(Rect {
                rect: [x0, y0, x1, y1],
                colour: white,
                params: [b.colormap.row() as f32, 0.0, 0.0, 0.0],
            });
            for t in &b.ticks {
                let x = x0 + (x1 - x0) * b.fraction(*t) as f32;
                rects.push(solid([x - 0.5, y1, x + 0.5, y1 + 4.0], white));
            }
        }
        // Scale bar, bottom left.
        let (bx, by) = (12.0, h - 18.0);
        rects.push(solid(
            [bx - 2.0, by - 2.0, bx + bar.pixels + 2.0, by + 6.0],
            frame_colour,
        ));
        rects.push(solid([bx, by, bx + bar.pixels, by + 4.0], white));
        rects.truncate(super::MAX_RECTS as usize);
        rects
    }

    /// Draws one frame into `colour`; returns its counts.
    fn encode(&mut self, colour: &wgpu::TextureView) -> Result<FrameStats, ViewError> {
        let st = self.state.as_ref().ok_or(ViewError::NoScene)?;
        let aspect = self.width as f32 / self.height as f32;
        let lod = LodView {
            eye: self.camera.eye(),
            planes: self.camera.frustum(aspect),
            px_per_rad: self.height as f32 / (2.0 * (FOV_Y_RAD / 2.0).tan()),
            max_error_px: 1.5,
        };
        let placement = Placement {
            exaggeration: self.settings.exaggeration,
            ..st.terrain.placement
        };
        let selected = st.terrain.pyramid.select(&lod, &placement);
        let instances: Vec<[f32; 4]> = selected
            .iter()
            .take(MAX_TILES as usize)
            .map(|t| {
                [
                    (t.tx as usize * TILE_CELLS) as f32,
                    (t.ty as usize * TILE_CELLS) as f32,
                    (1u32 << t.level) as f32,
                    t.level as f32,
                ]
            })
            .collect();
        self.queue
            .write_buffer(&self.uniform, 0, bytemuck::bytes_of(&self.uniform(st)));
        if !instances.is_empty() {
            self.queue
                .write_buffer(&self.tiles, 0, bytemuck::cast_slice(&instances));
        }
        let rects = self.overlay(st);
        if !rects.is_empty() {
            self.queue.write_buffer(&self.rects, 0, bytemuck::cast_slice(&rects));
        }
        let mut stats = FrameStats {
            tiles: instances.len() as u32,
            ..FrameStats::default()
        };
        let mut encoder = self.device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("mission-view"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: colour,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color {
                            r: 0.043,
                            g: 0.063,
                            b: 0.098,
                            a: 1.0,
                        }),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &self.depth,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(0, &st.bind_group, &[]);
            if !instances.is_empty() {
                pass.set_pipeline(&self.pipes.terrain);
                pass.set_vertex_buffer(0, self.tile_mesh.0.slice(..));
                pass.set_vertex_buffer(1, self.tiles.slice(..));
                pass.set_index_buffer(self.tile_mesh.1.slice(..), wgpu::IndexFormat::Uint16);
                pass.draw_indexed(0..self.tile_mesh.2, 0, 0..instances.len() as u32);
                stats.draw_calls += 1;
                stats.triangles += (instances.len() * TILE_TRIANGLES) as u64;
            }
            let mut instanced = |pass: &mut wgpu::RenderPass<'_>,
                                 pipe: &wgpu::RenderPipeline,
                                 buf: &Option<wgpu::Buffer>,
                                 count: usize| {
                if let Some(buf) = buf {
                    pass.set_pipeline(pipe);
                    pass.set_vertex_buffer(0, buf.slice(..));
                    pass.draw(0..6, 0..count as u32);
                    stats.draw_calls += 1;
                    stats.triangles += 2 * count as u64;
                }
            };
            // Edges first and without depth writes: each line's fill then covers the edges
            // of its neighbours where a polyline joins. Plans after tracks, so their edges
            // show on a track of the same colour.
            let (b, g) = (&st.buffers, &st.geometry);
            instanced(&mut pass, &self.pipes.edges, &b.edges, g.edges.len());
            instanced(&mut pass, &self.pipes.lines, &b.segments, g.segments.len());
            instanced(&mut pass, &self.pipes.edges, &b.plan_edges, g.plan_edges.len());
            instanced(&mut pass, &self.pipes.lines, &b.plans, g.plans.len());
            instanced(&mut pass, &self.pipes.sprites, &b.sprites, g.sprites.len());
            if let Some((vb, ib)) = &b.mesh {
                pass.set_pipeline(&self.pipes.mesh);
                pass.set_vertex_buffer(0, vb.slice(..));
                pass.set_index_buffer(ib.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..g.mesh_indices.len() as u32, 0, 0..1);
                stats.draw_calls += 1;
                stats.triangles += g.mesh_indices.len() as u64 / 3;
            }
            if !rects.is_empty() {
                pass.set_pipeline(&self.pipes.overlay);
                pass.set_vertex_buffer(0, self.rects.slice(..));
                pass.draw(0..6, 0..rects.len() as u32);
                stats.draw_calls += 1;
                stats.triangles += 2 * rects.len() as u64;
            }
        }
        self.queue.submit([encoder.finish()]);
        self.last = stats;
        Ok(stats)
    }

    /// Draws one frame to the target (presenting it on a surface).
    pub fn render(&mut self) -> Result<FrameStats, ViewError> {
        match &self.target {
            #[cfg(not(target_arch = "wasm32"))]
            Target::Offscreen(t) => {
                let view = t.create_view(&Default::default());
                self.encode(&view)
            }
            #[cfg(target_arch = "wasm32")]
            Target::Surface(surface, _) => {
                let frame = match surface.get_current_texture() {
                    wgpu::CurrentSurfaceTexture::Success(f) | wgpu::CurrentSurfaceTexture::Suboptimal(f) => f,
                    _ => {
                        return Err(ViewError::Readback(
                            "the canvas gave no frame (lost, outdated or timed out)".into(),
                        ));
                    }
                };
                let view = frame.texture.create_view(&Default::default());
                let stats = self.encode(&view)?;
                self.queue.present(frame);
                Ok(stats)
            }
        }
    }

    /// Renders one frame offscreen and reads it back (native only).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn render_image(&mut self) -> Result<Image, ViewError> {
        self.render()?;
        let Target::Offscreen(texture) = &self.target;
        let (w, h) = (self.width, self.height);
        let row = (w * 4).div_ceil(256) * 256;
        let buffer = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: (row * h) as u64,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let mut encoder = self.device.create_command_encoder(&Default::default());
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(row),
                    rows_per_image: Some(h),
                },
            },
            wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
        );
        self.queue.submit([encoder.finish()]);
        let (tx, rx) = std::sync::mpsc::channel();
        buffer.slice(..).map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| ViewError::Readback(e.to_string()))?;
        rx.recv()
            .map_err(|e| ViewError::Readback(e.to_string()))?
            .map_err(|e| ViewError::Readback(e.to_string()))?;
        let data = buffer
            .slice(..)
            .get_mapped_range()
            .map_err(|e| ViewError::Readback(e.to_string()))?;
        let mut rgba = Vec::with_capacity((w * h * 4) as usize);
        for y in 0..h as usize {
            rgba.extend_from_slice(&data[y * row as usize..][..(w * 4) as usize]);
        }
        Ok(Image {
            width: w,
            height: h,
            rgba,
        })
    }

    /// Waits until the GPU has finished every submitted frame (native; for benchmarks).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn finish(&self) -> Result<(), ViewError> {
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map(|_| ())
            .map_err(|e| ViewError::Readback(e.to_string()))
    }

    /// A flag that turns true when the GPU has finished every frame submitted so far.
    /// On WebGPU the browser sets it between tasks; elsewhere [`MissionView::poll`] drives it.
    pub fn work_done_flag(&self) -> std::sync::Arc<std::sync::atomic::AtomicBool> {
        let flag = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        let set = flag.clone();
        self.queue
            .on_submitted_work_done(move || set.store(true, std::sync::atomic::Ordering::Release));
        flag
    }

    /// Lets the device run finished-work callbacks without blocking.
    pub fn poll(&self) {
        // A poll error is a lost device, which the next render reports.
        let _ = self.device.poll(wgpu::PollType::Poll);
    }

    /// What is under pixel (px, py): the seabed, a track state or an observation.
    pub fn pick(&self, px: f32, py: f32) -> Option<crate::Pick> {
        let st = self.state.as_ref()?;
        crate::pick::pick(
            &st.scene,
            &st.terrain.frame,
            &st.terrain.pyramid,
            &Placement {
                exaggeration: self.settings.exaggeration,
                ..st.terrain.placement
            },
            &self.camera,
            px,
            py,
            self.width,
            self.height,
            self.settings.show_observations,
        )
    }

    /// The legend of the current frame (colour bars with ticks, runs, scale bar), for the
    /// key the page draws.
    pub fn legend(&self) -> Option<Legend> {
        let st = self.state.as_ref()?;
        let scale: ScaleBar = scale_bar(&self.camera, self.width, self.height);
        Some(crate::legend::legend(
            &st.scene,
            &self.settings,
            &Self::ranges(st),
            scale,
        ))
    }
}
