//! What the ground asks of the footprints: stones and the goal stance's feet, landed in order, and keep-out regions.

use glam::Vec2;

use super::{Aim, Asks, BeamFit, Fence, Seam, Target};
use crate::motion::feet::Side;
use crate::motion::ground::{GroundFrame, rotate, wrap_angle, yaw_of};
use crate::planning::adapt::{AdaptLimits, Adaptation};
use crate::planning::cost::{CostWeights, KEEP_OUT_CLEARANCE_M};
use crate::planning::features::REST_SPEED_MPS;
use crate::planning::footprint::{FOOT_HALF_WIDTH_M, FOOT_HEEL_M, FOOT_TOE_M, FootOutline};
use crate::planning::path::{Path, Region, SampledPath};
use crate::planning::turn_about::the_way_round;

/// How near a candidate's landing must come to the next target for it to be adapted onto it, m: about what the
/// stride and bend limits can move a landing (±20% of a 0.7 m step, ±15° of bend and pivot).
pub const STONE_REACH_M: f32 = 0.3;

/// Farther than this from the foot a step stands on, nothing it lands or turns on can touch a target or a
/// keep-out region, m: the longest captured step (1.1 m) stretched by 20%, plus a foot's length.
pub(super) const TARGET_NEAR_M: f32 = 1.6;

/// How long after its time a target may still be landed on before it counts as missed, s: about two steps, so a
/// plan a little behind the path's clock still takes it.
pub const STONE_SLACK_S: f32 = 1.0;

/// The path's stones in order, then the stance's feet, the one nearer the previous control point first (it is
/// the one the walk comes to first).
pub(super) fn of_path(path: &Path) -> Vec<Target> {
    let c = path.constraints();
    let mut out: Vec<Target> = c
        .stones
        .iter()
        .zip(path.stone_times_s())
        .map(|(s, &time_s)| Target {
            position: s.position,
            side: s.side,
            facing_rad: s.facing_rad,
            time_s,
            stance: false,
        })
        .collect();
    if let Some(stance) = c.stance {
        let points = path.points();
        let before = points[points.len().saturating_sub(2)].position;
        let mut feet = [Side::Left, Side::Right];
        if stance.right.distance(before) < stance.left.distance(before) {
            feet.reverse();
        }
        out.extend(feet.iter().map(|&side| Target {
            position: stance.foot(side),
            side: Some(side),
            facing_rad: Some(stance.facing_rad),
            time_s: path.end_s(),
            stance: true,
        }));
    }
    out
}

impl<'p> Fence<'p> {
    pub(super) fn new(region: &'p Region) -> Self {
        let (centre, radius_m) = match region {
            Region::Circle { centre, radius_m } => (*centre, *radius_m),
            Region::Polygon(points) => {
                let centre = points.iter().copied().sum::<Vec2>() / points.len().max(1) as f32;
                (centre, points.iter().map(|p| p.distance(centre)).fold(0.0, f32::max))
            }
        };
        Self { region, centre, radius_m }
    }
}

/// What touching the keep-out regions costs a footprint at `ankle` with yaw `yaw_rad`.
pub(super) fn keep_out_cost(fences: &[Fence], ankle: Vec2, yaw_rad: f32, w: &CostWeights) -> f32 {
    // The outline lies within this disc about its middle.
    let middle = ankle + rotate(Vec2::new(0.5 * (FOOT_TOE_M - FOOT_HEEL_M), 0.0), yaw_rad);
    let reach = (0.5 * (FOOT_TOE_M + FOOT_HEEL_M)).hypot(FOOT_HALF_WIDTH_M) + KEEP_OUT_CLEARANCE_M;
    let mut outline = None;
    fences
        .iter()
        .map(|f| {
            if middle.distance(f.centre) > f.radius_m + reach || f.region.signed_distance(middle) > reach {
                return 0.0;
            }
            let gap = outline.get_or_insert_with(|| FootOutline::of(ankle, yaw_rad)).gap_m(f.region);
            if gap <= 0.0 {
                w.keep_out * (1.0 - gap)
            } else if gap < KEEP_OUT_CLEARANCE_M {
                w.clearance * (KEEP_OUT_CLEARANCE_M - gap)
            } else {
                0.0
            }
        })
        .sum()
}

/// Most a step onto the goal stance may lengthen or shorten, m, whatever its length.
pub const SETTLING_STRIDE_M: f32 = 0.10;

/// The limits for a step that lands a foot of the goal stance. People place a settling foot where it must go: a
/// shuffle of 0.2 m may become 0.3 m, which the walking limit (a fifth of its stride) would not let it (the door's
/// closing step sat at that limit, its foot 5.6 cm off the stance). Its turn keeps the walking limit: a bend turns
/// the foot and the body with it, away from the stance's facing (tried at 30°: the foot on its mark, 21° turned).
fn settling_limits(walking: &AdaptLimits, stride_m: f32) -> AdaptLimits {
    let by = SETTLING_STRIDE_M / stride_m.max(0.05);
    AdaptLimits {
        time_scale: walking.time_scale,
        stride_scale: (walking.stride_scale.0.min(1.0 - by).max(0.5), walking.stride_scale.1.max(1.0 + by)),
        bend_rad: walking.bend_rad,
    }
}

