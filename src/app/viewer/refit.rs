//! The viewer's refits: planning and stitching the drawn path on a worker thread after an edit, showing the walk
//! from the planner's narrow search first while its wide search refines it, cancelling a refinement a newer edit
//! makes stale, and timing it all for `view --timings`.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use super::background::{FirstWalk, Refined};
use super::{Fitted, Viewer};
use crate::Error;
use crate::app::jobs::{Job, JobError};
use crate::app::state::AppState;
use crate::motion::library::Library;
use crate::motion::steps::Gait;
use crate::planning::path::Path;
use crate::planning::plan::Plan;
use crate::planning::{Early, Method, PlannerCache};
use crate::scene::camera::OrbitCamera;
use crate::session::{Planned, Rig, Session};
use crate::walk::Walk;
use crate::walk::character::Character;
use crate::walk::metrics::{WalkMetrics, measure_walk};
use crate::walk::stitch::{Posed, StitchOptions, stitch_reusing};

/// How long a refit took to show its walks, ms: from when it started, and from the first edit it plans (which
/// includes the wait for the hand to pause).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefitTimes {
    /// To the first walk shown.
    pub first_ms: f64,
    /// To the final walk, measured.
    pub final_ms: f64,
    /// From the edit to the first walk.
    pub edit_to_first_ms: f64,
}

/// The same viewpoint: the lens shift follows the panel's width, so it does not count as a move.
fn same_view(a: &OrbitCamera, b: &OrbitCamera) -> bool {
    a.target == b.target && a.yaw == b.yaw && a.pitch == b.pitch && a.distance_m == b.distance_m
}

/// The last walk, for the next refit to keep what it can of.
struct Previous {
    plan: Plan,
    /// The path it was planned on.
    path: Path,
    /// The character it was stitched onto, and its poses before blending.
    character: Arc<Character>,
    posed: Option<Arc<Posed>>,
}

/// What the status line ends with while a shown walk is being refined.
const REFINING: &str = ", refining…";

/// Plans and stitches the drawn path on a worker thread, planning on from the steps of `previous` (the last walk's
/// plan and path, with this library and method) that end before the path changed. The session's only note here,
/// that planning will be slow, is not shown: the status line already says `fitting…` until the walk lands.
///
/// With `first`, the planner's first plan (the beam planners' narrow search, a third of their time or less) is
/// stitched and sent unmeasured as soon as it is found, and the final walk, where it is another, is sent unmeasured
/// too; the answer is then the measures of the walk sent last. A newer edit may cancel the refinement or the
/// measuring rather than wait for it.
fn refit(
    library: Arc<Library>,
    planners: Arc<PlannerCache>,
    rig: Rig,
    state: &AppState,
    method: Method,
    previous: Option<Previous>,
    first: Option<FirstWalk>,
) -> Job<Result<Refined, JobError>> {
    let path = state.path();
    Job::spawn(move || {
        let path = path?;
        let session = Session::new(&library, &path, method);
        // The last walk's poses are taken for the frames of the steps kept, where it was stitched onto this rig.
        let mut earlier = previous
            .as_ref()
            .and_then(|p| p.posed.clone())
            .filter(|_| previous.as_ref().is_some_and(|p| Arc::ptr_eq(&p.character, &rig.character)));
        let stitched = |plan: &Plan, earlier: Option<&Posed>| {
            stitch_reusing(&library, plan, &rig.character, &rig.map, &StitchOptions::default(), earlier)
        };
        let fitted = |planned: Planned, walk: Walk, posed: Arc<Posed>, walk_metrics: Option<WalkMetrics>| {
            let Planned { plan, metrics: plan_metrics } = planned;
            let (path, character, library) = (path.clone(), rig.character.clone(), library.clone());
            Fitted { plan, walk, plan_metrics, walk_metrics, path, character, library, posed: Some(posed) }
        };
        // The planner's tables are kept from the last refit of this library (for thousands of steps, as long as
        // replanning after a drag).
        let previous_plan = previous.as_ref().map(|p| (&p.plan, &p.path));
        let started = Instant::now();
        // The first walk sent, kept to be measured if it stands.
        let sent = std::sync::Mutex::new(None::<(Plan, Walk, Arc<Posed>)>);
        let send_first = |plan: &Plan| {
            let Some(first) = &first else { return };
            // A first walk that fails to stitch is not sent: the final answer says why.
            let Ok((walk, posed)) = stitched(plan, earlier.as_deref()) else { return };
            let planned = session.scored(plan.clone(), started.elapsed().as_secs_f64() * 1e3);
            let posed = Arc::new(posed);
            if first.send.send((fitted(planned, walk.clone(), Arc::clone(&posed), None), true)).is_ok() {
                *sent.lock().unwrap_or_else(std::sync::PoisonError::into_inner) = Some((plan.clone(), walk, posed));
            }
        };
        let never = AtomicBool::new(false);
        let cancelled = first.as_ref().map_or(&never, |f| &*f.cancelled);
        // Without a viewer listening early (a character on trial), the searches run side by side as for `fit`.
        let early = first.as_ref().map(|_| Early { first: &send_first, cancelled });
        let planned = session.replan_early(&planners, &library, previous_plan, early.as_ref(), &mut |_| {})?;
        if cancelled.load(Ordering::Relaxed) {
            return Ok(Refined::Cancelled);
        }
        let sent = sent.into_inner().unwrap_or_else(std::sync::PoisonError::into_inner);
        match sent {
            Some((plan, walk, _)) if plan == planned.plan => {
                Ok(Refined::FirstStands(measure_walk(&walk, &rig.character, &path)))
            }
            _ => {
                // The first walk shares the kept steps with this one.
                if let Some((_, _, posed)) = sent {
                    earlier = Some(posed);
                }
                let (walk, posed) = stitched(&planned.plan, earlier.as_deref()).map_err(Error::from)?;
                let posed = Arc::new(posed);
                // Shown before it is measured (a third of the time to show it), where the viewer listens.
                let Some(first) = &first else {
                    let metrics = measure_walk(&walk, &rig.character, &path);
                    return Ok(Refined::Walk(Box::new(fitted(planned, walk, posed, Some(metrics)))));
                };
                let metrics_of = walk.clone();
                first.send.send((fitted(planned, walk, posed, None), false)).map_err(|_| JobError::Lost)?;
                Ok(Refined::FirstStands(measure_walk(&metrics_of, &rig.character, &path)))
            }
        }
    })
}

