//! The ground plane (`shaders/ground.wgsl`): grid, blob shadows, horizon.

use super::{Pass, Registered, Targets, pipeline, shader, uniform_entry};
use crate::render::gpu_data::{GroundUniform, MAX_SHADOWS};
use crate::scene::Scene;

/// The ground's entry in [`super::PASSES`].
pub const PASS: Registered =
    Registered { name: "ground", wgsl: wgsl!("ground"), build: |t| Box::new(GroundPipeline::new(t)) };

/// The ground pipeline and its uniform.
pub struct GroundPipeline {
    pipeline: wgpu::RenderPipeline,
    uniform: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    visible: bool,
}

/// The uniform for a scene's ground, or `None` when it has none.
pub fn ground_uniform(scene: &Scene) -> Option<GroundUniform> {
    let g = scene.ground?;
    let (_, far) = scene.camera.depth_range_m();
    let mut shadows = [[0.0; 4]; MAX_SHADOWS];
    for (slot, s) in shadows.iter_mut().zip(&scene.shadows) {
        *slot = [s.center.x, s.center.y, s.radius_m, s.strength];
    }
    // The plane reaches to just inside the far plane around the point looked at.
    let half_extent = 0.9 * far;
    Some(GroundUniform {
        color: g.color,
        line_color: g.line_color,
        sky: scene.sky,
        params: [g.grid_m, g.fade_m, scene.shadows.len().min(MAX_SHADOWS) as f32, half_extent],
        center: [scene.camera.target.x, scene.camera.target.z, 0.0, 0.0],
        shadows,
    })
}

impl GroundPipeline {
    /// Builds the pipeline.
    pub fn new(t: &Targets) -> Self {
        let module = shader(t.device, PASS.name, PASS.wgsl);
        let group_layout = t.device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("ground"),
            entries: &[uniform_entry(0, wgpu::ShaderStages::VERTEX_FRAGMENT)],
        });
        let uniform = t.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("ground"),
            size: size_of::<GroundUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = t.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("ground"),
            layout: &group_layout,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: uniform.as_entire_binding() }],
        });
        let layout = t.device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("ground"),
            bind_group_layouts: &[Some(t.camera_layout), Some(&group_layout)],
            immediate_size: 0,
        });
        let pipeline = pipeline(t, PASS.name, &module, &layout, &[], false);
        Self { pipeline, uniform, bind_group, visible: false }
    }
}

impl Pass for GroundPipeline {
    fn prepare(&mut self, _: &wgpu::Device, queue: &wgpu::Queue, scene: &Scene) {
        let uniform = ground_uniform(scene);
        self.visible = uniform.is_some();
        if let Some(u) = uniform {
            queue.write_buffer(&self.uniform, 0, bytemuck::bytes_of(&u));
        }
    }

    fn draw(&self, pass: &mut wgpu::RenderPass<'_>, camera: &wgpu::BindGroup) {
        if !self.visible {
            return;
        }
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, camera, &[]);
        pass.set_bind_group(1, &self.bind_group, &[]);
        pass.draw(0..6, 0..1);
    }
}
