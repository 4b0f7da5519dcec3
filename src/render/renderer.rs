//! The one draw path: [`Renderer::render_frame`] draws a [`Scene`] into any texture view, for the window and for
//! headless PNG frames alike.

use glam::{Mat4, Vec3, Vec4};

use super::context::GpuContext;
use super::gpu_data::CameraUniform;
use super::pipelines::{DEPTH_FORMAT, PASSES, Pass, Targets, uniform_entry};
use crate::scene::Scene;
use crate::scene::moving::PixelRect;

/// Clip space of a `size` picture onto that of its pixels `part`: the part's centre to the middle, scaled so its
/// edges are at ±1 (rows run down, clip space's y up).
fn onto_part(size: (u32, u32), part: PixelRect) -> Mat4 {
    let (w, h) = (size.0 as f32, size.1 as f32);
    let (sx, sy) = (w / part.width.max(1) as f32, h / part.height.max(1) as f32);
    let cx = (2 * part.x + part.width) as f32 / w - 1.0;
    let cy = 1.0 - (2 * part.y + part.height) as f32 / h;
    Mat4::from_cols(
        Vec4::new(sx, 0.0, 0.0, 0.0),
        Vec4::new(0.0, sy, 0.0, 0.0),
        Vec4::new(0.0, 0.0, 1.0, 0.0),
        Vec4::new(-cx * sx, -cy * sy, 0.0, 1.0),
    )
}

/// Samples per pixel wanted; 1 where the format cannot do 4.
pub const MSAA_SAMPLES: u32 = 4;
/// Direction towards the key light: high, from the front left of a camera at yaw 0.
const LIGHT_DIR: Vec3 = Vec3::new(0.45, 0.85, 0.3);
/// Share of light that reaches surfaces facing away from it.
const AMBIENT: f32 = 0.38;

struct FrameTargets {
    size: (u32, u32),
    msaa: Option<wgpu::TextureView>,
    depth: wgpu::TextureView,
}

/// The passes of [`PASSES`] for one colour format, and the frame-sized targets they draw into.
pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    format: wgpu::TextureFormat,
    samples: u32,
    camera: wgpu::Buffer,
    camera_group: wgpu::BindGroup,
    /// Built from [`PASSES`], in its order.
    passes: Vec<Box<dyn Pass>>,
    targets: Option<FrameTargets>,
}

impl Renderer {
    /// Pipelines drawing into textures of `format` (an sRGB format gives correct colour), with 4× MSAA.
    pub fn new(ctx: &GpuContext, format: wgpu::TextureFormat) -> Self {
        Self::with_samples(ctx, format, MSAA_SAMPLES)
    }

