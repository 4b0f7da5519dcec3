//! Filled ground shapes (`shaders/regions.wgsl`): keep-out ground and stepping stones as flat translucent triangles,
//! a fan per convex shape, under the footprints. Their outlines are lines, drawn by the lines pass.

use super::{GrowingBuffer, Pass, Registered, Targets, pipeline, shader};
use crate::render::gpu_data::RegionVertex;
use crate::scene::{FillShape, GroundFade, Scene};

/// Height of the fills above the ground, m: under the footprints (4 mm) and the lines (6 mm).
const LIFT_M: f32 = 0.003;
/// Chords a disc is filled with; the lines pass draws its outline with the same number, so they meet.
const DISC_SEGMENTS: usize = 64;

/// The regions' entry in [`super::PASSES`].
pub const PASS: Registered =
    Registered { name: "regions", wgsl: wgsl!("regions"), build: |t| Box::new(RegionsPipeline::new(t)) };

/// The regions pipeline and its vertex buffer.
pub struct RegionsPipeline {
    pipeline: wgpu::RenderPipeline,
    vertices: GrowingBuffer,
    count: u32,
}

/// The triangles a scene's fills become, three vertices each. A shape is taken to be convex (keep-out polygons are
/// checked convex when a path is made), so a fan from its first corner covers it.
pub fn fill_triangles(scene: &Scene) -> Vec<RegionVertex> {
    let mut out = Vec::new();
    for fill in &scene.fills {
        let mut ring = fill.shape.ring(DISC_SEGMENTS);
        ring.pop();
        let corner = |p: glam::Vec2| RegionVertex {
            position: [p.x, LIFT_M, p.y, 1.0],
            color: GroundFade::apply(scene.fade.as_ref(), fill.color, p),
        };
        let n = ring.len();
        if let FillShape::Disc { centre, .. } = fill.shape {
            // Wedges from the centre: the same triangles whichever chord the ring starts at.
            for k in 0..n {
                out.extend([corner(centre), corner(ring[k]), corner(ring[(k + 1) % n])]);
            }
        } else if n >= 3 {
            for pair in ring[1..].windows(2) {
                out.extend([corner(ring[0]), corner(pair[0]), corner(pair[1])]);
            }
        }
    }
    out
}

impl RegionsPipeline {
    /// Builds the pipeline.
    pub fn new(t: &Targets) -> Self {
        let module = shader(t.device, PASS.name, PASS.wgsl);
        let layout = t.device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(PASS.name),
            bind_group_layouts: &[Some(t.camera_layout)],
            immediate_size: 0,
        });
        let vertices = wgpu::VertexBufferLayout {
            array_stride: size_of::<RegionVertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &RegionVertex::ATTRIBUTES,
        };
        let pipeline = pipeline(t, PASS.name, &module, &layout, &[Some(vertices)], true);
        Self { pipeline, vertices: GrowingBuffer::new(PASS.name, wgpu::BufferUsages::VERTEX), count: 0 }
    }
}

impl Pass for RegionsPipeline {
    fn prepare(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, scene: &Scene) {
        let triangles = fill_triangles(scene);
        self.count = triangles.len() as u32;
        self.vertices.write(device, queue, bytemuck::cast_slice(&triangles));
    }

    fn draw(&self, pass: &mut wgpu::RenderPass<'_>, camera: &wgpu::BindGroup) {
        let Some(buffer) = self.vertices.buffer() else { return };
        if self.count == 0 {
            return;
        }
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, camera, &[]);
        pass.set_vertex_buffer(0, buffer.slice(..));
        pass.draw(0..self.count, 0..1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::GroundFill;
    use glam::Vec2;

    #[test]
    fn polygons_fan_and_discs_wedge_into_triangles() {
        let square = vec![Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y];
        let color = [1.0, 0.0, 0.0, 0.5];
        let scene = Scene {
            fills: vec![
                GroundFill { shape: FillShape::Polygon(square), color },
                GroundFill { shape: FillShape::Disc { centre: Vec2::ZERO, radius_m: 1.0 }, color },
            ],
            ..Scene::default()
        };
        let v = fill_triangles(&scene);
        assert_eq!(v.len(), 3 * (2 + DISC_SEGMENTS));
        // Twice the signed area of every triangle adds up to the shapes' areas: 1 and nearly π.
        let area = |t: &[RegionVertex]| {
            let p = |k: usize| Vec2::new(t[k].position[0], t[k].position[2]);
            0.5 * (p(1) - p(0)).perp_dot(p(2) - p(0)).abs()
        };
        let square_area: f32 = v[..6].chunks(3).map(area).sum();
        let disc_area: f32 = v[6..].chunks(3).map(area).sum();
        assert!((square_area - 1.0).abs() < 1e-5, "{square_area}");
        assert!((disc_area - std::f32::consts::PI).abs() < 0.01, "{disc_area}");
    }
}
