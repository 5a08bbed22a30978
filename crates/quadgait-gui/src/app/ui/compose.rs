//! Composites a frame: the 3D scene rendered into a texture that egui shows in its central panel,
//! then egui's panels painted over any target view — the window's surface or an offscreen texture.
//! The app, its screenshots and `quadgait capture` (without `--no-ui`) all go through here, so a
//! screenshot is the frame the window shows.

use crate::render::offscreen::{Gpu, Image, OFFSCREEN_FORMAT, OffscreenTarget};
use crate::render::{Frame, Renderer};
use quadgait_core::model::Robot;

use super::underlay::{Underlay, UnderlayPass};
use super::{Action, UiState};

/// The scene renderer and egui's renderer, for one output format.
pub struct Compositor {
    /// egui's wgpu renderer.
    pub egui: egui_wgpu::Renderer,
    /// The robot scene.
    pub scene: Renderer,
    scene_target: Option<OffscreenTarget>,
    /// How a plain 8-bit target (the window) reads the scene's sRGB texels: through a plain view
    /// of them (`Some(false)`), or decoded and encoded again by the underlay's shader where the
    /// device has no such views (`Some(true)`, WebGL2); `None` for an sRGB target.
    scene_encode: Option<bool>,
    /// The scene and the plots' data images, drawn under egui's shapes.
    underlay: UnderlayPass,
    /// The target stores sRGB-encoded texels (the offscreen capture) rather than the window's
    /// plain 8-bit values: the clear colour is given linear there.
    output_srgb: bool,
    /// Wait for the GPU after each part of a frame, so [`BuildTimes`] count the rasterising of
    /// each part where it happens (a frame-time report); off, the parts overlap as they may.
    pub sync_parts: bool,
}

/// Where the time of building a frame went, milliseconds of wall time on this thread.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BuildTimes {
    /// egui's pass over the panels and plots (layout, widgets, the plots' shapes).
    pub ui_ms: f64,
    /// Turning egui's shapes into triangles.
    pub tessellate_ms: f64,
    /// Rendering the 3D scene into its texture.
    pub scene_ms: f64,
    /// Uploading egui's texture changes.
    pub upload_ms: f64,
}

/// One frame of egui, ready to paint.
pub struct EguiFrame {
    /// Where the time of building it went.
    pub times: BuildTimes,
    /// Triangles.
    pub primitives: Vec<egui::ClippedPrimitive>,
    /// Texture changes.
    pub textures: egui::TexturesDelta,
    /// Size in physical pixels.
    pub size_px: (u32, u32),
    /// Pixels per point.
    pub pixels_per_point: f32,
    /// The panels' colour, which the target is cleared to: the panels paint no fill of their own.
    pub background: egui::Color32,
    /// Pixels drawn before egui's shapes: the 3D view, the plots' data.
    pub underlays: Vec<Underlay>,
}

impl Compositor {
    /// Renderers for views of `output_format` on `gpu`.
    pub fn new(gpu: &Gpu, output_format: wgpu::TextureFormat, robot: &Robot) -> Self {
        let device = &gpu.device;
        let view_formats = gpu
            .adapter
            .get_downlevel_capabilities()
            .flags
            .contains(wgpu::DownlevelFlags::VIEW_FORMATS);
        let scene_raw = !output_format.is_srgb();
        Compositor {
            egui: egui_wgpu::Renderer::new(
                device,
                output_format,
                egui_wgpu::RendererOptions {
                    msaa_samples: 1,
                    depth_stencil_format: None,
                    // Dithering hides banding in gradients the panels do not have; kept where
                    // the offscreen capture (sRGB) has always used it, so its PNGs stay as they
                    // were, and left out of the window's per-pixel cost.
                    dithering: output_format.is_srgb(),
                    predictable_texture_filtering: false,
                },
            ),
            scene: Renderer::new(device, OFFSCREEN_FORMAT, robot),
            scene_target: None,
            scene_encode: scene_raw.then_some(!view_formats),
            underlay: UnderlayPass::new(device, output_format),
            output_srgb: output_format.is_srgb(),
            sync_parts: false,
        }
    }

