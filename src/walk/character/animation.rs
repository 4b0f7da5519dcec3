//! glTF animation sampling: translation, rotation and scale channels with linear, step and cubic-spline keys.

use glam::{Quat, Vec4};

use super::Transform;

/// What a channel animates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Property {
    /// Translation.
    Translation,
    /// Rotation.
    Rotation,
    /// Scale.
    Scale,
}

/// How values between keys are found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interpolation {
    /// Straight lines (slerp for rotations).
    Linear,
    /// Held until the next key.
    Step,
    /// Cubic Hermite with in- and out-tangents per key (values stored as in-tangent, value, out-tangent).
    CubicSpline,
}

/// One animated property of one node.
#[derive(Clone, Debug, PartialEq)]
pub struct Channel {
    /// The node.
    pub node: usize,
    /// Which property.
    pub property: Property,
    /// How to interpolate.
    pub interpolation: Interpolation,
    /// Key times, s, increasing.
    pub times: Vec<f32>,
    /// Values as xyzw (w unused for vectors); three per key for cubic splines.
    pub values: Vec<Vec4>,
}

/// A named animation.
#[derive(Clone, Debug, PartialEq)]
pub struct Animation {
    /// Its name.
    pub name: String,
    /// Last key time, s.
    pub duration_s: f32,
    /// Its channels.
    pub channels: Vec<Channel>,
}

impl Channel {
    /// The value at `t` (clamped to the keys).
    pub fn sample(&self, t: f32) -> Vec4 {
        let n = self.times.len();
        if n == 0 {
            return Vec4::ZERO;
        }
        let key = |i: usize| match self.interpolation {
            Interpolation::CubicSpline => self.values[3 * i + 1],
            _ => self.values[i],
        };
        if n == 1 || t <= self.times[0] {
            return key(0);
        }
        if t >= self.times[n - 1] {
            return key(n - 1);
        }
        let i = self.times.partition_point(|&k| k <= t).saturating_sub(1).min(n - 2);
        let (t0, t1) = (self.times[i], self.times[i + 1]);
        let dt = (t1 - t0).max(1e-9);
        let u = ((t - t0) / dt).clamp(0.0, 1.0);
        let rotation = self.property == Property::Rotation;
        match self.interpolation {
            Interpolation::Step => key(i),
            Interpolation::Linear if rotation => {
                let (a, b) = (Quat::from_vec4(key(i)).normalize(), Quat::from_vec4(key(i + 1)).normalize());
                Vec4::from(a.slerp(b, u))
            }
            Interpolation::Linear => key(i).lerp(key(i + 1), u),
            Interpolation::CubicSpline => {
                let (p0, m0) = (self.values[3 * i + 1], self.values[3 * i + 2] * dt);
                let (p1, m1) = (self.values[3 * (i + 1) + 1], self.values[3 * (i + 1)] * dt);
                let (u2, u3) = (u * u, u * u * u);
                let v = p0 * (2.0 * u3 - 3.0 * u2 + 1.0)
                    + m0 * (u3 - 2.0 * u2 + u)
                    + p1 * (-2.0 * u3 + 3.0 * u2)
                    + m1 * (u3 - u2);
                if rotation { Vec4::from(Quat::from_vec4(v).normalize()) } else { v }
            }
        }
    }
}

impl Animation {
    /// Writes the animated properties at `t` into `pose` (indexed by node).
    pub fn apply(&self, t: f32, pose: &mut [Transform]) {
        for c in &self.channels {
            let Some(target) = pose.get_mut(c.node) else { continue };
            let v = c.sample(t);
            match c.property {
                Property::Translation => target.translation = v.truncate(),
                Property::Rotation => target.rotation = Quat::from_vec4(v).normalize(),
                Property::Scale => target.scale = v.truncate(),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn channel(property: Property, interpolation: Interpolation, values: Vec<Vec4>) -> Channel {
        Channel { node: 0, property, interpolation, times: vec![0.0, 1.0, 3.0], values }
    }

    #[test]
    fn linear_step_and_clamping() {
        let v = vec![Vec4::ZERO, Vec4::new(2.0, 0.0, 0.0, 0.0), Vec4::new(2.0, 4.0, 0.0, 0.0)];
        let lin = channel(Property::Translation, Interpolation::Linear, v.clone());
        assert_eq!(lin.sample(0.5), Vec4::new(1.0, 0.0, 0.0, 0.0));
        assert_eq!(lin.sample(2.0), Vec4::new(2.0, 2.0, 0.0, 0.0));
        assert_eq!(lin.sample(-1.0), v[0]);
        assert_eq!(lin.sample(9.0), v[2]);
        let step = channel(Property::Translation, Interpolation::Step, v.clone());
        assert_eq!(step.sample(0.99), v[0]);
        assert_eq!(step.sample(1.0), v[1]);
    }

    #[test]
    fn rotations_slerp_at_constant_speed() {
        let a = Quat::IDENTITY;
        let b = Quat::from_rotation_y(1.0);
        let c = Quat::from_rotation_y(2.0);
        let ch = channel(Property::Rotation, Interpolation::Linear, vec![a.into(), b.into(), c.into()]);
        let q = Quat::from_vec4(ch.sample(0.25));
        assert!(q.angle_between(Quat::from_rotation_y(0.25)) < 1e-4);
    }

    #[test]
    fn cubic_spline_passes_keys_and_follows_tangents() {
        // Keys 0, 1, 1 with zero tangents except an out-tangent of 3/s at the first key.
        let k = |x: f32| Vec4::new(x, 0.0, 0.0, 0.0);
        let values = vec![k(0.0), k(0.0), k(3.0), k(0.0), k(1.0), k(0.0), k(0.0), k(1.0), k(0.0)];
        let ch = channel(Property::Translation, Interpolation::CubicSpline, values);
        assert!((ch.sample(1.0).x - 1.0).abs() < 1e-6);
        assert!((ch.sample(2.0).x - 1.0).abs() < 1e-6, "flat between equal keys with zero tangents");
        let h = 1e-3;
        let slope = (ch.sample(h).x - ch.sample(0.0).x) / h;
        assert!((slope - 3.0).abs() < 0.05, "slope {slope}");
    }
}
