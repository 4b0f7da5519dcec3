//! Skinned meshes (`shaders/skinned.wgsl`): meshes uploaded once and cached by id, joint matrices per frame.

use std::collections::HashMap;

use wgpu::util::DeviceExt;

use super::{Pass, Registered, Targets, pipeline, shader, uniform_entry};
use crate::render::gpu_data::{MaterialUniform, SkinVertex};
use crate::scene::{MeshData, Scene, TextureData};

struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
    material: wgpu::BindGroup,
}

struct JointSlot {
    buffer: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
}

/// The skinned meshes' entry in [`super::PASSES`].
pub const PASS: Registered =
    Registered { name: "skinned", wgsl: wgsl!("skinned"), build: |t| Box::new(SkinnedPipeline::new(t)) };

/// The skinned-mesh pipeline, its mesh cache and per-instance joint buffers.
pub struct SkinnedPipeline {
    pipeline: wgpu::RenderPipeline,
    material_layout: wgpu::BindGroupLayout,
    joints_layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    white: wgpu::TextureView,
    meshes: HashMap<u64, GpuMesh>,
    slots: Vec<JointSlot>,
    /// Per instance this frame: mesh id and joint slot.
    draws: Vec<(u64, usize)>,
}

fn layout_entry(binding: u32, visibility: wgpu::ShaderStages, ty: wgpu::BindingType) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry { binding, visibility, ty, count: None }
}

/// The mip chain of an RGBA8 image, each level a 2x2 box filter of the one above.
fn mip_chain(t: &TextureData) -> Vec<(u32, u32, Vec<u8>)> {
    let mut levels = vec![(t.width, t.height, t.rgba8.clone())];
    while let Some((w, h, px)) = levels.last().filter(|(w, h, _)| *w > 1 || *h > 1) {
        let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
        let mut next = vec![0u8; (nw * nh * 4) as usize];
        for y in 0..nh {
            for x in 0..nw {
                for c in 0..4 {
                    let at = |xx: u32, yy: u32| px[((yy.min(h - 1) * w + xx.min(w - 1)) * 4 + c) as usize] as u32;
                    let sum = at(2 * x, 2 * y) + at(2 * x + 1, 2 * y) + at(2 * x, 2 * y + 1) + at(2 * x + 1, 2 * y + 1);
                    next[((y * nw + x) * 4 + c) as usize] = ((sum + 2) / 4) as u8;
                }
            }
        }
        levels.push((nw, nh, next));
    }
    levels
}

fn upload_texture(device: &wgpu::Device, queue: &wgpu::Queue, t: &TextureData) -> wgpu::TextureView {
    let levels = mip_chain(t);
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("base colour"),
        size: wgpu::Extent3d { width: t.width, height: t.height, depth_or_array_layers: 1 },
        mip_level_count: levels.len() as u32,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8UnormSrgb,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    for (level, (w, h, px)) in levels.iter().enumerate() {
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &texture,
                mip_level: level as u32,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            px,
            wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(4 * w), rows_per_image: Some(*h) },
            wgpu::Extent3d { width: *w, height: *h, depth_or_array_layers: 1 },
        );
    }
    texture.create_view(&Default::default())
}

