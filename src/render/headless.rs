//! Offscreen frames: render a scene into a texture and read it back as RGBA8, for PNG files and tests.

use super::context::{GpuContext, RenderError};
use super::renderer::Renderer;
use crate::scene::Scene;
use crate::scene::moving::PixelRect;

/// The format headless frames are drawn in (sRGB, so the bytes read back are what a PNG stores).
pub const HEADLESS_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

/// An RGBA8 frame, rows top to bottom.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Width, px.
    pub width: u32,
    /// Height, px.
    pub height: u32,
    /// `width * height * 4` bytes.
    pub rgba8: Vec<u8>,
}

/// Where the time of the last frame went, ms.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrameTimings {
    /// Building and submitting the frame and waiting for the GPU to finish it.
    pub render_ms: f64,
    /// Copying it to a buffer, mapping it and stripping the row padding.
    pub readback_ms: f64,
}

/// A GPU context and renderer for offscreen frames.
pub struct Headless {
    /// The device.
    pub ctx: GpuContext,
    /// The renderer, drawing [`HEADLESS_FORMAT`].
    pub renderer: Renderer,
    /// Timings of the last frame.
    pub last: FrameTimings,
}

impl Headless {
    /// Opens the GPU (see [`GpuContext::headless`]) and builds the pipelines.
    pub fn new() -> Result<Self, RenderError> {
        Ok(Self::with_context(GpuContext::headless()?))
    }

    /// Builds the pipelines on an open device.
    pub fn with_context(ctx: GpuContext) -> Self {
        let renderer = Renderer::new(&ctx, HEADLESS_FORMAT);
        Self { ctx, renderer, last: FrameTimings::default() }
    }

    /// Draws `scene` at `width` × `height` and reads the pixels back.
    pub fn render(&mut self, scene: &Scene, width: u32, height: u32) -> Result<Frame, RenderError> {
        let (frame, timings) = render_offscreen(&self.ctx, &mut self.renderer, scene, width, height)?;
        self.last = timings;
        Ok(frame)
    }
}

/// Draws `scene` with `renderer` (of [`HEADLESS_FORMAT`]) into a texture of `ctx`'s device and reads it back.
pub fn render_offscreen(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    scene: &Scene,
    width: u32,
    height: u32,
) -> Result<(Frame, FrameTimings), RenderError> {
    render_offscreen_with(ctx, renderer, scene, width, height, |_| {})
}

/// As [`render_offscreen`], with `overlay` drawing over the scene (the viewer's interface) before the read-back.
pub fn render_offscreen_with(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    scene: &Scene,
    width: u32,
    height: u32,
    overlay: impl FnOnce(&wgpu::TextureView),
) -> Result<(Frame, FrameTimings), RenderError> {
    drawn_and_read(ctx, (width, height), |view| {
        renderer.render_frame(view, (width, height), scene);
        overlay(view);
    })
}

/// The pixels `part` of a `width` × `height` picture of `scene`, drawn alone ([`Renderer::render_part`]) and read
/// back as a frame of `part`'s size.
pub fn render_offscreen_part(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    scene: &Scene,
    (width, height): (u32, u32),
    part: PixelRect,
) -> Result<(Frame, FrameTimings), RenderError> {
    drawn_and_read(ctx, (part.width, part.height), |view| {
        renderer.render_part(view, (width, height), Some(part), scene)
    })
}

impl Frame {
    /// Writes `part` (a frame of `at`'s size) over this frame's pixels `at`, but for pixels within `keep_within`
    /// (of 255, every channel) of what this frame shows there, which stay as they are; a part reaching past the
    /// edges is cut at them. A part drawn alone can round a pixel of unchanged ground a 255th away from the whole
    /// picture's; kept, the ground stays exactly as it was from frame to frame, which the encoders write once.
    pub fn paste(&mut self, part: &Frame, at: PixelRect, keep_within: u8) {
        let columns = at.width.min(part.width).min(self.width.saturating_sub(at.x)) as usize;
        let rows = at.height.min(part.height).min(self.height.saturating_sub(at.y));
        for row in 0..rows {
            let from = (row * part.width) as usize * 4;
            let to = (((at.y + row) * self.width + at.x) as usize) * 4;
            let shown = self.rgba8[to..to + 4 * columns].chunks_exact_mut(4);
            for (p, q) in shown.zip(part.rgba8[from..from + 4 * columns].chunks_exact(4)) {
                if p.iter().zip(q).any(|(a, b)| a.abs_diff(*b) > keep_within) {
                    p.copy_from_slice(q);
                }
            }
        }
    }
}

