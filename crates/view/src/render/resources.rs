//! The scene's GPU resources and their uploads: the frame's colour and depth attachments,
//! a terrain's height pyramid (one R32Float texture, a mip level per pyramid level), the
//! field texture, the geometry's vertex and index buffers, and the shared tile mesh.

use wgpu::util::DeviceExt;

use super::{MissionView, TerrainGpu};
use crate::ViewError;
use crate::geometry::{Geometry, Segment, Sprite, ValueVertex};
use crate::lod::{Placement, Pyramid, TILE_CELLS, TILE_TRIANGLES};
#[cfg(not(target_arch = "wasm32"))]
use crate::pipelines::COLOUR_FORMAT;
use crate::pipelines::DEPTH_FORMAT;
use crate::scene::{FieldSlice, LocalFrame, Terrain};

impl MissionView {
    /// A one-level texture the size of the frame (colour or depth attachment).
    fn frame_texture(
        device: &wgpu::Device,
        label: &str,
        format: wgpu::TextureFormat,
        usage: wgpu::TextureUsages,
        width: u32,
        height: u32,
    ) -> wgpu::Texture {
        device.create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d {
                width: width.max(1),
                height: height.max(1),
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage,
            view_formats: &[],
        })
    }

    #[cfg(not(target_arch = "wasm32"))]
    pub(super) fn colour_texture(device: &wgpu::Device, width: u32, height: u32) -> wgpu::Texture {
        let usage = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC;
        Self::frame_texture(device, "frame", COLOUR_FORMAT, usage, width, height)
    }

    pub(super) fn depth_texture(device: &wgpu::Device, width: u32, height: u32) -> wgpu::TextureView {
        Self::frame_texture(
            device,
            "depth",
            DEPTH_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
            width,
            height,
        )
        .create_view(&Default::default())
    }

    /// The pyramid, height texture and frame of a terrain.
    pub(super) fn terrain_gpu(&self, terrain: &Terrain) -> Result<TerrainGpu, ViewError> {
        let g = &terrain.grid;
        let frame = LocalFrame::for_grid(g);
        let z: Vec<f32> = terrain.depth_m.iter().map(|d| -d).collect();
        let pyramid = Pyramid::build(g.nx, g.ny, &z);
        let [x0, y0] = frame.to_xy(g.lon0_deg, g.lat0_deg);
        let placement = Placement {
            x0_m: x0 as f32,
            y0_m: y0 as f32,
            dx_m: (g.dlon_deg * frame.m_per_deg_lon) as f32,
            dy_m: (g.dlat_deg * frame.m_per_deg_lat) as f32,
            exaggeration: 1.0,
        };
        let heights = self.height_texture(&pyramid)?.create_view(&Default::default());
        let finite = || terrain.depth_m.iter().copied().filter(|d| d.is_finite());
        Ok(TerrainGpu {
            frame,
            pyramid,
            placement,
            heights,
            max_depth_m: finite().fold(1.0f32, f32::max),
            max_land_m: finite().fold(0.0f32, |m, d| m.max(-d)),
        })
    }

    fn height_texture(&self, pyramid: &Pyramid) -> Result<wgpu::Texture, ViewError> {
        // Mip L of a W-wide texture is W >> L wide; pad level 0 so every decimated level fits.
        let r = pyramid.root_level;
        let pad = |n: usize| (((n - 1).max(1)).div_ceil(1 << r) + 1) << r;
        let (w, h) = (pad(pyramid.nx) as u32, pad(pyramid.ny) as u32);
        if w.max(h) > self.max_texture {
            return Err(ViewError::TooLarge {
                what: "the terrain",
                side: w.max(h),
                max: self.max_texture,
            });
        }
        let texture = self.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("heights"),
            size: wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
            mip_level_count: r + 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::R32Float,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        for (l, level) in pyramid.levels.iter().enumerate() {
            let (lw, lh) = ((w >> l).max(1) as usize, (h >> l).max(1) as usize);
            let mut padded = Vec::with_capacity(lw * lh);
            for j in 0..lh {
                let row = &level.z_m[j.min(level.height - 1) * level.width..][..level.width];
                padded.extend((0..lw).map(|i| row[i.min(level.width - 1)]));
            }
            self.queue.write_texture(
                wgpu::TexelCopyTextureInfo {
                    texture: &texture,
                    mip_level: l as u32,
                    origin: wgpu::Origin3d::ZERO,
                    aspect: wgpu::TextureAspect::All,
                },
                bytemuck::cast_slice(&padded),
                wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(lw as u32 * 4),
                    rows_per_image: Some(lh as u32),
                },
                wgpu::Extent3d {
                    width: lw as u32,
                    height: lh as u32,
                    depth_or_array_layers: 1,
                },
            );
        }
        Ok(texture)
    }

    /// The field slice as an R32Float texture (a 2 × 2 placeholder without one), checked
    /// against the adapter's texture limit.
    pub(super) fn field_texture(&self, field: Option<&FieldSlice>) -> Result<wgpu::Texture, ViewError> {
        Ok(match field {
            Some(f) => {
                let (w, h) = (f.grid.nx as u32, f.grid.ny as u32);
                if w.max(h) > self.max_texture {
                    return Err(ViewError::TooLarge {
                        what: "the field",
                        side: w.max(h),
                        max: self.max_texture,
                    });
                }
                // Missing values as -1e30, which the terrain shader reads as no value.
                let v: Vec<f32> = f
                    .values
                    .iter()
                    .map(|v| if v.is_finite() { *v } else { -1e30 })
                    .collect();
                texture_r(
                    &self.device,
                    &self.queue,
                    "field",
                    wgpu::TextureFormat::R32Float,
                    w,
                    h,
                    bytemuck::cast_slice(&v),
                    4,
                )
            }
            None => texture_r(
                &self.device,
                &self.queue,
                "field",
                wgpu::TextureFormat::R32Float,
                2,
                2,
                &[0; 16],
                4,
            ),
        })
    }
}

