//! Diagnosis: the warnings a plan earns, one line each, saying where it falls short of its path and why.

use crate::motion::feet::Side;
use crate::motion::ground::{wrap_angle, yaw_of};
use crate::motion::library::Library;
use crate::planning::AdaptLimits;
use crate::planning::path::{Path, Region, Stance};
use crate::planning::plan::Plan;
use crate::planning::settle::settle_warnings;

use super::scoring::*;

/// A warning where either foot of the walk's first step is more than [`STONE_WARNING_M`] from the start stance.
fn start_warning(stance: &Stance, plan: &Plan) -> Option<String> {
    let first = plan.steps.first()?;
    let (side, error) = start_errors(plan, stance)?;
    if error <= STONE_WARNING_M {
        return None;
    }
    let why = if first.support.position.distance(stance.foot(first.support.side)) > STONE_WARNING_M {
        format!("the {} planner does not start from a start stance (use best or beam)", plan.method)
    } else {
        "the steps that start the walk begin with their feet as they were captured, and none of those that fit \
         the path begins with its feet as this stance has them; a stance as wide as the walker's own (about 0.2 m), \
         or a path that starts slowly, lets a start step fit"
            .to_string()
    };
    Some(format!("start stance: the {} foot starts {error:.2} m from where the stance puts it: {why}", side.name()))
}

/// First and last time the path itself runs over `region`, s (sampled every 20 ms); `None` where it never does.
fn path_crossing(path: &Path, region: &Region) -> Option<(f32, f32)> {
    let (mut from, mut to) = (f32::INFINITY, f32::NEG_INFINITY);
    let n = (path.duration_s() / 0.02).ceil() as usize;
    for i in 0..=n {
        let t = path.start_s() + i as f32 * 0.02;
        if region.signed_distance(path.at(t).position) < 0.0 {
            from = from.min(t);
            to = to.max(t);
        }
    }
    (from <= to).then_some((from, to))
}

/// Every warning about `plan`: one line per lagging stretch, naming the time span and the likely reason, then one
/// per constraint of the path it does not meet ([`constraint_warnings`]).
pub fn lag_warnings(plan: &Plan, path: &Path, library: &Library) -> Vec<String> {
    let mut out = stretch_warnings(plan, path, library);
    out.extend(crate::planning::gait::gait_warnings(plan, path, library));
    out.extend(constraint_warnings(plan, path, library));
    out
}

