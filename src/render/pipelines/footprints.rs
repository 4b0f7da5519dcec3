//! Footprints (`shaders/footprints.wgsl`): one instanced quad per print, shaped in the fragment shader.

use super::{Overlay, Pass, Registered, Targets};
use crate::motion::feet::Side;
use crate::render::gpu_data::FootprintInstance;
use crate::scene::build::footprint_color;
use crate::scene::{GroundFade, Scene};

/// The footprints' entry in [`super::PASSES`].
pub const PASS: Registered =
    Registered { name: "footprints", wgsl: wgsl!("footprints"), build: |t| Box::new(FootprintsPipeline::new(t)) };

/// The footprints pipeline and its instance buffer.
pub struct FootprintsPipeline(Overlay);

/// The instances a scene's footprints become.
pub fn footprint_instances(scene: &Scene) -> Vec<FootprintInstance> {
    scene
        .footprints
        .iter()
        .map(|f| FootprintInstance {
            place: [f.position.x, f.position.y, f.yaw, if f.side == Side::Left { 1.0 } else { -1.0 }],
            color: GroundFade::apply(
                scene.fade.as_ref(),
                f.color.unwrap_or_else(|| footprint_color(f.side)),
                f.position,
            ),
            flags: [f32::from(u8::from(f.highlight)), f32::from(u8::from(f.running)), 0.0, 0.0],
        })
        .collect()
}

impl FootprintsPipeline {
    /// Builds the pipeline.
    pub fn new(t: &Targets) -> Self {
        Self(Overlay::new(t, &PASS, size_of::<FootprintInstance>() as u64, &FootprintInstance::ATTRIBUTES))
    }
}

impl Pass for FootprintsPipeline {
    fn prepare(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, scene: &Scene) {
        self.0.upload(device, queue, &footprint_instances(scene));
    }

    fn draw(&self, pass: &mut wgpu::RenderPass<'_>, camera: &wgpu::BindGroup) {
        self.0.draw(pass, camera);
    }
}
