//! Adapting a step: small, bounded changes of its duration, stride and turn, applied the same way by the planner,
//! the plan and the stitching.
//!
//! In the step's frame (support foot at the origin facing +X) an adapted frame is the captured one scaled
//! horizontally by `1 + (stride_scale − 1)·w` and turned by `bend_rad·w` about the support foot, where `w` eases
//! from 0 at the step's start to 1 at touchdown and stays 1 after. So the step starts exactly as captured (its seam
//! with the previous step is untouched), the support foot only pivots in place, and once the swing foot is down the
//! whole body is moved rigidly: the landed foot does not slide. Time is stretched uniformly by `time_scale`. In a
//! turn-about part of the support foot's pivot is eased in as well (`eased_pivot_rad`), early in the swing.

use glam::{Quat, Vec2, Vec3};
use serde::{Deserialize, Serialize};

use crate::motion::ease::smoothstep;
use crate::motion::ground::rotate;
use crate::motion::steps::Step;

/// The changes made to one step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Adaptation {
    /// Duration multiplier (> 1 is slower).
    pub time_scale: f32,
    /// Stride multiplier about the support foot, reached at touchdown.
    pub stride_scale: f32,
    /// Extra turn about the support foot, reached at touchdown, rad.
    pub bend_rad: f32,
    /// The part of the support foot's pivot (the turn of the step's frame) that is eased in instead of taken at the
    /// seam, rad: the step starts turned back by this and spins onto its frame on the planted foot early in the swing
    /// (`PIVOT_EASED_BY`), so the root does not jump round the foot where it begins. 0 but in a turn-about
    /// ([`crate::planning::turn_about::EASED_PIVOT_SHARE`]).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub eased_pivot_rad: f32,
}

/// How far the bend has eased in (its weight) when an eased pivot is all taken: half, early in the swing, as a
/// walker turning about spins on the ball of the planted foot while the other leaves the ground. The pivot eases in
/// and out over that (a smoothstep), so the spin neither starts nor stops in a frame.
pub const PIVOT_EASED_BY: f32 = 1.0 / 2.0;

fn is_zero(v: &f32) -> bool {
    *v == 0.0
}

impl Default for Adaptation {
    /// The step as captured.
    fn default() -> Self {
        Self { time_scale: 1.0, stride_scale: 1.0, bend_rad: 0.0, eased_pivot_rad: 0.0 }
    }
}

/// How far a planner may adapt a step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AdaptLimits {
    /// Least and most time scale.
    pub time_scale: (f32, f32),
    /// Least and most stride scale.
    pub stride_scale: (f32, f32),
    /// Largest bend either way, rad.
    pub bend_rad: f32,
}

impl Default for AdaptLimits {
    /// ±25% in time, ±20% in stride and ±15° of turn per step: gait varies this much within one walker (cadence
    /// and step length each by about a fifth between slow and brisk walking), so adapted steps still look like the
    /// captured person, and the IK that holds the feet absorbs the change of leg reach.
    fn default() -> Self {
        Self { time_scale: (0.8, 1.25), stride_scale: (0.8, 1.2), bend_rad: 15f32.to_radians() }
    }
}

impl AdaptLimits {
    /// No adaptation at all.
    pub const NONE: AdaptLimits = AdaptLimits { time_scale: (1.0, 1.0), stride_scale: (1.0, 1.0), bend_rad: 0.0 };

    /// `a` clamped into these limits.
    pub fn clamp(&self, a: Adaptation) -> Adaptation {
        Adaptation {
            time_scale: a.time_scale.clamp(self.time_scale.0, self.time_scale.1),
            stride_scale: a.stride_scale.clamp(self.stride_scale.0, self.stride_scale.1),
            bend_rad: a.bend_rad.clamp(-self.bend_rad, self.bend_rad),
            eased_pivot_rad: a.eased_pivot_rad,
        }
    }
}

impl Adaptation {
    /// True if it changes nothing.
    pub fn is_identity(&self) -> bool {
        *self == Self::default()
    }

    /// How far the change has eased in at (possibly fractional) frame `f` of `step`: 0 at the start, 1 from touchdown.
    pub fn weight(step: &Step, f: f32) -> f32 {
        let touchdown = step.touchdown_frame.saturating_sub(step.first_frame).max(1) as f32;
        smoothstep(f / touchdown)
    }

    /// Scale and turn at weight `w`: the bend eased in, less what is still to come of an eased pivot.
    pub fn at(&self, w: f32) -> (f32, f32) {
        let pivot_left = self.eased_pivot_rad * (1.0 - smoothstep((w / PIVOT_EASED_BY).min(1.0)));
        (1.0 + (self.stride_scale - 1.0) * w, self.bend_rad * w - pivot_left)
    }

    /// A ground point of the step's frame, adapted at weight `w`.
    pub fn ground(&self, p: Vec2, w: f32) -> Vec2 {
        let (scale, turn) = self.at(w);
        rotate(p * scale, turn)
    }

    /// A 3D point of the step's frame (Y up), adapted at weight `w`: heights are kept.
    pub fn point(&self, p: Vec3, w: f32) -> Vec3 {
        self.points_at(w)(p)
    }

    /// [`Self::point`] at weight `w` for many points: the scale and the turn's sine and cosine worked out once, for
    /// every joint of a stitched frame.
    pub fn points_at(&self, w: f32) -> impl Fn(Vec3) -> Vec3 + use<> {
        let (scale, turn) = self.at(w);
        let turn = Quat::from_rotation_y(turn);
        move |p| turn * Vec3::new(p.x * scale, p.y, p.z * scale)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_eased_pivot_starts_turned_back_and_is_all_taken_by_half_the_bend() {
        let a = Adaptation { bend_rad: 0.3, eased_pivot_rad: 0.5, ..Adaptation::default() };
        assert!((a.at(0.0).1 + 0.5).abs() < 1e-6, "starts turned back by the eased part: {}", a.at(0.0).1);
        for w in [PIVOT_EASED_BY, 0.7, 1.0] {
            assert!((a.at(w).1 - 0.3 * w).abs() < 1e-6, "at {w} only the bend is left: {}", a.at(w).1);
        }
        // It comes round without a jump or a kink: small steps in the weight, small steps in the turn, and the
        // turn's rate eases to the bend's own where the pivot is all taken.
        let turns: Vec<f32> = (0..=1000).map(|i| a.at(i as f32 / 1000.0).1).collect();
        let steps: Vec<f32> = turns.windows(2).map(|t| t[1] - t[0]).collect();
        assert!(steps.iter().all(|d| d.abs() < 0.005), "a jump of {:?}", steps.iter().copied().fold(0.0, f32::max));
        let at = (PIVOT_EASED_BY * 1000.0) as usize;
        assert!((steps[at - 1] - steps[at]).abs() < 1e-4, "a kink where the pivot is taken");
        // Without an eased pivot the step is as before.
        let plain = Adaptation { eased_pivot_rad: 0.0, ..a };
        assert!((plain.at(0.0).1).abs() < 1e-6 && (plain.at(0.4).1 - 0.12).abs() < 1e-6);
    }
}
