//! The wgpu renderer of the robot scene. Owns the long-lived GPU objects — pipelines, the STL
//! meshes uploaded once, the shadow map — and, apart from them, the per-frame data written by
//! [`Renderer::prepare`] from a [`Snapshot`] and a [`Camera`]. It draws into any `TextureView` of
//! its target format: the window's 3D panel and the offscreen capture go through the same
//! [`Renderer::render`].
//!
//! One light and four short passes, shaped by what a software rasteriser (lavapipe, in CI and on
//! machines without a GPU) pays for:
//! 1. depth-only from the light into a 1024² shadow map fitted around the robot;
//! 2. the floor, one sample per pixel, straight into the target: its grid lines are anti-aliased
//!    analytically (`fwidth`), so MSAA would add nothing there; only the square around the robot
//!    where its shadow can fall samples the shadow map;
//! 3. the robot and the floor behind it at 4× MSAA, only inside the robot's projected bounding
//!    rectangle — every geometric edge in the frame is in there;
//! 4. that rectangle, resolved, copied into the target.
//!
//! Measured at 1280×720 on lavapipe (2 cores): one 4× MSAA pass over the whole frame with the
//! shadow lookup everywhere took 80 ms; this takes a third of that (see `bench --render`).

pub mod camera;
pub mod offscreen;
mod passes;
mod pipelines;

pub use pipelines::texel_source_layout;

use std::ops::Range;

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3};
use wgpu::util::DeviceExt;

use quadgait_core::model::mesh::TriMesh;
use quadgait_core::model::{Leg, PartKind, Robot};
use quadgait_core::sim::Snapshot;

pub use camera::{Camera, CameraPreset};
use pipelines::{BindLayouts, Pipelines, shadow_map};

/// The scene's WGSL, validated by naga in a unit test.
pub const SCENE_WGSL: &str = include_str!("../../../../shaders/scene.wgsl");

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

/// Colour of a part in linear RGB. Each leg is drawn in its own colour, the one the plots, the
/// footfall diagram and the charts give it ([`quadgait_run::style::LEG_RGB`]: LF red, LH green,
/// RF blue, RH amber), the thigh darker than the shank; each toe in its leg's colour from dark (in
/// the air) to full (carrying [`FULL_LOAD_N`]), so stance and swing read at a glance without a
/// second colour scheme. The body is teal and the weight purple, colours no leg or gait uses.
pub fn part_colour(kind: PartKind, leg: Option<Leg>, normal_force_n: f64) -> [f32; 3] {
    let leg_rgb = leg_linear_rgb(leg.unwrap_or(Leg::LF));
    let shade = |k: f32| leg_rgb.map(|c| c * k);
    match kind {
        PartKind::Body => [0.02, 0.36, 0.40],
        PartKind::Weight => [0.45, 0.18, 0.65],
        PartKind::Thigh => shade(0.55),
        PartKind::Shank => shade(1.0),
        PartKind::Sensor => shade(0.75),
        PartKind::Toe => {
            let load = (normal_force_n / FULL_LOAD_N).clamp(0.0, 1.0) as f32;
            shade(0.25 + 0.75 * load)
        }
    }
}

/// A leg's plot colour in linear RGB (the scene shades in linear light; the plots are sRGB).
pub fn leg_linear_rgb(leg: Leg) -> [f32; 3] {
    let i = Leg::ALL.iter().position(|&l| l == leg).unwrap_or(0);
    quadgait_run::style::LEG_RGB[i].map(|c| {
        let c = f32::from(c) / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    })
}

/// A flat-shaded vertex: position and face normal. Keep in sync with the vertex inputs of
/// `shaders/scene.wgsl` (locations 0–1 of `vs_mesh`) and the vertex layout in `pipelines.rs`.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Vertex {
    position: [f32; 3],
    normal: [f32; 3],
}

