//! The viewer without its window: what it shows, the work it runs in the background and the scripted actions.
//! The window (`window.rs`) feeds it input and draws it; the headless path (`shot.rs`) draws it the same way.

use std::collections::VecDeque;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use glam::{Vec2, Vec3};

use super::jobs::{Job, JobError, take_done};
use super::script::{Pick, ScriptCommand};
use super::sources::{BuiltLibrary, LibrarySetup, load_character};
use super::state::{AppState, End, Item, Tool, stance_centre, stance_handle};
use crate::Error;
use crate::motion::library::Library;
use crate::planning::Method;
use crate::planning::metrics::PlanMetrics;
use crate::planning::path::{Constraints, Path, PathFile, Region};
use crate::planning::plan::Plan;
use crate::scene::build::{
    Layers, Moment, PosedCharacter, arrow, build_scene, draw_constraints, outline, region_shape,
};
use crate::scene::camera::OrbitCamera;
use crate::scene::{Dot, FillShape, Polyline, Scene, srgb};
use crate::session::{Planned, Rig, Session, Stitched};
use crate::walk::Walk;
use crate::walk::character::Character;
use crate::walk::metrics::WalkMetrics;
use crate::walk::retarget::BoneMap;
use crate::walk::stitch::StitchOptions;

/// What the viewer starts with.
pub struct ViewerInputs {
    /// The step library, ready to plan with (mirrored steps appended).
    pub library: Arc<Library>,
    /// Where it came from, for the library panel's re-extraction.
    pub setup: LibrarySetup,
    /// The character.
    pub character: Arc<Character>,
    /// The file it was loaded from.
    pub character_file: PathBuf,
    /// Its bone map.
    pub map: BoneMap,
    /// The bundled characters offered in the panel.
    pub bundled_characters: Vec<PathBuf>,
    /// Initial control points.
    pub points: Vec<Vec2>,
    /// Their times, s (one second apart where empty).
    pub times_s: Vec<f32>,
    /// What the path asks besides its points (facings, a goal stance, keep-out ground, stones).
    pub constraints: Constraints,
    /// The planner it starts with (the panel switches it).
    pub method: Method,
    /// Scripted actions, one per frame once background work is done (for tests and screenshots).
    pub script: Vec<ScriptCommand>,
}

impl ViewerInputs {
    /// The bundled data sets named in `datasets` (subfolders of `assets/mocap`) and CesiumMan, over `points` one
    /// second apart: the viewer as tests and scripted pictures start it.
    pub fn bundled(assets: &std::path::Path, datasets: &[&str], points: Vec<Vec2>) -> Result<Self, JobError> {
        let assets = crate::assets::Assets::locate(Some(assets), None)?;
        let mocap = assets.mocap()?;
        let chosen: Vec<PathBuf> = datasets.iter().map(|d| mocap.join(d)).collect();
        let setup = LibrarySetup::discover(&mocap, &chosen, Default::default());
        let built = setup.build()?;
        let character_file = assets.character()?;
        let rig = load_character(&character_file)?;
        Ok(Self {
            library: built.library,
            setup,
            character: rig.character,
            character_file,
            map: rig.map,
            bundled_characters: super::sources::bundled_characters(&assets.characters()),
            points,
            times_s: Vec::new(),
            constraints: Constraints::default(),
            method: Method::default(),
            script: Vec::new(),
        })
    }
}

