//! The window surface: its format and present mode, chosen once per window; presenting a frame
//! to it and reading a frame back for a screenshot or a clip.

use anyhow::{Context, Result};
use web_time::Instant;

use super::App;
use super::ui::compose::{EguiFrame, ms_since};

use crate::render::offscreen::{Gpu, Image, OffscreenTarget, Readback};

/// On a software adapter (lavapipe, typically under Xvfb, with no vsync to wait for) Immediate:
/// FIFO and Mailbox there both made frames take 150–160 ms instead of 85 ms at 1280×720.
/// Otherwise Mailbox where offered (no tearing, never blocks), else FIFO (vsync).
fn present_mode(caps: &wgpu::SurfaceCapabilities, gpu: &Gpu) -> wgpu::PresentMode {
    let has = |m| caps.present_modes.contains(&m);
    let software = gpu.adapter.get_info().device_type == wgpu::DeviceType::Cpu;
    if software && has(wgpu::PresentMode::Immediate) {
        wgpu::PresentMode::Immediate
    } else if has(wgpu::PresentMode::Mailbox) {
        wgpu::PresentMode::Mailbox
    } else {
        wgpu::PresentMode::Fifo
    }
}

/// The window surface's configuration at `size`: an 8-bit format (egui's colours and the scene's
/// come out as on the offscreen path's sRGB target), and the present mode [`present_mode`] picks.
pub(super) fn surface_config(
    surface: &wgpu::Surface<'_>,
    gpu: &Gpu,
    size: winit::dpi::PhysicalSize<u32>,
) -> Result<wgpu::SurfaceConfiguration> {
    let caps = surface.get_capabilities(&gpu.adapter);
    // egui blends in gamma space either way; into a non-sRGB target its shader skips a
    // gamma-to-linear `pow` per pixel that the sRGB target's encode then undoes, the same bytes
    // for a third of the fill cost on a software rasteriser.
    let eight_bit = |f: &wgpu::TextureFormat| {
        matches!(
            f,
            wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Rgba8Unorm
        )
    };
    let format = caps
        .formats
        .iter()
        .copied()
        .find(eight_bit)
        .or_else(|| {
            caps.formats
                .iter()
                .copied()
                .find(wgpu::TextureFormat::is_srgb)
        })
        .or(caps.formats.first().copied())
        .context("the surface supports no format")?;
    // Copies out, where the surface allows them, let the record button and screenshots read
    // the frame the window shows instead of painting it a second time.
    let copy_src = caps.usages & wgpu::TextureUsages::COPY_SRC;
    Ok(wgpu::SurfaceConfiguration {
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | copy_src,
        format,
        width: size.width.max(1),
        height: size.height.max(1),
        present_mode: present_mode(&caps, gpu),
        desired_maximum_frame_latency: 2,
        alpha_mode: caps
            .alpha_modes
            .first()
            .copied()
            .unwrap_or(wgpu::CompositeAlphaMode::Auto),
        view_formats: vec![],
        color_space: wgpu::SurfaceColorSpace::Auto,
    })
}

impl super::Gfx {
    /// The surface texture's pixels as painted, where the surface allows copies out (`None`
    /// elsewhere: the caller paints the frame again offscreen).
    pub(super) fn read_surface(&mut self, texture: &wgpu::Texture) -> Option<Image> {
        use wgpu::TextureFormat as F;
        let bgra = match self.config.format {
            F::Bgra8Unorm | F::Bgra8UnormSrgb => true,
            F::Rgba8Unorm | F::Rgba8UnormSrgb => false,
            _ => return None,
        };
        if !self.config.usage.contains(wgpu::TextureUsages::COPY_SRC) {
            return None;
        }
        let size = (self.config.width, self.config.height);
        let device = &self.gpu.device;
        let readback = match &self.surface_readback {
            Some(r) if r.size() == size => self.surface_readback.as_ref()?,
            _ => self
                .surface_readback
                .insert(Readback::new(device, size, bgra)),
        };
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("surface readback"),
        });
        readback.copy_from(&mut encoder, texture);
        self.gpu.queue.submit([encoder.finish()]);
        Some(readback.read(device))
    }
}

impl App {
    /// Paints the frame to the window's surface, recovering from a lost or outdated surface and
    /// skipping a minimised (0×0) window. Returns the milliseconds spent acquiring the surface,
    /// painting egui into it and presenting it; with `read`, also the frame as shown, read back
    /// from the surface where it allows copies out, and the milliseconds that took.
    pub(super) fn present(
        &mut self,
        frame: &EguiFrame,
        read: bool,
    ) -> ([f64; 3], f64, Option<Image>) {
        let mut ms = [0.0; 3];
        let Some(gfx) = &mut self.gfx else {
            return (ms, 0.0, None);
        };
        if gfx.config.width == 0 || gfx.config.height == 0 {
            return (ms, 0.0, None);
        }
        let clock = Instant::now();
        let texture = match gfx.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                gfx.surface.configure(&gfx.gpu.device, &gfx.config);
                gfx.window.request_redraw();
                return (ms, 0.0, None);
            }
            _ => {
                gfx.window.request_redraw();
                return (ms, 0.0, None);
            }
        };
        ms[0] = ms_since(clock);
        let clock = Instant::now();
        let view = texture
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        gfx.compositor
            .paint(&gfx.gpu.device, &gfx.gpu.queue, &view, frame);
        if gfx.compositor.sync_parts {
            let _ = gfx.gpu.device.poll(wgpu::PollType::wait_indefinitely());
        }
        ms[1] = ms_since(clock);
        let clock = Instant::now();
        let shown = read.then(|| gfx.read_surface(&texture.texture)).flatten();
        let read_ms = ms_since(clock);
        let clock = Instant::now();
        gfx.window.pre_present_notify();
        gfx.gpu.queue.present(texture);
        ms[2] = ms_since(clock);
        (ms, read_ms, shown)
    }

    /// Writes the frame as PNG: `shown` (read from the surface), or else the same frame painted
    /// into an offscreen twin of the surface: exactly what the window shows.
    pub(super) fn screenshot(
        &mut self,
        frame: &EguiFrame,
        shown: Option<Image>,
        path: &std::path::Path,
    ) -> Result<()> {
        match shown {
            Some(image) => image.save_png(path)?,
            None => self.read_frame(frame)?.save_png(path)?,
        }
        Ok(())
    }

    /// The frame as the window shows it, read back through an offscreen twin of the surface.
    pub(super) fn read_frame(&mut self, frame: &EguiFrame) -> Result<Image> {
        let gfx = self.gfx.as_mut().context("no window")?;
        let target =
            OffscreenTarget::with_format(&gfx.gpu.device, frame.size_px, gfx.config.format)
                .with_context(|| format!("screenshots of a {:?} surface", gfx.config.format))?;
        Ok(gfx.compositor.paint_and_read(&gfx.gpu, &target, frame))
    }
}