/// One drawn part: its model matrix and colour. Keep in sync with `struct Instance` in
/// `shaders/scene.wgsl` (locations 2–6) and the instance layout in `pipelines.rs`.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Instance {
    model: [[f32; 4]; 4],
    colour: [f32; 4],
}

/// The frame's uniforms. Keep in sync with `struct Globals` in `shaders/scene.wgsl` (field order
/// and padding).
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Globals {
    view_proj: [[f32; 4]; 4],
    light_view_proj: [[f32; 4]; 4],
    camera_pos: [f32; 4],
    light_dir: [f32; 4],
    ground: [f32; 4],
    sky: [f32; 4],
    square: [f32; 4],
    rect: [f32; 4],
}

/// What one frame shows.
#[derive(Clone, Copy, Debug)]
pub struct Frame<'a> {
    /// The robot's state.
    pub snapshot: &'a Snapshot,
    /// Where it is seen from.
    pub camera: Camera,
}

/// The MSAA rectangle's textures, sized to the (rounded-up) rectangle.
struct RectTargets {
    size: (u32, u32),
    msaa: wgpu::TextureView,
    depth: wgpu::TextureView,
    resolved: wgpu::TextureView,
    blit_group: wgpu::BindGroup,
}

/// MSAA rectangle sizes are rounded up to this many pixels, so its textures are not re-made
/// every frame as the robot moves.
const RECT_QUANTUM_PX: u32 = 64;
/// Slack around the projected bounding box, pixels (MSAA edge samples).
const RECT_MARGIN_PX: f32 = 2.0;

/// A rectangle of the frame in pixels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PixelRect {
    /// Left.
    pub x0: u32,
    /// Top.
    pub y0: u32,
    /// Width.
    pub w: u32,
    /// Height.
    pub h: u32,
}