/// A `width` × `height` texture of [`HEADLESS_FORMAT`], drawn into by `draw` and read back.
fn drawn_and_read(
    ctx: &GpuContext,
    (width, height): (u32, u32),
    draw: impl FnOnce(&wgpu::TextureView),
) -> Result<(Frame, FrameTimings), RenderError> {
    let mut last = FrameTimings::default();
    {
        let max = ctx.device.limits().max_texture_dimension_2d;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(RenderError::Size { width, height, max });
        }
        let device = &ctx.device;
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("headless frame"),
            size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: HEADLESS_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = texture.create_view(&Default::default());
        let start = std::time::Instant::now();
        draw(&view);
        device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| RenderError::Readback(e.to_string()))?;
        let rendered = std::time::Instant::now();
        last.render_ms = (rendered - start).as_secs_f64() * 1e3;
        // Rows in a texture-to-buffer copy are padded to 256 bytes.
        let row = 4 * width;
        let padded = row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: (padded * height) as u64,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("readback") });
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded),
                    rows_per_image: Some(height),
                },
            },
            wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        );
        ctx.queue.submit([encoder.finish()]);
        let slice = buffer.slice(..);
        let (sender, receiver) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = sender.send(r);
        });
        device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| RenderError::Readback(e.to_string()))?;
        receiver
            .recv()
            .map_err(|e| RenderError::Readback(e.to_string()))?
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        let mapped = slice.get_mapped_range().map_err(|e| RenderError::Readback(e.to_string()))?;
        let mut rgba8 = Vec::with_capacity((row * height) as usize);
        for y in 0..height {
            let start = (y * padded) as usize;
            rgba8.extend_from_slice(&mapped[start..start + row as usize]);
        }
        drop(mapped);
        buffer.unmap();
        last.readback_ms = rendered.elapsed().as_secs_f64() * 1e3;
        Ok((Frame { width, height, rgba8 }, last))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_part_is_pasted_at_its_place_and_cut_at_the_edges() {
        let blank = |width, height, v| Frame { width, height, rgba8: vec![v; (width * height * 4) as usize] };
        let mut frame = blank(6, 4, 0);
        let mut part = blank(3, 2, 9);
        part.rgba8[0] = 7;
        frame.paste(&part, PixelRect { x: 2, y: 1, width: 3, height: 2 }, 0);
        let at = |f: &Frame, x: u32, y: u32| f.rgba8[((y * 6 + x) * 4) as usize];
        assert_eq!(at(&frame, 2, 1), 7, "the part's first pixel lands at its corner");
        let around = [(3, 1), (4, 2), (1, 1), (5, 1), (2, 0), (2, 3)].map(|(x, y)| at(&frame, x, y));
        assert_eq!(around, [9, 9, 0, 0, 0, 0]);
        // Reaching past the right and bottom edges, only what is inside is written.
        frame.paste(&blank(3, 3, 5), PixelRect { x: 4, y: 2, width: 3, height: 3 }, 0);
        assert_eq!([(4, 2), (5, 3), (3, 2)].map(|(x, y)| at(&frame, x, y)), [5, 5, 9]);
        // Within the tolerance, what is shown stays: a pixel of 9s (and the one of 7, 9, 9, 9) against 8s is kept,
        // one of 5s is written.
        frame.paste(&blank(3, 2, 8), PixelRect { x: 2, y: 1, width: 3, height: 2 }, 1);
        assert_eq!([(3, 1), (4, 2), (2, 1)].map(|(x, y)| at(&frame, x, y)), [9, 8, 7]);
        assert_eq!(frame.rgba8.len(), 6 * 4 * 4);
    }
}
