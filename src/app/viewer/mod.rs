//! The viewer without its window: what it shows, the work it runs in the background and the scripted actions.
//! The window (`window.rs`) feeds it input and draws it; the headless path (`shot.rs`) draws it the same way.

use std::collections::VecDeque;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use glam::{Vec2, Vec3};

use super::jobs::{Job, JobError, take_done};
use super::script::{Pick, ScriptCommand};
use super::sources::{LibrarySetup, load_character};
use super::state::{AppState, End, Item, Tool, stance_centre, stance_handle};
use crate::Error;
use crate::motion::library::Library;
use crate::planning::path::{Constraints, Path, PathFile, Region};
use crate::planning::plan::Plan;
use crate::planning::{Early, Method, PlannerCache};
use crate::scene::build::{
    Layers, Moment, PosedCharacter, arrow, build_scene, draw_constraints, outline, region_shape,
};
use crate::scene::camera::OrbitCamera;
use crate::scene::{Dot, FillShape, Polyline, Scene, srgb};
use crate::session::{Planned, Rig, Session};
use crate::walk::Walk;
use crate::walk::character::Character;
use crate::walk::metrics::{WalkMetrics, measure_walk};
use crate::walk::retarget::BoneMap;
use crate::walk::stitch::{Posed, StitchOptions, stitch_reusing};
use background::{Background, FirstWalk, Refined};

/// What the viewer starts with.
pub struct ViewerInputs {
    /// The step library, ready to plan with (mirrored steps appended).
    library: Arc<Library>,
    /// Where it came from, for the library panel's re-extraction.
    setup: LibrarySetup,
    /// The character.
    character: Arc<Character>,
    /// The file it was loaded from.
    character_file: PathBuf,
    /// Its bone map.
    map: BoneMap,
    /// The bundled characters offered in the panel.
    bundled_characters: Vec<PathBuf>,
    /// Initial control points.
    points: Vec<Vec2>,
    /// Their times, s (one second apart where empty).
    times_s: Vec<f32>,
    /// What the path asks besides its points (facings, a goal stance, keep-out ground, stones).
    constraints: Constraints,
    /// The planner it starts with (the panel switches it).
    method: Method,
    /// Scripted actions, one per frame once background work is done (for tests and screenshots).
    script: Vec<ScriptCommand>,
    /// Print each refit's times as it ends (`view --timings`).
    timings: bool,
}

impl ViewerInputs {
    /// A viewer of `library` (ready to plan with: mirrored steps appended), which `setup` says how to rebuild, and of
    /// `rig` loaded from `character_file`, with `bundled_characters` offered; no path drawn yet, the default planner
    /// and no script.
    pub fn new(
        library: Arc<Library>,
        setup: LibrarySetup,
        rig: Rig,
        character_file: PathBuf,
        bundled_characters: Vec<PathBuf>,
    ) -> Self {
        Self {
            library,
            setup,
            character: rig.character,
            character_file,
            map: rig.map,
            bundled_characters,
            points: Vec::new(),
            times_s: Vec::new(),
            constraints: Constraints::default(),
            method: Method::default(),
            script: Vec::new(),
            timings: false,
        }
    }

    /// The same, starting with `path` drawn: its points at their times (from its start) and what it asks.
    pub fn with_path(mut self, path: &Path) -> Self {
        self.points = path.points().iter().map(|p| p.position).collect();
        self.times_s = path.points().iter().map(|p| p.time_s - path.start_s()).collect();
        self.constraints = path.constraints().clone();
        self
    }

    /// The same, planning with `method`.
    pub fn with_method(mut self, method: Method) -> Self {
        self.method = method;
        self
    }

    /// The same, running `script` (one action per frame once background work is done).
    pub fn with_script(mut self, script: Vec<ScriptCommand>) -> Self {
        self.script = script;
        self
    }

    /// The same, printing each refit's times to stderr as it ends where `timings` (`view --timings`).
    pub fn with_timings(mut self, timings: bool) -> Self {
        self.timings = timings;
        self
    }