impl Viewer {
    /// Where the drawn path runs (past [`crate::planning::gait::RUN_FROM_MPS`] somewhere) and the library has no
    /// running step, ticks the bundled running sets and has the library rebuilt at once (or by the rebuild already
    /// due), as `fit` and `render` take them in for such a path; the refit then waits for the new library. True if
    /// it did. A library the user named, or running sets the user has ticked or unticked, are left as they are.
    fn join_running(&mut self, now: f64) -> bool {
        // Checked before the path is made and sampled for its pace: most refits are of walks that cannot join.
        if !self.setup.offers_running() || self.library.steps.iter().any(|s| s.gait == Gait::Run) {
            return false;
        }
        let runs = self.state.path().is_ok_and(|p| crate::assets::needs_running(&p));
        if !runs || !self.setup.join_running() {
            return false;
        }
        // A rebuild already due takes the ticks in when it starts (it builds from the setup then).
        if self.rebuild_since.is_none() {
            self.rebuild_since = Some(now - super::REBUILD_DEBOUNCE_S);
        }
        true
    }

    /// Starts the refit that is due (cancelling one that only refines a walk already shown) and takes in the walks
    /// and answers of the one in flight.
    pub(super) fn refits(&mut self, now: f64) {
        if self.state.refit_due(now) && self.state.point_count() < 2 {
            // Nothing to plan yet: the panel says to add points; an error would only repeat it. A walk being refined
            // or measured is not wanted either.
            self.state.start_refit();
            self.fitted = None;
            if self.jobs.refining() {
                self.jobs.cancel_refit();
            }
        }
        // A rebuild in flight would make this refit stale at once, so it waits for the new library. A refit that
        // has shown its first walk and is only refining it is cancelled for the newer edit.
        if self.state.refit_due(now) && self.jobs.refining() {
            self.jobs.cancel_refit();
        }
        if self.state.refit_due(now) && !self.jobs.refitting() && !self.jobs.rebuilding() && self.join_running(now) {
            return;
        }
        if self.state.refit_due(now) && !self.jobs.refitting() && !self.jobs.rebuilding() {
            self.refit_clock = Some((self.state.dirty_first.unwrap_or(now), now, None));
            self.state.start_refit();
            let previous = self
                .fitted
                .as_ref()
                .filter(|f| Arc::ptr_eq(&f.library, &self.library) && f.plan.method == self.method.name())
                .map(|f| Previous {
                    plan: f.plan.clone(),
                    path: f.path.clone(),
                    character: f.character.clone(),
                    posed: f.posed.clone(),
                });
            let current = || Rig { character: self.character.clone(), map: self.map.clone() };
            let (library, state, method) = (self.library.clone(), &self.state, self.method);
            let planners = Arc::clone(&self.planners);
            self.jobs.start_refit(current, |rig, first| refit(library, planners, rig, state, method, previous, first));
        }
        if let Some((first, refining)) = self.jobs.take_first() {
            self.show(first, !refining);
            if let Some((_, _, shown @ None)) = &mut self.refit_clock {
                *shown = Some(now);
            }
        }
        if let Some((done, trial)) = self.jobs.take_refitted() {
            self.time_refit(now, done.is_ok());
            let on_trial = trial.is_some();
            match done {
                Ok(Refined::Walk(f)) => {
                    if let Some((file, loaded)) = trial {
                        self.adopt_character(file, loaded);
                    }
                    self.show(*f, true);
                }
                // The walk shown is the final one: its measures.
                Ok(Refined::FirstStands(metrics)) => {
                    if let Some(f) = &mut self.fitted {
                        f.walk_metrics = Some(metrics);
                    }
                    self.settle_shown();
                }
                Ok(Refined::Cancelled) => {}
                Err(e) if on_trial => self.error = Some(format!("character unchanged: {e}")),
                Err(e) => {
                    self.error = Some(e.to_string());
                    // A first walk shown stays, no longer refined.
                    if self.status.ends_with(REFINING) {
                        self.settle_shown();
                    }
                }
            }
        }
    }