/// A finished refit.
pub struct Fitted {
    /// The plan.
    pub plan: Plan,
    /// Its stitched walk on the character.
    pub walk: Walk,
    /// How well it follows the path.
    pub plan_metrics: PlanMetrics,
    /// How clean the walk is.
    pub walk_metrics: WalkMetrics,
    /// The path it was planned on.
    pub path: Path,
    /// The character it was stitched onto (the walk's poses are this rig's).
    pub character: Arc<Character>,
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
    pub library: Arc<Library>,
    /// Where it comes from; edited by the library panel.
    pub setup: LibrarySetup,
    /// What the library holds, in one line.
    pub library_summary: String,
    /// Warnings from the last library build (files skipped, skeletons not mirrored).
    pub library_notes: Vec<String>,
    /// The character.
    pub character: Arc<Character>,
    /// Its file.
    pub character_file: PathBuf,
    /// Its bone map.
    pub map: BoneMap,
    /// Bundled characters offered.
    pub bundled_characters: Vec<PathBuf>,
    /// Path editing, playback and layers.
    pub state: AppState,
    /// The camera.
    pub camera: OrbitCamera,
    /// Viewport size, px ([`Viewer::set_viewport`] changes it).
    pub(super) size_px: Vec2,
    /// Width of the side panel over the scene's left edge, px (framing keeps things beside it); the panel sets it.
    pub(super) panel_px: f32,
    /// The last refit's result.
    pub fitted: Option<Fitted>,
    /// The last thing done, for the status line.
    pub status: String,
    /// The last error, shown in red until the next success.
    pub error: Option<String>,
    /// The planner.
    pub method: Method,
    /// Follow the character with the camera.
    pub follow: bool,
    /// Write numbers beside the footprints.
    pub step_numbers: bool,
    /// Frame everything when the next refit lands.
    pub refocus: bool,
    /// Footprint under the cursor, or the last one clicked (an index into `Plan::footprints`).
    pub hovered: Option<usize>,
    /// The path file field.
    pub path_file: String,
    /// The BVH file-or-folder field of the library panel.
    pub bvh_field: String,
    /// The glTF field of the character panel.
    pub character_field: String,
    /// Open only this panel section on the next frame (a scripted `only NAME`), for pictures of one section.
    pub only_section: Option<String>,
    /// A screenshot the panel asked for.
    pub screenshot_wanted: Option<PathBuf>,
    /// The output section's file fields: the screenshot, the GLB and the BVH export (the save dialogs' fallback).
    pub save_fields: [String; 3],
    /// An existing file a save would replace, waiting for a second press that confirms it.
    pub overwrite_asked: Option<(SaveKind, PathBuf)>,
    /// Files the user chose in a save dialog (which asks before replacing) or that this session wrote: saving to
    /// them again replaces them without asking.
    may_overwrite: Vec<PathBuf>,
    /// The camera as it was when the path last had fewer than two points, while the first walk is still to be
    /// framed: it is framed only if the camera is still so, so a view the user has since set up is kept.
    frame_first: Option<OrbitCamera>,
    /// When an extraction parameter last changed without a rebuild since (app clock, s).
    pub rebuild_since: Option<f64>,
    script: VecDeque<ScriptCommand>,
    /// Frames a scripted `wait` still holds the script for.
    script_wait: usize,
    clock: Instant,
    refit_job: Option<Job<Result<Fitted, JobError>>>,
    rebuild_job: Option<Job<Result<BuiltLibrary, JobError>>>,
    character_job: Option<Job<Result<(PathBuf, Rig), JobError>>>,
    /// A loaded character on trial: it becomes the character once a walk is stitched onto it.
    trial_character: Option<(PathBuf, Rig)>,
    /// The refit in flight is the trial character's.
    refit_is_trial: bool,
    dialog_job: Option<Job<Dialog>>,
    last_click: Option<(f64, Vec2)>,
}

/// What the output section writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SaveKind {
    /// The view, interface included, as PNG.
    Screenshot,
    /// The walk on the character, as GLB.
    Glb,
    /// The walk on the captures' skeleton, as BVH.
    Bvh,
}

impl SaveKind {
    /// All of them, in the order of [`Viewer::save_fields`].
    pub const ALL: [SaveKind; 3] = [SaveKind::Screenshot, SaveKind::Glb, SaveKind::Bvh];

    /// What it is, for the panel.
    pub fn label(self) -> &'static str {
        match self {
            SaveKind::Screenshot => "screenshot",
            SaveKind::Glb => "walk GLB",
            SaveKind::Bvh => "walk BVH",
        }
    }

    /// Where it is written until the user chooses another file.
    pub fn default_file(self) -> &'static str {
        match self {
            SaveKind::Screenshot => "out/view.png",
            SaveKind::Glb => "out/walk.glb",
            SaveKind::Bvh => "out/walk.bvh",
        }
    }

    fn extension(self) -> &'static str {
        match self {
            SaveKind::Screenshot => "png",
            SaveKind::Glb => "glb",
            SaveKind::Bvh => "bvh",
        }
    }

    /// Its place in [`Viewer::save_fields`].
    pub fn index(self) -> usize {
        self as usize
    }
}

/// What a file dialog is opened for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DialogKind {
    /// BVH files for the library.
    Captures,
    /// A folder of BVH files for the library.
    CaptureFolder,
    /// A glTF character.
    Character,
    /// A path JSON file to load.
    PathFile,
    /// A file to save to.
    Save(SaveKind),
}

/// What a file dialog was opened for, and what was chosen.
pub enum Dialog {
    /// BVH files or a folder for the library.
    Captures(Vec<PathBuf>),
    /// A glTF character.
    Character(Option<PathBuf>),
    /// A path JSON file to load.
    PathFile(Option<PathBuf>),
    /// A file to save to.
    Save(SaveKind, Option<PathBuf>),
}

