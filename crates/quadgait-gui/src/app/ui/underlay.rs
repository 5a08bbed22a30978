//! Pixels put under egui's shapes: the 3D view and the plots' data images, each copied one texel
//! per pixel into its rectangle of the frame by a pipeline that blends nothing. egui's shader
//! turns every textured pixel from linear to gamma (a `pow` per channel), which on a software
//! rasteriser made the window's largest images its costliest shapes: the view and the plots took
//! about 30 ms of a 1280×720 frame on lavapipe; copied here they take a few.

use std::sync::Arc;

/// The underlay pass's shader.
const UNDERLAY_WGSL: &str = include_str!("../../../../../shaders/underlay.wgsl");

/// A rectangle of the frame, physical pixels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RectPx {
    /// Left edge.
    pub x: u32,
    /// Top edge.
    pub y: u32,
    /// Width.
    pub w: u32,
    /// Height.
    pub h: u32,
}

impl RectPx {
    /// `rect` (points) at `pixels_per_point`, rounded to whole pixels.
    pub fn from_points(rect: egui::Rect, pixels_per_point: f32) -> Self {
        let px = |v: f32| (v * pixels_per_point).round().max(0.0) as u32;
        let (x, y) = (px(rect.min.x), px(rect.min.y));
        RectPx {
            x,
            y,
            w: px(rect.max.x).saturating_sub(x),
            h: px(rect.max.y).saturating_sub(y),
        }
    }

    /// The part inside a frame of `size_px`, `None` if nothing is.
    fn clipped(self, size_px: (u32, u32)) -> Option<Self> {
        let w = self.w.min(size_px.0.saturating_sub(self.x));
        let h = self.h.min(size_px.1.saturating_sub(self.y));
        (w > 0 && h > 0).then_some(RectPx { w, h, ..self })
    }
}

/// What an underlay shows.
#[derive(Clone, Debug)]
pub enum UnderlaySource {
    /// The 3D view, as the compositor rendered it this frame.
    Scene,
    /// An image held in `slot`, uploaded again only when `version` changes.
    Image {
        /// Which of the compositor's image textures holds it.
        slot: usize,
        /// Changes whenever the image does.
        version: u64,
        /// Its pixels (sRGB-encoded, opaque).
        image: Arc<egui::ColorImage>,
    },
}

/// One rectangle of pixels under egui's shapes.
#[derive(Clone, Debug)]
pub struct Underlay {
    /// Where, in the frame.
    pub rect_px: RectPx,
    /// What.
    pub source: UnderlaySource,
}

/// An image slot's texture and what it holds.
struct Slot {
    version: u64,
    texture: wgpu::Texture,
    bind_group: wgpu::BindGroup,
}

/// The pipeline and textures that draw underlays into targets of one format.
pub struct UnderlayPass {
    pipeline: wgpu::RenderPipeline,
    /// `fs_encode`'s pipeline: an sRGB scene texture, read as linear, encoded into the target.
    encode_pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    /// Image textures are made in the target's own encoding, so their bytes reach it unchanged.
    image_format: wgpu::TextureFormat,
    slots: Vec<Option<Slot>>,
    scene: Option<wgpu::BindGroup>,
    /// Whether the scene is drawn through `encode_pipeline`.
    scene_encoded: bool,
}

