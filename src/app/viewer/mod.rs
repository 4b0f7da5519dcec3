//! The viewer without its window: what it shows, the work it runs in the background and the scripted actions.
//! The window (`window.rs`) feeds it input and draws it; the headless path (`shot.rs`) draws it the same way.

use std::collections::VecDeque;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use glam::{Vec2, Vec3};

use super::jobs::{Job, JobError, take_done};
use super::script::{Pick, ScriptCommand};
use super::sources::{LibrarySetup, load_character};
use super::state::{AppState, End, Item, Tool, stance_centre, stance_handle};
use crate::Error;
use crate::motion::library::Library;
use crate::planning::path::{Constraints, Path, PathFile, Region};
use crate::planning::{Method, PlannerCache};
use crate::scene::build::{
    Layers, Moment, PosedCharacter, arrow, build_scene, draw_constraints, outline, region_shape,
};
use crate::scene::camera::OrbitCamera;
use crate::scene::{Dot, FillShape, Polyline, Scene, srgb};
use crate::session::Rig;
use crate::walk::character::Character;
use crate::walk::retarget::BoneMap;
use background::Background;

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
        // The running sets are offered unticked: a path that runs ticks them (`Viewer::join_running`).
        let setup = LibrarySetup::discover(&mocap, &chosen, Default::default());
        let setup = match assets.running() {
            Ok(running) => setup.with_running(&running, false),
            Err(_) => setup,
        };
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
            self.status = if setup.running_joining() {
                "the path runs: extracting steps with the bundled running captures…".into()
            } else {
                "extracting steps…".into()
            };
            self.jobs.start_rebuild(Job::spawn(move || setup.build()));
        }
        if let Some(done) = self.jobs.take_rebuilt() {
            match done {
                Ok(built) => {
                    self.setup.rebuilt(true);
                    self.library = built.library;
                    self.library_summary = format!("{}, built in {:.0} ms", built.summary, built.build_ms);
                    self.library_notes = built.notes;
                    self.error = None;
                    self.state.mark_dirty(now);
                }
                Err(e) if self.setup.rebuilt(false) => {
                    self.error = Some(format!("library unchanged: the bundled running captures could not join: {e}"));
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
        self.refits(now);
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
mod refit;
mod scripted;

pub use files::{Dialog, DialogKind, SaveKind};
pub use fitted::Fitted;
pub use refit::RefitTimes;