    /// Shows a refit's walk: its first (`done` false, the planner still refining it) or its final one (measured or
    /// not yet).
    fn show(&mut self, f: Fitted, done: bool) {
        // The first walk is framed once, as `F` would, unless the user has moved the camera since the path got its
        // second point; later walks keep the camera where the user put it.
        let first = self.frame_first.take().is_some_and(|c| same_view(&c, &self.camera));
        let refocus = std::mem::take(&mut self.refocus);
        self.error = None;
        self.hovered = self.hovered.filter(|&k| k <= f.plan.steps.len());
        self.fitted = Some(f);
        self.status = self.status_of_walk(done);
        if first || refocus {
            self.frame_all();
        }
        if first && !refocus {
            // A first walk is often a metre or two, which `F` fills the picture with, the character in the
            // foreground: it is centred, but the camera comes no closer than the view opened at.
            let opened = OrbitCamera::default().distance_m;
            self.camera.distance_m = self.camera.distance_m.max(opened);
        }
        // The final walk, whose footprints may differ, is framed again unless the camera was moved meanwhile.
        if !done && (first || refocus) {
            self.frame_first = Some(self.camera);
        }
    }

    /// Records (and prints) the times of the refit that ended at `now`, where they are measured and it gave a walk.
    fn time_refit(&mut self, now: f64, walked: bool) {
        let (Some(log), Some((edited, started, first)), true) = (&mut self.timings, self.refit_clock.take(), walked)
        else {
            return;
        };
        let first = first.unwrap_or(now);
        let times = RefitTimes {
            first_ms: (first - started) * 1e3,
            final_ms: (now - started) * 1e3,
            edit_to_first_ms: (first - edited) * 1e3,
        };
        eprintln!(
            "refit {}: first walk after {:.1} ms, final walk after {:.1} ms ({:.1} ms from the edit to the first walk)",
            log.len() + 1,
            times.first_ms,
            times.final_ms,
            times.edit_to_first_ms
        );
        log.push(times);
    }

    /// The walk shown is the last of its refit: it was framed as it was shown, and no later walk is.
    fn settle_shown(&mut self) {
        self.frame_first = None;
        if self.fitted.is_some() {
            self.status = self.status_of_walk(true);
        }
    }

    /// The status line for the walk shown: `done` false while the planner is still refining it.
    fn status_of_walk(&self, done: bool) -> String {
        let Some(f) = &self.fitted else { return String::new() };
        let refining = if done { "" } else { REFINING };
        let (steps, duration_s) = (f.plan.steps.len(), f.walk.duration_s());
        // Said the way the walk goes: a run is not called a walk, and a walk that breaks into a run says how much.
        match crate::planning::gait::gait_counts(&f.plan, &f.library) {
            [_, 0] => format!("{steps} steps, {duration_s:.1} s walk{refining}"),
            [0, _] => format!("{steps} steps, {duration_s:.1} s run{refining}"),
            [walking, running] => {
                format!("{steps} steps ({walking} walking, {running} running), {duration_s:.1} s{refining}")
            }
        }
    }
}