/// A one-level 2D texture of `format` (`bpp` bytes a texel) filled with `bytes`.
#[allow(clippy::too_many_arguments)]
pub(super) fn texture_r(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    label: &str,
    format: wgpu::TextureFormat,
    w: u32,
    h: u32,
    bytes: &[u8],
    bpp: u32,
) -> wgpu::Texture {
    device.create_texture_with_data(
        queue,
        &wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        },
        wgpu::util::TextureDataOrder::LayerMajor,
        &bytes[..(w * h * bpp) as usize],
    )
}

/// The geometry on the GPU; None where a kind is empty (wgpu refuses empty buffers).
pub(super) struct GeometryBuffers {
    pub edges: Option<wgpu::Buffer>,
    pub segments: Option<wgpu::Buffer>,
    pub plan_edges: Option<wgpu::Buffer>,
    pub plans: Option<wgpu::Buffer>,
    pub sprites: Option<wgpu::Buffer>,
    pub mesh: Option<(wgpu::Buffer, wgpu::Buffer)>,
}

pub(super) fn upload_geometry(device: &wgpu::Device, g: &Geometry) -> GeometryBuffers {
    let buffer = |label, bytes: &[u8], usage| {
        (!bytes.is_empty()).then(|| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytes,
                usage,
            })
        })
    };
    let lines = |label, s: &[Segment]| {
        buffer(
            label,
            bytemuck::cast_slice::<Segment, u8>(s),
            wgpu::BufferUsages::VERTEX,
        )
    };
    let sprites = buffer(
        "sprites",
        bytemuck::cast_slice::<Sprite, u8>(&g.sprites),
        wgpu::BufferUsages::VERTEX,
    );
    let mesh = buffer(
        "mesh-vertices",
        bytemuck::cast_slice::<ValueVertex, u8>(&g.mesh_vertices),
        wgpu::BufferUsages::VERTEX,
    )
    .zip(buffer(
        "mesh-indices",
        bytemuck::cast_slice::<u32, u8>(&g.mesh_indices),
        wgpu::BufferUsages::INDEX,
    ));
    GeometryBuffers {
        edges: lines("edges", &g.edges),
        segments: lines("segments", &g.segments),
        plan_edges: lines("plan-edges", &g.plan_edges),
        plans: lines("plans", &g.plans),
        sprites,
        mesh,
    }
}

/// The shared tile mesh on the GPU: vertices, indices and the index count.
pub(super) fn upload_tile_mesh(device: &wgpu::Device) -> (wgpu::Buffer, wgpu::Buffer, u32) {
    let (vertices, indices) = tile_mesh();
    (
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("tile-vertices"),
            contents: bytemuck::cast_slice(&vertices),
            usage: wgpu::BufferUsages::VERTEX,
        }),
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("tile-indices"),
            contents: bytemuck::cast_slice(&indices),
            usage: wgpu::BufferUsages::INDEX,
        }),
        indices.len() as u32,
    )
}

/// The shared tile mesh: (TILE_CELLS + 1)² grid vertices, then a skirt copy of the edge.
fn tile_mesh() -> (Vec<[f32; 3]>, Vec<u16>) {
    let n = TILE_CELLS as u16 + 1;
    let mut vertices: Vec<[f32; 3]> = (0..n)
        .flat_map(|j| (0..n).map(move |i| [i as f32, j as f32, 0.0]))
        .collect();
    let mut indices = Vec::with_capacity(TILE_TRIANGLES * 3);
    let at = |i: u16, j: u16| j * n + i;
    for j in 0..n - 1 {
        for i in 0..n - 1 {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            indices.extend_from_slice(&[a, b, c, a, c, d]);
        }
    }
    let edges: [Vec<(u16, u16)>; 4] = [
        (0..n).map(|i| (i, 0)).collect(),
        (0..n).map(|i| (i, n - 1)).collect(),
        (0..n).map(|j| (0, j)).collect(),
        (0..n).map(|j| (n - 1, j)).collect(),
    ];
    for edge in edges {
        let base = vertices.len() as u16;
        vertices.extend(edge.iter().map(|&(i, j)| [i as f32, j as f32, 1.0]));
        for k in 0..edge.len() as u16 - 1 {
            let (a, b) = (
                at(edge[k as usize].0, edge[k as usize].1),
                at(edge[k as usize + 1].0, edge[k as usize + 1].1),
            );
            let (sa, sb) = (base + k, base + k + 1);
            indices.extend_from_slice(&[a, b, sb, a, sb, sa]);
        }
    }
    (vertices, indices)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tile_mesh_has_the_triangles_the_budget_counts() {
        let (v, i) = tile_mesh();
        assert_eq!(i.len() / 3, TILE_TRIANGLES);
        assert_eq!(v.len(), 65 * 65 + 4 * 65);
        assert!(i.iter().all(|&k| (k as usize) < v.len()));
    }
}
