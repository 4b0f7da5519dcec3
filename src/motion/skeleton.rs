//! A joint hierarchy with rest translations, independent of file format.

use glam::Vec3;
use serde::{Deserialize, Serialize};

/// Joints in topological order (every parent index is smaller than its child's).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Skeleton {
    /// Joint names as the source file spells them.
    pub names: Vec<String>,
    /// Parent of each joint; `None` for a root.
    pub parents: Vec<Option<usize>>,
    /// Each joint's translation from its parent in the rest pose, metres once scaled.
    pub rest_translations: Vec<Vec3>,
    /// Offset of an end site below each joint, if the file has one.
    pub end_sites: Vec<Option<Vec3>>,
}

impl Skeleton {
    /// Number of joints.
    pub fn joint_count(&self) -> usize {
        self.names.len()
    }

    /// Index of the joint with exactly this name.
    pub fn find(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// Joints from `joint` up to its root, `joint` first.
    pub fn ancestors(&self, joint: usize) -> Vec<usize> {
        ancestors(&self.parents, joint)
    }

    /// True if `ancestor` is `joint` or above it.
    pub fn is_ancestor(&self, ancestor: usize, joint: usize) -> bool {
        self.ancestors(joint).contains(&ancestor)
    }

    /// The deepest joint above (or equal to) both `a` and `b`.
    pub fn common_ancestor(&self, a: usize, b: usize) -> Option<usize> {
        common_ancestor(&self.parents, a, b)
    }

    /// Sum of rest bone lengths from `ancestor` down to `joint` (0 if `ancestor` is not above it).
    pub fn chain_length(&self, ancestor: usize, joint: usize) -> f32 {
        let mut length = 0.0;
        for j in self.ancestors(joint) {
            if j == ancestor {
                return length;
            }
            length += self.rest_translations[j].length();
        }
        0.0
    }

    /// Rest-pose world positions of every joint.
    pub fn rest_positions(&self) -> Vec<Vec3> {
        let mut out: Vec<Vec3> = Vec::with_capacity(self.joint_count());
        for (j, t) in self.rest_translations.iter().enumerate() {
            let base = self.parents[j].map_or(Vec3::ZERO, |p| out[p]);
            out.push(base + *t);
        }
        out
    }

    /// The same skeleton with every length multiplied by `scale`.
    pub fn scaled(&self, scale: f32) -> Self {
        Self {
            names: self.names.clone(),
            parents: self.parents.clone(),
            rest_translations: self.rest_translations.iter().map(|t| *t * scale).collect(),
            end_sites: self.end_sites.iter().map(|e| e.map(|e| e * scale)).collect(),
        }
    }
}

/// In a hierarchy given by each joint's parent, the joints from `joint` up to its root, `joint` first. Free of
/// [`Skeleton`] so hierarchies that are not captures (a character's nodes, a bone map's joints) walk it the same way.
pub fn ancestors(parents: &[Option<usize>], joint: usize) -> Vec<usize> {
    let mut chain = vec![joint];
    let mut j = joint;
    while let Some(p) = parents[j] {
        chain.push(p);
        j = p;
    }
    chain
}

/// In a hierarchy given by each joint's parent, the deepest joint above (or equal to) both `a` and `b`.
pub fn common_ancestor(parents: &[Option<usize>], a: usize, b: usize) -> Option<usize> {
    let above_b = ancestors(parents, b);
    ancestors(parents, a).into_iter().find(|j| above_b.contains(j))
}
