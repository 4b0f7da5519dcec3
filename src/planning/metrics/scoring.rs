//! Scoring: how far a plan is from its path, its stones and stances, and where it lags.

use serde::Serialize;

use glam::Vec2;

use crate::motion::feet::Side;
use crate::motion::ground::{wrap_angle, yaw_of};
use crate::motion::library::Library;
use crate::planning::footprint::FootOutline;
use crate::planning::path::{Path, Stance};
use crate::planning::plan::{Plan, WorldFootprint, root_at};
use crate::planning::settle::last_feet;
use crate::planning::warning::Warning;

/// Below this path speed the tangent says little about where the body should face, m/s.
pub(super) const HEADING_MIN_SPEED_MPS: f32 = 0.1;
/// A plan further than this from the path is reported as not keeping up, m.
pub const LAG_WARNING_M: f32 = 0.5;

/// A plan's scores against its path.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlanMetrics {
    /// Planner name.
    pub method: String,
    /// Steps in the plan.
    pub steps: usize,
    /// Mean ground distance of the plan's root to the path at the same time, frame by frame, m.
    pub mean_path_error_m: f32,
    /// Largest such distance, m.
    pub max_path_error_m: f32,
    /// Distance of the plan's last root to the path's end, m.
    pub final_error_m: f32,
    /// Mean absolute angle between body heading and the way the path asks it to face (its tangent, where it asks
    /// no facing) while the path moves, degrees.
    pub mean_heading_error_deg: f32,
    /// Mean distance the root jumps between one step's last frame and the next one's first, m: the stitching has to
    /// hide this (a continuous walk moves about 2 cm a frame).
    pub mean_seam_jump_m: f32,
    /// Largest such jump, m.
    pub max_seam_jump_m: f32,
    /// Plan duration over path duration; above 1 where the walk settles onto a goal stance after the path's end.
    pub coverage: f32,
    /// How far along the path the plan ends: arc length at its final root's nearest path point over path length.
    pub reached_fraction: f32,
    /// Footprints whose outline touches a keep-out region; `null` when the path has none.
    pub keep_out_violations: Option<usize>,
    /// Largest distance from a stone to the footprint nearest it (of the foot it names, if any), m; `null` without
    /// stones.
    pub max_stone_error_m: Option<f32>,
    /// The worse foot's distance from where the start stance puts it, as the walk begins, m: the foot the first
    /// step stands on and, from standing, the one it lifts; `null` without a start stance (and for a plan without
    /// steps, which is infinitely far: JSON has no infinity).
    pub start_stance_error_m: Option<f32>,
    /// The worse foot's distance from where the goal stance puts it, at the end of the walk, m; `null` without a
    /// stance (and where a foot never lands, which is infinitely far: JSON has no infinity; `lag_warnings` says so).
    pub final_stance_error_m: Option<f32>,
    /// Body heading at the end of the walk against the facing asked there (the stance's, or the last point's),
    /// degrees; `null` where the path asks none at its end.
    pub final_facing_error_deg: Option<f32>,
    /// Mean absolute angle between body heading and the facing the path asks, over the times it asks one,
    /// degrees; `null` where it asks none.
    pub mean_facing_error_deg: Option<f32>,
    /// Time the planner took, ms.
    pub runtime_ms: f64,
    /// Where the plan falls behind, and why.
    pub warnings: Vec<Warning>,
}

/// A stretch of the path the plan does not keep up with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LagStretch {
    /// First time the plan is too far from the path, s.
    pub from_s: f32,
    /// Last such time, s.
    pub to_s: f32,
    /// Largest distance in it, m.
    pub worst_m: f32,
    /// Mean path speed over it, m/s.
    pub path_speed_mps: f32,
    /// Mean path turn rate over it, rad/s.
    pub path_turn_rate: f32,
}

/// Lag stretches closer than this in time are reported as one, s.
pub(super) const LAG_MERGE_GAP_S: f32 = 1.0;
/// Share of a library's steps slower (or turning less) than its reach: the top tenth, as a few odd steps (a stumble,
/// a hop) must not make it look able to sustain what it cannot.
const REACH_QUANTILE: f32 = 0.9;

/// What a library's steps can do: the speed and turn rate of its faster and sharper steps (90th percentile).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LibraryReach {
    /// Root progress of its faster steps as captured, m/s: nine in ten make at most this.
    pub speed_mps: f32,
    /// Body turn of its sharper steps, rad/s: nine in ten turn at most this fast.
    pub turn_rate: f32,
}

impl LibraryReach {
    /// Measures `library`.
    pub fn of(library: &Library) -> Self {
        Self::of_steps(library.steps.iter())
    }

