//! The wgpu renderer of the robot scene. Owns the long-lived GPU objects — pipelines, the STL
//! meshes uploaded once, the shadow map — and, apart from them, the per-frame data written by
//! [`Renderer::prepare`] from a [`Snapshot`] and a [`Camera`]. It draws into any `TextureView` of
//! its target format: the window's 3D panel and the offscreen capture go through the same
//! [`Renderer::render`].
//!
//! One light, two passes: a depth-only pass from the light into a 1024² shadow map fitted around
//! the robot, then one 4× MSAA pass drawing the parts and the ground (whose grid is computed in the
//! fragment shader, so the floor is two triangles).

pub mod camera;
pub mod offscreen;

use std::ops::Range;

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3};
use wgpu::util::DeviceExt;

use crate::model::mesh::TriMesh;
use crate::model::{Leg, PartKind, Robot};
use crate::sim::Snapshot;

pub use camera::{Camera, CameraPreset};

/// The scene's WGSL, validated by naga in a unit test.
pub const SCENE_WGSL: &str = include_str!("../../shaders/scene.wgsl");

/// MSAA samples of the main pass.
pub const SAMPLE_COUNT: u32 = 4;
/// Shadow-map resolution: 0.7 mm per texel over the 0.7 m square around the robot, sharp enough for
/// a leg's shadow; 2048² measured no different to the eye and costs four times the clear.
pub const SHADOW_MAP_SIZE: u32 = 1024;
/// Half-size of the square the shadow map covers, centred on the robot.
pub const SHADOW_HALF_EXTENT_M: f32 = 0.35;
/// Half-size of the drawn floor, centred under the camera's target.
pub const GROUND_HALF_EXTENT_M: f32 = 30.0;
/// Distance at which the floor has faded into the sky.
pub const FOG_DISTANCE_M: f32 = 14.0;
/// The sky (the clear colour), linear RGB.
pub const SKY_RGB: [f32; 3] = [0.58, 0.66, 0.76];
/// Ambient share of the light.
pub const AMBIENT: f32 = 0.35;
/// Direction toward the light (normalised on use): from above, slightly ahead and on the robot's
/// right, so in the side view the shadow falls behind the robot, away from the camera.
pub const LIGHT_DIR: Vec3 = Vec3::new(0.3, -0.45, 1.0);
/// Toe load at which a toe is drawn fully "loaded": half the weight of a 1 kg robot, the load of a
/// toe in a two-legged support phase.
pub const FULL_LOAD_N: f64 = 4.9;

const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
const MAX_PARTS: usize = 64;

