//! A first, cheap pass over a whole pool: every step's O(1) estimate to within a few microunits, so that only the
//! few that can be among a seam's best are placed exactly ([`BeamFit::place_on`]).
//!
//! Placing every step of a side's pool on every partial plan's seam is most of the planner's time (about 400 steps
//! for each of 48 partial plans at each of `long`'s 98 seams, the bundled library's), and a third of that was
//! `libm`'s arctangents, sines and logarithms. The estimate needs far less precision than they give: it only decides
//! which `keep` steps are scored frame by frame. So this pass computes the same estimate, four steps at a time in
//! SIMD lanes, with polynomial approximations (angles to about 10⁻⁷ rad, the seam's turns to 10⁻¹⁰), and for a
//! plain seam only: one that follows a step and joins the next at its first frame, with no targets to aim at, no
//! keep-out region near, no turn-about. The best [`MARGIN`] × `keep` by it are then placed exactly and the best
//! `keep` of those kept, so the plan is the one placing every step exactly gives unless two estimates a few
//! microunits apart straddle the margin's edge (the plans of every built-in path are identical, see
//! docs/planning-scaling.md). Other seams are placed exactly, step by step.

use std::f32::consts::{PI, TAU};

use glam::{Vec2, Vec4};

use super::place::Stand;
use super::{Asks, BeamFit, Node};
use crate::motion::approx::atan2_4;
use crate::motion::steps::Step;
use crate::planning::features::StepFeatures;
use crate::planning::path::SampledPath;

/// How many times `keep` steps the cheap pass hands on to be placed exactly.
pub(super) const MARGIN: usize = 2;

/// A pool's steps as the cheap pass reads them: what the estimate needs of each, four steps to a chunk, lane by
/// lane, so that four steps are estimated in the time of about one.
pub(super) struct QuickPool {
    chunks: Vec<Chunk>,
    /// The steps, in the pool's order.
    steps: Vec<usize>,
}

/// Four steps' features, one per lane (a last chunk of fewer repeats its last step in the spare lanes).
#[derive(Clone, Copy)]
struct Chunk {
    duration_s: Vec4,
    speed_mps: Vec4,
    last_root_s: Vec4,
    root_end_m: Vec4,
    travel_yaw: Vec4,
    root_end_yaw: Vec4,
    heading_end: Vec4,
    root_end: [Vec4; 2],
    root_start: [Vec4; 2],
    velocity_start: [Vec4; 2],
    swing_start: [Vec4; 2],
}

impl QuickPool {
    /// The chunks of `pool`, whose steps' features are `features`.
    pub(super) fn new(steps: &[Step], features: &[StepFeatures], pool: &[usize]) -> Self {
        let chunks = pool
            .chunks(4)
            .map(|four| {
                let lane = |k: usize| four[k.min(four.len() - 1)];
                let of = |get: &dyn Fn(usize) -> f32| Vec4::new(get(lane(0)), get(lane(1)), get(lane(2)), get(lane(3)));
                let pair = |get: &dyn Fn(usize) -> Vec2| [of(&|i| get(i).x), of(&|i| get(i).y)];
                Chunk {
                    duration_s: of(&|i| features[i].duration_s.max(1e-3)),
                    speed_mps: of(&|i| features[i].speed_mps),
                    last_root_s: of(&|i| features[i].last_root_s),
                    root_end_m: of(&|i| features[i].root_end_m),
                    travel_yaw: of(&|i| features[i].travel_yaw),
                    root_end_yaw: of(&|i| features[i].root_end_yaw),
                    heading_end: of(&|i| features[i].heading_end),
                    root_end: pair(&|i| features[i].root_end),
                    root_start: pair(&|i| features[i].root_start),
                    velocity_start: pair(&|i| features[i].velocity_start),
                    swing_start: pair(&|i| steps[i].swing_start.position),
                }
            })
            .collect();
        Self { chunks, steps: pool.to_vec() }
    }

    /// What it holds, bytes.
    pub(super) fn bytes(&self) -> usize {
        self.chunks.len() * std::mem::size_of::<Chunk>() + self.steps.len() * std::mem::size_of::<usize>()
    }
}