    /// Measures `library`'s steps of one gait (zero where it has none).
    pub fn of_gait(library: &Library, gait: crate::motion::steps::Gait) -> Self {
        Self::of_steps(library.steps.iter().filter(|s| s.gait == gait))
    }

    fn of_steps<'s>(steps: impl Iterator<Item = &'s crate::motion::steps::Step>) -> Self {
        let (mut speeds, mut turns) = (Vec::new(), Vec::new());
        for s in steps {
            let (Some(a), Some(b)) = (s.root.first(), s.root.last()) else { continue };
            let (Some(ha), Some(hb)) = (s.root_heading.first(), s.root_heading.last()) else { continue };
            let d = s.duration_s().max(1e-3);
            speeds.push(a.distance(*b) / d);
            turns.push(wrap_angle(hb - ha).abs() / d);
        }
        let quantile = |mut v: Vec<f32>| {
            v.sort_by(f32::total_cmp);
            v.get(((v.len() as f32 * REACH_QUANTILE) as usize).min(v.len().saturating_sub(1))).copied().unwrap_or(0.0)
        };
        Self { speed_mps: quantile(speeds), turn_rate: quantile(turns) }
    }
}

/// Scores `plan` against `path`; `runtime_ms` is what the planner took.
pub fn measure(plan: &Plan, path: &Path, runtime_ms: f64) -> PlanMetrics {
    let c = path.constraints();
    let (mut sum, mut max, mut count) = (0.0f64, 0.0f32, 0usize);
    let (mut heading_sum, mut heading_count) = (0.0f64, 0usize);
    let (mut facing_sum, mut facing_count) = (0.0f64, 0usize);
    let mut last = None;
    let mut last_heading = None;
    // A walk joined under way has frames before the path's start, and one that goes on past its end frames after
    // that: neither is on it.
    let until_s = if c.ends_under_way { path.end_s() + 1e-4 } else { f32::INFINITY };
    for r in plan.root_track().filter(|r| r.time_s >= path.start_s() - 1e-4 && r.time_s <= until_s) {
        let p = path.at(r.time_s);
        let d = r.position.distance(p.position);
        sum += d as f64;
        max = max.max(d);
        count += 1;
        let asked = if r.time_s <= path.end_s() { path.requested_facing(r.time_s) } else { None };
        if r.time_s <= path.end_s() && p.speed_mps > HEADING_MIN_SPEED_MPS {
            heading_sum += wrap_angle(r.heading - asked.unwrap_or_else(|| yaw_of(p.tangent))).abs() as f64;
            heading_count += 1;
        }
        if let Some(facing) = asked {
            facing_sum += wrap_angle(r.heading - facing).abs() as f64;
            facing_count += 1;
        }
        last = Some(r.position);
        last_heading = Some(r.heading);
    }
    let jumps: Vec<f32> =
        plan.steps.windows(2).filter_map(|w| Some(w[0].root.last()?.distance(*w[1].root.first()?))).collect();
    let end = path.at(path.end_s()).position;
    // A walk that goes on through the path's end is measured where it is then, between its frames either side.
    if c.ends_under_way {
        let track: Vec<_> = plan.root_track().collect();
        last = root_at(&track, path.end_s()).map(|r| r.position).or(last);
    }
    let final_error_m = last.map_or(f32::NAN, |p| p.distance(end));
    let walked =
        plan.root_track().filter(|r| r.time_s >= path.start_s() - 1e-4 && r.time_s <= until_s).map(|r| r.position);
    let reached_fraction = if last.is_some() { progress_arc_length(path, walked) / path.length_m() } else { 0.0 };
    PlanMetrics {
        method: plan.method.clone(),
        steps: plan.steps.len(),
        mean_path_error_m: if count > 0 { (sum / count as f64) as f32 } else { f32::NAN },
        max_path_error_m: if count > 0 { max } else { f32::NAN },
        final_error_m,
        // Not measured (no frame where the path moves, a plan of one step or none) reads NaN, `null` in JSON: 0
        // would say measured and zero.
        mean_heading_error_deg: if heading_count > 0 {
            (heading_sum / heading_count as f64).to_degrees() as f32
        } else {
            f32::NAN
        },
        mean_seam_jump_m: if jumps.is_empty() { f32::NAN } else { jumps.iter().sum::<f32>() / jumps.len() as f32 },
        max_seam_jump_m: if jumps.is_empty() { f32::NAN } else { jumps.iter().copied().fold(0.0, f32::max) },
        coverage: plan.duration_s() / path.duration_s(),
        reached_fraction,
        keep_out_violations: (!c.keep_out.is_empty()).then(|| keep_out_touches(plan, path).len()),
        max_stone_error_m: (!c.stones.is_empty()).then(|| stone_errors(plan, path).into_iter().fold(0.0, f32::max)),
        start_stance_error_m: c.start.map(|stance| start_errors(plan, &stance).map_or(f32::INFINITY, |(_, e)| e)),
        final_stance_error_m: stance_errors(plan, path).map(|s| s.worst_m()),
        final_facing_error_deg: path
            .requested_facing(path.end_s())
            .map(|f| last_heading.map_or(f32::NAN, |h| wrap_angle(h - f).abs().to_degrees())),
        mean_facing_error_deg: c
            .asks_facing()
            .then(|| if facing_count > 0 { (facing_sum / facing_count as f64).to_degrees() as f32 } else { f32::NAN }),
        runtime_ms,
        warnings: Vec::new(),
    }
}

