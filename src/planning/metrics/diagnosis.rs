//! Diagnosis: the warnings a plan earns ([`Warning`]), each saying where it falls short of its path and why.

use crate::motion::feet::Side;
use crate::motion::ground::{wrap_angle, yaw_of};
use crate::motion::library::Library;
use crate::planning::AdaptLimits;
use crate::planning::path::{Path, Region, Stance};
use crate::planning::plan::Plan;
use crate::planning::settle::settle_warnings;
use crate::planning::warning::{Crossing, FacingCause, GoalCause, LagCause, StartCause, StoneCause, Stride, Warning};

use super::scoring::*;

/// A warning where either foot of the walk's first step is more than [`STONE_WARNING_M`] from the start stance.
fn start_warning(stance: &Stance, plan: &Plan) -> Option<Warning> {
    let first = plan.steps.first()?;
    let (side, error_m) = start_errors(plan, stance)?;
    if error_m <= STONE_WARNING_M {
        return None;
    }
    let cause = if first.support.position.distance(stance.foot(first.support.side)) > STONE_WARNING_M {
        StartCause::Planner(plan.method.clone())
    } else {
        StartCause::NoStartStep
    };
    Some(Warning::StartStance { side, error_m, cause })
}

/// Where the path itself runs over `region` (sampled every 20 ms); `None` where it never does.
fn path_crossing(path: &Path, region: &Region) -> Option<Crossing> {
    let (mut from, mut to) = (f32::INFINITY, f32::NEG_INFINITY);
    let n = (path.duration_s() / 0.02).ceil() as usize;
    for i in 0..=n {
        let t = path.start_s() + i as f32 * 0.02;
        if region.signed_distance(path.at(t).position) < 0.0 {
            from = from.min(t);
            to = to.max(t);
        }
    }
    (from <= to).then(|| Crossing {
        from_s: from,
        to_s: to,
        across_m: path.at(to).arc_length_m - path.at(from).arc_length_m,
    })
}

/// Every warning about `plan`: one per lagging stretch, naming the time span and the likely reason, one per stretch
/// walked where the path runs, then one per constraint of the path it does not meet ([`constraint_warnings`]).
pub fn lag_warnings(plan: &Plan, path: &Path, library: &Library) -> Vec<Warning> {
    let mut out = stretch_warnings(plan, path, library);
    out.extend(crate::planning::gait::gait_warnings(plan, path, library));
    out.extend(constraint_warnings(plan, path, library));
    out
}

/// One warning per lagging stretch, naming the time span and the likely reason.
fn stretch_warnings(plan: &Plan, path: &Path, library: &Library) -> Vec<Warning> {
    let reach = LibraryReach::of(library);
    // Where the path runs, what the running steps reach: with 1,857 running steps beside 403 walking ones, nine in
    // ten of all of them make 3.16 m/s, which an 8 m/s path was said to be faster than, where the runs make 4.0.
    let runs = library.steps.iter().any(|s| s.gait == crate::motion::steps::Gait::Run);
    let run_reach = runs.then(|| LibraryReach::of_gait(library, crate::motion::steps::Gait::Run));
    let crossings: Vec<(usize, Crossing)> = path
        .constraints()
        .keep_out
        .iter()
        .enumerate()
        .filter_map(|(i, r)| path_crossing(path, r).map(|c| (i, c)))
        .collect();
    let stride = StepSpan::of(library).stride();
    lag_stretches(plan, path)
        .iter()
        .map(|s| {
            // A walk held up by ground it may not step on falls behind from where the path reaches that ground: the
            // region is the reason, not the steps.
            let blocking = crossings.iter().find(|(_, c)| s.from_s <= c.to_s + LAG_MERGE_GAP_S && s.to_s >= c.from_s);
            let (reach, running) = match run_reach {
                Some(r) if s.path_speed_mps >= crate::planning::gait::RUN_FROM_MPS => (r, true),
                _ => (reach, false),
            };
            let cause = if let Some(&(index, crossing)) = blocking {
                LagCause::KeepOut { index, region: path.constraints().keep_out[index].clone(), crossing, stride }
            } else if s.path_speed_mps > reach.speed_mps {
                LagCause::TooFast { path_mps: s.path_speed_mps, library_mps: reach.speed_mps, running }
            } else if s.path_turn_rate > reach.turn_rate {
                LagCause::TooSharp { path_rad_s: s.path_turn_rate, library_rad_s: reach.turn_rate }
            } else {
                LagCause::Drifted { library_mps: reach.speed_mps, library_rad_s: reach.turn_rate }
            };
            Warning::Lag { from_s: s.from_s, to_s: s.to_s, worst_m: s.worst_m, cause }
        })
        .collect()
}

/// A stone or stance foot further than this from its footprint is reported, m (the aim).
pub const STONE_WARNING_M: f32 = 0.05;
/// A body facing further than this from the one asked, at the end or on average, is reported, degrees.
pub const FACING_WARNING_DEG: f32 = 10.0;
/// A step that walks within this of the way a path asks (forwards, sideways, backwards) counts as one the library
/// has for it, rad.
const DIRECTION_MATCH_RAD: f32 = 0.35;

/// What a library's steps can reach, for saying why a constraint was not met.
struct StepSpan {
    /// Longest captured step (support ankle to landing), m.
    longest_m: f32,
    /// Shortest one, m.
    shortest_m: f32,
    /// Per step, the way it travels against the body's heading, rad (0 forwards, π backwards).
    directions: Vec<f32>,
    /// Of the steps that come to rest, how far each lands from the support foot, m.
    resting_m: Vec<f32>,
}

