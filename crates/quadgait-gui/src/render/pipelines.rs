//! The scene's GPU objects that do not change with the frame: the bind-group layouts, the six
//! render pipelines of `shaders/scene.wgsl` (shadow, parts, the floor unshadowed / shadowed / in
//! the MSAA rectangle, and the blit of that rectangle), and the shadow map.

use super::{DEPTH_FORMAT, Instance, SAMPLE_COUNT, SCENE_WGSL, SHADOW_MAP_SIZE, Vertex};

/// The bind-group layouts: group 0 the frame's globals, group 1 the shadow map, group 2 the blit's
/// source. Keep in sync with the `@group` bindings of `shaders/scene.wgsl`.
pub(super) struct BindLayouts {
    pub globals: wgpu::BindGroupLayout,
    pub shadow: wgpu::BindGroupLayout,
    pub blit: wgpu::BindGroupLayout,
}

impl BindLayouts {
    pub fn new(device: &wgpu::Device) -> Self {
        let globals_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("globals"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let shadow_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("shadow map"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Depth,
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison),
                    count: None,
                },
            ],
        });
        let blit_layout = texel_source_layout(device, "blit source");
        BindLayouts {
            globals: globals_layout,
            shadow: shadow_layout,
            blit: blit_layout,
        }
    }
}

/// The render pipelines, for views of one colour format.
pub(super) struct Pipelines {
    pub mesh: wgpu::RenderPipeline,
    /// The floor at one sample, unshadowed / shadowed.
    pub ground: wgpu::RenderPipeline,
    pub ground_shadowed: wgpu::RenderPipeline,
    /// The floor inside the MSAA rectangle.
    pub ground_msaa: wgpu::RenderPipeline,
    pub shadow: wgpu::RenderPipeline,
    pub blit: wgpu::RenderPipeline,
}

impl Pipelines {
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat, layouts: &BindLayouts) -> Self {
        let b = PipelineBuilder::new(device, format, layouts);
        Pipelines {
            shadow: b.shadow(),
            mesh: b.mesh(),
            ground: b.ground("floor", "fs_ground", false),
            ground_shadowed: b.ground("floor, shadowed", "fs_ground_shadowed", false),
            ground_msaa: b.ground("floor, MSAA", "fs_ground_shadowed", true),
            blit: b.blit(),
        }
    }
}

/// What every pipeline of one colour format is made from: the scene's shader module, the
/// pipeline layouts, the vertex layouts of the parts' meshes and instances.
struct PipelineBuilder<'a> {
    device: &'a wgpu::Device,
    module: wgpu::ShaderModule,
    colour_target: [Option<wgpu::ColorTargetState>; 1],
    scene_layout: wgpu::PipelineLayout,
    blit_layout: wgpu::PipelineLayout,
    shadow_layout: wgpu::PipelineLayout,
}

/// A part's vertices (position, normal) and its instance (model matrix, colour).
const VERTEX_LAYOUTS: [Option<wgpu::VertexBufferLayout<'static>>; 2] = [
    Some(wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<Vertex>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3],
    }),
    Some(wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<Instance>() as u64,
        step_mode: wgpu::VertexStepMode::Instance,
        attributes: &wgpu::vertex_attr_array![
            2 => Float32x4, 3 => Float32x4, 4 => Float32x4, 5 => Float32x4, 6 => Float32x4
        ],
    }),
];

/// The scene's multisampling (the parts and the floor inside the MSAA rectangle).
const MSAA: wgpu::MultisampleState = wgpu::MultisampleState {
    count: SAMPLE_COUNT,
    mask: !0,
    alpha_to_coverage_enabled: false,
};

/// Depth test and write, with `bias`.
fn depth(bias: wgpu::DepthBiasState) -> Option<wgpu::DepthStencilState> {
    Some(wgpu::DepthStencilState {
        format: DEPTH_FORMAT,
        depth_write_enabled: Some(true),
        depth_compare: Some(wgpu::CompareFunction::Less),
        stencil: wgpu::StencilState::default(),
        bias,
    })
}

