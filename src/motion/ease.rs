//! The one easing curve that step adaptation, seam blending, foot locks and the planner's estimate of a swing foot
//! part-way through its step share, so a change of curve reaches all of them at once.

/// Cubic ease from 0 at `x ≤ 0` to 1 at `x ≥ 1`, with zero slope at both ends (nothing jumps in velocity where a
/// blend starts or ends).
pub fn smoothstep(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}
