//! Rigged glTF characters: meshes, materials, skin, node hierarchy and their own animations, on the CPU.

mod animation;
mod checks;
mod load;
pub mod mesh;
mod rigid;
mod warnings;

pub use animation::{Animation, Channel, Interpolation, Property};
pub use warnings::{Unused, Warning};

use std::path::PathBuf;
use std::sync::Arc;

use glam::{Mat4, Quat, Vec3};

use crate::walk::character::mesh::{MeshData, SkinnedInstance};

/// Why a glTF file cannot be used as a character.
#[derive(Debug, thiserror::Error)]
#[error("{}: {message}", path.display())]
pub struct CharacterError {
    /// The file.
    pub path: PathBuf,
    /// What is wrong and what was expected.
    pub message: String,
}

/// A node's local transform.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// Translation, m.
    pub translation: Vec3,
    /// Rotation.
    pub rotation: Quat,
    /// Scale.
    pub scale: Vec3,
}

impl Transform {
    /// No change.
    pub const IDENTITY: Self = Self { translation: Vec3::ZERO, rotation: Quat::IDENTITY, scale: Vec3::ONE };

    /// As a matrix: `parent_from_node`.
    pub fn matrix(&self) -> Mat4 {
        Mat4::from_scale_rotation_translation(self.scale, self.rotation, self.translation)
    }

    /// From a matrix `parent_from_node` without shear (what the walk's IK and turns compose); the rotation
    /// renormalised, as matrix products drift off unit length.
    pub fn from_matrix(m: Mat4) -> Self {
        let (scale, rotation, translation) = m.to_scale_rotation_translation();
        Self { translation, rotation: rotation.normalize(), scale }
    }
}

/// One node of the character's hierarchy.
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    /// Its name ("" when the file gives none).
    pub name: String,
    /// Its parent, if any.
    pub parent: Option<usize>,
    /// Its rest (file) transform relative to the parent.
    pub rest: Transform,
}

/// A rigged character.
#[derive(Clone, Debug)]
pub struct Character {
    /// The file it came from.
    pub path: PathBuf,
    /// Every node, parents before children.
    pub nodes: Vec<Node>,
    /// Nodes that are the skins' joints, then the nodes that carry a rigid mesh (a mesh on a node without a skin,
    /// loaded as a skin of that one joint), in the order the meshes' joint indices use.
    pub joints: Vec<usize>,
    /// How many of `joints`, from the first, are skins' joints; the rest carry rigid meshes.
    pub skin_joint_count: usize,
    /// Per joint, `joint_from_bind`: from the bind-pose mesh space into the joint's space.
    pub inverse_bind: Vec<Mat4>,
    /// The skinned meshes (one per primitive).
    pub meshes: Vec<Arc<MeshData>>,
    /// Its own animations.
    pub animations: Vec<Animation>,
    /// Things loaded but not supported, reported once.
    pub warnings: Vec<Warning>,
    /// Per node here, its index in the glTF file (nodes here are reordered parents first).
    pub gltf_order: Vec<usize>,
    /// The file's bytes where it was read from memory (a character built into the binary), so an export that
    /// rewrites the source document needs no file on disk.
    pub source_bytes: Option<Arc<[u8]>>,
}

impl Character {
    /// A capture's skeleton as a character with no mesh: same names and bone lengths, its zero pose as the bind
    /// pose. Retargeting a capture onto it must give the capture back (the identity test of retargeting).
    pub fn from_skeleton(skeleton: &crate::motion::skeleton::Skeleton, label: &str) -> Self {
        let n = skeleton.joint_count();
        let nodes = (0..n)
            .map(|j| Node {
                name: skeleton.names[j].clone(),
                parent: skeleton.parents[j],
                rest: Transform { translation: skeleton.rest_translations[j], ..Transform::IDENTITY },
            })
            .collect();
        Self {
            path: PathBuf::from(label),
            nodes,
            joints: (0..n).collect(),
            skin_joint_count: n,
            inverse_bind: vec![Mat4::IDENTITY; n],
            meshes: Vec::new(),
            animations: Vec::new(),
            warnings: Vec::new(),
            gltf_order: (0..n).collect(),
            source_bytes: None,
        }
    }

    /// A mesh-less character of named joints, each `rest[j]` from its parent: the small rigs unit tests build.
    #[cfg(test)]
    pub(crate) fn from_joints(names: &[&str], parents: &[Option<usize>], rest: &[glam::Vec3], label: &str) -> Self {
        let skeleton = crate::motion::skeleton::Skeleton {
            names: names.iter().map(|n| n.to_string()).collect(),
            parents: parents.to_vec(),
            rest_translations: rest.to_vec(),
            end_sites: vec![None; names.len()],
        };
        Self::from_skeleton(&skeleton, label)
    }
}