/// The same viewpoint: the lens shift follows the panel's width, so it does not count as a move.
fn same_view(a: &OrbitCamera, b: &OrbitCamera) -> bool {
    a.target == b.target && a.yaw == b.yaw && a.pitch == b.pitch && a.distance_m == b.distance_m
}

/// Plans and stitches the drawn path on a worker thread. The session's only note here, that planning will be slow,
/// is not shown: the status line already says `fitting…` until the walk lands.
fn refit(library: Arc<Library>, rig: Rig, state: &AppState, method: Method) -> Job<Result<Fitted, JobError>> {
    let path = state.path();
    Job::spawn(move || {
        let path = path?;
        let session = Session::new(&library, &path, method);
        let (Planned { plan, metrics: plan_metrics }, Stitched { walk, metrics: walk_metrics, .. }) =
            session.walk(&rig.character, &rig.map, &StitchOptions::default(), &mut |_| {})?;
        Ok(Fitted { plan, walk, plan_metrics, walk_metrics, path, character: rig.character })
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
            script_wait: 0,
            clock: Instant::now(),
            refit_job: None,
            rebuild_job: None,
            character_job: None,
            trial_character: None,
            refit_is_trial: false,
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
        self.refit_job.is_some()
            || self.rebuild_job.is_some()
            || self.character_job.is_some()
            || self.state.dirty_since.is_some()
            || self.rebuild_since.is_some()
    }

    /// True while the picture changes by itself: playing, following, background work, a script or a file dialog.
    pub fn needs_frames(&self) -> bool {
        (self.state.playing && self.fitted.is_some())
            || self.follow
            || self.busy()
            || !self.script.is_empty()
            || self.script_wait > 0
            || self.dialog_job.is_some()
    }

    /// True while a refit runs.
    pub fn refitting(&self) -> bool {
        self.refit_job.is_some()
    }

    /// True while the library is being rebuilt.
    pub fn rebuilding(&self) -> bool {
        self.rebuild_job.is_some()
    }

    /// Records that an extraction parameter or the choice of captures changed.
    pub fn library_changed(&mut self) {
        self.rebuild_since = Some(self.now());
    }

    /// Starts work that is due and takes in finished work; then advances playback by `dt_s`.
    pub fn update(&mut self, dt_s: f32) {
        let now = self.now();
        if self.state.points.len() < 2
            && let Some(before) = &mut self.frame_first
        {
            // Looking around an empty scene before drawing is not a view to keep: the first walk is still framed.
            *before = self.camera;
        }
        if self.rebuild_since.is_some_and(|t| now - t >= REBUILD_DEBOUNCE_S) && self.rebuild_job.is_none() {
            self.rebuild_since = None;
            let setup = self.setup.clone();
            self.status = "extracting steps…".into();
            self.rebuild_job = Some(Job::spawn(move || setup.build()));
        }
        if let Some(done) = take_done(&mut self.rebuild_job) {
            match done.and_then(|r| r) {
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
        if let Some(done) = take_done(&mut self.character_job) {
            match done.and_then(|r| r) {
                Ok((file, loaded)) => {
                    // Only a walk stitched onto it proves a rig usable (its legs must map), so it is tried first.
                    if self.state.points.len() < 2 {
                        self.adopt_character(file, loaded);
                    } else {
                        self.trial_character = Some((file, loaded));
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
        if self.state.refit_due(now) && self.state.points.len() < 2 {
            // Nothing to plan yet: the panel says to add points; an error would only repeat it.
            self.state.start_refit();
            self.fitted = None;
        }
        // A rebuild in flight would make this refit stale at once, so it waits for the new library.
        if self.state.refit_due(now) && self.refit_job.is_none() && self.rebuild_job.is_none() {
            self.state.start_refit();
            let rig = match &self.trial_character {
                Some((_, rig)) => rig.clone(),
                None => Rig { character: self.character.clone(), map: self.map.clone() },
            };
            self.refit_is_trial = self.trial_character.is_some();
            self.refit_job = Some(refit(self.library.clone(), rig, &self.state, self.method));
        }
        if let Some(done) = take_done(&mut self.refit_job) {
            match done.and_then(|r| r) {
                Ok(f) => {
                    if let Some((file, loaded)) = self.trial_character.take_if(|_| self.refit_is_trial) {
                        self.adopt_character(file, loaded);
                    }
                    // The first walk is framed once, as `F` would, unless the user has moved the camera since the path
                    // got its second point; later walks keep the camera where the user put it.
                    let first = self.frame_first.take().is_some_and(|c| same_view(&c, &self.camera));
                    let refocus = std::mem::take(&mut self.refocus);
                    self.status = format!("{} steps, {:.1} s walk", f.plan.steps.len(), f.walk.duration_s());
                    self.error = None;
                    self.hovered = self.hovered.filter(|&k| k <= f.plan.steps.len());
                    self.fitted = Some(f);
                    if first || refocus {
                        self.frame_all();
                    }
                    if first && !refocus {
                        // A first walk is often a metre or two, which `F` fills the picture with, the character in
                        // the foreground: it is centred, but the camera comes no closer than the view opened at.
                        let opened = OrbitCamera::default().distance_m;
                        self.camera.distance_m = self.camera.distance_m.max(opened);
                    }
                }
                Err(e) if self.refit_is_trial => {
                    self.trial_character = None;
                    self.error = Some(format!("character unchanged: {e}"));
                }
                Err(e) => self.error = Some(e.to_string()),
            }
        }
        let duration = self.duration_s();
        self.state.advance(dt_s, duration);
        self.state.time_s = self.state.time_s.clamp(0.0, duration.max(0.0));
        if self.follow
            && let Some(f) = &self.fitted
        {
            let world = f
                .character
                .world_from_nodes(&f.walk.poses[f.walk.frame_at(self.state.time_s)], f.walk.world_from_model);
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
        self.character_job =
            Some(Job::spawn(move || load_character(&file).map(|rig| (file, rig)).map_err(JobError::from)));
    }

    /// Opens a native file dialog on a worker thread (where the desktop offers none, the fields still work).
    pub fn open_dialog(&mut self, what: DialogKind) {
        if self.dialog_job.is_some() {
            return;
        }
        self.status = "waiting for the file dialog… (if none opens, type the path in the field)".into();
        let save_start = match what {
            DialogKind::Save(kind) => Some(save_dialog_start(&self.save_fields[kind.index()], kind)),
            _ => None,
        };
        self.dialog_job = Some(Job::spawn(move || match what {
            DialogKind::Captures => Dialog::Captures(
                rfd::FileDialog::new().add_filter("BVH", &["bvh", "BVH"]).pick_files().unwrap_or_default(),
            ),
            DialogKind::CaptureFolder => Dialog::Captures(rfd::FileDialog::new().pick_folder().into_iter().collect()),
            DialogKind::Character => {
                Dialog::Character(rfd::FileDialog::new().add_filter("glTF", &["glb", "gltf"]).pick_file())
            }
            DialogKind::PathFile => {
                Dialog::PathFile(rfd::FileDialog::new().add_filter("path JSON", &["json"]).pick_file())
            }
            DialogKind::Save(kind) => {
                let mut dialog = rfd::FileDialog::new()
                    .set_title(format!("save the {}", kind.label()))
                    .add_filter(kind.label(), &[kind.extension()])
                    .set_can_create_directories(true);
                if let Some((dir, name)) = save_start {
                    dialog = dialog.set_directory(dir).set_file_name(name);
                }
                Dialog::Save(kind, dialog.save_file())
            }
        }));
    }

    /// Acts on what a file dialog returned (the worker thread's answer; tests pass one in).
    pub fn dialog_chosen(&mut self, dialog: Dialog) {
        match dialog {
            Dialog::Captures(files) if !files.is_empty() => {
                for f in files {
                    self.add_capture(f);
                }
            }
            Dialog::Character(Some(file)) => self.choose_character(file),
            Dialog::PathFile(Some(file)) => {
                self.path_file = file.display().to_string();
                self.load_path_file();
            }
            Dialog::Save(kind, Some(mut file)) => {
                // The dialog asked before replacing the file it returned, so that one may be written over.
                if file.extension().is_none() {
                    file.set_extension(kind.extension());
                } else {
                    self.may_overwrite.push(file.clone());
                }
                self.save_fields[kind.index()] = file.display().to_string();
                self.save(kind);
            }
            _ => self.status = "no file chosen (where no dialog opens, type the file in the field)".into(),
        }
    }

    /// Opens a file dropped onto the window with the loader its field uses: a folder or `.bvh` file joins the
    /// library, a `.glb`/`.gltf` file becomes the character (on trial, as when picked), a `.json` file is loaded as
    /// the path. Anything else is refused with a message saying what can be dropped.
    pub fn drop_file(&mut self, file: PathBuf) {
        let extension = file.extension().map(|e| e.to_string_lossy().to_ascii_lowercase());
        match extension.as_deref() {
            _ if file.is_dir() => {
                self.bvh_field = file.display().to_string();
                self.add_capture(file);
            }
            Some("bvh") => {
                self.bvh_field = file.display().to_string();
                self.add_capture(file);
            }
            Some("glb" | "gltf") => {
                self.character_field = file.display().to_string();
                self.choose_character(file);
            }
            Some("json") => {
                self.path_file = file.display().to_string();
                self.load_path_file();
            }
            _ if !file.exists() => self.error = Some(format!("{}: no such file or folder", file.display())),
            _ => {
                self.error = Some(format!(
                    "{}: not a file the viewer opens; drop BVH files or folders of them (library), a glTF/GLB \
                     character or a path JSON file",
                    file.display()
                ))
            }
        }
    }

    /// Adds a BVH file or folder to the library's sources and rebuilds.
    pub fn add_capture(&mut self, path: PathBuf) {
        if !path.exists() {
            self.error = Some(format!("{}: no such file or folder", path.display()));
            return;
        }
        let same = |a: &std::path::Path| a == path || a.canonicalize().ok() == path.canonicalize().ok();
        // A bundled data set's folder ticks its box rather than adding its steps a second time.
        if let Some(bundled) = self.setup.datasets.iter_mut().find(|d| same(&d.1)) {
            bundled.2 = true;
        } else if !self.setup.extra.iter().any(|e| same(e)) {
            self.setup.extra.push(path);
        }
        self.library_changed();
    }

    /// Loads the path file named in the field.
    pub fn load_path_file(&mut self) {
        let now = self.now();
        match crate::planning::path::PathFile::load(std::path::Path::new(&self.path_file)) {
            Ok(path) => self.replace_path(&path, now),
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    /// Saves the drawn path to the file named in the field.
    pub fn save_path_file(&mut self) {
        match self.write_path_file() {
            Ok(()) => self.status = format!("path saved to {}", self.path_file),
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    fn write_path_file(&self) -> Result<(), JobError> {
        let path = self.state.path()?;
        crate::planning::path::PathFile::save(&path, std::path::Path::new(&self.path_file)).map_err(Error::from)?;
        Ok(())
    }

    /// Replaces the drawn path with `path`, keeping its times and what it asks.
    pub fn replace_path(&mut self, path: &Path, now: f64) {
        self.state.load_path(path, now);
        self.refocus = true;
        self.error = None;
    }

    /// Points the camera at everything drawn.
    pub fn frame_all(&mut self) {
        let mut points: Vec<Vec3> = self.state.points.iter().map(|p| Vec3::new(p.x, 0.0, p.y)).collect();
        let mut marks = Scene::default();
        draw_constraints(&mut marks, &self.state.constraints, &[], None);
        points.extend(marks.points());
        if let Some(f) = &self.fitted {
            points.extend(f.plan.footprints().iter().map(|p| Vec3::new(p.position.x, 0.0, p.position.y)));
        }
        points.push(Vec3::new(0.0, 1.6, 0.0) + points.first().copied().unwrap_or(Vec3::ZERO));
        // Frame into the part of the window beside the panel: fit the narrower view, then shift the lens over.
        self.camera.shift_ndc_x = 0.0;
        self.camera.frame_all(&points, self.free_px() / self.size_px.y.max(1.0));
        self.fit_lens();
    }

    /// Viewport size, px.
    pub fn size_px(&self) -> Vec2 {
        self.size_px
    }

    /// Width of the side panel as last laid out, px.
    pub fn panel_px(&self) -> f32 {
        self.panel_px
    }

    /// Sets the viewport size, px, keeping the picture beside the panel.
    pub fn set_viewport(&mut self, size_px: Vec2) {
        if size_px != self.size_px {
            self.size_px = size_px;
            self.fit_lens();
        }
    }

    /// Takes the panel's laid-out width, px: a dragged edge moves the free space, and the picture stays centred in it.
    pub(super) fn set_panel_px(&mut self, panel_px: f32) {
        if (panel_px - self.panel_px).abs() > 0.5 {
            self.panel_px = panel_px;
            self.fit_lens();
        }
    }

    /// Width of the scene beside the panel, px (never under 30 % of the window, however wide the panel).
    fn free_px(&self) -> f32 {
        (self.size_px.x - self.panel_px).max(self.size_px.x * 0.3)
    }

    /// Keeps the picture's centre in the middle of the space beside the panel.
    fn fit_lens(&mut self) {
        self.camera.shift_ndc_x = (self.size_px.x - self.free_px()) / self.size_px.x.max(1.0);
    }

    /// Where a cursor position (px) meets the ground.
    pub fn ground_at(&self, cursor: Vec2) -> Option<Vec2> {
        let size = self.size_px.max(Vec2::ONE);
        let ndc = Vec2::new(cursor.x / size.x * 2.0 - 1.0, 1.0 - cursor.y / size.y * 2.0);
        self.camera.ground_point(ndc, size.x / size.y)
    }

    /// Where a world point lands on screen, px, if in front of the camera.
    pub fn screen_of(&self, p: Vec3) -> Option<Vec2> {
        let size = self.size_px.max(Vec2::ONE);
        let clip = self.camera.clip_from_world(size.x / size.y) * p.extend(1.0);
        (clip.w > 1e-4).then(|| {
            let ndc = clip.truncate() / clip.w;
            Vec2::new((ndc.x + 1.0) * 0.5 * size.x, (1.0 - ndc.y) * 0.5 * size.y)
        })
    }

    /// How near the pointer a control point or handle is picked up, m: a few pixels' worth at the camera's
    /// distance.
    pub fn pick_radius_m(&self) -> f32 {
        0.03 * self.camera.distance_m
    }

    /// The footprint under a cursor position, px.
    pub fn footprint_at(&self, cursor: Vec2) -> Option<usize> {
        let (f, g) = (self.fitted.as_ref()?, self.ground_at(cursor)?);
        AppState::pick_footprint(&f.plan, g, 0.12)
    }

    /// A click on footprint `k` at `cursor` shows its step; a second one within 0.4 s orbits the camera around it.
    pub fn click_footprint(&mut self, k: usize, cursor: Vec2) {
        let now = self.now();
        let Some(print) = self.fitted.as_ref().and_then(|f| f.plan.footprints().get(k).copied()) else { return };
        let double = self.last_click.is_some_and(|(t, at)| now - t < 0.4 && at.distance(cursor) < 8.0);
        self.hovered = Some(k);
        if double {
            self.camera.target = Vec3::new(print.position.x, 0.0, print.position.y);
            self.follow = false;
            self.last_click = None;
        } else {
            self.last_click = Some((now, cursor));
        }
    }

    /// Saves what `kind` names to the file in its field. An existing file this session did not write and the user
    /// did not choose in a save dialog is replaced only on a second press, so nothing is overwritten unasked.
    pub fn save(&mut self, kind: SaveKind) {
        if kind != SaveKind::Screenshot && self.fitted.is_none() {
            self.error = Some(JobError::NothingToExport.to_string());
            return;
        }
        let field = self.save_fields[kind.index()].trim();
        if field.is_empty() {
            self.error = Some(format!("no file for the {}: type one in its field or press …", kind.label()));
            return;
        }
        let file = PathBuf::from(field);
        let asked = self.overwrite_asked.take();
        if file.exists() && !self.may_overwrite.contains(&file) && asked.as_ref() != Some(&(kind, file.clone())) {
            self.overwrite_asked = Some((kind, file));
            return;
        }
        match kind {
            // The window draws and writes it at the end of the frame, then reports through `saved`.
            SaveKind::Screenshot => self.screenshot_wanted = Some(file),
            SaveKind::Glb | SaveKind::Bvh => {
                let written = self.export_to(kind == SaveKind::Bvh, &file);
                self.saved(kind, &file, written);
            }
        }
    }

    /// Reports a save: the status says where it went, and the file may be written over again without asking.
    pub fn saved(&mut self, kind: SaveKind, file: &std::path::Path, result: Result<(), impl std::fmt::Display>) {
        match result {
            Ok(()) => {
                self.status = format!("{} written to {}", kind.label(), file.display());
                self.error = None;
                if !self.may_overwrite.iter().any(|f| f == file) {
                    self.may_overwrite.push(file.to_path_buf());
                }
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    /// Writes the current walk as GLB on the character, or as BVH on the skeleton of the data set that gave most of
    /// its steps, to `file` (atomically).
    fn export_to(&self, bvh: bool, file: &std::path::Path) -> Result<(), JobError> {
        let Some(f) = &self.fitted else { return Err(JobError::NothingToExport) };
        let written = if bvh {
            crate::walk::export::bvh_on_most_used_skeleton(&self.library, &f.plan, &Default::default())
                .and_then(|(w, _)| crate::walk::export::write_bvh(&w, crate::walk::export::BvhUnits::M, file))
        } else {
            crate::walk::export::write_glb(&f.character, &f.walk, file)
        };
        Ok(written.map_err(Error::from)?)
    }

    /// The scene at the current time. What the path asks is drawn from the edited state, not the last refit's
    /// path, so a stance or region follows the hand while the walk catches up.
    pub fn scene(&self) -> Scene {
        let mut scene = match &self.fitted {
            None => {
                let mut scene = Scene { camera: self.camera, ..Default::default() };
                scene.dots.extend(self.state.points.iter().map(|p| Dot {
                    position: Vec3::new(p.x, 0.0, p.y),
                    color: srgb(220, 30, 30, 1.0),
                    diameter_px: 9.0,
                }));
                scene
            }
            Some(f) => {
                let pose = f.walk.poses[f.walk.frame_at(self.state.time_s)].clone();
                let posed = PosedCharacter { character: &f.character, pose, world_from_model: f.walk.world_from_model };
                let moment = Moment {
                    path: Some(&f.path),
                    plan: Some(&f.plan),
                    character: Some(posed),
                    time_s: self.state.time_s,
                };
                let layers = Layers { constraints: false, ..self.state.layers };
                build_scene(&moment, &layers, self.camera)
            }
        };
        if self.state.layers.constraints {
            let mut marks = Scene::default();
            let plan = self.fitted.as_ref().map(|f| &f.plan);
            draw_constraints(&mut marks, &self.state.constraints, &self.state.points, plan);
            self.edit_marks(&mut marks);
            // Under the path and the plan's marks, as `build_scene` draws them.
            scene.fills = marks.fills;
            scene.footprints.splice(0..0, marks.footprints);
            scene.lines.splice(0..0, marks.lines);
            scene.dots.splice(0..0, marks.dots);
        }
        if let Some(i) = self.state.selected.and_then(|i| self.state.points.get(i)) {
            scene.dots.push(Dot {
                position: Vec3::new(i.x, 0.0, i.y),
                color: srgb(255, 200, 40, 1.0),
                diameter_px: 14.0,
            });
        }
        if self.state.tool == Tool::Points
            && let Some(handle) = self.state.selected.and_then(|i| self.state.facing_handle(i))
        {
            // The handle to drag: solid where a facing is asked, hollow-looking grey where it follows travel.
            let asked = self.state.selected.and_then(|i| self.state.constraints.facing_at_point(i)).is_some();
            let color = if asked { crate::scene::build::facing_color() } else { srgb(120, 125, 130, 1.0) };
            scene.dots.push(Dot { position: Vec3::new(handle.x, 0.0, handle.y), color, diameter_px: 13.0 });
            if !asked {
                scene.dots.push(Dot {
                    position: Vec3::new(handle.x, 0.0, handle.y),
                    color: srgb(245, 245, 245, 1.0),
                    diameter_px: 7.0,
                });
            }
        }
        scene
    }

    /// What only editing shows: the selected point's facing arrow where it follows travel, the selected region,
    /// stone or stance outlined in the selection's yellow, and the handles the current tool drags.
    fn edit_marks(&self, marks: &mut Scene) {
        let s = &self.state;
        let yellow = srgb(255, 200, 40, 1.0);
        let ground = |p: glam::Vec2| Vec3::new(p.x, 0.0, p.y);
        if s.tool == Tool::Points
            && let Some(i) = s.selected.filter(|&i| s.constraints.facing_at_point(i).is_none())
            && let Some(&p) = s.points.get(i)
        {
            marks.lines.extend(arrow(p, s.travel_yaw(i), super::state::FACING_HANDLE_M, srgb(120, 125, 130, 0.8), 2.0));
        }
        let c = &s.constraints;
        match s.item {
            Some(Item::Region(i)) => {
                if let Some(r) = c.keep_out.get(i) {
                    marks.lines.insert(0, Polyline { points: outline(&region_shape(r)), color: yellow, width_px: 6.0 });
                    if let Region::Circle { centre, radius_m } = r {
                        let rim = *centre + glam::Vec2::new(*radius_m, 0.0);
                        marks.dots.push(Dot { position: ground(rim), color: yellow, diameter_px: 12.0 });
                    }
                }
            }
            Some(Item::Stone(i)) => {
                if let Some(stone) = c.stones.get(i) {
                    let ring =
                        FillShape::Disc { centre: stone.position, radius_m: crate::scene::build::STONE_MARK_M + 0.02 };
                    marks.lines.insert(0, Polyline { points: outline(&ring), color: yellow, width_px: 4.0 });
                }
            }
            Some(Item::Stance | Item::Start) | None => {}
        }
        for end in End::BOTH {
            let Some(stance) = s.stance(end).filter(|_| s.tool == end.tool() || s.item == Some(end.item())) else {
                continue;
            };
            let selected = s.item == Some(end.item());
            if selected {
                let ring = FillShape::Disc { centre: stance_centre(&stance), radius_m: 0.28 };
                marks.lines.insert(0, Polyline { points: outline(&ring), color: yellow, width_px: 3.0 });
            }
            let color = if selected { yellow } else { crate::scene::build::stance_color() };
            marks.dots.push(Dot { position: ground(stance_handle(&stance)), color, diameter_px: 13.0 });
        }
    }

    /// Runs the next scripted action once background work is done; what only the window can do is returned.
    pub fn script_step(&mut self) -> Option<ScriptAction> {
        if self.busy() {
            return None;
        }
        if self.script_wait > 0 {
            self.script_wait -= 1;
            return None;
        }
        let now = self.now();
        match self.script.pop_front()? {
            ScriptCommand::Add(p) => self.state.add_point(p, now),
            ScriptCommand::Play => self.state.playing = true,
            ScriptCommand::Pause => self.state.playing = false,
            ScriptCommand::Frame => self.frame_all(),
            ScriptCommand::Camera(yaw, pitch, distance, at) => {
                let target = at.map_or(self.camera.target, |p| Vec3::new(p.x, 0.0, p.y));
                let shift = self.camera.shift_ndc_x;
                self.camera = OrbitCamera::new(target, yaw.to_radians(), pitch.to_radians(), distance);
                self.camera.shift_ndc_x = shift;
            }
            ScriptCommand::Time(t) => self.state.time_s = t,
            ScriptCommand::Hover(k) => self.hovered = Some(k),
            ScriptCommand::Numbers => self.step_numbers = true,
            ScriptCommand::Only(name) => self.only_section = Some(name),
            // This frame is the first of the wait.
            ScriptCommand::Wait(n) => self.script_wait = n.saturating_sub(1),
            ScriptCommand::Drop(file) => self.drop_file(file),
            ScriptCommand::Path(name) => match PathFile::resolve(&name) {
                Ok(path) => self.replace_path(&path, now),
                Err(e) => self.error = Some(e.to_string()),
            },
            ScriptCommand::Tool(tool) => self.state.set_tool(tool),
            ScriptCommand::Click(p) => {
                let radius = self.pick_radius_m();
                if self.state.press(p, radius, now).is_none() {
                    self.state.add_point(p, now);
                }
            }
            ScriptCommand::Drag(from, to) => {
                let radius = self.pick_radius_m();
                if let Some(mut grab) = self.state.press(from, radius, now) {
                    self.state.drag(&mut grab, to, now);
                }
            }
            ScriptCommand::KeepOut(centre, radius_m) => self.state.add_region(Region::Circle { centre, radius_m }, now),
            ScriptCommand::Rect(a, b) => self.state.add_region(super::state::rectangle(a, b), now),
            ScriptCommand::Stone(p, side) => self.state.add_stone(p, side, now),
            ScriptCommand::Stance(end, p, deg, width) => {
                let width = width.unwrap_or_else(|| self.state.stance_width_m(end));
                self.state.set_stance(end, p, deg.to_radians(), width, now);
            }
            ScriptCommand::Facing(i, deg) => self.state.set_facing(i, deg.map(f32::to_radians), now),
            ScriptCommand::Select(Pick::Point(i)) => self.state.select_point(i),
            ScriptCommand::Select(Pick::Region(i)) => self.state.select_item(Item::Region(i)),
            ScriptCommand::Select(Pick::Stone(i)) => self.state.select_item(Item::Stone(i)),
            ScriptCommand::Select(Pick::Stance(end)) => self.state.select_item(end.item()),
            ScriptCommand::Delete => self.state.delete_selected(now),
            ScriptCommand::Undo => {
                self.state.undo(now);
            }
            ScriptCommand::Redo => {
                self.state.redo(now);
            }
            ScriptCommand::Save(file) => {
                self.path_file = file.display().to_string();
                self.save_path_file();
            }
            ScriptCommand::Screenshot(file) => return Some(ScriptAction::Screenshot(file)),
            ScriptCommand::Quit => return Some(ScriptAction::Quit),
        }
        None
    }
}

/// Where a save dialog opens: the field's folder (or the working folder, while that does not exist yet; portals want
/// an absolute one) and its file name, or the kind's default name.
fn save_dialog_start(field: &str, kind: SaveKind) -> (PathBuf, String) {
    let field = std::path::Path::new(field.trim());
    let default = std::path::Path::new(kind.default_file());
    let name = field.file_name().or(default.file_name()).map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let folder = field.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(std::path::Path::new("."));
    let dir = folder.canonicalize().or_else(|_| std::env::current_dir()).unwrap_or_else(|_| folder.to_path_buf());
    (dir, name)
}
