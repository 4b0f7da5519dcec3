//! Easing one pose into another: seam blending (a light inertialization: at a seam the difference between the last
//! pose and the new step's first, per joint rotation and for the hips, is added to the new step and decays to nothing,
//! so nothing jumps while the new step's own motion plays from its first frame) and the fade of a foot lock in and
//! out around its contact. Both ease with [`smoothstep`].

use glam::{Quat, Vec3};

use crate::motion::ease::smoothstep;
use crate::walk::character::Transform;

/// Adds, at each seam (the first frame of a step), the difference between the previous pose and the new step's first
/// pose, decaying to nothing over `length` frames.
pub fn blend_seams(mut poses: Vec<Vec<Transform>>, seams: &[usize], length: usize) -> Vec<Vec<Transform>> {
    if length == 0 {
        return poses;
    }
    for &k0 in seams {
        let (before, after) = poses.split_at_mut(k0);
        let (Some(prev), Some(next)) = (before.last(), after.first()) else { continue };
        let offsets: Vec<(Quat, Vec3)> = prev
            .iter()
            .zip(next)
            .map(|(p, n)| ((p.rotation * n.rotation.inverse()).normalize(), p.translation - n.translation))
            .collect();
        for (i, pose) in after.iter_mut().take(length).enumerate() {
            // The first frame already moves on a little, so the seam never holds a frame still.
            let w = 1.0 - smoothstep((i + 1) as f32 / (length + 1) as f32);
            for (t, (dr, dt)) in pose.iter_mut().zip(&offsets) {
                t.rotation = (Quat::IDENTITY.slerp(*dr, w) * t.rotation).normalize();
                t.translation += *dt * w;
            }
        }
    }
    poses
}

/// How much of a hold applies `distance` frames outside it (1: the frame next to it), fading to nothing over
/// `fade` frames; spaced like the seam blend, so the frame next to the hold already eases.
pub fn fade_weight(distance: usize, fade: usize) -> f32 {
    smoothstep(1.0 - distance as f32 / (fade as f32 + 1.0))
}