impl BeamFit<'_> {
    /// Takes the targets (stones, stance feet) into step `i` placed on `seam` at `t` with `adapt` and `pivot_rad`:
    /// misses what it passes, re-adapts it onto the next target where it lands within reach, and says what that
    /// costs.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn aim(
        &self,
        i: usize,
        seam: Seam,
        t: f32,
        path: &SampledPath,
        asks: &Asks,
        mut adapt: Adaptation,
        mut pivot_rad: f32,
    ) -> Aim {
        let w = &self.options.weights;
        let (f, step) = (&self.t.features[i], &self.library.steps[i]);
        let (walking, max_pivot) = self.limits_on(&seam);
        let mut asked = 0.0;
        let mut next_target = seam.next_target;
        let (mut stood, mut hit) = (false, false);
        let mut owed_s = seam.owed_s;
        let touchdown_s =
            t + step.touchdown_frame.saturating_sub(step.first_frame) as f32 * step.frame_time_s * adapt.time_scale;
        if touchdown_s > owed_s {
            asked += w.stone_miss;
            owed_s = f32::INFINITY;
        }
        // Targets the walk has gone past with no foot on them.
        while let Some(tg) = asks.targets.get(next_target)
            && touchdown_s > tg.time_s + STONE_SLACK_S
        {
            asked += w.stone_miss;
            next_target += 1;
        }
        // Targets further than any step's reach from the foot stood on are neither landed on nor passed by
        // this step: most candidates skip the geometry below.
        let within = |tg: &Target| tg.position.distance_squared(seam.origin) < TARGET_NEAR_M * TARGET_NEAR_M;
        if let Some(tg) = asks.targets.get(next_target)
            && seam.previous.is_some()
            && tg.side.is_none_or(|s| s == step.swing)
            && within(tg)
        {
            let frame = GroundFrame { origin: seam.origin, yaw: seam.yaw + pivot_rad };
            let landing = frame.to_parent(adapt.ground(step.swing_end.position, 1.0));
            if landing.distance(tg.position) < STONE_REACH_M {
                // Stride and turn that put the landing on the target: the bend first (it keeps the support
                // foot still), the pivot for what the bend cannot turn.
                let reach = step.swing_end.position;
                let limits = if tg.stance { settling_limits(&walking, reach.length()) } else { walking };
                let wanted = rotate(tg.position - seam.origin, -seam.yaw);
                let turn = wrap_angle(yaw_of(wanted) - yaw_of(reach));
                let turn = seam.turn_about.map_or(turn, |sense| the_way_round(turn, sense));
                let bend = (turn - pivot_rad).clamp(-limits.bend_rad, limits.bend_rad);
                pivot_rad = (turn - bend).clamp(-max_pivot, max_pivot);
                adapt = limits.clamp(Adaptation {
                    stride_scale: wanted.length() / reach.length().max(1e-3),
                    bend_rad: bend,
                    ..adapt
                });
                let frame = GroundFrame { origin: seam.origin, yaw: seam.yaw + pivot_rad };
                let landed = frame.to_parent(adapt.ground(reach, 1.0));
                asked += w.stone_m * landed.distance(tg.position);
                if let Some(facing) = tg.facing_rad {
                    let yaw = frame.yaw + step.swing_end.yaw + adapt.bend_rad;
                    asked += w.stone_yaw * wrap_angle(yaw - facing).abs();
                }
                next_target += 1;
                hit = true;
                if next_target == asks.targets.len() && tg.stance {
                    stood = true;
                    // The body too ends facing the stance's way, and so does the first stance foot, which this
                    // step may have pivoted.
                    if let Some(facing) = tg.facing_rad {
                        let heading_end = frame.yaw + adapt.bend_rad + f.heading_end;
                        asked += w.stone_yaw * wrap_angle(heading_end - facing).abs();
                        asked += w.stone_yaw * wrap_angle(frame.yaw - facing).abs();
                    }
                    if !f.ends_at_rest {
                        // The walk ends on this step: best one that comes to rest.
                        let speed = f.end_speed_mps * adapt.stride_scale / adapt.time_scale;
                        asked += w.rest * speed.max(REST_SPEED_MPS);
                    }
                }
            }
        }
        // A target the landing has left behind along the path is out of reach of every step after it: missed
        // now, or a step that leaves it behind would look cheaper than one that reaches it until its time ran out.
        if !hit
            && let Some(tg) = asks.targets.get(next_target)
            && touchdown_s > tg.time_s - STONE_SLACK_S
            && within(tg)
        {
            let frame = GroundFrame { origin: seam.origin, yaw: seam.yaw + pivot_rad };
            let landing = frame.to_parent(adapt.ground(step.swing_end.position, 1.0));
            if (tg.position - landing).dot(path.tangent(touchdown_s)) < -STONE_REACH_M {
                asked += w.stone_miss;
                next_target += 1;
            }
        }
        // Stones are stepped on one after the other, like the stance's two feet: once a foot is on one, the
        // next footprint must be on the next, or the run is broken and that one is missed.
        let chained = seam.on_target
            && !hit
            && next_target == seam.next_target
            && next_target > 0
            && asks.targets.get(next_target).is_some_and(|t| t.stance == asks.targets[next_target - 1].stance);
        let ends = t + f.duration_s * adapt.time_scale >= asks.end_s - 1e-4;
        if chained && asks.targets[next_target].stance {
            // The walk ends in the stance, so everything that does not stand it pays at about this time.
            asked += w.stone_miss;
            next_target += 1;
        } else if chained {
            // A stone missed now, but paid when the walk passes it, as a plan that never came near the run
            // pays: charged at once it would make reaching the stone before it look worse than not trying.
            if owed_s.is_finite() {
                asked += w.stone_miss;
            }
            owed_s = asks.targets[next_target].time_s + STONE_SLACK_S;
            next_target += 1;
        }
        if ends {
            // The walk ends with this step: what it has not reached it misses.
            let owed = usize::from(owed_s.is_finite()) + (asks.targets.len() - next_target);
            asked += w.stone_miss * owed as f32;
            next_target = asks.targets.len();
            owed_s = f32::INFINITY;
        }
        Aim { adapt, pivot_rad, asked, next_target, stood, hit, owed_s }
    }
}
