//! Drawing one egui frame over a texture view that already holds the scene: the window's frames, its screenshots
//! and the headless full-UI frames all go through [`UiPainter::paint`].

use crate::render::GpuContext;

/// An egui frame, tessellated, ready to paint (possibly more than once, onto different targets).
pub struct UiFrame {
    /// Triangles by clip rectangle.
    pub(super) jobs: Vec<egui::ClippedPrimitive>,
    /// Scale of points to pixels.
    pub(super) pixels_per_point: f32,
}

/// egui's renderer for one target format.
pub struct UiPainter {
    renderer: egui_wgpu::Renderer,
}

impl UiPainter {
    /// A painter for targets of `format`.
    pub fn new(ctx: &GpuContext, format: wgpu::TextureFormat) -> Self {
        Self { renderer: egui_wgpu::Renderer::new(&ctx.device, format, egui_wgpu::RendererOptions::PREDICTABLE) }
    }

    /// Uploads new and changed textures (fonts, images); every painter must see every frame's delta.
    pub fn update_textures(&mut self, ctx: &GpuContext, delta: &egui::TexturesDelta) {
        for (id, images) in &delta.set {
            for image in images {
                self.renderer.update_texture(&ctx.device, &ctx.queue, *id, image);
            }
        }
    }

    /// Drops textures egui no longer uses (after the frame that last used them is painted).
    pub fn free_textures(&mut self, delta: &egui::TexturesDelta) {
        for id in &delta.free {
            self.renderer.free_texture(id);
        }
    }

    /// Paints `frame` over `view` (`size_px` wide and high), keeping what is there.
    pub fn paint(&mut self, ctx: &GpuContext, view: &wgpu::TextureView, size_px: (u32, u32), frame: &UiFrame) {
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [size_px.0, size_px.1],
            pixels_per_point: frame.pixels_per_point,
        };
        let mut encoder = ctx.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("egui") });
        let extra = self.renderer.update_buffers(&ctx.device, &ctx.queue, &mut encoder, &frame.jobs, &screen);
        {
            let pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("egui"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations { load: wgpu::LoadOp::Load, store: wgpu::StoreOp::Store },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            let mut pass = pass.forget_lifetime();
            self.renderer.render(&mut pass, &frame.jobs, &screen);
        }
        ctx.queue.submit(extra.into_iter().chain([encoder.finish()]));
    }
}