/// Colour of a part in linear RGB: the body orange, left legs blue, right legs green, sensors
/// yellow; each toe from pale blue (in the air) to red (carrying [`FULL_LOAD_N`]), so stance and
/// swing read at a glance.
pub fn part_colour(kind: PartKind, leg: Option<Leg>, normal_force_n: f64) -> [f32; 3] {
    let left = leg.is_some_and(Leg::is_left);
    match kind {
        PartKind::Body => [0.90, 0.42, 0.08],
        PartKind::Weight => [0.45, 0.18, 0.65],
        PartKind::Thigh if left => [0.10, 0.28, 0.85],
        PartKind::Thigh => [0.05, 0.50, 0.25],
        PartKind::Shank if left => [0.22, 0.42, 0.95],
        PartKind::Shank => [0.12, 0.65, 0.35],
        PartKind::Sensor => [0.85, 0.70, 0.05],
        PartKind::Toe => {
            let load = (normal_force_n / FULL_LOAD_N).clamp(0.0, 1.0) as f32;
            let swing = [0.35, 0.65, 0.95];
            let stance = [0.90, 0.08, 0.05];
            std::array::from_fn(|i| swing[i] + (stance[i] - swing[i]) * load)
        }
    }
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Vertex {
    position: [f32; 3],
    normal: [f32; 3],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Instance {
    model: [[f32; 4]; 4],
    colour: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Globals {
    view_proj: [[f32; 4]; 4],
    light_view_proj: [[f32; 4]; 4],
    camera_pos: [f32; 4],
    light_dir: [f32; 4],
    ground: [f32; 4],
    sky: [f32; 4],
}

/// What one frame shows.
#[derive(Clone, Copy, Debug)]
pub struct Frame<'a> {
    /// The robot's state.
    pub snapshot: &'a Snapshot,
    /// Where it is seen from.
    pub camera: Camera,
}

struct Targets {
    size: (u32, u32),
    msaa: wgpu::TextureView,
    depth: wgpu::TextureView,
}

/// The scene renderer; see the module docs.
pub struct Renderer {
    format: wgpu::TextureFormat,
    mesh_pipeline: wgpu::RenderPipeline,
    ground_pipeline: wgpu::RenderPipeline,
    shadow_pipeline: wgpu::RenderPipeline,
    vertices: wgpu::Buffer,
    /// Vertex range of each mesh, indexed like [`PartKind::ALL`].
    mesh_ranges: [Range<u32>; 6],
    instances: wgpu::Buffer,
    /// Mesh index of each instance written by the last `prepare`.
    drawn: Vec<usize>,
    globals: wgpu::Buffer,
    globals_group: wgpu::BindGroup,
    shadow_view: wgpu::TextureView,
    shadow_group: wgpu::BindGroup,
    targets: Option<Targets>,
}

fn flat_shaded(mesh: &TriMesh, out: &mut Vec<Vertex>) {
    for tri in &mesh.triangles {
        let [a, b, c] = tri.map(|i| mesh.vertices[i as usize]);
        let n = (b - a).cross(c - a).normalize_or_zero();
        if n == Vec3::ZERO {
            continue;
        }
        for p in [a, b, c] {
            out.push(Vertex {
                position: p.to_array(),
                normal: n.to_array(),
            });
        }
    }
}

fn part_index(kind: PartKind) -> usize {
    PartKind::ALL
        .iter()
        .position(|k| *k == kind)
        .unwrap_or_default()
}

impl Renderer {
    /// Builds the pipelines for `format` (the format of the views it will draw into) and uploads
    /// the robot's meshes.
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat, robot: &Robot) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("scene.wgsl"),
            source: wgpu::ShaderSource::Wgsl(SCENE_WGSL.into()),
        });

        let mut verts = Vec::new();
        let mesh_ranges: [Range<u32>; 6] = std::array::from_fn(|i| {
            let start = verts.len() as u32;
            flat_shaded(&robot.meshes[i], &mut verts);
            start..verts.len() as u32
        });
        let vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("robot meshes"),
            contents: bytemuck::cast_slice(&verts),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let instances = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("part instances"),
            size: (MAX_PARTS * std::mem::size_of::<Instance>()) as u64,
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });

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
        let globals_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("globals"),
            layout: &globals_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals.as_entire_binding(),
            }],
        });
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
            layout: &shadow_layout,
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

        let scene_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene"),
            bind_group_layouts: &[Some(&globals_layout), Some(&shadow_layout)],
            immediate_size: 0,
        });
        let shadow_pipeline_layout =
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("shadow"),
                bind_group_layouts: &[Some(&globals_layout)],
                immediate_size: 0,
            });

        let vertex_layouts = [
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
        let depth = |bias: wgpu::DepthBiasState| {
            Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Less),
                stencil: wgpu::StencilState::default(),
                bias,
            })
        };
        let msaa = wgpu::MultisampleState {
            count: SAMPLE_COUNT,
            ..Default::default()
        };
        let colour_target = [Some(wgpu::ColorTargetState {
            format,
            blend: None,
            write_mask: wgpu::ColorWrites::ALL,
        })];

        let shadow_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("shadow"),
            layout: Some(&shadow_pipeline_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_shadow"),
                compilation_options: Default::default(),
                buffers: &vertex_layouts,
            },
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
        });
        let mesh_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("parts"),
            layout: Some(&scene_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_mesh"),
                compilation_options: Default::default(),
                buffers: &vertex_layouts,
            },
            primitive: wgpu::PrimitiveState {
                cull_mode: Some(wgpu::Face::Back),
                ..Default::default()
            },
            depth_stencil: depth(wgpu::DepthBiasState::default()),
            multisample: msaa,
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_mesh"),
                compilation_options: Default::default(),
                targets: &colour_target,
            }),
            multiview_mask: None,
            cache: None,
        });
        let ground_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("ground"),
            layout: Some(&scene_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_ground"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: depth(wgpu::DepthBiasState::default()),
            multisample: msaa,
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_ground"),
                compilation_options: Default::default(),
                targets: &colour_target,
            }),
            multiview_mask: None,
            cache: None,
        });

        Renderer {
            format,
            mesh_pipeline,
            ground_pipeline,
            shadow_pipeline,
            vertices,
            mesh_ranges,
            instances,
            drawn: Vec::new(),
            globals,
            globals_group,
            shadow_view,
            shadow_group,
            targets: None,
        }
    }

    /// The format of the views this renderer draws into.
    pub fn format(&self) -> wgpu::TextureFormat {
        self.format
    }

    /// Triangles drawn per frame: the parts twice (shadow pass and main pass) and the floor.
    pub fn triangles_per_frame(&self) -> u32 {
        let parts: u32 = self
            .drawn
            .iter()
            .map(|&m| self.mesh_ranges[m].len() as u32 / 3)
            .sum();
        2 * parts + 2
    }

    /// Writes the frame's data and (re)creates the size-dependent targets. `size` is the size of
    /// the view `render` will draw into; a zero dimension is clamped to 1.
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        size: (u32, u32),
        frame: &Frame<'_>,
    ) {
        let size = (size.0.max(1), size.1.max(1));
        if self.targets.as_ref().is_none_or(|t| t.size != size) {
            self.targets = Some(self.create_targets(device, size));
        }
        let snap = frame.snapshot;
        let instances: Vec<Instance> = snap
            .parts
            .iter()
            .take(MAX_PARTS)
            .map(|p| {
                let force = p.leg.map_or(0.0, |l| snap.normal_forces_n[l.index()]);
                let [r, g, b] = part_colour(p.kind, p.leg, force);
                Instance {
                    model: Mat4::from(p.pose).to_cols_array_2d(),
                    colour: [r, g, b, 1.0],
                }
            })
            .collect();
        self.drawn = snap
            .parts
            .iter()
            .take(MAX_PARTS)
            .map(|p| part_index(p.kind))
            .collect();
        queue.write_buffer(&self.instances, 0, bytemuck::cast_slice(&instances));

        let cam = frame.camera;
        let aspect = size.0 as f32 / size.1 as f32;
        let light = LIGHT_DIR.normalize();
        let centre = Vec3::new(snap.body_position_m.x, snap.body_position_m.y, 0.05);
        let light_view =
            glam::camera::rh::view::look_at_mat4(centre + light * 2.0, centre, Vec3::X);
        let e = SHADOW_HALF_EXTENT_M;
        let light_proj = glam::camera::rh::proj::directx::orthographic(-e, e, -e, e, 0.5, 4.0);
        let eye = cam.eye_m();
        let globals = Globals {
            view_proj: cam.view_proj(aspect).to_cols_array_2d(),
            light_view_proj: (light_proj * light_view).to_cols_array_2d(),
            camera_pos: [eye.x, eye.y, eye.z, 1.0],
            light_dir: [light.x, light.y, light.z, AMBIENT],
            ground: [
                cam.target_m.x.round(),
                cam.target_m.y.round(),
                GROUND_HALF_EXTENT_M,
                FOG_DISTANCE_M,
            ],
            sky: [SKY_RGB[0], SKY_RGB[1], SKY_RGB[2], 1.0],
        };
        queue.write_buffer(&self.globals, 0, bytemuck::bytes_of(&globals));
    }

    fn create_targets(&self, device: &wgpu::Device, size: (u32, u32)) -> Targets {
        let texture = |label, format| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size: wgpu::Extent3d {
                        width: size.0,
                        height: size.1,
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: 1,
                    sample_count: SAMPLE_COUNT,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&wgpu::TextureViewDescriptor::default())
        };
        Targets {
            size,
            msaa: texture("msaa colour", self.format),
            depth: texture("depth", DEPTH_FORMAT),
        }
    }

    fn draw_parts(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_vertex_buffer(0, self.vertices.slice(..));
        pass.set_vertex_buffer(1, self.instances.slice(..));
        for (i, &mesh) in self.drawn.iter().enumerate() {
            let i = i as u32;
            pass.draw(self.mesh_ranges[mesh].clone(), i..i + 1);
        }
    }

    /// Records the frame into `encoder`, resolving into `view` (of the size given to `prepare`).
    pub fn render(&self, encoder: &mut wgpu::CommandEncoder, view: &wgpu::TextureView) {
        let Some(targets) = &self.targets else {
            return;
        };
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("shadow pass"),
                color_attachments: &[],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &self.shadow_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(&self.shadow_pipeline);
            pass.set_bind_group(0, &self.globals_group, &[]);
            self.draw_parts(&mut pass);
        }
        let [r, g, b] = SKY_RGB.map(f64::from);
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("scene pass"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &targets.msaa,
                depth_slice: None,
                resolve_target: Some(view),
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a: 1.0 }),
                    store: wgpu::StoreOp::Discard,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &targets.depth,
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
        pass.set_bind_group(0, &self.globals_group, &[]);
        pass.set_bind_group(1, &self.shadow_group, &[]);
        // Parts first, so the depth test spares the floor's shading under them.
        pass.set_pipeline(&self.mesh_pipeline);
        self.draw_parts(&mut pass);
        pass.set_pipeline(&self.ground_pipeline);
        pass.draw(0..6, 0..1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every WGSL file in `shaders/` parses and validates through naga.
    #[test]
    fn every_wgsl_file_validates() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
        let mut n = 0;
        for entry in std::fs::read_dir(&dir).expect("shaders/ exists") {
            let path = entry.expect("readable entry").path();
            if path.extension().is_none_or(|e| e != "wgsl") {
                continue;
            }
            let src = std::fs::read_to_string(&path).expect("readable WGSL");
            let module = naga::front::wgsl::parse_str(&src)
                .unwrap_or_else(|e| panic!("{}: {}", path.display(), e.emit_to_string(&src)));
            naga::valid::Validator::new(
                naga::valid::ValidationFlags::all(),
                naga::valid::Capabilities::all(),
            )
            .validate(&module)
            .unwrap_or_else(|e| panic!("{}: {e:?}", path.display()));
            n += 1;
        }
        assert!(n >= 1, "no WGSL found in {}", dir.display());
    }

    #[test]
    fn toe_colour_goes_from_swing_to_stance_with_load() {
        let air = part_colour(PartKind::Toe, Some(Leg::LF), 0.0);
        let loaded = part_colour(PartKind::Toe, Some(Leg::LF), 10.0);
        assert!(air[2] > air[0], "a toe in the air is blue: {air:?}");
        assert!(loaded[0] > loaded[2], "a loaded toe is red: {loaded:?}");
        let half = part_colour(PartKind::Toe, Some(Leg::LF), FULL_LOAD_N / 2.0);
        assert!(half[0] > air[0] && half[0] < loaded[0]);
    }
}