    /// The bundled data sets named in `datasets` (subfolders of `assets/mocap`) and CesiumMan, over `points` one
    /// second apart: the viewer as tests and scripted pictures start it.
    pub fn bundled(assets: &std::path::Path, datasets: &[&str], points: Vec<Vec2>) -> Result<Self, JobError> {
        let assets = crate::assets::Assets::locate(Some((assets, "the caller")), None)?;
        let mocap = assets.mocap()?;
        let chosen: Vec<PathBuf> = datasets.iter().map(|d| mocap.join(d)).collect();
        let setup = LibrarySetup::discover(&mocap, &chosen, Default::default());
        let built = setup.build()?;
        let character_file = assets.character()?;
        let rig = load_character(&character_file)?;
        let bundled = super::sources::bundled_characters(&assets.characters());
        Ok(Self { points, ..Self::new(built.library, setup, rig, character_file, bundled) })
    }
}

/// What a scripted action asks of the window.
#[derive(Clone, Debug, PartialEq)]
pub enum ScriptAction {
    /// Write a screenshot to this file.
    Screenshot(PathBuf),
    /// Close the window.
    Quit,
}

/// Width of the side panel when the viewer opens, px (points, before HiDPI scaling); here, not in panel.rs, which
/// draws it: the viewer sizes its 3D view around the panel, and panel.rs is the viewer's own drawing.
pub const PANEL_WIDTH_PX: f32 = 270.0;

/// Time after the last change of an extraction parameter before the library is rebuilt, s.
pub const REBUILD_DEBOUNCE_S: f64 = 0.3;

/// The viewer's state, background work and results; everything but the window and the GPU.
pub struct Viewer {
    /// The library planned with.
    pub(super) library: Arc<Library>,
    /// Where it comes from; edited by the library panel.
    pub(super) setup: LibrarySetup,
    /// What the library holds, in one line.
    pub(super) library_summary: String,
    /// Warnings from the last library build (files skipped, skeletons not mirrored).
    pub(super) library_notes: Vec<String>,
    /// The character.
    pub(super) character: Arc<Character>,
    /// Its file.
    pub(super) character_file: PathBuf,
    /// Its bone map.
    pub(super) map: BoneMap,
    /// Bundled characters offered.
    pub(super) bundled_characters: Vec<PathBuf>,
    /// Path editing, playback and layers.
    pub(super) state: AppState,
    /// The camera.
    pub(super) camera: OrbitCamera,
    /// Viewport size, px ([`Viewer::set_viewport`] changes it).
    pub(super) size_px: Vec2,
    /// Width of the side panel over the scene's left edge, px (framing keeps things beside it); the panel sets it.
    pub(super) panel_px: f32,
    /// The last refit's result.
    pub(super) fitted: Option<Fitted>,
    /// The last thing done, for the status line.
    pub(super) status: String,
    /// The last error, shown in red until the next success.
    pub(super) error: Option<String>,
    /// The planner.
    pub(super) method: Method,
    /// Follow the character with the camera.
    pub(super) follow: bool,
    /// Write numbers beside the footprints.
    pub(super) step_numbers: bool,
    /// Frame everything when the next refit lands.
    refocus: bool,
    /// Footprint under the cursor, or the last one clicked (an index into `Plan::footprints`).
    pub(super) hovered: Option<usize>,
    /// The path file field.
    pub(super) path_file: String,
    /// The BVH file-or-folder field of the library panel.
    pub(super) bvh_field: String,
    /// The glTF field of the character panel.
    pub(super) character_field: String,
    /// Open only this panel section on the next frame (a scripted `only NAME`), for pictures of one section.
    pub(super) only_section: Option<String>,
    /// A screenshot the panel asked for.
    pub(super) screenshot_wanted: Option<PathBuf>,
    /// The output section's file fields: the screenshot, the GLB and the BVH export (the save dialogs' fallback).
    pub(super) save_fields: [String; 3],
    /// An existing file a save would replace, waiting for a second press that confirms it.
    pub(super) overwrite_asked: Option<(SaveKind, PathBuf)>,
    /// Files the user chose in a save dialog (which asks before replacing) or that this session wrote: saving to
    /// them again replaces them without asking.
    may_overwrite: Vec<PathBuf>,
    /// The camera as it was when the path last had fewer than two points, while the first walk is still to be
    /// framed: it is framed only if the camera is still so, so a view the user has since set up is kept.
    frame_first: Option<OrbitCamera>,
    /// When an extraction parameter last changed without a rebuild since (app clock, s).
    pub(super) rebuild_since: Option<f64>,
    script: VecDeque<ScriptCommand>,
    /// Frames a scripted `wait` still holds the script for.
    script_wait: usize,
    clock: Instant,
    /// Refit, rebuild and character load in flight, and a character on trial.
    jobs: Background,
    /// The planner's tables, kept from one refit to the next.
    planners: Arc<PlannerCache>,
    /// A file dialog open on a worker thread.
    dialog_job: Option<Job<Dialog>>,
    last_click: Option<(f64, Vec2)>,
    /// Every refit's times, where they are measured (`view --timings`).
    timings: Option<Vec<RefitTimes>>,
    /// The refit in flight's: when its edit came and when it started, and when its first walk was shown, s.
    refit_clock: Option<(f64, f64, Option<f64>)>,
}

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
        let fitted = |planned: Planned, (walk, posed): (Walk, Posed), walk_metrics: Option<WalkMetrics>| {
            let Planned { plan, metrics: plan_metrics } = planned;
            let (path, character, library, posed) =
                (path.clone(), rig.character.clone(), library.clone(), Arc::new(posed));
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
            let shown = fitted(planned, (walk.clone(), posed), None);
            let posed = shown.posed.clone().unwrap_or_default();
            if first.send.send((shown, true)).is_ok() {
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
                // Shown before it is measured (a third of the time to show it), where the viewer listens.
                let Some(first) = &first else {
                    let metrics = measure_walk(&walk, &rig.character, &path);
                    return Ok(Refined::Walk(Box::new(fitted(planned, (walk, posed), Some(metrics)))));
                };
                let metrics_of = walk.clone();
                first.send.send((fitted(planned, (walk, posed), None), false)).map_err(|_| JobError::Lost)?;
                Ok(Refined::FirstStands(measure_walk(&metrics_of, &rig.character, &path)))
            }
        }
    })
}

