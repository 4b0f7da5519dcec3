//! A motion clip in footfall's conventions (metres, Y up, quaternions), built from a parsed BVH.

use glam::{EulerRot, Quat, Vec3};

use crate::motion::bvh::{Bvh, Channel};
use crate::motion::skeleton::Skeleton;
use crate::motion::units::UpAxis;

/// Local joint transforms for every frame of a capture.
#[derive(Clone, Debug, PartialEq)]
pub struct Clip {
    /// The hierarchy, rest translations in metres.
    pub skeleton: Skeleton,
    /// Seconds between frames.
    pub frame_time_s: f32,
    /// Translation of each joint from its parent, `frame * joints + joint`, metres.
    pub local_translations: Vec<Vec3>,
    /// Rotation of each joint relative to its parent, `frame * joints + joint`.
    pub local_rotations: Vec<Quat>,
}

impl Clip {
    /// Number of frames.
    pub fn frame_count(&self) -> usize {
        self.local_rotations.len().checked_div(self.skeleton.joint_count()).unwrap_or(0)
    }

    /// Frames per second.
    pub fn fps(&self) -> f32 {
        1.0 / self.frame_time_s
    }

    /// Local translations of one frame.
    pub fn translations(&self, frame: usize) -> &[Vec3] {
        let n = self.skeleton.joint_count();
        &self.local_translations[frame * n..(frame + 1) * n]
    }

    /// Local rotations of one frame.
    pub fn rotations(&self, frame: usize) -> &[Quat] {
        let n = self.skeleton.joint_count();
        &self.local_rotations[frame * n..(frame + 1) * n]
    }
}

/// The skeleton as the file states it, in file units.
///
/// Position channels: a root's are added to its OFFSET (the root OFFSET is an origin shift, usually zero, and CMU's
/// CC_Base files put the hip height there); a non-root joint's replace its OFFSET, since exporters that animate every
/// joint's translation (the Bandai Namco files) write the whole local translation there, OFFSET included. The rest
/// translation of such a joint is its first frame's.
pub fn file_skeleton(bvh: &Bvh) -> Skeleton {
    let first = bvh.values.get(..bvh.channel_count).unwrap_or(&[]);
    let rest_translations = bvh
        .joints
        .iter()
        .map(|j| {
            if j.parent.is_some() && j.channels.iter().any(|c| c.is_position()) {
                local_translation(
                    j.offset,
                    &j.channels,
                    &first[j.first_channel..j.first_channel + j.channels.len()],
                    false,
                )
            } else {
                j.offset
            }
        })
        .collect();
    Skeleton {
        names: bvh.joints.iter().map(|j| j.name.clone()).collect(),
        parents: bvh.joints.iter().map(|j| j.parent).collect(),
        rest_translations,
        end_sites: bvh.joints.iter().map(|j| j.end_site).collect(),
    }
}

fn local_translation(offset: Vec3, channels: &[Channel], values: &[f32], is_root: bool) -> Vec3 {
    let mut t = if is_root { offset } else { Vec3::ZERO };
    let mut seen = [false; 3];
    for (c, &v) in channels.iter().zip(values) {
        let axis = match c {
            Channel::Xposition => 0,
            Channel::Yposition => 1,
            Channel::Zposition => 2,
            _ => continue,
        };
        t[axis] += v;
        seen[axis] = true;
    }
    if !is_root {
        // An axis without a channel keeps its OFFSET component.
        for axis in 0..3 {
            if !seen[axis] {
                t[axis] = offset[axis];
            }
        }
    }
    t
}

/// Rotation for `channels` in the file's order: `R = R_first * R_second * R_third`, degrees to radians.
pub fn channel_rotation(channels: &[Channel], values: &[f32]) -> Quat {
    let mut q = Quat::IDENTITY;
    for (c, &v) in channels.iter().zip(values) {
        let a = v.to_radians();
        let r = match c {
            Channel::Xrotation => Quat::from_rotation_x(a),
            Channel::Yrotation => Quat::from_rotation_y(a),
            Channel::Zrotation => Quat::from_rotation_z(a),
            _ => continue,
        };
        q *= r;
    }
    q.normalize()
}

/// Converts a BVH to a clip: lengths times `metres_per_unit`, and a Z-up file turned to Y up.
pub fn clip_from_bvh(bvh: &Bvh, metres_per_unit: f32, up: UpAxis) -> Clip {
    let skeleton = file_skeleton(bvh).scaled(metres_per_unit);
    let joints = bvh.joints.len();
    let frames = bvh.frame_count();
    // Z up to Y up: −90° about X takes +Z to +Y and keeps the frame right-handed.
    let up_fix = match up {
        UpAxis::Y => Quat::IDENTITY,
        UpAxis::Z => Quat::from_euler(EulerRot::XYZ, -std::f32::consts::FRAC_PI_2, 0.0, 0.0),
    };
    let mut local_translations = Vec::with_capacity(frames * joints);
    let mut local_rotations = Vec::with_capacity(frames * joints);
    for f in 0..frames {
        let values = bvh.frame(f);
        for j in &bvh.joints {
            let v = &values[j.first_channel..j.first_channel + j.channels.len()];
            let is_root = j.parent.is_none();
            let mut t = local_translation(j.offset, &j.channels, v, is_root) * metres_per_unit;
            let mut r = channel_rotation(&j.channels, v);
            if is_root {
                t = up_fix * t;
                r = up_fix * r;
            }
            local_translations.push(t);
            local_rotations.push(r);
        }
    }
    Clip { skeleton, frame_time_s: bvh.frame_time_s as f32, local_translations, local_rotations }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn rotation_order_is_honoured() {
        let zyx = channel_rotation(&[Channel::Zrotation, Channel::Yrotation, Channel::Xrotation], &[30.0, 45.0, 60.0]);
        let expected = Quat::from_rotation_z(30f32.to_radians())
            * Quat::from_rotation_y(45f32.to_radians())
            * Quat::from_rotation_x(60f32.to_radians());
        assert!(zyx.angle_between(expected) < 1e-5);
        let xyz = channel_rotation(&[Channel::Xrotation, Channel::Yrotation, Channel::Zrotation], &[60.0, 45.0, 30.0]);
        assert!(xyz.angle_between(zyx) > 0.1, "different orders must give different rotations");
    }

    #[test]
    fn root_adds_offset_child_replaces_it() {
        let text = "HIERARCHY\nROOT a\n{\nOFFSET 0 100 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\nJOINT b\n{\nOFFSET 0 10 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\nEnd Site\n{\nOFFSET 0 1 0\n}\n}\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n5 -5 0 0 0 0 0 10 0 0 0 0\n";
        let bvh = Bvh::parse_str(text, Path::new("t")).unwrap();
        let clip = clip_from_bvh(&bvh, 0.01, UpAxis::Y);
        assert!((clip.translations(0)[0] - Vec3::new(0.05, 0.95, 0.0)).length() < 1e-6);
        assert!((clip.translations(0)[1] - Vec3::new(0.0, 0.1, 0.0)).length() < 1e-6);
        let z_up = clip_from_bvh(&bvh, 0.01, UpAxis::Z);
        // The root's +Y offset in a Z-up file is "forward"; after the fix it lies along −Z.
        assert!((z_up.translations(0)[0] - Vec3::new(0.05, 0.0, -0.95)).length() < 1e-5);
    }
}