/// The scene renderer; see the module docs.
pub struct Renderer {
    format: wgpu::TextureFormat,
    pipelines: Pipelines,
    blit_layout: wgpu::BindGroupLayout,
    vertices: wgpu::Buffer,
    /// Vertex range of each mesh, indexed like [`PartKind::ALL`].
    mesh_ranges: [Range<u32>; 6],
    /// Bounding box of each mesh in its own frame.
    mesh_bounds: [(Vec3, Vec3); 6],
    instances: wgpu::Buffer,
    /// Mesh index of each instance written by the last `prepare`.
    drawn: Vec<usize>,
    /// Globals of the whole frame and of the MSAA rectangle (its sub-frustum).
    globals: wgpu::Buffer,
    globals_group: wgpu::BindGroup,
    rect_globals: wgpu::Buffer,
    rect_globals_group: wgpu::BindGroup,
    shadow_view: wgpu::TextureView,
    shadow_group: wgpu::BindGroup,
    rect_targets: Option<RectTargets>,
    /// The frame size and MSAA rectangle of the last `prepare`.
    frame_size: Option<(u32, u32)>,
    rect: Option<PixelRect>,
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
        let layouts = BindLayouts::new(device);
        let pipelines = Pipelines::new(device, format, &layouts);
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
        let mesh_bounds: [(Vec3, Vec3); 6] = std::array::from_fn(|i| robot.meshes[i].aabb());
        let uniform = |label| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: std::mem::size_of::<Globals>() as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        };
        let globals = uniform("globals");
        let rect_globals = uniform("MSAA rectangle globals");

        let globals_group_of = |buffer: &wgpu::Buffer| {
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("globals"),
                layout: &layouts.globals,
                entries: &[wgpu::BindGroupEntry {
                    binding: 0,
                    resource: buffer.as_entire_binding(),
                }],
            })
        };
        let globals_group = globals_group_of(&globals);
        let rect_globals_group = globals_group_of(&rect_globals);
        let (shadow_view, shadow_group) = shadow_map(device, &layouts.shadow);

        Renderer {
            format,
            pipelines,
            blit_layout: layouts.blit,
            vertices,
            mesh_ranges,
            mesh_bounds,
            instances,
            drawn: Vec::new(),
            globals,
            globals_group,
            rect_globals,
            rect_globals_group,
            shadow_view,
            shadow_group,
            rect_targets: None,
            frame_size: None,
            rect: None,
        }
    }

    /// The format of the views this renderer draws into.
    pub fn format(&self) -> wgpu::TextureFormat {
        self.format
    }

    /// Triangles drawn per frame: the parts twice (shadow pass and MSAA pass), the floor three
    /// times (whole, shadowed square, behind the robot) and the blit's one.
    pub fn triangles_per_frame(&self) -> u32 {
        let parts: u32 = self
            .drawn
            .iter()
            .map(|&m| self.mesh_ranges[m].len() as u32 / 3)
            .sum();
        2 * parts + 6 + 1
    }

    /// The MSAA rectangle of the last `prepare` (`None`: the robot is out of view).
    pub fn msaa_rect(&self) -> Option<PixelRect> {
        self.rect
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
        self.frame_size = Some(size);
        let snap = frame.snapshot;
        self.write_instances(queue, snap);
        let view_proj = frame.camera.view_proj(size.0 as f32 / size.1 as f32);
        self.rect = self.robot_rect(snap, view_proj, size);
        let rect = self.rect.unwrap_or(PixelRect {
            x0: 0,
            y0: 0,
            w: size.0,
            h: size.1,
        });
        let mut globals = scene_globals(frame, view_proj, rect);
        queue.write_buffer(&self.globals, 0, bytemuck::bytes_of(&globals));
        globals.view_proj = (sub_frustum(rect, size) * view_proj).to_cols_array_2d();
        queue.write_buffer(&self.rect_globals, 0, bytemuck::bytes_of(&globals));
        if self.rect.is_some()
            && self
                .rect_targets
                .as_ref()
                .is_none_or(|t| t.size != (rect.w, rect.h))
        {
            self.rect_targets = Some(self.create_rect_targets(device, (rect.w, rect.h)));
        }
    }

    /// Each part's pose and colour (toes by their load) as an instance, and which mesh it draws.
    fn write_instances(&mut self, queue: &wgpu::Queue, snap: &Snapshot) {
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
    }

    /// The robot's bounding box projected to the frame, with a margin, rounded up to
    /// [`RECT_QUANTUM_PX`] and kept inside the frame; the whole frame if a corner is behind the
    /// camera; `None` if the robot is entirely out of view.
    fn robot_rect(&self, snap: &Snapshot, view_proj: Mat4, size: (u32, u32)) -> Option<PixelRect> {
        let (w, h) = (size.0 as f32, size.1 as f32);
        let mut lo = glam::Vec2::splat(f32::MAX);
        let mut hi = glam::Vec2::splat(f32::MIN);
        for (part, &mesh) in snap.parts.iter().zip(&self.drawn) {
            let (a, b) = self.mesh_bounds[mesh];
            for i in 0..8 {
                let c = Vec3::new(
                    if i & 1 == 0 { a.x } else { b.x },
                    if i & 2 == 0 { a.y } else { b.y },
                    if i & 4 == 0 { a.z } else { b.z },
                );
                let clip = view_proj * part.pose.transform_point3(c).extend(1.0);
                if clip.w <= 1e-4 {
                    return Some(PixelRect {
                        x0: 0,
                        y0: 0,
                        w: size.0,
                        h: size.1,
                    });
                }
                let px = glam::Vec2::new(
                    (clip.x / clip.w * 0.5 + 0.5) * w,
                    (0.5 - clip.y / clip.w * 0.5) * h,
                );
                lo = lo.min(px);
                hi = hi.max(px);
            }
        }
        let lo = (lo - RECT_MARGIN_PX).max(glam::Vec2::ZERO);
        let hi = (hi + RECT_MARGIN_PX).min(glam::Vec2::new(w, h));
        if hi.x <= lo.x || hi.y <= lo.y {
            return None;
        }
        let fit = |lo: f32, hi: f32, limit: u32| {
            let want = (hi.ceil() - lo.floor()) as u32;
            let len = want.next_multiple_of(RECT_QUANTUM_PX).min(limit);
            let start = (lo.floor() as u32).saturating_sub((len - want.min(len)) / 2);
            (start.min(limit - len), len)
        };
        let (x0, rw) = fit(lo.x, hi.x, size.0);
        let (y0, rh) = fit(lo.y, hi.y, size.1);
        Some(PixelRect {
            x0,
            y0,
            w: rw,
            h: rh,
        })
    }

    fn create_rect_targets(&self, device: &wgpu::Device, size: (u32, u32)) -> RectTargets {
        let texture = |label, format, samples, usage| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size: wgpu::Extent3d {
                        width: size.0,
                        height: size.1,
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: 1,
                    sample_count: samples,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage,
                    view_formats: &[],
                })
                .create_view(&wgpu::TextureViewDescriptor::default())
        };
        let attach = wgpu::TextureUsages::RENDER_ATTACHMENT;
        let resolved = texture(
            "MSAA rectangle, resolved",
            self.format,
            1,
            attach | wgpu::TextureUsages::TEXTURE_BINDING,
        );
        let blit_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("blit source"),
            layout: &self.blit_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::TextureView(&resolved),
            }],
        });
        RectTargets {
            size,
            msaa: texture("MSAA rectangle", self.format, SAMPLE_COUNT, attach),
            depth: texture("MSAA rectangle depth", DEPTH_FORMAT, SAMPLE_COUNT, attach),
            resolved,
            blit_group,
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

    /// Draws `frame` into `target`: prepare, record, submit; with `read_back`, also the copy to
    /// the target's readback buffer in the same submission. The app's 3D view and the scene-only
    /// capture both draw so.
    pub fn draw_to(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        target: &offscreen::OffscreenTarget,
        frame: &Frame<'_>,
        read_back: bool,
    ) {
        self.prepare(device, queue, target.size(), frame);
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("scene"),
        });
        self.render(&mut encoder, target.view());
        if read_back {
            target.copy_to_readback(&mut encoder);
        }
        queue.submit([encoder.finish()]);
    }

    /// Records the frame into `encoder`, drawing into `view` (of the size given to `prepare`):
    /// the shadow map, the floor, and the robot in its MSAA rectangle blitted over the floor.
    pub fn render(&self, encoder: &mut wgpu::CommandEncoder, view: &wgpu::TextureView) {
        let Some(frame_size) = self.frame_size else {
            return;
        };
        self.shadow_pass(encoder);
        self.floor_pass(encoder, view);
        let (Some(rect), Some(targets)) = (self.rect, &self.rect_targets) else {
            return;
        };
        if targets.size != (rect.w, rect.h)
            || rect.x0 + rect.w > frame_size.0
            || rect.y0 + rect.h > frame_size.1
        {
            return;
        }
        self.robot_pass(encoder, targets);
        self.blit_pass(encoder, view, rect, targets);
    }
}