/// A footprint touching a keep-out region.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KeepOutTouch {
    /// Index in [`Plan::footprints`].
    pub footprint: usize,
    /// Index in the path's `keep_out`.
    pub region: usize,
    /// How deep the outline overlaps it, m (0 touching).
    pub depth_m: f32,
}

/// Every footprint of `plan` whose outline touches one of `path`'s keep-out regions, once per region it touches.
pub fn keep_out_touches(plan: &Plan, path: &Path) -> Vec<KeepOutTouch> {
    let regions = &path.constraints().keep_out;
    let mut out = Vec::new();
    for (footprint, f) in plan.footprints().iter().enumerate() {
        let outline = FootOutline::of(f.position, f.yaw);
        for (region, r) in regions.iter().enumerate() {
            let gap = outline.gap_m(r);
            if gap <= 0.0 {
                out.push(KeepOutTouch { footprint, region, depth_m: -gap });
            }
        }
    }
    out
}

/// The footprint of `plan` nearest `stone` among those of `side` (any, if `None`).
fn nearest_footprint(prints: &[WorldFootprint], stone: Vec2, side: Option<Side>) -> Option<&WorldFootprint> {
    prints
        .iter()
        .filter(|f| side.is_none_or(|s| s == f.side))
        .min_by(|a, b| a.position.distance(stone).total_cmp(&b.position.distance(stone)))
}

/// Per stone of `path`, the distance to the footprint of `plan` nearest it (of the foot it names, if any), m;
/// infinite where the plan has no such foot at all.
pub fn stone_errors(plan: &Plan, path: &Path) -> Vec<f32> {
    let prints = plan.footprints();
    path.constraints()
        .stones
        .iter()
        .map(|s| {
            nearest_footprint(&prints, s.position, s.side).map_or(f32::INFINITY, |f| f.position.distance(s.position))
        })
        .collect()
}

/// How far the walk ends from its goal stance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StanceErrors {
    /// Distance of the left foot's last footprint from the stance's left foot, m.
    pub left_m: f32,
    /// The same for the right foot, m.
    pub right_m: f32,
    /// Largest angle between a foot's last yaw and the stance's facing, degrees.
    pub foot_yaw_deg: f32,
}

impl StanceErrors {
    /// The worse foot's distance, m.
    pub fn worst_m(&self) -> f32 {
        self.left_m.max(self.right_m)
    }
}

/// Where each foot stands at the end of `plan` (left, right): its last landing, turned by any pivot it made as the
/// support foot of a later step and by the settle.
pub fn final_feet(plan: &Plan) -> [Option<WorldFootprint>; 2] {
    let feet = last_feet(&plan.steps);
    match plan.settle {
        Some(settle) => feet.map(|f| f.map(|f| settle.turned(f))),
        None => feet,
    }
}

/// Where the feet end against the goal stance; `None` without a stance, infinite for a foot that never lands.
pub fn stance_errors(plan: &Plan, path: &Path) -> Option<StanceErrors> {
    let stance = path.constraints().stance?;
    let feet = final_feet(plan);
    let last = |side: Side| feet[side.index()].as_ref();
    let error = |side: Side| last(side).map_or(f32::INFINITY, |f| f.position.distance(stance.foot(side)));
    let yaw = |side: Side| last(side).map_or(180.0, |f| wrap_angle(f.yaw - stance.facing_rad).abs().to_degrees());
    Some(StanceErrors {
        left_m: error(Side::Left),
        right_m: error(Side::Right),
        foot_yaw_deg: yaw(Side::Left).max(yaw(Side::Right)),
    })
}