    /// As [`Renderer::new`] with `preferred` samples per pixel (more than 1 means [`MSAA_SAMPLES`]); the
    /// environment variable `FOOTFALL_MSAA` overrides it (software rasterizers pay for every sample).
    pub fn with_samples(ctx: &GpuContext, format: wgpu::TextureFormat, preferred: u32) -> Self {
        let device = ctx.device.clone();
        let queue = ctx.queue.clone();
        let wanted = std::env::var("FOOTFALL_MSAA").ok().and_then(|v| v.parse::<u32>().ok()).unwrap_or(preferred);
        let samples = if wanted > 1
            && ctx.adapter.get_texture_format_features(format).flags.sample_count_supported(MSAA_SAMPLES)
            && ctx.adapter.get_texture_format_features(DEPTH_FORMAT).flags.sample_count_supported(MSAA_SAMPLES)
        {
            MSAA_SAMPLES
        } else {
            1
        };
        let camera_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("camera"),
            entries: &[uniform_entry(0, wgpu::ShaderStages::VERTEX_FRAGMENT)],
        });
        let camera = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("camera"),
            size: size_of::<CameraUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let camera_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("camera"),
            layout: &camera_layout,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: camera.as_entire_binding() }],
        });
        let t = Targets { device: &device, queue: &queue, format, samples, camera_layout: &camera_layout };
        let passes = PASSES.iter().map(|p| (p.build)(&t)).collect();
        Self { device, queue, format, samples, camera, camera_group, passes, targets: None }
    }

    /// The colour format it draws.
    pub fn format(&self) -> wgpu::TextureFormat {
        self.format
    }

    /// Samples per pixel (4 with MSAA).
    pub fn samples(&self) -> u32 {
        self.samples
    }

    fn ensure_targets(&mut self, size: (u32, u32)) {
        if self.targets.as_ref().is_some_and(|t| t.size == size) {
            return;
        }
        let extent = wgpu::Extent3d { width: size.0, height: size.1, depth_or_array_layers: 1 };
        let make = |format, label| {
            self.device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size: extent,
                    mip_level_count: 1,
                    sample_count: self.samples,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&Default::default())
        };
        let msaa = (self.samples > 1).then(|| make(self.format, "msaa colour"));
        let depth = make(DEPTH_FORMAT, "depth");
        self.targets = Some(FrameTargets { size, msaa, depth });
    }

    /// Draws `scene` into `target` (a view of a `size` texture of this renderer's format) and submits the work.
    pub fn render_frame(&mut self, target: &wgpu::TextureView, size: (u32, u32), scene: &Scene) {
        self.render_part(target, size, None, scene);
    }

    /// Draws the pixels `part` of a `size` picture of `scene` (all of it for `None`) into `target`, a view of a
    /// texture of `part`'s size: the same pixels the whole picture has there, since the camera is the whole
    /// picture's with its clip space scaled and moved onto the part, and lines keep their widths in pixels.
    pub fn render_part(
        &mut self,
        target: &wgpu::TextureView,
        size: (u32, u32),
        part: Option<PixelRect>,
        scene: &Scene,
    ) {
        let size = (size.0.max(1), size.1.max(1));
        let drawn = part.map_or(size, |p| (p.width.max(1), p.height.max(1)));
        self.ensure_targets(drawn);
        let aspect = size.0 as f32 / size.1 as f32;
        let light = LIGHT_DIR.normalize();
        let whole = scene.camera.clip_from_world(aspect);
        let camera = CameraUniform {
            clip_from_world: part.map_or(whole, |p| onto_part(size, p) * whole).to_cols_array_2d(),
            // Lines pull themselves towards the eye by pixels' worth of metres, the tangent over the height drawn
            // (`shaders/lines.wgsl`): scaled so a part's pixel is as many metres as the whole picture's.
            eye: scene
                .camera
                .eye()
                .extend((0.5 * scene.camera.fov_y).tan() * drawn.1 as f32 / size.1 as f32)
                .to_array(),
            viewport: [drawn.0 as f32, drawn.1 as f32, 1.0 / drawn.0 as f32, 1.0 / drawn.1 as f32],
            light: [light.x, light.y, light.z, AMBIENT],
        };
        self.queue.write_buffer(&self.camera, 0, bytemuck::bytes_of(&camera));
        for p in &mut self.passes {
            p.prepare(&self.device, &self.queue, scene);
        }
        let Some(targets) = &self.targets else { return };
        let mut encoder = self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("frame") });
        {
            let (view, resolve) = match &targets.msaa {
                Some(msaa) => (msaa, Some(target)),
                None => (target, None),
            };
            let [r, g, b, a] = scene.sky.map(f64::from);
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("scene"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target: resolve,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a }),
                        // The multisampled colour is only needed until it is resolved.
                        store: if resolve.is_some() { wgpu::StoreOp::Discard } else { wgpu::StoreOp::Store },
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &targets.depth,
                    depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Discard }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            for p in &self.passes {
                p.draw(&mut pass, &self.camera_group);
            }
        }
        self.queue.submit([encoder.finish()]);
    }
}
