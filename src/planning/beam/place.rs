//! One candidate: placed on the footprint it stands on, adapted in closed form with its O(1) estimate, then scored
//! frame by frame.

use glam::Vec2;

use super::index::{SeamBound, polar};
use super::targets::{TARGET_NEAR_M, keep_out_cost};
use super::{Aim, Asks, BeamFit, Node, Placed, Seam};
use crate::motion::ground::{GroundFrame, Rotation, rotate, wrap_angle, yaw_of};
use crate::planning::adapt::{AdaptLimits, Adaptation};
use crate::planning::path::SampledPath;
use crate::planning::plan::CostTerms;
use crate::planning::turn_about::{EASED_PIVOT_SHARE, WRONG_WAY_S, WRONG_WAY_TOLERANCE_RAD, the_way_round};

/// How much more the lifted foot's mismatch costs on the first step from a standing start: that foot is where the
/// stance puts it, and a step that has it elsewhere makes it jump there when the walk begins. On a 5 m walk from
/// feet side by side, ×1 took a walking step whose trailing foot was 0.44 m behind the stance; ×4 the same; ×10 a
/// start step 0.10 m off (the library's nearest), at the cost of lagging a path that leaves at walking speed (path
/// error 0.039 → 0.089 m).
pub(super) const STANDING_FOOT_FACTOR: f32 = 10.0;

/// Where the swing foot is on the ground at frame `k` of `step`, in the step's frame: its lift-off and landing
/// blended by how far through the swing `k` is (eased, as a foot speeds up and slows down), for seams that join a
/// step part-way.
fn swing_foot_at(step: &crate::motion::steps::Step, k: usize) -> Vec2 {
    let swing = step.touchdown_frame.saturating_sub(step.first_frame).max(1) as f32;
    let eased = crate::motion::ease::smoothstep(k as f32 / swing);
    step.swing_start.position.lerp(step.swing_end.position, eased)
}

/// What placing any step on one seam at one time shares, worked out once for the hundreds of steps placed there:
/// taken per step, its sines and cosines, path lookups and keep-out test were a fifth of the planner's instructions.
#[derive(Clone, Copy)]
pub(super) struct Stand {
    pub(super) seam: Seam,
    /// When the step begins (or, for a seam that joins it part-way, when that frame is), s.
    pub(super) t: f32,
    /// Where the path is then.
    pub(super) here: Vec2,
    pub(super) limits: AdaptLimits,
    pub(super) max_pivot: f32,
    /// Into the frame of the footprint stood on.
    pub(super) to_local: Rotation,
    /// True if a keep-out region is near enough the footprint for its steps to touch it.
    pub(super) fenced: bool,
}