/// The frame's uniforms: the camera, the light and its shadow map's square (following the
/// robot), the floor, the sky, and the MSAA rectangle `rect`.
fn scene_globals(frame: &Frame<'_>, view_proj: Mat4, rect: PixelRect) -> Globals {
    let (cam, snap) = (frame.camera, frame.snapshot);
    let light = LIGHT_DIR.normalize();
    let centre = Vec3::new(snap.body_position_m.x, snap.body_position_m.y, 0.05);
    let light_view = glam::camera::rh::view::look_at_mat4(centre + light * 2.0, centre, Vec3::X);
    let e = SHADOW_HALF_EXTENT_M;
    let light_proj = glam::camera::rh::proj::directx::orthographic(-e, e, -e, e, 0.5, 4.0);
    // Shadows fall from the parts (≤ 0.15 m up) away from the light: the shadowed square is the
    // shadow map's square, shifted along the light's ground direction.
    let shift = -Vec3::new(light.x, light.y, 0.0) / light.z * 0.08;
    let eye = cam.eye_m();
    Globals {
        view_proj: view_proj.to_cols_array_2d(),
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
        square: [
            centre.x + shift.x,
            centre.y + shift.y,
            SHADOW_HALF_EXTENT_M,
            0.0,
        ],
        rect: [rect.x0 as f32, rect.y0 as f32, rect.w as f32, rect.h as f32],
    }
}