impl SkinnedPipeline {
    /// Builds the pipeline.
    pub fn new(t: &Targets) -> Self {
        let device = t.device;
        let module = shader(device, PASS.name, PASS.wgsl);
        let fragment = wgpu::ShaderStages::FRAGMENT;
        let material_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("material"),
            entries: &[
                uniform_entry(0, fragment),
                layout_entry(
                    1,
                    fragment,
                    wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                ),
                layout_entry(2, fragment, wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering)),
            ],
        });
        let joints_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("joints"),
            entries: &[layout_entry(
                0,
                wgpu::ShaderStages::VERTEX,
                wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Storage { read_only: true },
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
            )],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("skinned"),
            bind_group_layouts: &[Some(t.camera_layout), Some(&material_layout), Some(&joints_layout)],
            immediate_size: 0,
        });
        let pipeline = pipeline(
            t,
            PASS.name,
            &module,
            &layout,
            &[Some(wgpu::VertexBufferLayout {
                array_stride: size_of::<SkinVertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &SkinVertex::ATTRIBUTES,
            })],
            false,
        );
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("base colour"),
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::Repeat,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            mipmap_filter: wgpu::MipmapFilterMode::Linear,
            ..Default::default()
        });
        let white_data = TextureData { width: 1, height: 1, rgba8: vec![255; 4] };
        let white = upload_texture(device, t.queue, &white_data);
        Self {
            pipeline,
            material_layout,
            joints_layout,
            sampler,
            white,
            meshes: HashMap::new(),
            slots: Vec::new(),
            draws: Vec::new(),
        }
    }

    fn upload(&self, device: &wgpu::Device, queue: &wgpu::Queue, m: &MeshData) -> GpuMesh {
        let vertices: Vec<SkinVertex> = (0..m.positions.len())
            .map(|i| SkinVertex {
                position: m.positions[i],
                normal: m.normals[i],
                uv: m.uvs[i],
                joints: m.joints[i],
                weights: m.weights[i],
            })
            .collect();
        let vertex_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("skinned vertices"),
            contents: bytemuck::cast_slice(&vertices),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let index_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("skinned indices"),
            contents: bytemuck::cast_slice(&m.indices),
            usage: wgpu::BufferUsages::INDEX,
        });
        let texture = m.texture.as_ref().map(|t| upload_texture(device, queue, t));
        let uniform = MaterialUniform { base_color: m.base_color, flags: [texture.is_some() as u32, 0, 0, 0] };
        let uniform = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("material"),
            contents: bytemuck::bytes_of(&uniform),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let material = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("material"),
            layout: &self.material_layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: uniform.as_entire_binding() },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(texture.as_ref().unwrap_or(&self.white)),
                },
                wgpu::BindGroupEntry { binding: 2, resource: wgpu::BindingResource::Sampler(&self.sampler) },
            ],
        });
        GpuMesh { vertices: vertex_buffer, indices: index_buffer, index_count: m.indices.len() as u32, material }
    }
}

impl Pass for SkinnedPipeline {
    /// Uploads new meshes and this frame's joint matrices.
    fn prepare(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, scene: &Scene) {
        self.draws.clear();
        for (slot, instance) in scene.meshes.iter().enumerate() {
            if instance.mesh.indices.is_empty() || instance.joint_matrices.is_empty() {
                continue;
            }
            if !self.meshes.contains_key(&instance.mesh.id) {
                let gpu = self.upload(device, queue, &instance.mesh);
                self.meshes.insert(instance.mesh.id, gpu);
            }
            let bytes: &[u8] = bytemuck::cast_slice(&instance.joint_matrices);
            if self.slots.get(slot).is_none_or(|s| s.buffer.size() < bytes.len() as u64) {
                let buffer = device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("joint matrices"),
                    size: (bytes.len() as u64).next_power_of_two(),
                    usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                });
                let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("joint matrices"),
                    layout: &self.joints_layout,
                    entries: &[wgpu::BindGroupEntry { binding: 0, resource: buffer.as_entire_binding() }],
                });
                let fresh = JointSlot { buffer, bind_group };
                if slot < self.slots.len() {
                    self.slots[slot] = fresh;
                } else {
                    self.slots.push(fresh);
                }
            }
            queue.write_buffer(&self.slots[slot].buffer, 0, bytes);
            self.draws.push((instance.mesh.id, slot));
        }
        // Meshes no longer in the scene are released.
        let live: std::collections::HashSet<u64> = scene.meshes.iter().map(|m| m.mesh.id).collect();
        self.meshes.retain(|id, _| live.contains(id));
    }

    fn draw(&self, pass: &mut wgpu::RenderPass<'_>, camera: &wgpu::BindGroup) {
        if self.draws.is_empty() {
            return;
        }
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, camera, &[]);
        for &(id, slot) in &self.draws {
            let (Some(mesh), Some(joints)) = (self.meshes.get(&id), self.slots.get(slot)) else { continue };
            pass.set_bind_group(1, &mesh.material, &[]);
            pass.set_bind_group(2, &joints.bind_group, &[]);
            pass.set_vertex_buffer(0, mesh.vertices.slice(..));
            pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..mesh.index_count, 0, 0..1);
        }
    }
}