/// The foot of the walk's first step furthest from where `stance` puts it, and how far, m: the foot it stands on and
/// the one it lifts (from a standing start; under way that foot is in the air). `None` for a plan without steps.
pub(super) fn start_errors(plan: &Plan, stance: &Stance) -> Option<(Side, f32)> {
    let first = plan.steps.first()?;
    let support = (first.support.side, first.support.position.distance(stance.foot(first.support.side)));
    let lifted = first.lifted.map(|f| (f.side, f.position.distance(stance.foot(f.side))));
    Some(lifted.filter(|l| l.1 > support.1).unwrap_or(support))
}

/// How far along `path` a walk through `track` (ground positions in time order) got, m: each position is matched
/// to the nearest point of the path from the last match on, up to the distance walked since the last position,
/// [`PROGRESS_AHEAD_M`] and as far again as the walk was from its last match further, up to [`PROGRESS_OFF_MAX_M`]
/// (a walk off the path may rejoin it further on, one far off is not credited with every pass it is near). Matched against the whole path instead, a walk that ends where it began (out and back,
/// or round a loop) reached 0%, its end nearest the path's start; matched in order without the window, a walk that
/// turns back early on such a path would reach its end.
fn progress_arc_length(path: &Path, track: impl Iterator<Item = glam::Vec2>) -> f32 {
    let n = (path.duration_s() / 0.02).ceil() as usize;
    let samples: Vec<(glam::Vec2, f32)> = (0..=n)
        .map(|i| {
            let s = path.at(path.start_s() + i as f32 * 0.02);
            (s.position, s.arc_length_m)
        })
        .collect();
    let (mut progress, mut off, mut previous): (f32, f32, Option<glam::Vec2>) = (0.0, 0.0, None);
    for p in track {
        let walked = previous.map_or(0.0, |q| q.distance(p));
        let to = progress + walked + PROGRESS_AHEAD_M + off;
        let first = samples.partition_point(|s| s.1 < progress);
        let nearest = samples[first..]
            .iter()
            .take_while(|s| s.1 <= to)
            .min_by(|a, b| a.0.distance_squared(p).total_cmp(&b.0.distance_squared(p)));
        if let Some(&(position, arc)) = nearest {
            (progress, off) = (arc, position.distance(p).min(PROGRESS_OFF_MAX_M));
        }
        previous = Some(p);
    }
    progress
}

/// How much further along the path than the distance walked a walk's position is looked for, m: more than the
/// pelvis sways across the path, less than the gap between two passes of a path that doubles back within a step.
const PROGRESS_AHEAD_M: f32 = 0.5;

/// The most that being off the path widens the look ahead, m: a corner cut by a step or two.
const PROGRESS_OFF_MAX_M: f32 = 1.0;

/// Stretches where the plan is more than [`LAG_WARNING_M`] from the path.
pub fn lag_stretches(plan: &Plan, path: &Path) -> Vec<LagStretch> {
    let mut out: Vec<LagStretch> = Vec::new();
    let mut open: Option<LagStretch> = None;
    for r in plan.root_track().filter(|r| r.time_s <= path.end_s()) {
        let d = r.position.distance(path.at(r.time_s).position);
        match (&mut open, d > LAG_WARNING_M) {
            (Some(s), true) => {
                s.to_s = r.time_s;
                s.worst_m = s.worst_m.max(d);
            }
            (None, true) if out.last().is_some_and(|s: &LagStretch| r.time_s - s.to_s < LAG_MERGE_GAP_S) => {
                open = out.pop();
                if let Some(s) = &mut open {
                    s.to_s = r.time_s;
                    s.worst_m = s.worst_m.max(d);
                }
            }
            (None, true) => {
                open = Some(LagStretch {
                    from_s: r.time_s,
                    to_s: r.time_s,
                    worst_m: d,
                    path_speed_mps: 0.0,
                    path_turn_rate: 0.0,
                })
            }
            (Some(_), false) => out.extend(open.take()),
            (None, false) => {}
        }
    }
    out.extend(open);
    for s in &mut out {
        // Speed and turn over the stretch and the second before it, where the lag builds up.
        let (a, b) = ((s.from_s - 1.0).max(path.start_s()), s.to_s.max(s.from_s + 0.1));
        let (pa, pb) = (path.at(a), path.at(b));
        s.path_speed_mps = (pb.arc_length_m - pa.arc_length_m) / (b - a);
        s.path_turn_rate = wrap_angle(yaw_of(pb.tangent) - yaw_of(pa.tangent)).abs() / (b - a);
    }
    out
}

#[cfg(test)]
#[path = "scoring_tests.rs"]
mod tests;
