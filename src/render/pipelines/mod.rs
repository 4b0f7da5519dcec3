//! The render passes, one file here and one WGSL file in `shaders/` each, and [`PASSES`], the list the renderer
//! draws in order. A new pipeline is a file here implementing [`Pass`], `shaders/<name>.wgsl`, its `mod` line and its
//! entry in [`PASSES`].

use crate::scene::Scene;

/// `shaders/common.wgsl` followed by `shaders/<name>.wgsl`: the source a pass compiles.
macro_rules! wgsl {
    ($name:literal) => {
        concat!(
            include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/shaders/common.wgsl")),
            include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/shaders/", $name, ".wgsl"))
        )
    };
}

pub mod footprints;
pub mod ground;
pub mod lines;
pub mod regions;
pub mod skinned;

/// Every pass, in draw order: opaque first (ground, characters), then what is blended over their depth: filled
/// ground shapes, lines and dots, and the footprints over them all (overlays test depth but do not write it, so a
/// footprint is hidden by the character in front of it, never by the path drawn across it).
pub const PASSES: &[Registered] = &[ground::PASS, skinned::PASS, regions::PASS, lines::PASS, footprints::PASS];

/// A pass as the registry knows it: enough to build it and to check its shader without a GPU.
pub struct Registered {
    /// Its file stem in `shaders/`, also its label.
    pub name: &'static str,
    /// `common.wgsl` followed by its own WGSL.
    pub wgsl: &'static str,
    /// Builds its pipeline and buffers.
    pub build: fn(&Targets) -> Box<dyn Pass>,
}

/// One pipeline's share of a frame: the renderer calls `prepare` on every pass, then `draw` on every pass inside the
/// one render pass of the frame. `Send + Sync` keeps the [`Renderer`](super::Renderer) so (tests share one headless
/// renderer behind a mutex).
pub trait Pass: Send + Sync {
    /// Uploads what it draws of `scene`; runs before the frame's render pass begins.
    fn prepare(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, scene: &Scene);

    /// Records what was prepared, with the frame's camera as group 0.
    fn draw(&self, pass: &mut wgpu::RenderPass<'_>, camera: &wgpu::BindGroup);
}

/// What every pipeline is built against.
pub struct Targets<'a> {
    /// The device.
    pub device: &'a wgpu::Device,
    /// Its queue, for data uploaded once when a pass is built.
    pub queue: &'a wgpu::Queue,
    /// Colour format of the frame.
    pub format: wgpu::TextureFormat,
    /// MSAA samples.
    pub samples: u32,
    /// Group 0: the camera uniform.
    pub camera_layout: &'a wgpu::BindGroupLayout,
}

/// Depth format of every pass.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Compiles a pass's composed WGSL.
pub fn shader(device: &wgpu::Device, label: &str, source: &str) -> wgpu::ShaderModule {
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    })
}

/// A pipeline over `module`'s `vs_main` and `fs_main` with the frame's format and samples: opaque (depth written, no
/// blending) or an overlay (alpha-blended, depth tested but not written).
pub fn pipeline(
    t: &Targets,
    label: &str,
    module: &wgpu::ShaderModule,
    layout: &wgpu::PipelineLayout,
    buffers: &[Option<wgpu::VertexBufferLayout>],
    overlay: bool,
) -> wgpu::RenderPipeline {
    t.device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers,
        },
        // Quads and rigs of either winding are drawn; glTF rigs sometimes mirror.
        primitive: wgpu::PrimitiveState { cull_mode: None, ..Default::default() },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(!overlay),
            depth_compare: Some(wgpu::CompareFunction::LessEqual),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: wgpu::MultisampleState { count: t.samples, ..Default::default() },
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: t.format,
                blend: overlay.then_some(wgpu::BlendState::ALPHA_BLENDING),
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// A pipeline drawing a quad (6 vertices) per instance, alpha-blended over the depth of what is already drawn.
pub fn instanced_overlay(
    t: &Targets,
    label: &str,
    module: &wgpu::ShaderModule,
    instance_layout: wgpu::VertexBufferLayout,
) -> wgpu::RenderPipeline {
    let layout = t.device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(label),
        bind_group_layouts: &[Some(t.camera_layout)],
        immediate_size: 0,
    });
    pipeline(t, label, module, &layout, &[Some(instance_layout)], true)
}

/// A uniform buffer binding.
pub fn uniform_entry(binding: u32, visibility: wgpu::ShaderStages) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

/// An instanced quad pipeline with its instance buffer: what lines and footprints share.
pub struct Overlay {
    pipeline: wgpu::RenderPipeline,
    instances: GrowingBuffer,
    count: u32,
}

impl Overlay {
    /// Builds `pass`'s pipeline with instances of `stride` bytes laid out as `attributes`.
    pub fn new(t: &Targets, pass: &Registered, stride: u64, attributes: &[wgpu::VertexAttribute]) -> Self {
        let module = shader(t.device, pass.name, pass.wgsl);
        let layout =
            wgpu::VertexBufferLayout { array_stride: stride, step_mode: wgpu::VertexStepMode::Instance, attributes };
        let pipeline = instanced_overlay(t, pass.name, &module, layout);
        Self { pipeline, instances: GrowingBuffer::new(pass.name, wgpu::BufferUsages::VERTEX), count: 0 }
    }

    /// Uploads this frame's instances.
    pub fn upload<T: bytemuck::Pod>(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, instances: &[T]) {
        self.count = instances.len() as u32;
        self.instances.write(device, queue, bytemuck::cast_slice(instances));
    }

    /// Draws what was uploaded.
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>, camera: &wgpu::BindGroup) {
        let Some(buffer) = self.instances.buffer() else { return };
        if self.count == 0 {
            return;
        }
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, camera, &[]);
        pass.set_vertex_buffer(0, buffer.slice(..));
        pass.draw(0..6, 0..self.count);
    }
}

/// A vertex buffer that grows to fit what is written into it.
pub struct GrowingBuffer {
    label: &'static str,
    usage: wgpu::BufferUsages,
    buffer: Option<wgpu::Buffer>,
}

impl GrowingBuffer {
    /// An empty buffer for `usage` (COPY_DST is added).
    pub fn new(label: &'static str, usage: wgpu::BufferUsages) -> Self {
        Self { label, usage: usage | wgpu::BufferUsages::COPY_DST, buffer: None }
    }

    /// The buffer, once something has been written.
    pub fn buffer(&self) -> Option<&wgpu::Buffer> {
        self.buffer.as_ref()
    }

    /// Writes `bytes`, reallocating to the next power of two when they do not fit.
    pub fn write(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, bytes: &[u8]) -> Option<&wgpu::Buffer> {
        if bytes.is_empty() {
            return None;
        }
        let needed = (bytes.len() as u64).next_power_of_two().max(256);
        if self.buffer.as_ref().is_none_or(|b| b.size() < bytes.len() as u64) {
            self.buffer = Some(device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(self.label),
                size: needed,
                usage: self.usage,
                mapped_at_creation: false,
            }));
        }
        let buffer = self.buffer.as_ref()?;
        queue.write_buffer(buffer, 0, bytes);
        Some(buffer)
    }
}