impl Viewer {
    /// A viewer over `inputs`; the first refit starts with the first [`Viewer::update`].
    pub fn new(inputs: ViewerInputs) -> Self {
        let summary = super::sources::summary(&inputs.library);
        let mut viewer = Self {
            library: inputs.library,
            setup: inputs.setup,
            library_summary: summary,
            library_notes: Vec::new(),
            character: inputs.character,
            character_file: inputs.character_file,
            map: inputs.map,
            bundled_characters: inputs.bundled_characters,
            state: if inputs.times_s.len() == inputs.points.len() {
                AppState::timed(inputs.points, &inputs.times_s)
            } else {
                AppState::new(inputs.points)
            }
            .with_constraints(inputs.constraints),
            camera: OrbitCamera::default(),
            size_px: Vec2::new(1280.0, 720.0),
            panel_px: PANEL_WIDTH_PX,
            fitted: None,
            status: "fitting…".into(),
            error: None,
            method: inputs.method,
            follow: false,
            step_numbers: false,
            refocus: false,
            hovered: None,
            path_file: "out/path.json".into(),
            bvh_field: String::new(),
            character_field: String::new(),
            only_section: None,
            screenshot_wanted: None,
            save_fields: SaveKind::ALL.map(|k| k.default_file().to_string()),
            overwrite_asked: None,
            may_overwrite: Vec::new(),
            frame_first: Some(OrbitCamera::default()),
            rebuild_since: None,
            script: inputs.script.into(),
            timings: inputs.timings.then(Vec::new),
            refit_clock: None,
            script_wait: 0,
            clock: Instant::now(),
            jobs: Background::new(),
            planners: Arc::new(PlannerCache::new()),
            dialog_job: None,
            last_click: None,
        };
        viewer.fit_lens();
        viewer.frame_first = Some(viewer.camera);
        viewer
    }

    /// Seconds since the viewer started.
    pub fn now(&self) -> f64 {
        self.clock.elapsed().as_secs_f64()
    }

    /// True while any background work runs or is due.
    pub fn busy(&self) -> bool {
        self.jobs.busy() || self.state.dirty_since.is_some() || self.rebuild_since.is_some()
    }

    /// True while the picture changes by itself: playing, following, background work, a script or a file dialog.
    pub fn needs_frames(&self) -> bool {
        (self.state.playback().is_playing() && self.fitted.is_some())
            || self.follow
            || self.busy()
            || !self.script.is_empty()
            || self.script_wait > 0
            || self.dialog_job.is_some()
    }

    /// True while a refit runs.
    pub fn refitting(&self) -> bool {
        self.jobs.refitting()
    }

