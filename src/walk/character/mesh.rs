//! A character's meshes as plain data: triangles in the bind pose, one material each, and a mesh posed for drawing.
//! No GPU types, so the walk layer that loads them and every renderer above it share one definition.

use std::sync::Arc;

use glam::{Mat4, Vec3};

/// An RGBA8 image (sRGB-encoded colour), rows top to bottom.
#[derive(Clone, Debug, PartialEq)]
pub struct TextureData {
    /// Width, px.
    pub width: u32,
    /// Height, px.
    pub height: u32,
    /// `width * height * 4` bytes.
    pub rgba8: Vec<u8>,
}

/// Triangles of a skinned mesh, in its bind pose, with one material.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshData {
    /// Unique for the life of the program, so renderers can cache what they upload.
    pub id: u64,
    /// Positions, m.
    pub positions: Vec<[f32; 3]>,
    /// Unit normals.
    pub normals: Vec<[f32; 3]>,
    /// Texture coordinates.
    pub uvs: Vec<[f32; 2]>,
    /// Up to four joint indices per vertex, into the instance's joint matrices.
    pub joints: Vec<[u32; 4]>,
    /// Their weights, summing to 1.
    pub weights: Vec<[f32; 4]>,
    /// Triangle list.
    pub indices: Vec<u32>,
    /// Base colour factor, linear RGBA.
    pub base_color: [f32; 4],
    /// Base colour texture, multiplied by the factor.
    pub texture: Option<Arc<TextureData>>,
}

impl MeshData {
    /// A fresh id for a new mesh.
    pub fn next_id() -> u64 {
        static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);
        NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
    }
}

/// A mesh drawn with a pose.
#[derive(Clone, Debug, PartialEq)]
pub struct SkinnedInstance {
    /// The triangles.
    pub mesh: Arc<MeshData>,
    /// Per joint, `world_from_joint * joint_from_bind`: maps a bind-pose vertex to the world.
    pub joint_matrices: Vec<Mat4>,
    /// World position of each joint, m (for framing and drawing the skeleton).
    pub joint_positions: Vec<Vec3>,
}

impl SkinnedInstance {
    /// The mesh's vertices as drawn, skinned on the CPU (linear blend, as the shader does): for framing and for
    /// measuring what the skin does that the joints do not (a toe's mesh through the floor).
    pub fn skinned_positions(&self) -> impl Iterator<Item = Vec3> + '_ {
        self.mesh.positions.iter().zip(&self.mesh.joints).zip(&self.mesh.weights).map(|((p, joints), weights)| {
            let rest = Vec3::from(*p);
            joints
                .iter()
                .zip(weights)
                .filter_map(|(&j, &w)| self.joint_matrices.get(j as usize).map(|m| m.transform_point3(rest) * w))
                .sum()
        })
    }
}
