//! Pace chooses the gait: where the path is fast enough people run, so the planner takes running steps there and
//! walking steps elsewhere, and says so where the library cannot follow.
//!
//! People walking faster and faster break into a run at about 2 m/s, and running slower and slower drop back to a
//! walk a little below that (the preferred transition speed, about 2.0–2.1 m/s, is higher speeding up than slowing
//! down). So a walk turns into a run where the path passes [`RUN_FROM_MPS`] and a run into a walk where it drops
//! under [`WALK_FROM_MPS`]; between them the gait stays as it was, so a path hovering about 2 m/s does not switch at
//! every step. A library with steps of one gait only plans with them everywhere, as before gaits; a walk adapted
//! past [`WALK_LIMIT_MPS`] is then warned about ([`gait_warnings`]).

use crate::motion::library::Library;
use crate::motion::steps::Gait;
use crate::planning::path::{Path, SampledPath};
use crate::planning::plan::Plan;
use crate::planning::warning::{CADENCE_WARNING, Warning};

/// A walk becomes a run where the path passes this, m/s.
pub const RUN_FROM_MPS: f32 = 2.1;
/// A run becomes a walk where the path drops under this, m/s.
pub const WALK_FROM_MPS: f32 = 1.9;
/// Past this no one walks, m/s: a walking step planned faster is warned about.
pub const WALK_LIMIT_MPS: f32 = 2.2;
/// Over how long ahead the path's pace is measured, s: about a running stride, so one fast sample does not switch.
pub const PACE_AHEAD_S: f32 = 0.5;

/// The path's mean speed over the [`PACE_AHEAD_S`] from `t_s` (clamped to its end), m/s.
pub fn pace_mps(table: &SampledPath, t_s: f32, end_s: f32) -> f32 {
    let to = (t_s + PACE_AHEAD_S).min(end_s);
    if to <= t_s + 1e-3 {
        return 0.0;
    }
    // Along the path, not its chord: a tight curve at speed is still run.
    let n = 8;
    let mut length = 0.0;
    for k in 0..n {
        let (a, b) = (t_s + (to - t_s) * k as f32 / n as f32, t_s + (to - t_s) * (k + 1) as f32 / n as f32);
        length += table.position(a).distance(table.position(b));
    }
    length / (to - t_s)
}

/// The gait at a pace of `pace` m/s after a step of gait `previous` (none: the first step).
pub fn choose(previous: Option<Gait>, pace: f32) -> Gait {
    let run_from = match previous {
        None => 0.5 * (RUN_FROM_MPS + WALK_FROM_MPS),
        Some(Gait::Walk) => RUN_FROM_MPS,
        Some(Gait::Run) => WALK_FROM_MPS,
    };
    if pace >= run_from { Gait::Run } else { Gait::Walk }
}

/// One warning per stretch of `plan` that walks where the path runs past [`WALK_LIMIT_MPS`], or where its walking
/// steps were adapted past it, saying why (the library has no running steps, or none was taken there).
pub fn gait_warnings(plan: &Plan, path: &Path, library: &Library) -> Vec<Warning> {
    let table = path.sampled(crate::planning::PATH_TABLE_HZ);
    let library_runs = library.steps.iter().any(|s| s.gait == Gait::Run);
    let mut out = Vec::new();
    // (from, to, the path's fastest pace, the fastest walking step) of the stretch under way.
    let mut stretch: Option<(f32, f32, f32, f32)> = None;
    let mut flush = |stretch: &mut Option<(f32, f32, f32, f32)>| {
        if let Some((from_s, to_s, pace_mps, walked_mps)) = stretch.take() {
            out.push(Warning::WalksWhereItRuns {
                from_s,
                to_s,
                pace_mps,
                walked_mps,
                limit_mps: WALK_LIMIT_MPS,
                library_runs,
            });
        }
    };
    for step in &plan.steps {
        let Some(captured) = library.steps.get(step.library_step) else { continue };
        let duration = (step.end_s() - step.start_s).max(1e-3);
        let speed = match (step.root.first(), step.root.last()) {
            (Some(a), Some(b)) => a.distance(*b) / duration,
            _ => 0.0,
        };
        let pace = pace_mps(&table, step.start_s.max(path.start_s()), path.end_s());
        if captured.gait == Gait::Walk && pace.max(speed) > WALK_LIMIT_MPS {
            let s = stretch.get_or_insert((step.start_s.max(path.start_s()), step.end_s(), 0.0, 0.0));
            s.1 = step.end_s();
            s.2 = s.2.max(pace);
            s.3 = s.3.max(speed);
        } else {
            flush(&mut stretch);
        }
    }
    flush(&mut stretch);
    out.extend(ends_running(plan, path, library, &table));
    out.extend(cadence_missed(plan, path));
    out
}

/// Where the plan stops at the path's end on a running step and no running step of `library` comes to rest (the
/// bundled running captures have none of 2,082): the walk ends mid-stride, frozen with a leg kicked up behind.
fn ends_running(plan: &Plan, path: &Path, library: &Library, table: &SampledPath) -> Option<Warning> {
    let last = library.steps.get(plan.steps.last()?.library_step)?;
    let stops = library.steps.iter().any(|s| s.gait == Gait::Run && s.ends_at_rest);
    if path.constraints().ends_under_way || last.gait != Gait::Run || stops {
        return None;
    }
    let from = (path.end_s() - 1.0).max(path.start_s());
    Some(Warning::EndsRunning { pace_mps: pace_mps(table, from, path.end_s()) })
}

/// Where the path asks a cadence and the plan's whole steps keep off it by more than [`CADENCE_WARNING`].
fn cadence_missed(plan: &Plan, path: &Path) -> Option<Warning> {
    let asked_hz = path.constraints().cadence_hz?;
    let (first, last) = (plan.steps.first()?, plan.steps.last()?);
    let time_s = last.end_s() - first.start_s;
    if plan.steps.len() < 2 || time_s <= 0.0 {
        return None;
    }
    let planned_hz = plan.steps.len() as f32 / time_s;
    ((planned_hz / asked_hz - 1.0).abs() > CADENCE_WARNING)
        .then_some(Warning::CadenceMissed { asked_spm: asked_hz * 60.0, planned_spm: planned_hz * 60.0 })
}

/// How many of the plan's steps walk and how many run, by [`Gait::index`] (steps missing from `library` in neither).
pub fn gait_counts(plan: &Plan, library: &Library) -> [usize; 2] {
    let mut counts = [0; 2];
    for s in plan.steps.iter().filter_map(|s| library.steps.get(s.library_step)) {
        counts[s.gait.index()] += 1;
    }
    counts
}

/// How many times the plan's gait changes from one step to the next.
pub fn gait_changes(plan: &Plan, library: &Library) -> usize {
    let gaits: Vec<Gait> =
        plan.steps.iter().filter_map(|s| library.steps.get(s.library_step)).map(|s| s.gait).collect();
    gaits.windows(2).filter(|w| w[0] != w[1]).count()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_gait_switches_with_hysteresis() {
        assert_eq!(choose(None, 1.9), Gait::Walk);
        assert_eq!(choose(None, 2.05), Gait::Run);
        // Between the two thresholds the gait stays as it was.
        assert_eq!(choose(Some(Gait::Walk), 2.05), Gait::Walk);
        assert_eq!(choose(Some(Gait::Run), 2.0), Gait::Run);
        assert_eq!(choose(Some(Gait::Walk), 2.1), Gait::Run);
        assert_eq!(choose(Some(Gait::Run), 1.85), Gait::Walk);
    }
}