    /// Renders the scene at `size_px` into the texture its underlay shows.
    pub fn render_scene(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        size_px: (u32, u32),
        frame: &Frame<'_>,
    ) {
        let size_px = (size_px.0.max(1), size_px.1.max(1));
        if self
            .scene_target
            .as_ref()
            .is_none_or(|t| t.size() != size_px)
        {
            self.scene_target = Some(self.new_scene_target(device, size_px));
        }
        let Some(target) = &self.scene_target else {
            return;
        };
        self.scene.draw_to(device, queue, target, frame, false);
    }

    /// A scene target of `size_px`, shown through the underlay.
    fn new_scene_target(&mut self, device: &wgpu::Device, size_px: (u32, u32)) -> OffscreenTarget {
        let target = match self.scene_encode {
            Some(false) => OffscreenTarget::with_raw_view(device, size_px),
            _ => OffscreenTarget::new(device, size_px),
        };
        let view = target.raw_view().unwrap_or(target.view());
        self.underlay
            .set_scene(device, view, self.scene_encode == Some(true));
        target
    }

    /// Runs the panels for one frame at `size_px`, renders the 3D scene at the size they gave
    /// its view, and uploads the frame's textures: the frame sequence of the window and of the
    /// offscreen capture alike. Paint the frame (any number of times), then [`Self::finish`] it.
    pub fn prepare_frame(
        &mut self,
        gpu: &Gpu,
        ctx: &egui::Context,
        raw: egui::RawInput,
        state: &mut UiState,
        size_px: (u32, u32),
    ) -> (EguiFrame, Vec<Action>, egui::PlatformOutput) {
        let (mut frame, actions, platform) = run_ui(ctx, raw, state, true, size_px);
        let clock = web_time::Instant::now();
        if let Some(snapshot) = state.snapshot.clone() {
            let scene = Frame {
                snapshot: &snapshot,
                camera: state.camera,
            };
            self.render_scene(&gpu.device, &gpu.queue, state.view_px, &scene);
            if self.sync_parts {
                let _ = gpu.device.poll(wgpu::PollType::wait_indefinitely());
            }
        }
        frame.times.scene_ms = ms_since(clock);
        let clock = web_time::Instant::now();
        self.upload_textures(&gpu.device, &gpu.queue, &frame);
        self.underlay
            .upload(&gpu.device, &gpu.queue, &frame.underlays);
        frame.times.upload_ms = ms_since(clock);
        (frame, actions, platform)
    }

    /// Paints `frame` into `target` and reads it back: a screenshot of exactly that frame.
    pub fn paint_and_read(
        &mut self,
        gpu: &Gpu,
        target: &OffscreenTarget,
        frame: &EguiFrame,
    ) -> Image {
        self.paint(&gpu.device, &gpu.queue, target.view(), frame);
        let mut encoder = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("readback"),
            });
        target.copy_to_readback(&mut encoder);
        gpu.queue.submit([encoder.finish()]);
        target.read(&gpu.device)
    }

    /// Uploads the frame's texture changes (fonts, images). Call once per frame, before painting
    /// it, even when it is not painted (a minimised window), so no change is lost.
    pub fn upload_textures(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        frame: &EguiFrame,
    ) {
        for (id, deltas) in &frame.textures.set {
            for delta in deltas {
                self.egui.update_texture(device, queue, *id, delta);
            }
        }
    }

    /// Paints `frame` (textures uploaded) into `view`, cleared first; may be called more than
    /// once per frame (the window, then its screenshot twin).
    pub fn paint(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        view: &wgpu::TextureView,
        frame: &EguiFrame,
    ) {
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [frame.size_px.0, frame.size_px.1],
            pixels_per_point: frame.pixels_per_point,
        };
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("egui"),
        });
        let extra =
            self.egui
                .update_buffers(device, queue, &mut encoder, &frame.primitives, &screen);
        {
            let mut pass = encoder
                .begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("egui pass"),
                    color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                        view,
                        depth_slice: None,
                        resolve_target: None,
                        ops: wgpu::Operations {
                            load: wgpu::LoadOp::Clear(self.clear_colour(frame.background)),
                            store: wgpu::StoreOp::Store,
                        },
                    })],
                    depth_stencil_attachment: None,
                    timestamp_writes: None,
                    occlusion_query_set: None,
                    multiview_mask: None,
                })
                .forget_lifetime();
            self.underlay
                .draw(&mut pass, &frame.underlays, frame.size_px);
            self.egui.render(&mut pass, &frame.primitives, &screen);
        }
        queue.submit(extra.into_iter().chain([encoder.finish()]));
    }

    /// `colour` as the clear value of this compositor's target: linear for an sRGB target, the
    /// 8-bit values themselves for the window's plain one (where egui writes gamma values).
    fn clear_colour(&self, colour: egui::Color32) -> wgpu::Color {
        let [r, g, b, a] = if self.output_srgb {
            egui::Rgba::from(colour).to_array()
        } else {
            colour.to_normalized_gamma_f32()
        };
        wgpu::Color {
            r: r.into(),
            g: g.into(),
            b: b.into(),
            a: a.into(),
        }
    }

    /// Ends a frame: frees the textures egui no longer needs, and marks its changes handled.
    pub fn finish(&mut self, mut frame: EguiFrame) {
        for id in &frame.textures.free {
            self.egui.free_texture(id);
        }
        frame.textures.clear();
    }
}