/// [`crate::motion::ground::wrap_angle`] in four lanes, to [−π, π) where it wraps to (−π, π]: at ±π (a step
/// headed straight away from the path) a pivot's clamp may take the other sign than the exact placement's, an
/// estimate off for a step that cannot be among the best, and the best 2 × `keep` are placed exactly anyway.
fn wrap_4(a: Vec4) -> Vec4 {
    a - TAU * ((a + PI) / TAU).floor()
}

/// Sine and cosine in four lanes of angles within about 0.3 rad of 0 (the seam's pivot and bend, clamped to their
/// limits of 15° here), to about 10⁻¹⁰: Taylor series to the 7th and 8th power.
fn small_sin_cos_4(a: Vec4) -> (Vec4, Vec4) {
    let a2 = a * a;
    let sin = a * (1.0 - a2 / 6.0 * (1.0 - a2 / 20.0 * (1.0 - a2 / 42.0)));
    let cos = 1.0 - a2 / 2.0 * (1.0 - a2 / 12.0 * (1.0 - a2 / 30.0 * (1.0 - a2 / 56.0)));
    (sin, cos)
}

/// `ln(x)` in four lanes for `x` in 0.7–1.45 (a time scale within its limits, 0.8–1.25 by default), to about
/// 10⁻⁹: 2·atanh of (x − 1)/(x + 1) to the 9th power.
fn ln_near_one_4(x: Vec4) -> Vec4 {
    let u = (x - 1.0) / (x + 1.0);
    let u2 = u * u;
    2.0 * u * (1.0 + u2 * (1.0 / 3.0 + u2 * (1.0 / 5.0 + u2 * (1.0 / 7.0 + u2 / 9.0))))
}

/// Lanes `v` turned by lanes `(sin, cos)`, as [`crate::motion::ground::Rotation::apply`] turns one vector.
fn turn_4([x, y]: [Vec4; 2], (s, c): (Vec4, Vec4)) -> [Vec4; 2] {
    [c * x + s * y, -s * x + c * y]
}

/// Lanes' distances from `to`.
fn distance_4([x, y]: [Vec4; 2], [tx, ty]: [Vec4; 2]) -> Vec4 {
    let (dx, dy) = (x - tx, y - ty);
    (dx * dx + dy * dy).sqrt()
}

/// A point as lanes.
fn splat(v: Vec2) -> [Vec4; 2] {
    [Vec4::splat(v.x), Vec4::splat(v.y)]
}