impl Character {
    /// How a user finds node `i` in their file: its name, else its glTF node index and skin joint index (footfall
    /// keeps nodes parents first, so its own indices are not the file's).
    pub fn node_label(&self, i: usize) -> String {
        match self.nodes.get(i) {
            Some(n) if !n.name.is_empty() => n.name.clone(),
            Some(_) => {
                let file = self.gltf_order.get(i).copied().unwrap_or(i);
                match self.joints.iter().position(|&j| j == i) {
                    Some(k) => format!("unnamed glTF node {file} (skin joint {k})"),
                    None => format!("unnamed glTF node {file}"),
                }
            }
            None => format!("node {i}"),
        }
    }

    /// Per node, whether it is a skin's joint, a rigid mesh's node, or above one: the nodes that carry some of the
    /// mesh when they turn.
    pub fn joints_and_above(&self) -> Vec<bool> {
        self.and_above(self.joints.iter().copied())
    }

    /// Per node, whether it is a bone ([`Character::bone_nodes`]) or above one: the skeleton without the rigid
    /// meshes' nodes.
    pub fn bones_and_above(&self) -> Vec<bool> {
        let bones = self.bone_nodes();
        self.and_above((0..self.nodes.len()).filter(|&n| bones[n]))
    }

    fn and_above(&self, nodes: impl Iterator<Item = usize>) -> Vec<bool> {
        let mut marked = vec![false; self.nodes.len()];
        for j in nodes {
            let mut at = Some(j);
            while let Some(n) = at.filter(|&n| !marked[n]) {
                marked[n] = true;
                at = self.nodes[n].parent;
            }
        }
        marked
    }

    /// Per node, whether it is a bone of the skeleton: a skin's joint, or a node that rigid meshes hang below (in a
    /// file without skins, the nodes above its rigid meshes). The nodes carrying rigid meshes are not bones unless
    /// they are one of these too: a mesh node named `FootL.001` is a foot's part, not a foot.
    pub fn bone_nodes(&self) -> Vec<bool> {
        let mut bone = vec![false; self.nodes.len()];
        for &j in &self.joints[..self.skin_joint_count.min(self.joints.len())] {
            bone[j] = true;
        }
        for &part in &self.joints[self.skin_joint_count.min(self.joints.len())..] {
            let mut at = self.nodes[part].parent;
            while let Some(n) = at.filter(|&n| !bone[n]) {
                bone[n] = true;
                at = self.nodes[n].parent;
            }
        }
        bone
    }

    /// Per node, whether it is `node` or the node of a rigid mesh hung on it (the nearest bone above it is `node`):
    /// what carries the mesh `node` carries by itself.
    pub fn node_and_its_parts(&self, node: usize) -> Vec<bool> {
        let mut marked = vec![false; self.nodes.len()];
        if let Some(m) = marked.get_mut(node) {
            *m = true;
        }
        let bones = self.bone_nodes();
        for &part in &self.joints[self.skin_joint_count.min(self.joints.len())..] {
            let mut at = Some(part);
            while let Some(n) = at.filter(|&n| n != node && !bones[n]) {
                at = self.nodes[n].parent;
            }
            if at == Some(node) {
                marked[part] = true;
            }
        }
        marked
    }

    /// Per node, whether it is `node` or below it: what moves with it.
    pub fn node_and_below(&self, node: usize) -> Vec<bool> {
        let mut marked = vec![false; self.nodes.len()];
        if let Some(m) = marked.get_mut(node) {
            *m = true;
        }
        // Parents come before their children.
        for (j, n) in self.nodes.iter().enumerate() {
            if n.parent.is_some_and(|p| marked[p]) {
                marked[j] = true;
            }
        }
        marked
    }

    /// How much of a vertex with skin `joints` and `weights` the nodes marked in `nodes` carry, of 1.
    pub fn weight_on(&self, joints: &[u32; 4], weights: &[f32; 4], nodes: &[bool]) -> f32 {
        joints
            .iter()
            .zip(weights)
            .filter(|&(&j, _)| self.joints.get(j as usize).is_some_and(|&n| nodes.get(n).copied().unwrap_or(false)))
            .map(|(_, &w)| w)
            .sum()
    }

    /// Every node at its rest transform.
    pub fn rest_pose(&self) -> Vec<Transform> {
        self.nodes.iter().map(|n| n.rest).collect()
    }

    /// The pose of animation `index` at `time_s` (looping over its duration), from the rest pose.
    pub fn animated_pose(&self, index: usize, time_s: f32) -> Vec<Transform> {
        let mut pose = self.rest_pose();
        if let Some(a) = self.animations.get(index) {
            let t = if a.duration_s > 0.0 { time_s.rem_euclid(a.duration_s) } else { 0.0 };
            a.apply(t, &mut pose);
        }
        pose
    }

    /// `world_from_node` for every node of `pose`, placed in the world by `world_from_model`.
    pub fn world_from_nodes(&self, pose: &[Transform], world_from_model: Mat4) -> Vec<Mat4> {
        let mut out: Vec<Mat4> = Vec::with_capacity(self.nodes.len());
        for (i, node) in self.nodes.iter().enumerate() {
            let parent = node.parent.map_or(world_from_model, |p| out[p]);
            out.push(parent * pose[i].matrix());
        }
        out
    }

