//! Lines and dots (`shaders/lines.wgsl`): one instanced quad per segment.

use super::{Overlay, Pass, Registered, Targets};
use crate::render::gpu_data::SegmentInstance;
use crate::scene::{GroundFade, Scene};

/// Height added to every line so ones drawn on the ground are not lost in it, m.
const LIFT_M: f32 = 0.006;

/// The lines' entry in [`super::PASSES`].
pub const PASS: Registered =
    Registered { name: "lines", wgsl: wgsl!("lines"), build: |t| Box::new(LinesPipeline::new(t)) };

/// The lines pipeline and its instance buffer.
pub struct LinesPipeline(Overlay);

/// The segments a scene's polylines and dots become.
pub fn segments(scene: &Scene) -> Vec<SegmentInstance> {
    let mut out = Vec::new();
    for line in &scene.lines {
        for pair in line.points.windows(2) {
            let middle = 0.5 * (pair[0] + pair[1]);
            let color = GroundFade::apply(scene.fade.as_ref(), line.color, glam::Vec2::new(middle.x, middle.z));
            if color[3] <= 0.0 {
                continue;
            }
            out.push(SegmentInstance {
                start_width: [pair[0].x, pair[0].y + LIFT_M, pair[0].z, line.width_px],
                end: [pair[1].x, pair[1].y + LIFT_M, pair[1].z, 0.0],
                color,
            });
        }
    }
    for d in &scene.dots {
        let p = [d.position.x, d.position.y + LIFT_M, d.position.z];
        let color = GroundFade::apply(scene.fade.as_ref(), d.color, glam::Vec2::new(p[0], p[2]));
        if color[3] <= 0.0 {
            continue;
        }
        out.push(SegmentInstance {
            start_width: [p[0], p[1], p[2], d.diameter_px],
            end: [p[0], p[1], p[2], 0.0],
            color,
        });
    }
    out
}

impl LinesPipeline {
    /// Builds the pipeline.
    pub fn new(t: &Targets) -> Self {
        Self(Overlay::new(t, &PASS, size_of::<SegmentInstance>() as u64, &SegmentInstance::ATTRIBUTES))
    }
}

impl Pass for LinesPipeline {
    fn prepare(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, scene: &Scene) {
        self.0.upload(device, queue, &segments(scene));
    }

    fn draw(&self, pass: &mut wgpu::RenderPass<'_>, camera: &wgpu::BindGroup) {
        self.0.draw(pass, camera);
    }
}