impl BeamFit<'_> {
    /// The best `keep` of `pool`'s steps placed on `stand`, scored frame by frame: where the seam allows, the pool is
    /// first estimated cheaply (this module) and only its best [`MARGIN`] × `keep` placed exactly.
    pub(super) fn expand_on(
        &self,
        pool: &QuickPool,
        stand: &Stand,
        parent: Option<(u32, &Node)>,
        path: &SampledPath,
        asks: &Asks,
        keep: usize,
    ) -> Vec<Node> {
        let place = |i: usize| self.place_on(i, stand, path, asks);
        let handed_on = keep.max(1) * MARGIN;
        if handed_on >= pool.steps.len() || !self.quick_holds(stand, asks) {
            return self.expand(pool.steps.iter().copied(), place, parent, path, keep);
        }
        let mut quick = self.quick_estimates(pool, stand, path);
        quick.select_nth_unstable_by(handed_on - 1, |a, b| a.0.total_cmp(&b.0));
        quick.truncate(handed_on);
        // In the pool's order, so that what is placed exactly, and the order its best come out in, do not depend
        // on how the cheap pass's selection arranged them.
        quick.sort_unstable_by_key(|q| q.1);
        self.expand(quick.iter().map(|q| q.1), place, parent, path, keep)
    }

    /// True if [`Self::quick_estimates`] holds for steps placed on `stand`: a seam after a step, joined at the next
    /// step's first frame, with nothing to aim at, no cadence asked, nothing fenced, no turn-about, and limits the
    /// series cover.
    pub(super) fn quick_holds(&self, stand: &Stand, asks: &Asks) -> bool {
        let seam = &stand.seam;
        seam.previous.is_some()
            && seam.phase == 0
            && seam.turn_about.is_none()
            && asks.targets.is_empty()
            && asks.cadence_hz.is_none()
            && !stand.fenced
            && stand.max_pivot <= 0.3
            && stand.limits.bend_rad <= 0.3
            && stand.limits.time_scale.0 >= 0.7
            && stand.limits.time_scale.1 <= 1.45
    }

    /// Every step of `pool` with its estimate placed on `stand` ([`Self::place_on`]'s `estimate`), approximately;
    /// only where [`Self::quick_holds`].
    pub(super) fn quick_estimates(&self, pool: &QuickPool, stand: &Stand, path: &SampledPath) -> Vec<(f32, usize)> {
        let (seam, w, limits) = (&stand.seam, &self.options.weights, &stand.limits);
        let Some((root, velocity, trailing)) = seam.previous else { return Vec::new() };
        let (root, velocity, trailing) = (splat(root), splat(velocity), splat(trailing));
        let foot_weight =
            if seam.standing { w.seam_foot_m * super::place::STANDING_FOOT_FACTOR } else { w.seam_foot_m };
        let (t, here, origin) = (Vec4::splat(stand.t), splat(stand.here), splat(seam.origin));
        let (back_sin, back_cos) = stand.to_local.sin_cos();
        let (to_local, yaw) = ((Vec4::splat(back_sin), Vec4::splat(back_cos)), Vec4::splat(seam.yaw));
        let (least, most) = (Vec4::splat(limits.time_scale.0), Vec4::splat(limits.time_scale.1));
        let max_pivot = Vec4::splat(stand.max_pivot);
        let bend_limit = Vec4::splat(limits.bend_rad);
        let (stride_least, stride_most) = (Vec4::splat(limits.stride_scale.0), Vec4::splat(limits.stride_scale.1));
        let facings = path.asks_any_facing();
        let mut out = Vec::with_capacity(pool.steps.len());
        for (c, four) in pool.chunks.iter().zip(pool.steps.chunks(4)) {
            let d = c.duration_s;
            let chord = distance_4(path.position4(t + d), here) / d;
            let time_scale = Vec4::select(chord.cmpgt(Vec4::splat(1e-3)), c.speed_mps / chord, most).clamp(least, most);
            let end_s = t + c.last_root_s * time_scale;
            let target = path.position4(end_s);
            let local = turn_4([target[0] - origin[0], target[1] - origin[1]], to_local);
            let facing = path.facing4(end_s);
            // Steps that travel: pivoted along the path, bent onto it, stretched to reach it.
            let along = wrap_4(atan2_4(here[1] - target[1], target[0] - here[0]) - yaw - c.travel_yaw);
            let onto = wrap_4(atan2_4(-local[1], local[0]) - c.root_end_yaw);
            let pivot = along.clamp(-max_pivot, max_pivot);
            let bend = (onto - pivot).clamp(-bend_limit, bend_limit);
            let stride = (local[0] * local[0] + local[1] * local[1]).sqrt() / c.root_end_m;
            let pivot = (onto - bend).clamp(-max_pivot, max_pivot);
            // Turns on the spot: only the heading is matched.
            let travels = c.root_end_m.cmpgt(Vec4::splat(0.05));
            let stride = Vec4::select(travels, stride, Vec4::ONE).clamp(stride_least, stride_most);
            let pivot = Vec4::select(travels, pivot, Vec4::ZERO);
            let bend = Vec4::select(travels, bend, wrap_4(facing - yaw - c.heading_end)).clamp(-bend_limit, bend_limit);
            // The frame's turn, yaw + pivot, composed from the footprint's and the pivot's.
            let (sp, cp) = small_sin_cos_4(pivot);
            let (sy, cy) = (-to_local.0, to_local.1);
            let frame = (sy * cp + cy * sp, cy * cp - sy * sp);
            let stretched = [c.root_end[0] * stride, c.root_end[1] * stride];
            let end = turn_4(turn_4(stretched, small_sin_cos_4(bend)), frame);
            let end = [origin[0] + end[0], origin[1] + end[1]];
            let heading_end = yaw + pivot + bend + c.heading_end;
            let start = turn_4(c.root_start, frame);
            let moving = turn_4(c.velocity_start, frame);
            let lifted = turn_4(c.swing_start, frame);
            let fixed = w.time_warp * ln_near_one_4(time_scale).abs()
                + w.stride * (stride - 1.0).abs()
                + w.bend * bend.abs()
                + w.foot_yaw * pivot.abs()
                - w.duration * d * time_scale
                + w.seam_root_m * distance_4([origin[0] + start[0], origin[1] + start[1]], root)
                + w.seam_velocity * distance_4([moving[0] / time_scale, moving[1] / time_scale], velocity)
                + foot_weight * distance_4([origin[0] + lifted[0], origin[1] + lifted[1]], trailing);
            let heading_error = wrap_4(heading_end - facing).abs();
            let heading_weight = if facings {
                Vec4::from_array(end_s.to_array().map(|t| if path.asks_facing(t) { w.facing } else { w.heading }))
            } else {
                Vec4::splat(w.heading)
            };
            let estimate =
                fixed + w.final_m * distance_4(end, target) + heading_weight * heading_error * d * time_scale;
            out.extend(four.iter().zip(estimate.to_array()).map(|(&i, e)| (e, i)));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_approximations_are_within_their_stated_errors() {
        for i in 0..=20_000 {
            let a = -PI + i as f32 * (2.0 * PI / 20_000.0);
            let wrapped = wrap_4(Vec4::new(a, a + TAU, a - 3.0 * TAU, a + 7.0 * TAU)).to_array();
            assert!(wrapped.iter().all(|w| (w - a).abs() < 1e-5 || (w - a).abs() > TAU - 1e-5), "{a}: {wrapped:?}");
        }
        for i in 0..=1000 {
            let a = -0.3 + i as f32 * 0.0006;
            let (s, c) = small_sin_cos_4(Vec4::splat(a));
            assert!((s.x - a.sin()).abs() < 1e-7 && (c.x - a.cos()).abs() < 1e-7, "{a}: {s} {c}");
            let x = 0.7 + i as f32 * 0.00075;
            let ln = ln_near_one_4(Vec4::splat(x)).x;
            assert!((ln - x.ln()).abs() < 2e-7, "ln {x}: {ln} against {}", x.ln());
        }
    }

    #[test]
    fn the_cheap_estimates_are_the_exact_ones_to_a_few_microunits() -> super::super::index::tests::Outcome {
        let (mut compared, mut worst) = (0, 0.0f32);
        super::super::index::tests::on_the_spiral(|fit, path, asks, t, seam| {
            let stand = fit.stand(seam, t, path, asks);
            assert!(fit.quick_holds(&stand, asks));
            for side in 0..2 {
                let quick = fit.quick_estimates(&fit.t.quick_pools[0][side], &stand, path);
                assert_eq!(quick.len(), fit.t.by_support[0][side].len());
                for (e, i) in quick {
                    let exact = fit.place_on(i, &stand, path, asks).estimate;
                    worst = worst.max((e - exact).abs() / exact.abs().max(1.0));
                    compared += 1;
                }
            }
        })?;
        assert!(compared > 1000, "{compared}");
        // Measured: 1.1e-6 of the estimate at worst, over 4,928 steps placed on 11 seams.
        assert!(worst < 1e-5, "the cheap estimates are {worst} of the exact ones off");
        Ok(())
    }

    #[test]
    fn a_seam_keeps_the_steps_placing_every_step_exactly_keeps() -> super::super::index::tests::Outcome {
        let mut seams = 0;
        super::super::index::tests::on_the_spiral(|fit, path, asks, t, seam| {
            let stand = fit.stand(seam, t, path, asks);
            for side in 0..2 {
                let pool = &fit.t.by_support[0][side];
                for keep in [1, 8, 32] {
                    let place = |i: usize| fit.place_on(i, &stand, path, asks);
                    let mut whole: Vec<u32> =
                        fit.expand(pool.iter().copied(), place, None, path, keep).iter().map(|n| n.step).collect();
                    let mut quick: Vec<u32> = fit
                        .expand_on(&fit.t.quick_pools[0][side], &stand, None, path, asks, keep)
                        .iter()
                        .map(|n| n.step)
                        .collect();
                    whole.sort_unstable();
                    quick.sort_unstable();
                    assert_eq!(quick, whole, "keeping {keep} at {t} s");
                }
            }
            seams += 1;
        })?;
        assert!(seams > 5);
        Ok(())
    }
}