impl UnderlayPass {
    /// A pass drawing into targets of `output_format`.
    pub fn new(device: &wgpu::Device, output_format: wgpu::TextureFormat) -> Self {
        let layout = crate::render::texel_source_layout(device, "underlay");
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("underlay"),
            source: wgpu::ShaderSource::Wgsl(UNDERLAY_WGSL.into()),
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("underlay"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let make_pipeline = |entry_point: &str| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("underlay"),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &shader,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: &[],
                },
                fragment: Some(wgpu::FragmentState {
                    module: &shader,
                    entry_point: Some(entry_point),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: output_format,
                        blend: None,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                primitive: wgpu::PrimitiveState::default(),
                depth_stencil: None,
                multisample: wgpu::MultisampleState::default(),
                multiview_mask: None,
                cache: None,
            })
        };
        let pipeline = make_pipeline("fs_main");
        let encode_pipeline = make_pipeline("fs_encode");
        let image_format = if output_format.is_srgb() {
            wgpu::TextureFormat::Rgba8UnormSrgb
        } else {
            wgpu::TextureFormat::Rgba8Unorm
        };
        UnderlayPass {
            pipeline,
            encode_pipeline,
            layout,
            image_format,
            slots: Vec::new(),
            scene: None,
            scene_encoded: false,
        }
    }

    /// Shows `view` (the scene's texture) wherever an underlay asks for the scene: copied as it
    /// is when it is in the target's encoding, or `encode`d from an sRGB view into a plain target.
    pub fn set_scene(&mut self, device: &wgpu::Device, view: &wgpu::TextureView, encode: bool) {
        self.scene = Some(self.bind(device, view));
        self.scene_encoded = encode;
    }

    fn bind(&self, device: &wgpu::Device, view: &wgpu::TextureView) -> wgpu::BindGroup {
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("underlay"),
            layout: &self.layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::TextureView(view),
            }],
        })
    }

    /// Uploads the images of `underlays` whose version changed, into their slot's texture
    /// (made again only when the size changed).
    pub fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, underlays: &[Underlay]) {
        for u in underlays {
            let UnderlaySource::Image {
                slot,
                version,
                image,
            } = &u.source
            else {
                continue;
            };
            let [w, h] = image.size.map(|n| n as u32);
            if self.slots.len() <= *slot {
                self.slots.resize_with(slot + 1, || None);
            }
            if w == 0
                || h == 0
                || self.slots[*slot]
                    .as_ref()
                    .is_some_and(|s| s.version == *version)
            {
                continue;
            }
            let size = wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            };
            if self.slots[*slot]
                .as_ref()
                .is_none_or(|s| s.texture.size() != size)
            {
                let texture = device.create_texture(&wgpu::TextureDescriptor {
                    label: Some("underlay image"),
                    size,
                    mip_level_count: 1,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D2,
                    format: self.image_format,
                    usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                    view_formats: &[],
                });
                let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
                let bind_group = self.bind(device, &view);
                self.slots[*slot] = Some(Slot {
                    version: *version,
                    texture,
                    bind_group,
                });
            }
            let Some(s) = self.slots[*slot].as_mut() else {
                continue;
            };
            s.version = *version;
            queue.write_texture(
                s.texture.as_image_copy(),
                image.as_raw(),
                wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(4 * w),
                    rows_per_image: Some(h),
                },
                size,
            );
        }
    }

    /// Draws `underlays` into `pass`, on a target of `size_px`.
    pub fn draw(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        underlays: &[Underlay],
        size_px: (u32, u32),
    ) {
        for u in underlays {
            let (pipeline, bind_group) = match &u.source {
                UnderlaySource::Scene if self.scene_encoded => {
                    (&self.encode_pipeline, self.scene.as_ref())
                }
                UnderlaySource::Scene => (&self.pipeline, self.scene.as_ref()),
                UnderlaySource::Image { slot, .. } => (
                    &self.pipeline,
                    self.slots
                        .get(*slot)
                        .and_then(|s| s.as_ref())
                        .map(|s| &s.bind_group),
                ),
            };
            let (Some(bind_group), Some(r)) = (bind_group, u.rect_px.clipped(size_px)) else {
                continue;
            };
            pass.set_pipeline(pipeline);
            pass.set_viewport(r.x as f32, r.y as f32, r.w as f32, r.h as f32, 0.0, 1.0);
            pass.set_scissor_rect(r.x, r.y, r.w, r.h);
            pass.set_bind_group(0, bind_group, &[]);
            pass.draw(0..3, 0..1);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rect_is_rounded_to_pixels_and_clipped_to_the_frame() {
        let r = RectPx::from_points(
            egui::Rect::from_min_max(egui::pos2(10.2, 5.0), egui::pos2(50.0, 30.6)),
            2.0,
        );
        assert_eq!(
            r,
            RectPx {
                x: 20,
                y: 10,
                w: 80,
                h: 51
            }
        );
        assert_eq!(
            r.clipped((60, 40)),
            Some(RectPx {
                x: 20,
                y: 10,
                w: 40,
                h: 30
            })
        );
        assert_eq!(r.clipped((20, 40)), None);
    }
}