/// One line per lagging stretch, naming the time span and the likely reason.
fn stretch_warnings(plan: &Plan, path: &Path, library: &Library) -> Vec<String> {
    let reach = LibraryReach::of(library);
    let crossings: Vec<(usize, (f32, f32))> = path
        .constraints()
        .keep_out
        .iter()
        .enumerate()
        .filter_map(|(i, r)| path_crossing(path, r).map(|c| (i, c)))
        .collect();
    let span = StepSpan::of(library);
    let stretch = AdaptLimits::default().stride_scale.1;
    lag_stretches(plan, path)
        .iter()
        .map(|s| {
            // A walk held up by ground it may not step on falls behind from where the path reaches that ground: the
            // region is the reason, not the steps.
            let blocking = crossings.iter().find(|(_, (from, to))| s.from_s <= to + LAG_MERGE_GAP_S && s.to_s >= *from);
            let reason = if let Some(&(index, (from, to))) = blocking {
                let region = &path.constraints().keep_out[index];
                let across = path.at(to).arc_length_m - path.at(from).arc_length_m;
                format!(
                    "keep-out region {index} ({}) covers the path from {from:.1} s to {to:.1} s ({across:.2} m along it), \
                     and no step fits over or beside it (the library's longest step is {:.2} m, {:.2} m \
                     stretched by {:.0}%): the walk keeps off it and falls behind",
                    region.describe(),
                    span.longest_m,
                    span.longest_m * stretch,
                    100.0 * (stretch - 1.0)
                )
            } else if s.path_speed_mps > reach.speed_mps {
                format!(
                    "the path moves at {:.2} m/s there but the library's fastest step makes {:.2} m/s",
                    s.path_speed_mps, reach.speed_mps
                )
            } else if s.path_turn_rate > reach.turn_rate {
                format!(
                    "the path turns {:.0} deg/s there but the library's sharpest step turns {:.0} deg/s",
                    s.path_turn_rate.to_degrees(),
                    reach.turn_rate.to_degrees()
                )
            } else {
                format!(
                    "the library has the speed ({:.2} m/s) and turn ({:.0} deg/s) for it, but the chosen steps drifted \
                     off",
                    reach.speed_mps,
                    reach.turn_rate.to_degrees()
                )
            };
            format!("{:.1}-{:.1} s: up to {:.2} m off the path: {reason}", s.from_s, s.to_s, s.worst_m)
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

    /// The library's step whose direction is nearest `wanted`, as the angle between them, rad.
    fn nearest_direction(&self, wanted: f32) -> f32 {
        self.directions.iter().map(|&d| wrap_angle(d - wanted).abs()).fold(std::f32::consts::PI, f32::min)
    }
}

/// One line per constraint `plan` does not meet, naming it and, where it can tell, why: a region the path runs
/// through with no step fitting beside it, stones further apart than the library's longest step, a stance or a
/// facing no step walks into.
pub fn constraint_warnings(plan: &Plan, path: &Path, library: &Library) -> Vec<String> {
    let c = path.constraints();
    if c.is_empty() {
        return Vec::new();
    }
    let span = StepSpan::of(library);
    let stretch = AdaptLimits::default().stride_scale;
    let mut out = Vec::new();
    let prints = plan.footprints();
    let touches = keep_out_touches(plan, path);
    for (index, region) in c.keep_out.iter().enumerate() {
        let here: Vec<&KeepOutTouch> = touches.iter().filter(|t| t.region == index).collect();
        if here.is_empty() {
            continue;
        }
        let times: Vec<String> = here.iter().map(|t| format!("{:.1} s", prints[t.footprint].time_s)).collect();
        let deepest = here.iter().map(|t| t.depth_m).fold(0.0, f32::max);
        let why = if let Some((from, to)) = path_crossing(path, region) {
            let across = path.at(to).arc_length_m - path.at(from).arc_length_m;
            format!(
                "it covers the path from {from:.1} s to {to:.1} s ({across:.2} m along it) and no step fitted beside \
                 or over it (the library's longest step is {:.2} m, {:.2} m stretched by {:.0}%)",
                span.longest_m,
                span.longest_m * stretch.1,
                100.0 * (stretch.1 - 1.0)
            )
        } else {
            "it is off the path, but the steps chosen to follow the path land on it".to_string()
        };
        out.push(format!(
            "keep-out region {index} ({}): {} footprint{} touch it (at {}; up to {:.3} m deep): {why}",
            region.describe(),
            here.len(),
            if here.len() == 1 { "" } else { "s" },
            times.join(", "),
            deepest
        ));
    }
    let errors = stone_errors(plan, path);
    for (index, (stone, &error)) in c.stones.iter().zip(&errors).enumerate() {
        if error <= STONE_WARNING_M {
            continue;
        }
        let at = format!("stone {index} at ({:.2}, {:.2})", stone.position.x, stone.position.y);
        let gap = (index > 0).then(|| stone.position.distance(c.stones[index - 1].position));
        let why = match gap {
            Some(g) if g > span.longest_m * stretch.1 => format!(
                "it is {g:.2} m from stone {}: longer than the library's longest step of {:.2} m ({:.2} m stretched \
                 by {:.0}%)",
                index - 1,
                span.longest_m,
                span.longest_m * stretch.1,
                100.0 * (stretch.1 - 1.0)
            ),
            Some(g) if g < span.shortest_m * stretch.0 => format!(
                "it is {g:.2} m from stone {}: shorter than the library's shortest step of {:.2} m",
                index - 1,
                span.shortest_m
            ),
            _ if error.is_infinite() => {
                format!("the plan has no {} footprint at all", stone.side.map_or("", Side::name))
            }
            _ => "the steps that fit the path around it could not be adapted onto it".to_string(),
        };
        let miss = if error.is_finite() { format!("{error:.2} m") } else { "infinitely far".to_string() };
        out.push(format!("{at}: the nearest footprint is {miss} from it: {why}"));
    }
    if let (Some(stance), Some(e)) = (c.stance, stance_errors(plan, path)) {
        for (side, error) in [(Side::Left, e.left_m), (Side::Right, e.right_m)] {
            if error > STONE_WARNING_M {
                let goal = stance.foot(side);
                let why = if plan.duration_s() + 1e-3 < path.duration_s() * 0.9 {
                    "the plan ends before the path does".to_string()
                } else {
                    let width = stance.left.distance(stance.right);
                    let fit = span.resting_m.iter().filter(|&&l| (l - width).abs() <= 0.2 * width).count();
                    format!(
                        "the stance is {width:.2} m wide and {fit} of the library's {} steps that come to rest land \
                         the foot that far from the other (within 20%); the last steps could not be adapted onto it \
                         closer",
                        span.resting_m.len()
                    )
                };
                out.push(format!(
                    "goal stance: the {} foot ends {error:.2} m from ({:.2}, {:.2}): {why}",
                    side.name(),
                    goal.x,
                    goal.y
                ));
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
    if let Some(f) = metrics.final_facing_error_deg
        && f > FACING_WARNING_DEG
    {
        out.push(format!("the body ends facing {f:.0} deg away from the facing asked at the end of the path"));
    }
    if let Some(mean) = metrics.mean_facing_error_deg
        && mean > FACING_WARNING_DEG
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
        let why = if nearest > DIRECTION_MATCH_RAD {
            format!(
                "the path asks to walk {:.0} deg off the body's facing (at {worst_t:.1} s) and the library's nearest \
                 step walks {:.0} deg from that",
                worst.to_degrees(),
                nearest.to_degrees()
            )
        } else {
            format!(
                "the library has steps that walk {:.0} deg off the body's facing, but the plan did not keep to them",
                worst.to_degrees()
            )
        };
        out.push(format!("the body faces {mean:.0} deg on average from the facing the path asks: {why}"));
    }
    out
}