impl<'a> PipelineBuilder<'a> {
    fn new(device: &'a wgpu::Device, format: wgpu::TextureFormat, layouts: &BindLayouts) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("scene.wgsl"),
            source: wgpu::ShaderSource::Wgsl(SCENE_WGSL.into()),
        });
        let layout = |label, groups: &[Option<&wgpu::BindGroupLayout>]| {
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(label),
                bind_group_layouts: groups,
                immediate_size: 0,
            })
        };
        PipelineBuilder {
            device,
            module,
            colour_target: [Some(wgpu::ColorTargetState {
                format,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
            scene_layout: layout("scene", &[Some(&layouts.globals), Some(&layouts.shadow)]),
            blit_layout: layout("blit", &[Some(&layouts.globals), None, Some(&layouts.blit)]),
            shadow_layout: layout("shadow", &[Some(&layouts.globals)]),
        }
    }

    fn vertex(&self, entry_point: &'static str, meshes: bool) -> wgpu::VertexState<'_> {
        wgpu::VertexState {
            module: &self.module,
            entry_point: Some(entry_point),
            compilation_options: Default::default(),
            buffers: if meshes { &VERTEX_LAYOUTS } else { &[] },
        }
    }

    fn fragment(&self, entry_point: &'static str) -> Option<wgpu::FragmentState<'_>> {
        Some(wgpu::FragmentState {
            module: &self.module,
            entry_point: Some(entry_point),
            compilation_options: Default::default(),
            targets: &self.colour_target,
        })
    }

    /// The parts' depth from the light, into the shadow map.
    fn shadow(&self) -> wgpu::RenderPipeline {
        self.device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("shadow"),
                layout: Some(&self.shadow_layout),
                vertex: self.vertex("vs_shadow", true),
                // Both faces cast: some STL parts are thin plates.
                primitive: wgpu::PrimitiveState::default(),
                // Slope-scaled bias against shadow acne on the lit faces.
                depth_stencil: depth(wgpu::DepthBiasState {
                    constant: 2,
                    slope_scale: 2.0,
                    clamp: 0.0,
                }),
                multisample: wgpu::MultisampleState::default(),
                fragment: None,
                multiview_mask: None,
                cache: None,
            })
    }

    /// The lit, shadowed parts.
    fn mesh(&self) -> wgpu::RenderPipeline {
        self.device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("parts"),
                layout: Some(&self.scene_layout),
                vertex: self.vertex("vs_mesh", true),
                primitive: wgpu::PrimitiveState {
                    cull_mode: Some(wgpu::Face::Back),
                    ..Default::default()
                },
                depth_stencil: depth(wgpu::DepthBiasState::default()),
                multisample: MSAA,
                fragment: self.fragment("fs_mesh"),
                multiview_mask: None,
                cache: None,
            })
    }

    /// The floor at one sample, or (`msaa_pass`) inside the MSAA rectangle with depth.
    fn ground(
        &self,
        label: &str,
        entry_point: &'static str,
        msaa_pass: bool,
    ) -> wgpu::RenderPipeline {
        self.device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&self.scene_layout),
                vertex: self.vertex("vs_ground", false),
                primitive: wgpu::PrimitiveState::default(),
                depth_stencil: msaa_pass
                    .then(|| depth(wgpu::DepthBiasState::default()))
                    .flatten(),
                multisample: if msaa_pass {
                    MSAA
                } else {
                    wgpu::MultisampleState::default()
                },
                fragment: self.fragment(entry_point),
                multiview_mask: None,
                cache: None,
            })
    }

    /// The resolved MSAA rectangle copied into the single-sample frame.
    fn blit(&self) -> wgpu::RenderPipeline {
        self.device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("blit"),
                layout: Some(&self.blit_layout),
                vertex: self.vertex("vs_blit", false),
                primitive: wgpu::PrimitiveState::default(),
                depth_stencil: None,
                multisample: wgpu::MultisampleState::default(),
                fragment: self.fragment("fs_blit"),
                multiview_mask: None,
                cache: None,
            })
    }
}

/// A layout of one texture read texel by texel (`textureLoad`, no sampler) in the fragment
/// stage: the blit's source here, and the app's underlays.
pub fn texel_source_layout(device: &wgpu::Device, label: &str) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some(label),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: false },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        }],
    })
}

/// The shadow map's depth texture (a view to render into) and its bind group (texture and
/// comparison sampler, for the lit passes).
pub(super) fn shadow_map(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
) -> (wgpu::TextureView, wgpu::BindGroup) {
    let shadow_texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("shadow map"),
        size: wgpu::Extent3d {
            width: SHADOW_MAP_SIZE,
            height: SHADOW_MAP_SIZE,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: DEPTH_FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    });
    let shadow_view = shadow_texture.create_view(&wgpu::TextureViewDescriptor::default());
    let shadow_sampler = device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("shadow comparison"),
        address_mode_u: wgpu::AddressMode::ClampToEdge,
        address_mode_v: wgpu::AddressMode::ClampToEdge,
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        compare: Some(wgpu::CompareFunction::LessEqual),
        ..Default::default()
    });
    let shadow_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("shadow map"),
        layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::TextureView(&shadow_view),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: wgpu::BindingResource::Sampler(&shadow_sampler),
            },
        ],
    });
    (shadow_view, shadow_group)
}
