//! Forward kinematics: world transforms of every joint in every frame.

use glam::{Quat, Vec3};

use crate::motion::clip::Clip;
use crate::motion::ground::{ground, wrap_angle, yaw_of};
use crate::motion::skeleton::Skeleton;

/// World transforms (`world_from_joint`) of every joint, `frame * joints + joint`.
#[derive(Clone, Debug, PartialEq)]
pub struct Poses {
    /// Joints per frame.
    pub joint_count: usize,
    /// Joint positions in the world, metres.
    pub positions: Vec<Vec3>,
    /// Joint orientations in the world.
    pub rotations: Vec<Quat>,
}

impl Poses {
    /// Number of frames.
    pub fn frame_count(&self) -> usize {
        self.positions.len().checked_div(self.joint_count).unwrap_or(0)
    }

    /// Position of `joint` at `frame`.
    pub fn position(&self, frame: usize, joint: usize) -> Vec3 {
        self.positions[frame * self.joint_count + joint]
    }

    /// Orientation of `joint` at `frame`.
    pub fn rotation(&self, frame: usize, joint: usize) -> Quat {
        self.rotations[frame * self.joint_count + joint]
    }

    /// One joint's positions over all frames.
    pub fn track(&self, joint: usize) -> Vec<Vec3> {
        (0..self.frame_count()).map(|f| self.position(f, joint)).collect()
    }
}

/// World transforms of one frame from its local transforms, written into `positions` and `rotations`.
pub fn pose_frame(
    skeleton: &Skeleton,
    local_translations: &[Vec3],
    local_rotations: &[Quat],
    positions: &mut [Vec3],
    rotations: &mut [Quat],
) {
    for j in 0..skeleton.joint_count() {
        match skeleton.parents[j] {
            Some(p) => {
                rotations[j] = rotations[p] * local_rotations[j];
                positions[j] = positions[p] + rotations[p] * local_translations[j];
            }
            None => {
                rotations[j] = local_rotations[j];
                positions[j] = local_translations[j];
            }
        }
    }
}

/// World transforms of every frame of a clip.
pub fn forward_kinematics(clip: &Clip) -> Poses {
    let n = clip.skeleton.joint_count();
    let frames = clip.frame_count();
    let mut positions = vec![Vec3::ZERO; n * frames];
    let mut rotations = vec![Quat::IDENTITY; n * frames];
    for ((pos, rot), f) in positions.chunks_exact_mut(n).zip(rotations.chunks_exact_mut(n)).zip(0..frames) {
        pose_frame(&clip.skeleton, clip.translations(f), clip.rotations(f), pos, rot);
    }
    Poses { joint_count: n, positions, rotations }
}

/// The body's heading from its hips: forward is perpendicular to the right-to-left hip vector, on the ground.
///
/// Hips are used rather than a joint's local axis because every rig orients its pelvis bone differently.
pub fn heading_from_hips(left_hip: Vec3, right_hip: Vec3) -> f32 {
    // The character's left is its forward turned by +90° (facing +X with Y up, left is −Z).
    wrap_angle(yaw_of(ground(left_hip - right_hip)) - std::f32::consts::FRAC_PI_2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chains_parent_transforms() {
        let skeleton = Skeleton {
            names: vec!["a".into(), "b".into()],
            parents: vec![None, Some(0)],
            rest_translations: vec![Vec3::ZERO, Vec3::X],
            end_sites: vec![None, None],
        };
        let t = [Vec3::new(0.0, 1.0, 0.0), Vec3::X];
        let r = [Quat::from_rotation_y(std::f32::consts::FRAC_PI_2), Quat::IDENTITY];
        let (mut p, mut q) = ([Vec3::ZERO; 2], [Quat::IDENTITY; 2]);
        pose_frame(&skeleton, &t, &r, &mut p, &mut q);
        assert!((p[1] - Vec3::new(0.0, 1.0, -1.0)).length() < 1e-6);
    }

    #[test]
    fn heading_faces_forward() {
        // Facing +X: left hip at −Z.
        let h = heading_from_hips(Vec3::new(0.0, 1.0, -0.1), Vec3::new(0.0, 1.0, 0.1));
        assert!(h.abs() < 1e-6, "{h}");
        // Facing +Z (yaw −90°): left hip at +X.
        let h = heading_from_hips(Vec3::new(0.1, 1.0, 0.0), Vec3::new(-0.1, 1.0, 0.0));
        assert!((h + std::f32::consts::FRAC_PI_2).abs() < 1e-6, "{h}");
    }
}