    /// True while the library is being rebuilt.
    pub fn rebuilding(&self) -> bool {
        self.jobs.rebuilding()
    }

    /// Records that an extraction parameter or the choice of captures changed.
    pub fn library_changed(&mut self) {
        self.rebuild_since = Some(self.now());
    }

    /// Starts work that is due and takes in finished work; then advances playback by `dt_s`.
    pub fn update(&mut self, dt_s: f32) {
        let now = self.now();
        if self.state.point_count() < 2
            && let Some(before) = &mut self.frame_first
        {
            // Looking around an empty scene before drawing is not a view to keep: the first walk is still framed.
            *before = self.camera;
        }
        if self.rebuild_since.is_some_and(|t| now - t >= REBUILD_DEBOUNCE_S) && !self.jobs.rebuilding() {
            self.rebuild_since = None;
            let setup = self.setup.clone();
            self.status = "extracting steps…".into();
            self.jobs.start_rebuild(Job::spawn(move || setup.build()));
        }
        if let Some(done) = self.jobs.take_rebuilt() {
            match done {
                Ok(built) => {
                    self.library = built.library;
                    self.library_summary = format!("{}, built in {:.0} ms", built.summary, built.build_ms);
                    self.library_notes = built.notes;
                    self.error = None;
                    self.state.mark_dirty(now);
                }
                Err(e) => self.error = Some(format!("library unchanged: {e}")),
            }
        }
        if let Some(done) = self.jobs.take_loaded() {
            match done {
                Ok((file, loaded)) => {
                    // Only a walk stitched onto it proves a rig usable (its legs must map), so it is tried first.
                    if self.state.point_count() < 2 {
                        self.adopt_character(file, loaded);
                    } else {
                        self.jobs.try_out((file, loaded));
                        self.state.mark_dirty(now);
                    }
                }
                Err(e) => self.error = Some(format!("character unchanged: {e}")),
            }
        }
        match take_done(&mut self.dialog_job) {
            Some(Ok(dialog)) => self.dialog_chosen(dialog),
            Some(Err(e)) => self.error = Some(format!("the file dialog failed: {e}; type the path in the field")),
            None => {}
        }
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
        let duration = self.duration_s();
        let playback = self.state.playback_mut();
        playback.advance(dt_s, duration);
        playback.keep_within(duration);
        let time_s = playback.time_s();
        if self.follow
            && let Some(f) = &self.fitted
        {
            let world = f.character.world_from_nodes(&f.walk.poses[f.walk.frame_at(time_s)], f.walk.world_from_model);
            if let Some(hips) = f.walk.legs[0].first().and_then(|&j| world.get(j)) {
                let hips = hips.w_axis.truncate();
                self.camera.target = self.camera.target.lerp(Vec3::new(hips.x, 0.9, hips.z), 0.2);
            }
        }
    }

    /// Blocks until no background work is running or due (headless frames and tests), at most `timeout_s`.
    pub fn settle(&mut self, timeout_s: f64) -> bool {
        let until = self.now() + timeout_s;
        while self.busy() {
            if self.now() > until {
                return false;
            }
            self.update(0.0);
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        true
    }

    /// The walk's length, s (0 before the first refit).
    pub fn duration_s(&self) -> f32 {
        self.fitted.as_ref().map_or(0.0, |f| f.walk.duration_s())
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
        format!("{} steps, {:.1} s walk{refining}", f.plan.steps.len(), f.walk.duration_s())
    }

    fn adopt_character(&mut self, file: PathBuf, rig: Rig) {
        self.character = rig.character;
        self.map = rig.map;
        self.status = format!("character {}", file.display());
        self.character_file = file;
        self.error = None;
    }

    /// Loads another character in the background; the current one stays until a walk is stitched onto the new one.
    pub fn choose_character(&mut self, file: PathBuf) {
        self.status = format!("loading {}…", file.display());
        self.jobs
            .load_character(Job::spawn(move || load_character(&file).map(|rig| (file, rig)).map_err(JobError::from)));
    }

    /// Replaces the drawn path with `path`, keeping its times and what it asks.
    pub fn replace_path(&mut self, path: &Path, now: f64) {
        self.state.load_path(path, now);
        self.refocus = true;
        self.error = None;
    }
}

mod access;
mod background;
mod files;
mod fitted;
mod picture;
mod scripted;

pub use files::{Dialog, DialogKind, SaveKind};
pub use fitted::Fitted;
