//! How well a plan follows its path: one implementation for every planner, report and test.

use serde::Serialize;

use crate::motion::ground::{wrap_angle, yaw_of};
use crate::motion::library::Library;
use crate::planning::path::Path;
use crate::planning::plan::Plan;

/// Below this path speed the tangent says little about where the body should face, m/s.
const HEADING_MIN_SPEED_MPS: f32 = 0.1;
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
    /// Mean absolute angle between body heading and path tangent while the path moves, degrees.
    pub mean_heading_error_deg: f32,
    /// Mean distance the root jumps between one step's last frame and the next one's first, m: the stitching has to
    /// hide this (a continuous walk moves about 2 cm a frame).
    pub mean_seam_jump_m: f32,
    /// Largest such jump, m.
    pub max_seam_jump_m: f32,
    /// Plan duration over path duration.
    pub coverage: f32,
    /// How far along the path the plan ends: arc length at its final root's nearest path point over path length.
    pub reached_fraction: f32,
    /// Time the planner took, ms.
    pub runtime_ms: f64,
    /// Where the plan falls behind, and why.
    pub warnings: Vec<String>,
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
const LAG_MERGE_GAP_S: f32 = 1.0;
/// Share of a library's steps slower (or turning less) than its reach: the top tenth, as a few odd steps (a stumble,
/// a hop) must not make it look able to sustain what it cannot.
const REACH_QUANTILE: f32 = 0.9;

/// What a library's steps can do: the speed and turn rate of its faster and sharper steps (90th percentile).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LibraryReach {
    /// Fastest root progress of any step, m/s.
    pub speed_mps: f32,
    /// Fastest body turn of any step, rad/s.
    pub turn_rate: f32,
}

impl LibraryReach {
    /// Measures `library`.
    pub fn of(library: &Library) -> Self {
        let (mut speeds, mut turns) = (Vec::new(), Vec::new());
        for s in &library.steps {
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
    let (mut sum, mut max, mut count) = (0.0f64, 0.0f32, 0usize);
    let (mut heading_sum, mut heading_count) = (0.0f64, 0usize);
    let mut last = None;
    for r in plan.root_track() {
        let p = path.at(r.time_s);
        let d = r.position.distance(p.position);
        sum += d as f64;
        max = max.max(d);
        count += 1;
        if r.time_s <= path.end_s() && p.speed_mps > HEADING_MIN_SPEED_MPS {
            heading_sum += wrap_angle(r.heading - yaw_of(p.tangent)).abs() as f64;
            heading_count += 1;
        }
        last = Some(r.position);
    }
    let jumps: Vec<f32> =
        plan.steps.windows(2).filter_map(|w| Some(w[0].root.last()?.distance(*w[1].root.first()?))).collect();
    let end = path.at(path.end_s()).position;
    let final_error_m = last.map_or(f32::NAN, |p| p.distance(end));
    let reached_fraction = last.map_or(0.0, |p| nearest_arc_length(path, p) / path.length_m());
    PlanMetrics {
        method: plan.method.clone(),
        steps: plan.steps.len(),
        mean_path_error_m: if count > 0 { (sum / count as f64) as f32 } else { f32::NAN },
        max_path_error_m: max,
        final_error_m,
        mean_heading_error_deg: if heading_count > 0 {
            (heading_sum / heading_count as f64).to_degrees() as f32
        } else {
            0.0
        },
        mean_seam_jump_m: if jumps.is_empty() { 0.0 } else { jumps.iter().sum::<f32>() / jumps.len() as f32 },
        max_seam_jump_m: jumps.iter().copied().fold(0.0, f32::max),
        coverage: plan.duration_s() / path.duration_s(),
        reached_fraction,
        runtime_ms,
        warnings: Vec::new(),
    }
}

/// Arc length of the path point nearest `p`, m (sampled every 20 ms).
fn nearest_arc_length(path: &Path, p: glam::Vec2) -> f32 {
    let n = (path.duration_s() / 0.02).ceil() as usize;
    let mut best = (f32::INFINITY, 0.0);
    for i in 0..=n {
        let s = path.at(path.start_s() + i as f32 * 0.02);
        let d = s.position.distance_squared(p);
        if d < best.0 {
            best = (d, s.arc_length_m);
        }
    }
    best.1
}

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

/// One line per lagging stretch, naming the time span and the likely reason.
pub fn lag_warnings(plan: &Plan, path: &Path, library: &Library) -> Vec<String> {
    let reach = LibraryReach::of(library);
    lag_stretches(plan, path)
        .iter()
        .map(|s| {
            let reason = if s.path_speed_mps > reach.speed_mps {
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