impl StepSpan {
    fn of(library: &Library) -> Self {
        let lengths = library.steps.iter().map(|s| s.length_m());
        let (shortest_m, longest_m) = lengths.fold((f32::INFINITY, 0.0f32), |(a, b), l| (a.min(l), b.max(l)));
        let directions = library.steps.iter().map(crate::planning::features::travel_off_heading).collect();
        let resting_m = library.steps.iter().filter(|s| s.ends_at_rest).map(|s| s.length_m()).collect();
        Self { longest_m, shortest_m, directions, resting_m }
    }

    /// The longest step and how far adapting stretches it.
    fn stride(&self) -> Stride {
        Stride { longest_m: self.longest_m, stretch: AdaptLimits::default().stride_scale.1 }
    }

    /// The library's step whose direction is nearest `wanted`, as the angle between them, rad.
    fn nearest_direction(&self, wanted: f32) -> f32 {
        self.directions.iter().map(|&d| wrap_angle(d - wanted).abs()).fold(std::f32::consts::PI, f32::min)
    }
}

/// One warning per constraint `plan` does not meet, naming it and, where it can tell, why: a region the path runs
/// through with no step fitting beside it, stones further apart than the library's longest step, a stance or a
/// facing no step walks into.
pub fn constraint_warnings(plan: &Plan, path: &Path, library: &Library) -> Vec<Warning> {
    let c = path.constraints();
    if c.is_empty() {
        return Vec::new();
    }
    let span = StepSpan::of(library);
    let stride = span.stride();
    let shrink = AdaptLimits::default().stride_scale.0;
    let mut out = Vec::new();
    let prints = plan.footprints();
    let touches = keep_out_touches(plan, path);
    for (index, region) in c.keep_out.iter().enumerate() {
        let here: Vec<&KeepOutTouch> = touches.iter().filter(|t| t.region == index).collect();
        if here.is_empty() {
            continue;
        }
        out.push(Warning::KeepOut {
            index,
            region: region.clone(),
            times_s: here.iter().map(|t| prints[t.footprint].time_s).collect(),
            deepest_m: here.iter().map(|t| t.depth_m).fold(0.0, f32::max),
            crossing: path_crossing(path, region),
            stride,
        });
    }
    let errors = stone_errors(plan, path);
    for (index, (stone, &error)) in c.stones.iter().zip(&errors).enumerate() {
        if error <= STONE_WARNING_M {
            continue;
        }
        let gap = (index > 0).then(|| stone.position.distance(c.stones[index - 1].position));
        let cause = match gap {
            Some(gap_m) if gap_m > stride.stretched_m() => StoneCause::TooFar { gap_m, stride },
            Some(gap_m) if gap_m < span.shortest_m * shrink => {
                StoneCause::TooNear { gap_m, shortest_m: span.shortest_m }
            }
            _ if error.is_infinite() => StoneCause::NoFootprint(stone.side),
            _ => StoneCause::NotAdapted,
        };
        out.push(Warning::Stone { index, at: stone.position, miss_m: error, cause });
    }
    if let (Some(stance), Some(e)) = (c.stance, stance_errors(plan, path)) {
        for (side, error_m) in [(Side::Left, e.left_m), (Side::Right, e.right_m)] {
            if error_m > STONE_WARNING_M {
                let cause = if plan.duration_s() + 1e-3 < path.duration_s() * 0.9 {
                    GoalCause::EndsEarly
                } else {
                    let width_m = stance.left.distance(stance.right);
                    let fitting = span.resting_m.iter().filter(|&&l| (l - width_m).abs() <= 0.2 * width_m).count();
                    GoalCause::Width { width_m, fitting, resting: span.resting_m.len() }
                };
                out.push(Warning::GoalStance { side, error_m, goal: stance.foot(side), cause });
            }
        }
    }
    if let Some(stance) = c.stance {
        out.extend(settle_warnings(&stance, &plan.steps, plan.settle.as_ref(), path));
    }
    if let Some(stance) = c.start {
        out.extend(start_warning(&stance, plan));
    }
    let metrics = measure(plan, path, 0.0);
    if let Some(off_deg) = metrics.final_facing_error_deg
        && off_deg > FACING_WARNING_DEG
    {
        out.push(Warning::EndFacing { off_deg });
    }
    if let Some(mean_deg) = metrics.mean_facing_error_deg
        && mean_deg > FACING_WARNING_DEG
    {
        // The way the path asks to walk relative to the body, where it asks most: forwards, sideways, backwards.
        let (mut worst, mut worst_t) = (0.0f32, path.start_s());
        let n = (path.duration_s() / 0.05).ceil() as usize;
        for i in 0..=n {
            let t = path.start_s() + i as f32 * 0.05;
            let p = path.at(t);
            if let Some(f) = path.requested_facing(t)
                && p.speed_mps > HEADING_MIN_SPEED_MPS
            {
                let off = wrap_angle(yaw_of(p.tangent) - f);
                if off.abs() > worst.abs() {
                    (worst, worst_t) = (off, t);
                }
            }
        }
        let nearest = span.nearest_direction(worst);
        let cause = if nearest > DIRECTION_MATCH_RAD {
            FacingCause::NoStepWalksSo { asked_rad: worst, at_s: worst_t, nearest_rad: nearest }
        } else {
            FacingCause::NotKept { asked_rad: worst }
        };
        out.push(Warning::MeanFacing { mean_deg, cause });
    }
    out
}

#[cfg(test)]
#[path = "diagnosis_tests.rs"]
mod tests;
