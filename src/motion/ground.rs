//! The ground plane: points as `Vec2(x, z)`, headings as yaw about +Y.
//!
//! Yaw follows `Quat::from_rotation_y`: yaw 0 faces +X, and a positive yaw turns +X towards −Z (to the left, seen
//! from above with Y up), so ground directions and 3D rotations never disagree on sign.

use glam::{Quat, Vec2, Vec3};

/// The ground projection of a point: `(x, z)`.
pub fn ground(p: Vec3) -> Vec2 {
    Vec2::new(p.x, p.z)
}

/// A ground point back in 3D at height `y`.
pub fn lift(g: Vec2, y: f32) -> Vec3 {
    Vec3::new(g.x, y, g.y)
}

/// Yaw (radians) of a ground direction; 0 for a zero vector.
pub fn yaw_of(dir: Vec2) -> f32 {
    if dir.length_squared() == 0.0 { 0.0 } else { (-dir.y).atan2(dir.x) }
}

/// Unit ground direction of a yaw.
pub fn dir_of(yaw: f32) -> Vec2 {
    Vec2::new(yaw.cos(), -yaw.sin())
}

/// Rotates a ground vector by `yaw`, as `Quat::from_rotation_y(yaw)` rotates it in 3D.
pub fn rotate(v: Vec2, yaw: f32) -> Vec2 {
    Rotation::new(yaw).apply(v)
}

/// A yaw's sine and cosine, taken once to turn several vectors by it exactly as [`rotate`] does.
#[derive(Clone, Copy, Debug)]
pub struct Rotation {
    sin: f32,
    cos: f32,
}

impl Rotation {
    /// The rotation by `yaw`.
    pub fn new(yaw: f32) -> Self {
        let (sin, cos) = yaw.sin_cos();
        Self { sin, cos }
    }

    /// Its sine and cosine.
    pub fn sin_cos(&self) -> (f32, f32) {
        (self.sin, self.cos)
    }

    /// `v` turned by it.
    pub fn apply(&self, v: Vec2) -> Vec2 {
        let (s, c) = (self.sin, self.cos);
        Vec2::new(c * v.x + s * v.y, -s * v.x + c * v.y)
    }
}

/// The rotation about +Y for a yaw.
pub fn yaw_rotation(yaw: f32) -> Quat {
    Quat::from_rotation_y(yaw)
}

/// Wraps an angle to (−π, π].
pub fn wrap_angle(a: f32) -> f32 {
    use std::f32::consts::{PI, TAU};
    // Most angles are already within a turn: `rem_euclid` of a value in [0, 2π) is that value, so skipping its
    // division there gives the same bits, in the planner's hottest loop (`fmodf` took 3.5 % of its time).
    let shifted = a + PI;
    let w = if (0.0..TAU).contains(&shifted) { shifted } else { shifted.rem_euclid(TAU) } - PI;
    if w <= -PI { w + TAU } else { w }
}

/// A rigid motion of the ground: rotate by `yaw`, then translate.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GroundFrame {
    /// Where the local origin lands.
    pub origin: Vec2,
    /// Where local +X points.
    pub yaw: f32,
}

impl GroundFrame {
    /// Maps a local ground point into this frame's parent space.
    pub fn to_parent(&self, local: Vec2) -> Vec2 {
        self.origin + rotate(local, self.yaw)
    }

    /// Maps a parent-space ground point into local coordinates.
    pub fn to_local(&self, parent: Vec2) -> Vec2 {
        rotate(parent - self.origin, -self.yaw)
    }

    /// The same motion as a 3D rotation and translation (height unchanged).
    pub fn to_parent_3d(&self, local: Vec3) -> Vec3 {
        self.to_parent_3d_fn()(local)
    }

    /// [`Self::to_parent_3d`] for many points, its rotation made once.
    pub fn to_parent_3d_fn(&self) -> impl Fn(Vec3) -> Vec3 + use<> {
        let (rotation, origin) = (yaw_rotation(self.yaw), lift(self.origin, 0.0));
        move |local| rotation * local + origin
    }

    /// Inverse of [`Self::to_parent_3d`].
    pub fn to_local_3d(&self, parent: Vec3) -> Vec3 {
        yaw_rotation(-self.yaw) * (parent - lift(self.origin, 0.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ground_rotation_matches_3d_rotation() {
        for yaw in [-2.5f32, -0.3, 0.0, 0.7, 3.0] {
            let v = Vec2::new(0.3, -1.2);
            let r3 = yaw_rotation(yaw) * lift(v, 0.0);
            assert!((rotate(v, yaw) - ground(r3)).length() < 1e-6);
            assert!((yaw_of(dir_of(yaw)) - yaw).abs() < 1e-5);
            assert!((ground(yaw_rotation(yaw) * Vec3::X) - dir_of(yaw)).length() < 1e-6);
        }
    }

    #[test]
    fn frame_round_trips() {
        let f = GroundFrame { origin: Vec2::new(2.0, -1.0), yaw: 1.1 };
        let p = Vec2::new(0.4, 0.9);
        assert!((f.to_local(f.to_parent(p)) - p).length() < 1e-6);
        let q = Vec3::new(0.4, 0.5, 0.9);
        assert!((f.to_local_3d(f.to_parent_3d(q)) - q).length() < 1e-6);
        assert!((wrap_angle(3.5) - (3.5 - std::f32::consts::TAU)).abs() < 1e-6);
    }
}