/// Runs one egui pass of the panels at `size_px` and returns it tessellated, with the actions.
pub fn run_ui(
    ctx: &egui::Context,
    raw: egui::RawInput,
    state: &mut UiState,
    with_scene: bool,
    size_px: (u32, u32),
) -> (EguiFrame, Vec<Action>, egui::PlatformOutput) {
    let mut actions = Vec::new();
    let clock = web_time::Instant::now();
    let output = ctx.run_ui(raw, |ui| actions = state.show(ui, with_scene));
    let ui_ms = ms_since(clock);
    let ppp = output.pixels_per_point;
    let clock = web_time::Instant::now();
    let primitives = ctx.tessellate(output.shapes, ppp);
    let tessellate_ms = ms_since(clock);
    (
        EguiFrame {
            times: BuildTimes {
                ui_ms,
                tessellate_ms,
                ..BuildTimes::default()
            },
            primitives,
            textures: output.textures_delta,
            size_px,
            pixels_per_point: ppp,
            background: ctx.global_style().visuals.panel_fill,
            underlays: std::mem::take(&mut state.underlays),
        },
        actions,
        output.platform_output,
    )
}

/// Milliseconds since `clock`.
pub fn ms_since(clock: web_time::Instant) -> f64 {
    clock.elapsed().as_secs_f64() * 1e3
}

/// A headless raw input for a screen of `size_px` at 1 pixel per point.
pub fn headless_input(size_px: (u32, u32), time_s: f64) -> egui::RawInput {
    egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(
            egui::Pos2::ZERO,
            egui::vec2(size_px.0 as f32, size_px.1 as f32),
        )),
        time: Some(time_s),
        ..Default::default()
    }
}

/// Draws the whole app frame (panels and 3D view) for `state` offscreen and reads it back:
/// `quadgait capture` without `--no-ui`. Two egui passes: the first lays the panels out and
/// tells the 3D view its size.
pub fn draw_ui_offscreen(
    gpu: &Gpu,
    compositor: &mut Compositor,
    ctx: &egui::Context,
    state: &mut UiState,
    size_px: (u32, u32),
) -> Image {
    let target = OffscreenTarget::new(&gpu.device, size_px);
    let (first, _, _) =
        compositor.prepare_frame(gpu, ctx, headless_input(size_px, 0.0), state, size_px);
    compositor.finish(first);
    let (frame, _, _) =
        compositor.prepare_frame(gpu, ctx, headless_input(size_px, 0.1), state, size_px);
    let image = compositor.paint_and_read(gpu, &target, &frame);
    compositor.finish(frame);
    image
}