/// Clip-space transform taking the pixel rectangle `rect` of a `size` frame to the whole of
/// normalised device coordinates: the sub-frustum the MSAA rectangle is rendered with, so its
/// pixels line up exactly with the frame's.
pub fn sub_frustum(rect: PixelRect, size: (u32, u32)) -> Mat4 {
    let (w, h) = (size.0 as f32, size.1 as f32);
    let xl = 2.0 * rect.x0 as f32 / w - 1.0;
    let xr = 2.0 * (rect.x0 + rect.w) as f32 / w - 1.0;
    let yt = 1.0 - 2.0 * rect.y0 as f32 / h;
    let yb = 1.0 - 2.0 * (rect.y0 + rect.h) as f32 / h;
    Mat4::from_cols(
        glam::Vec4::new(2.0 / (xr - xl), 0.0, 0.0, 0.0),
        glam::Vec4::new(0.0, 2.0 / (yt - yb), 0.0, 0.0),
        glam::Vec4::Z,
        glam::Vec4::new(-(xl + xr) / (xr - xl), -(yt + yb) / (yt - yb), 0.0, 1.0),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every WGSL file in `shaders/` parses and validates through naga.
    #[test]
    fn every_wgsl_file_validates() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shaders");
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
    fn the_sub_frustum_maps_its_rectangle_onto_the_whole_viewport() {
        let size = (1280, 720);
        let rect = PixelRect {
            x0: 320,
            y0: 128,
            w: 448,
            h: 256,
        };
        let s = sub_frustum(rect, size);
        let ndc = |px: f32, py: f32| {
            glam::Vec2::new(
                2.0 * px / size.0 as f32 - 1.0,
                1.0 - 2.0 * py / size.1 as f32,
            )
        };
        let map = |p: glam::Vec2| s.project_point3(p.extend(0.5)).truncate();
        let tl = map(ndc(320.0, 128.0));
        let br = map(ndc(768.0, 384.0));
        assert!((tl - glam::Vec2::new(-1.0, 1.0)).length() < 1e-5, "{tl}");
        assert!((br - glam::Vec2::new(1.0, -1.0)).length() < 1e-5, "{br}");
        // Depth is untouched.
        assert!((s.project_point3(glam::Vec3::new(0.1, 0.2, 0.7)).z - 0.7).abs() < 1e-6);
    }

    #[test]
    fn toe_colour_goes_from_swing_to_stance_with_load_in_its_legs_colour() {
        for leg in Leg::ALL {
            let air = part_colour(PartKind::Toe, Some(leg), 0.0);
            let loaded = part_colour(PartKind::Toe, Some(leg), 10.0);
            let half = part_colour(PartKind::Toe, Some(leg), FULL_LOAD_N / 2.0);
            let sum = |c: [f32; 3]| c.iter().sum::<f32>();
            assert!(sum(air) < sum(half) && sum(half) < sum(loaded), "{leg:?}");
            let hue = |c: [f32; 3]| c.iter().map(|v| v / sum(c)).collect::<Vec<f32>>();
            for (a, b) in hue(air).iter().zip(hue(loaded)) {
                assert!((a - b).abs() < 1e-5, "{leg:?}: the toe keeps its leg's hue");
            }
            assert_eq!(
                part_colour(PartKind::Shank, Some(leg), 0.0),
                leg_linear_rgb(leg)
            );
        }
        assert_ne!(leg_linear_rgb(Leg::LF), leg_linear_rgb(Leg::RF));
    }
}
