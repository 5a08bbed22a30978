//! The window surface: its format and present mode, chosen once per window.

use anyhow::{Context, Result};

use crate::render::offscreen::Gpu;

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
    Ok(wgpu::SurfaceConfiguration {
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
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
