//! The render passes of one frame, in order: the parts' depth from the light, the floor, the
//! robot (and the floor under it) in the MSAA rectangle, and that rectangle blitted over the
//! floor.

use super::{PixelRect, RectTargets, Renderer, SKY_RGB};

/// The sky, the colour every pass clears to.
fn sky() -> wgpu::Color {
    let [r, g, b] = SKY_RGB.map(f64::from);
    wgpu::Color { r, g, b, a: 1.0 }
}

/// A colour attachment drawing into `view`, cleared to the sky or (`clear` false) loaded.
fn into_view(view: &wgpu::TextureView, clear: bool) -> Option<wgpu::RenderPassColorAttachment<'_>> {
    Some(wgpu::RenderPassColorAttachment {
        view,
        depth_slice: None,
        resolve_target: None,
        ops: wgpu::Operations {
            load: if clear {
                wgpu::LoadOp::Clear(sky())
            } else {
                wgpu::LoadOp::Load
            },
            store: wgpu::StoreOp::Store,
        },
    })
}

impl Renderer {
    /// The parts' depth from the light, into the shadow map.
    pub(super) fn shadow_pass(&self, encoder: &mut wgpu::CommandEncoder) {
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
        pass.set_pipeline(&self.pipelines.shadow);
        pass.set_bind_group(0, &self.globals_group, &[]);
        self.draw_parts(&mut pass);
    }

    /// The floor over the whole frame: unshadowed, then the shadowed square.
    pub(super) fn floor_pass(&self, encoder: &mut wgpu::CommandEncoder, view: &wgpu::TextureView) {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("floor pass"),
            color_attachments: &[into_view(view, true)],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_bind_group(0, &self.globals_group, &[]);
        pass.set_bind_group(1, &self.shadow_group, &[]);
        pass.set_pipeline(&self.pipelines.ground);
        pass.draw(0..6, 0..1);
        pass.set_pipeline(&self.pipelines.ground_shadowed);
        pass.draw(0..6, 1..2);
    }

    /// The robot and the floor under it at 4× MSAA in the rectangle's own targets.
    pub(super) fn robot_pass(&self, encoder: &mut wgpu::CommandEncoder, targets: &RectTargets) {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("robot pass (MSAA rectangle)"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &targets.msaa,
                depth_slice: None,
                resolve_target: Some(&targets.resolved),
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(sky()),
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
        pass.set_bind_group(0, &self.rect_globals_group, &[]);
        pass.set_bind_group(1, &self.shadow_group, &[]);
        // Parts first, so the depth test spares the floor's shading under them.
        pass.set_pipeline(&self.pipelines.mesh);
        self.draw_parts(&mut pass);
        pass.set_pipeline(&self.pipelines.ground_msaa);
        pass.draw(0..6, 0..1);
    }

    /// The resolved rectangle copied into its place in the frame.
    pub(super) fn blit_pass(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        view: &wgpu::TextureView,
        rect: PixelRect,
        targets: &RectTargets,
    ) {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("blit MSAA rectangle"),
            color_attachments: &[into_view(view, false)],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        let [x, y, w, h] = [rect.x0, rect.y0, rect.w, rect.h].map(|v| v as f32);
        pass.set_viewport(x, y, w, h, 0.0, 1.0);
        pass.set_scissor_rect(rect.x0, rect.y0, rect.w, rect.h);
        pass.set_pipeline(&self.pipelines.blit);
        pass.set_bind_group(0, &self.rect_globals_group, &[]);
        pass.set_bind_group(2, &targets.blit_group, &[]);
        pass.draw(0..3, 0..1);
    }
}