    /// Per node, whether it is one of `nodes` or above one: the nodes whose world matrices place those.
    pub fn nodes_and_above(&self, nodes: &[usize]) -> Vec<bool> {
        let mut marked = vec![false; self.nodes.len()];
        for &node in nodes {
            let mut at = Some(node);
            while let Some(n) = at.filter(|&n| n < marked.len() && !marked[n]) {
                marked[n] = true;
                at = self.nodes[n].parent;
            }
        }
        marked
    }

    /// [`Self::world_from_nodes`] of the nodes marked in `needed` alone, into `out` (one matrix per node), `needed`
    /// holding the parent of every node it marks ([`Self::nodes_and_above`] gives such a set): the same products in
    /// the same order, so their matrices are bit for bit the ones `world_from_nodes` gives; the others are left as
    /// they were (a buffer kept from frame to frame saves an allocation per frame). Tracking an ankle through a walk
    /// needs its five or six ancestors, not the arms and the head.
    pub fn world_from_some_nodes_into(
        &self,
        pose: &[Transform],
        world_from_model: Mat4,
        needed: &[bool],
        out: &mut [Mat4],
    ) {
        for (i, node) in self.nodes.iter().enumerate() {
            if needed.get(i).copied().unwrap_or(false) {
                let parent = node.parent.map_or(world_from_model, |p| out[p]);
                out[i] = parent * pose[i].matrix();
            }
        }
    }

    /// Brings `world` (from [`Self::world_from_nodes`] of `pose`) up to date after the local transforms of the nodes
    /// marked in `below` changed, those nodes being a whole subtree ([`Self::node_and_below`]): the same products in
    /// the same order, so the matrices are exactly the ones a new `world_from_nodes` would give.
    pub fn update_world_below(&self, world: &mut [Mat4], pose: &[Transform], world_from_model: Mat4, below: &[bool]) {
        for (i, node) in self.nodes.iter().enumerate() {
            if below[i] {
                let parent = node.parent.map_or(world_from_model, |p| world[p]);
                world[i] = parent * pose[i].matrix();
            }
        }
    }

    /// The meshes drawn in `pose`, placed by `world_from_model`.
    pub fn instances(&self, pose: &[Transform], world_from_model: Mat4) -> Vec<SkinnedInstance> {
        let world = self.world_from_nodes(pose, world_from_model);
        let joint_matrices: Vec<Mat4> =
            self.joints.iter().zip(&self.inverse_bind).map(|(&j, inverse)| world[j] * *inverse).collect();
        let joint_positions: Vec<Vec3> = self.joints.iter().map(|&j| world[j].w_axis.truncate()).collect();
        self.meshes
            .iter()
            .map(|m| SkinnedInstance {
                mesh: m.clone(),
                joint_matrices: joint_matrices.clone(),
                joint_positions: joint_positions.clone(),
            })
            .collect()
    }

    /// Bones as `(parent joint position, joint position)` segments in `pose`, for drawing the skeleton.
    pub fn bones(&self, pose: &[Transform], world_from_model: Mat4) -> Vec<(Vec3, Vec3)> {
        let world = self.world_from_nodes(pose, world_from_model);
        let is_bone = self.bone_nodes();
        (0..self.nodes.len())
            .filter(|&j| is_bone[j])
            .filter_map(|j| {
                let p = self.nodes[j].parent.filter(|&p| is_bone[p])?;
                Some((world[p].w_axis.truncate(), world[j].w_axis.truncate()))
            })
            .collect()
    }

    /// Which way the rest pose faces, as ground yaw in model space: from its left- and right-named joints when it
    /// has them (forward is the left-to-right axis turned a quarter), else glTF's +Z.
    pub fn rest_facing_yaw(&self) -> f32 {
        let world = self.world_from_nodes(&self.rest_pose(), Mat4::IDENTITY);
        let mut sums = [(Vec3::ZERO, 0usize); 2];
        let is_bone = self.bone_nodes();
        for j in (0..self.nodes.len()).filter(|&j| is_bone[j]) {
            if let Some(side) = crate::motion::feet::side_of_name(&self.nodes[j].name) {
                sums[side.index()].0 += world[j].w_axis.truncate();
                sums[side.index()].1 += 1;
            }
        }
        match sums {
            [(l, nl), (r, nr)] if nl > 0 && nr > 0 => {
                crate::motion::kinematics::heading_from_hips(l / nl as f32, r / nr as f32)
            }
            _ => crate::motion::ground::yaw_of(glam::Vec2::new(0.0, 1.0)),
        }
    }

    /// Lowest point of the meshes in the rest pose, m: how far to lift the model so its feet touch the ground.
    pub fn rest_floor_m(&self) -> f32 {
        let lowest = self
            .instances(&self.rest_pose(), Mat4::IDENTITY)
            .iter()
            .flat_map(|inst| inst.skinned_positions().map(|p| p.y).collect::<Vec<_>>())
            .fold(f32::INFINITY, f32::min);
        if lowest.is_finite() { lowest } else { 0.0 }
    }
}
