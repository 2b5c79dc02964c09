//! The six render pipelines and their one bind group layout (frame uniform, height
//! pyramid, colour maps, field), shared so every pass binds the same group, and the
//! attachment formats they are built for (here, so the renderer depends on the pipelines
//! and not the other way round).

use crate::shaders;

/// The colour format of offscreen frames (and the preferred surface format): not sRGB,
/// because the colour tables already hold display values.
#[cfg(not(target_arch = "wasm32"))]
pub(crate) const COLOUR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
pub(crate) const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

pub(crate) struct Pipelines {
    layout: wgpu::BindGroupLayout,
    pub terrain: wgpu::RenderPipeline,
    pub lines: wgpu::RenderPipeline,
    /// The lines' dark edges: the line shader without depth writes, drawn before the
    /// lines, so a line's fill is never hidden behind a neighbouring segment's edge.
    pub edges: wgpu::RenderPipeline,
    pub sprites: wgpu::RenderPipeline,
    pub mesh: wgpu::RenderPipeline,
    pub overlay: wgpu::RenderPipeline,
}

const fn attrs<const N: usize>(start: u32) -> [wgpu::VertexAttribute; N] {
    let mut out = [wgpu::VertexAttribute {
        format: wgpu::VertexFormat::Float32x4,
        offset: 0,
        shader_location: 0,
    }; N];
    let mut k = 0;
    while k < N {
        out[k] = wgpu::VertexAttribute {
            format: wgpu::VertexFormat::Float32x4,
            offset: 16 * k as u64,
            shader_location: start + k as u32,
        };
        k += 1;
    }
    out
}

const SEGMENT_ATTRS: [wgpu::VertexAttribute; 5] = attrs::<5>(0);
const SPRITE_ATTRS: [wgpu::VertexAttribute; 3] = attrs::<3>(0);
const MESH_ATTRS: [wgpu::VertexAttribute; 2] = attrs::<2>(0);
const TILE_ATTRS: [wgpu::VertexAttribute; 1] = attrs::<1>(1);
const GRID_ATTRS: [wgpu::VertexAttribute; 1] = [wgpu::VertexAttribute {
    format: wgpu::VertexFormat::Float32x3,
    offset: 0,
    shader_location: 0,
}];

fn buffer(attributes: &[wgpu::VertexAttribute], step_mode: wgpu::VertexStepMode) -> wgpu::VertexBufferLayout<'_> {
    let stride = attributes.iter().map(|a| a.offset + a.format.size()).max().unwrap_or(0);
    wgpu::VertexBufferLayout {
        array_stride: stride,
        step_mode,
        attributes,
    }
}

impl Pipelines {
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        let texture = |binding| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: false },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("mission-view"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
                texture(1),
                texture(2),
                texture(3),
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("mission-view"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let make = |name: &str,
                    source: &str,
                    vs: &str,
                    fs: &str,
                    buffers: &[wgpu::VertexBufferLayout<'_>],
                    blend: bool,
                    depth: Option<(bool, wgpu::CompareFunction)>| {
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(name),
                source: wgpu::ShaderSource::Wgsl(source.into()),
            });
            let buffers: Vec<Option<wgpu::VertexBufferLayout<'_>>> = buffers.iter().cloned().map(Some).collect();
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(name),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some(vs),
                    compilation_options: Default::default(),
                    buffers: &buffers,
                },
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    cull_mode: None,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(depth.is_some_and(|d| d.0)),
                    depth_compare: Some(depth.map_or(wgpu::CompareFunction::Always, |d| d.1)),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some(fs),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format,
                        blend: blend.then_some(wgpu::BlendState::ALPHA_BLENDING),
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let inst = wgpu::VertexStepMode::Instance;
        let less = Some((true, wgpu::CompareFunction::LessEqual));
        Pipelines {
            terrain: make(
                "terrain",
                shaders::TERRAIN,
                "vs_terrain",
                "fs_terrain",
                &[
                    buffer(&GRID_ATTRS, wgpu::VertexStepMode::Vertex),
                    buffer(&TILE_ATTRS, inst),
                ],
                false,
                less,
            ),
            lines: make(
                "lines",
                shaders::LINES,
                "vs_line",
                "fs_line",
                &[buffer(&SEGMENT_ATTRS, inst)],
                false,
                less,
            ),
            edges: make(
                "edges",
                shaders::LINES,
                "vs_line",
                "fs_line",
                &[buffer(&SEGMENT_ATTRS, inst)],
                false,
                Some((false, wgpu::CompareFunction::LessEqual)),
            ),
            sprites: make(
                "sprites",
                shaders::SPRITES,
                "vs_sprite",
                "fs_sprite",
                &[buffer(&SPRITE_ATTRS, inst)],
                false,
                less,
            ),
            mesh: make(
                "mesh",
                shaders::MESH,
                "vs_mesh",
                "fs_mesh",
                &[buffer(&MESH_ATTRS, wgpu::VertexStepMode::Vertex)],
                true,
                Some((false, wgpu::CompareFunction::LessEqual)),
            ),
            overlay: make(
                "overlay",
                shaders::OVERLAY,
                "vs_rect",
                "fs_rect",
                &[buffer(&SEGMENT_ATTRS[..3], inst)],
                false,
                None,
            ),
            layout,
        }
    }

    pub fn bind_group(
        &self,
        device: &wgpu::Device,
        uniform: &wgpu::Buffer,
        heights: &wgpu::TextureView,
        cmaps: &wgpu::TextureView,
        field: &wgpu::TextureView,
    ) -> wgpu::BindGroup {
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("mission-view"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: uniform.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(heights),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(cmaps),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: wgpu::BindingResource::TextureView(field),
                },
            ],
        })
    }
}