impl BeamFit<'_> {
    /// What every step placed on `seam` at `t` shares.
    pub(super) fn stand(&self, seam: Seam, t: f32, path: &SampledPath, asks: &Asks) -> Stand {
        let (limits, max_pivot) = self.limits_on(&seam);
        Stand {
            seam,
            t,
            here: path.position(t),
            limits,
            max_pivot,
            to_local: Rotation::new(-seam.yaw),
            fenced: asks.keep_out.iter().any(|f| f.centre.distance(seam.origin) < f.radius_m + TARGET_NEAR_M),
        }
    }

    /// Places and adapts step `i` on `seam` at `t`, with its O(1) cost estimate. `t` is when the step begins, or
    /// for a seam that joins it part-way ([`Seam::phase`]) when that frame is.
    #[cfg(test)]
    pub(super) fn place(&self, i: usize, seam: Seam, t: f32, path: &SampledPath, asks: &Asks) -> Placed {
        self.place_on(i, &self.stand(seam, t, path, asks), path, asks)
    }

    /// Places and adapts step `i` on a seam already [stood on](Self::stand), with its O(1) cost estimate.
    pub(super) fn place_on(&self, i: usize, stand: &Stand, path: &SampledPath, asks: &Asks) -> Placed {
        let (seam, t) = (stand.seam, stand.t);
        let w = &self.options.weights;
        let f = &self.t.features[i];
        let step = &self.library.steps[i];
        let from_frame = seam.phase.min(step.root.len().saturating_sub(1));
        let skipped_s = from_frame as f32 * step.frame_time_s;
        // What is left of the step from where it is joined: all of it but for a walk under way.
        let d = (f.duration_s - skipped_s).max(1e-3);
        let (root_from, speed) = if from_frame == 0 {
            (f.root_start, f.speed_mps)
        } else {
            (step.root[from_frame], step.root[from_frame].distance(f.root_end) / d)
        };
        let chord = path.position(t + d).distance(stand.here) / d;
        let (limits, max_pivot) = (stand.limits, stand.max_pivot);
        let time_scale = match asks.cadence_hz {
            // A cadence asked sets the step's time, and its stride then follows the path: warped to the path's
            // speed instead, a step's time is its stride over that speed, which the cadence term alone could only
            // choose among (a 3 m/s run asked 150 or 200 steps a minute kept steps of 0.44 s).
            Some(hz) => 1.0 / (hz * f.duration_s.max(1e-3)),
            None if chord > 1e-3 => speed / chord,
            None => limits.time_scale.1,
        };
        let time_scale = time_scale.clamp(limits.time_scale.0, limits.time_scale.1);
        let end_s = t + (f.last_root_s - skipped_s) * time_scale;
        let target = path.position(end_s);
        let local = stand.to_local.apply(target - seam.origin);
        let (stride, pivot, bend) = if seam.previous.is_none() {
            // The first step has no footprint to stand on: it stays where the report puts it, only its time warped.
            (1.0, 0.0, 0.0)
        } else if f.root_end_m > 0.05 {
            // The support foot pivots so the step travels the way the path does, and the bend puts its end on the
            // path. Turning by the bend alone is unstable: the bend turns the landing foot too, the next step
            // inherits that yaw and must bend back further, and the feet zigzag; the pivot resets the yaw each step.
            let mut along = wrap_angle(yaw_of(target - stand.here) - seam.yaw - f.travel_yaw);
            let mut onto = wrap_angle(yaw_of(local) - f.root_end_yaw);
            if let Some(sense) = seam.turn_about {
                (along, onto) = (the_way_round(along, sense), the_way_round(onto, sense));
            }
            let pivot = along.clamp(-max_pivot, max_pivot);
            let bend = (onto - pivot).clamp(-limits.bend_rad, limits.bend_rad);
            (local.length() / f.root_end_m, (onto - bend).clamp(-max_pivot, max_pivot), bend)
        } else {
            // A turn on the spot: only the heading can be matched.
            let turn = wrap_angle(path.facing(end_s) - seam.yaw - f.heading_end);
            (1.0, 0.0, seam.turn_about.map_or(turn, |sense| the_way_round(turn, sense)))
        };
        let adapt = limits.clamp(Adaptation { time_scale, stride_scale: stride, bend_rad: bend, eased_pivot_rad: 0.0 });
        let aim = if asks.targets.is_empty() {
            Aim {
                adapt,
                pivot_rad: pivot,
                asked: 0.0,
                next_target: seam.next_target,
                stood: false,
                hit: false,
                owed_s: seam.owed_s,
            }
        } else {
            self.aim(i, seam, t - skipped_s * adapt.time_scale, path, asks, adapt, pivot)
        };
        let (mut adapt, pivot_rad, mut asked) = (aim.adapt, aim.pivot_rad, aim.asked);
        if seam.turn_about.is_some() {
            // Turning about, the walker spins on the planted foot as the other lifts, rather than the root jumping
            // round it at the seam.
            adapt.eased_pivot_rad = EASED_PIVOT_SHARE * pivot_rad;
        }
        let start_s = t - skipped_s * adapt.time_scale;
        let frame = GroundFrame { origin: seam.origin, yaw: seam.yaw + pivot_rad };
        if stand.fenced {
            let landing = frame.to_parent(adapt.ground(step.swing_end.position, 1.0));
            let landing_yaw = frame.yaw + step.swing_end.yaw + adapt.bend_rad;
            asked += keep_out_cost(&asks.keep_out, landing, landing_yaw, w);
            // The support foot as it turns in place, and the first one, which no earlier step has checked.
            if pivot_rad != 0.0 || seam.previous.is_none() {
                asked += keep_out_cost(&asks.keep_out, frame.origin, frame.yaw, w);
            }
        }
        let turned = Rotation::new(frame.yaw);
        let end = frame.origin + turned.apply(adapt.ground(f.root_end, 1.0));
        let heading_end = frame.yaw + adapt.bend_rad + f.heading_end;
        // In a turn-about, turning the other way round from the path's is facing ever further off until the walker
        // has turned all the way: priced as the turn held for a turn-about's time.
        let wrong_way = match seam.turn_about {
            Some(sense) => {
                // Where the body ends, turned from the foot it stood on as that foot landed (the way the walker was
                // headed), unwrapped through the pivot and the bend. Counting only the body's own turn over the step
                // instead (from the frame it is joined at) chose steps that turned the right way but carried the walk
                // on past the turn: Bandai's turn-about 0.152 -> 0.560 m at worst (with 90° limits).
                let turn = pivot_rad + adapt.bend_rad + f.heading_end;
                let weight = if path.asks_facing(start_s) { w.facing } else { w.heading };
                if turn * sense < -WRONG_WAY_TOLERANCE_RAD { weight * turn.abs() * WRONG_WAY_S } else { 0.0 }
            }
            None => 0.0,
        };
        let mut fixed = wrong_way
            + w.time_warp * adapt.time_scale.ln().abs()
            + w.stride * (adapt.stride_scale - 1.0).abs()
            + w.bend * adapt.bend_rad.abs()
            + w.foot_yaw * pivot_rad.abs()
            - w.duration * d * adapt.time_scale
            + asked;
        if let Some(hz) = asks.cadence_hz {
            // The whole step's time as adapted, however much of it is on the path: a cadence is how often feet land.
            fixed += w.cadence * (f.duration_s * adapt.time_scale * hz).max(1e-3).ln().abs();
        }
        if let Some((root, velocity, trailing)) = seam.previous {
            // Where part of the pivot is eased in, the step starts turned back by what is still to come of it.
            let w0 = Adaptation::weight(step, from_frame as f32);
            let yaw = frame.yaw + adapt.at(w0).1 - adapt.bend_rad * w0;
            // Most steps are joined at their first frame with nothing eased in: the frame's own turn, bit for bit.
            let turned = if yaw.to_bits() == frame.yaw.to_bits() { turned } else { Rotation::new(yaw) };
            let (velocity_from, trailing_from) = if from_frame == 0 {
                (f.velocity_start, step.swing_start.position)
            } else {
                let next = step.root[(from_frame + 1).min(step.root.len() - 1)];
                ((next - root_from) / step.frame_time_s.max(1e-4), swing_foot_at(step, from_frame))
            };
            let foot_weight = if seam.standing { w.seam_foot_m * STANDING_FOOT_FACTOR } else { w.seam_foot_m };
            fixed += w.seam_root_m * (frame.origin + turned.apply(root_from)).distance(root)
                + w.seam_velocity * (turned.apply(velocity_from) / adapt.time_scale).distance(velocity)
                + foot_weight * (frame.origin + turned.apply(trailing_from)).distance(trailing);
        }
        let end_s = start_s + f.last_root_s * adapt.time_scale;
        let target = path.position(end_s);
        let heading_error = wrap_angle(heading_end - path.facing(end_s)).abs();
        let heading_weight = if path.asks_facing(end_s) { w.facing } else { w.heading };
        // A run of stones this step breaks is owed from now on, as partial plans are ranked.
        let owes = if aim.owed_s.is_finite() && !seam.owed_s.is_finite() { w.stone_miss } else { 0.0 };
        let estimate =
            fixed + owes + w.final_m * end.distance(target) + heading_weight * heading_error * d * adapt.time_scale;
        Placed {
            step: i,
            frame,
            adapt,
            start_s,
            from_frame,
            fixed,
            estimate,
            next_target: aim.next_target as u16,
            stood: aim.stood,
            on_target: aim.hit,
            owed_s: aim.owed_s,
        }
    }

    /// What bounds [`Self::place_on`]'s estimate on `seam` at `t` from below, term by term (see [`super::index`]): the
    /// seam's three terms, the end of the step unless a target may re-adapt it, and the duration reward. Only for a
    /// seam that follows a step and joins the next at its first frame.
    pub(super) fn seam_bound<'p>(&'p self, seam: &Seam, t: f32, path: &'p SampledPath, asks: &Asks) -> SeamBound<'p> {
        let w = &self.options.weights;
        let (limits, max_pivot) = self.limits_on(seam);
        let (root, velocity, trailing) = seam.previous.unwrap_or_default();
        let local = |v: Vec2| polar(rotate(v, -seam.yaw));
        SeamBound {
            root: local(root - seam.origin),
            velocity: local(velocity),
            trailing: local(trailing - seam.origin),
            seam_foot: if seam.standing { w.seam_foot_m * STANDING_FOOT_FACTOR } else { w.seam_foot_m },
            weights: w,
            limits,
            max_pivot_rad: max_pivot,
            aimed: !asks.targets.is_empty(),
            turning_about: seam.turn_about.is_some(),
            start_s: t,
            origin: seam.origin,
            yaw: seam.yaw,
            path,
        }
    }

    /// Scores a placed candidate frame by frame; returns its cost terms and the node it leads to.
    pub(super) fn score(&self, p: &Placed, parent: Option<(u32, &Node)>, path: &SampledPath) -> Node {
        let w = &self.options.weights;
        let step = &self.library.steps[p.step];
        let f = &self.t.features[p.step];
        let dt = step.frame_time_s * p.adapt.time_scale;
        let t = p.start_s;
        let (mut path_sum, mut heading_sum, mut facing_sum) = (0.0, 0.0, 0.0);
        let mut last = Vec2::ZERO;
        // Frames before the path's start (a first step joined part-way) are not on it.
        let samples = || f.samples.iter().filter(|s| s.0 >= p.from_frame);
        for &(k, wk) in samples() {
            let (scale, turn) = p.adapt.at(wk);
            let root = p.frame.to_parent(rotate(step.root[k] * scale, turn));
            let at = t + k as f32 * dt;
            last = root;
            path_sum += root.distance(path.position(at));
            let error = wrap_angle(p.frame.yaw + turn + step.root_heading[k] - path.facing(at)).abs();
            if path.asks_facing(at) {
                facing_sum += error;
            } else {
                heading_sum += error;
            }
        }
        let n = samples().count().max(1) as f32;
        let (path_m, heading_rad, facing_rad) = (path_sum / n, heading_sum / n, facing_sum / n);
        let end_s = t + step.root.len() as f32 * dt;
        // The part of the step on the path's clock.
        let duration_s = (step.root.len() - p.from_frame) as f32 * dt;
        let final_m = last.distance(path.position(t + (step.root.len().saturating_sub(1)) as f32 * dt));
        // Where the path asks no facing the facing term is 0 and the sum is exactly the one without it.
        let total = duration_s * (w.path * path_m + w.heading * heading_rad + w.facing * facing_rad)
            + w.final_m * final_m
            + p.fixed;
        let landing = p.frame.to_parent(p.adapt.ground(step.swing_end.position, 1.0));
        Node {
            parent: parent.map(|(i, _)| i),
            step: p.step as u32,
            frame: p.frame,
            adapt: p.adapt,
            cost: CostTerms { path_m, final_m, time_s: -duration_s, total },
            start_s: t,
            end_s,
            landing,
            landing_yaw: wrap_angle(p.frame.yaw + step.swing_end.yaw + p.adapt.bend_rad),
            swing: step.swing,
            support: p.frame.origin,
            root_end: last,
            velocity_end: rotate(rotate(f.velocity_end, p.adapt.bend_rad) * p.adapt.stride_scale, p.frame.yaw)
                / p.adapt.time_scale,
            total: parent.map_or(0.0, |(_, n)| n.total) + total,
            next_target: p.next_target,
            stood: p.stood,
            on_target: p.on_target,
            owed_s: p.owed_s,
        }
    }

    /// The best `candidates` of `pool` placed on `seam`, scored frame by frame.
    pub(super) fn expand(
        &self,
        pool: impl Iterator<Item = usize>,
        place: impl Fn(usize) -> Placed,
        parent: Option<(u32, &Node)>,
        path: &SampledPath,
        keep: usize,
    ) -> Vec<Node> {
        let mut placed: Vec<Placed> = pool.map(place).collect();
        let keep = keep.max(1).min(placed.len());
        if keep < placed.len() {
            placed.select_nth_unstable_by(keep - 1, |a, b| a.estimate.total_cmp(&b.estimate));
            placed.truncate(keep);
        }
        placed.iter().map(|p| self.score(p, parent, path)).collect()
    }
}
