//! The one run from inputs to a measured walk: resolve the library and the character, plan along a path, stitch
//! the plan onto the character and measure both. The command line, the viewer and the studies all go through it, so
//! a walk is made the same way everywhere. What is worth saying on the way (a skeleton that could not be mirrored,
//! planning that will be slow, an odd character) comes back as [`Note`]s for the caller to show as it sees fit.

use std::fmt;
use std::path::{Path as FsPath, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use crate::Error;
use crate::motion::library::{BuildOptions, Library};
use crate::planning::metrics::{PlanMetrics, lag_warnings, measure};
use crate::planning::path::Path;
use crate::planning::plan::Plan;
use crate::planning::replan::{replan, replan_early};
use crate::planning::{Early, Method, PlannerCache, check_library, estimated_runtime_s, fit, prepare_library};
use crate::walk::Walk;
use crate::walk::character::Character;
use crate::walk::metrics::{WalkMetrics, measure_walk};
use crate::walk::retarget::{BoneMap, character_map};
use crate::walk::stitch::{StitchOptions, stitch};

/// Something worth telling the user that does not stop the run.
#[derive(Clone, Debug, PartialEq)]
pub enum Note {
    /// A capture's skeleton could not be mirrored, so its steps plan on their captured side only; the text names
    /// the capture and why.
    NotMirrored(String),
    /// Planning is expected to take more than a second (said before it starts).
    SlowPlanning {
        /// Length of the path, s.
        path_s: f32,
        /// Steps in the library.
        steps: usize,
        /// The planner.
        method: Method,
        /// The expected planning time, s.
        expected_s: f64,
    },
    /// Something odd about a character that still loaded.
    Character {
        /// The character's file.
        file: PathBuf,
        /// What is odd.
        warning: crate::walk::character::Warning,
    },
    /// The walk joins its first step part-way ([`crate::planning::path::Constraints::under_way`]): its frames begin
    /// this long before the path does, so an exported clip's frame 0 is that much before the handover.
    JoinedUnderWay {
        /// How long before the path's start the walk's first frame is, s.
        lead_s: f32,
    },
    /// The walk goes on past the path's end ([`crate::planning::path::Constraints::ends_under_way`]): its last step
    /// ends this long after it, so an exported clip runs that much past the path.
    WalksOnPastEnd {
        /// How long after the path's end the walk's last frame is, s.
        tail_s: f32,
    },
}

impl Note {
    /// How the command line labels it: `note` for what is only worth knowing, `warning` for what may spoil a walk.
    pub fn level(&self) -> &'static str {
        match self {
            Note::NotMirrored(_)
            | Note::SlowPlanning { .. }
            | Note::JoinedUnderWay { .. }
            | Note::WalksOnPastEnd { .. } => "note",
            Note::Character { .. } => "warning",
        }
    }
}

impl fmt::Display for Note {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Note::NotMirrored(text) => f.write_str(text),
            Note::SlowPlanning { path_s, steps, method, expected_s } => write!(
                f,
                "planning {path_s:.0} s of path with {steps} steps ({}) takes about {expected_s:.0} s",
                method.name()
            ),
            Note::Character { file, warning } => write!(f, "{}: {warning}", file.display()),
            Note::JoinedUnderWay { lead_s } => write!(
                f,
                "the walk is joined under way: its first step began {lead_s:.2} s before the path's start, so an \
                 exported clip reaches the handover {lead_s:.2} s in"
            ),
            Note::WalksOnPastEnd { tail_s } => write!(
                f,
                "the walk goes on past the path's end: its last step ends {tail_s:.2} s after it, and an exported \
                 clip runs that long past the path"
            ),
        }
    }
}

/// Where a library comes from: a saved library, or captures to cut steps from.
#[derive(Clone, Debug, PartialEq)]
pub enum LibrarySource {
    /// A saved library file.
    Saved(PathBuf),
    /// BVH files, each listed (folders already searched), so a progress bar knows their number.
    Captures(Vec<PathBuf>),
}

impl LibrarySource {
    /// What the command line's library inputs name: one saved library, else BVH files and folders, the bundled
    /// captures where there are none.
    pub fn of(inputs: &[PathBuf]) -> Result<Self, Error> {
        use crate::motion::LibraryFileError;
        let library_error = |path: &PathBuf, problem| crate::motion::Error::Library { path: path.clone(), problem };
        // Read as a capture, a library beside other inputs, or a file named as a library that is none, failed on its
        // first line as a BVH ("not a text file", "expected HIERARCHY"), which says nothing of what went wrong.
        if let Some(saved) = inputs.iter().find(|p| inputs.len() > 1 && Library::is_library_file(p)) {
            return Err(library_error(saved, LibraryFileError::NotAlone { others: inputs.len() - 1 }).into());
        }
        let named_library = |p: &PathBuf| p.extension().is_some_and(|e| e.eq_ignore_ascii_case("fflib"));
        if let Some(fake) = inputs.iter().find(|p| p.is_file() && named_library(p) && !Library::is_library_file(p)) {
            return Err(library_error(fake, LibraryFileError::NotALibrary).into());
        }
        match inputs {
            [one] if Library::is_library_file(one) => Ok(Self::Saved(one.clone())),
            _ => Self::captures(inputs),
        }
    }

    /// BVH files and folders, the bundled captures where there are none.
    pub fn captures(inputs: &[PathBuf]) -> Result<Self, Error> {
        let inputs = if inputs.is_empty() { vec![crate::assets::current().mocap()?] } else { inputs.to_vec() };
        Ok(Self::Captures(crate::assets::collect_bvh_files(&inputs)?))
    }

    /// The files read: one saved library, or each capture.
    pub fn files(&self) -> usize {
        match self {
            Self::Saved(_) => 1,
            Self::Captures(files) => files.len(),
        }
    }

    /// Loads or builds the library, calling `progress` after each capture; with the files skipped (`skip_bad`).
    pub fn load(
        &self,
        options: &BuildOptions,
        progress: &(dyn Fn(&FsPath) + Sync),
    ) -> Result<(Library, Vec<crate::motion::Error>), Error> {
        match self {
            Self::Saved(file) => Ok((Library::load(file)?, Vec::new())),
            Self::Captures(files) => Ok(crate::assets::build_library(files, options, progress)?),
        }
    }
}

/// `library` ready to plan with `method`: its mirror image appended where the method plans with it (see
/// [`prepare_library`]), with a note for each skeleton that could not be mirrored.
pub fn prepare(library: Library, method: Method, notes: &mut dyn FnMut(Note)) -> Library {
    let (library, not_mirrored) = prepare_library(library, method);
    not_mirrored.into_iter().for_each(|n| notes(Note::NotMirrored(n)));
    library
}

/// A character ready to be walked: the rig and its bone map.
#[derive(Clone)]
pub struct Rig {
    /// The rig.
    pub character: Arc<Character>,
    /// Which of its nodes play which role.
    pub map: BoneMap,
}

impl Rig {
    /// `file`, else the default character (CesiumMan, from `--assets`, `FOOTFALL_ASSETS`, `./assets` or built in);
    /// its bones mapped by `bone_map`, else by a map shipped beside it, else by name and structure. Its warnings
    /// are noted as soon as it is read, before a bad bone map can stop the run.
    pub fn load(file: Option<&FsPath>, bone_map: Option<&FsPath>, notes: &mut dyn FnMut(Note)) -> Result<Self, Error> {
        match file {
            Some(file) => Self::from_file(file, bone_map, notes),
            None => Self::from_file(&crate::assets::current().character()?, bone_map, notes),
        }
    }

    /// The character in `file` (a built-in path reads the built-in copy), mapped and noted as [`Rig::load`] does.
    pub fn from_file(file: &FsPath, bone_map: Option<&FsPath>, notes: &mut dyn FnMut(Note)) -> Result<Self, Error> {
        let character = crate::assets::load_character(file)?;
        for warning in &character.warnings {
            notes(Note::Character { file: character.path.clone(), warning: warning.clone() });
        }
        let map = character_map(&character, bone_map)?;
        Ok(Self { character: Arc::new(character), map })
    }
}

/// A plan and how well it follows its path.
#[derive(Clone, Debug)]
pub struct Planned {
    /// The steps chosen.
    pub plan: Plan,
    /// Its scores, the planner's time and the lag warnings included.
    pub metrics: PlanMetrics,
}

/// A plan stitched onto a character and how clean the walk is.
#[derive(Clone, Debug)]
pub struct Stitched {
    /// The walk.
    pub walk: Walk,
    /// Its scores.
    pub metrics: WalkMetrics,
    /// Time stitching and retargeting took, ms.
    pub stitch_ms: f64,
}

/// One library, path and planner: what every walk is made from.
#[derive(Clone, Copy)]
pub struct Session<'a> {
    /// The steps, ready for the planner (see [`prepare`]); stitching uses the same library.
    pub library: &'a Library,
    /// The path to walk.
    pub path: &'a Path,
    /// The planner.
    pub method: Method,
}

impl<'a> Session<'a> {
    /// A session over `library`, already prepared for `method`.
    pub fn new(library: &'a Library, path: &'a Path, method: Method) -> Self {
        Self { library, path, method }
    }

    /// Plans the path, timing the planner, and scores the plan (lag warnings filled in). A note before planning
    /// says when it will take more than a second.
    pub fn plan(&self, notes: &mut dyn FnMut(Note)) -> Result<Planned, Error> {
        self.plan_by(notes, |s| fit(s.library, s.path, s.method))
    }

    /// As [`Session::plan`], keeping the steps of `previous` (planned with this library and method on `before`)
    /// that end before the path changed, and planning on from there ([`replan`]): what the viewer does after an
    /// edit.
    pub fn replan(&self, previous: &Plan, before: &Path, notes: &mut dyn FnMut(Note)) -> Result<Planned, Error> {
        self.plan_by(notes, |s| replan(s.library, s.path, s.method, previous, before).map(|r| r.plan))
    }

    /// As [`Session::replan`], with the planner's tables kept in `planners` from the last plan of `shared` (this
    /// session's library, as the viewer holds it) and this method: what the viewer's refit does. Without a
    /// `previous` plan the path is planned whole. The tables are made, where they must be, inside the planning time.
    pub fn replan_cached(
        &self,
        planners: &PlannerCache,
        shared: &Arc<Library>,
        previous: Option<(&Plan, &Path)>,
        notes: &mut dyn FnMut(Note),
    ) -> Result<Planned, Error> {
        self.replan_early(planners, shared, previous, None, notes)
    }

    /// As [`Session::replan_cached`], handing `early` the planner's first plan before its final one where it finds
    /// one sooner ([`crate::planning::Planner::plan_after_early`]; make it [`Planned`] with [`Session::scored`]).
    pub fn replan_early(
        &self,
        planners: &PlannerCache,
        shared: &Arc<Library>,
        previous: Option<(&Plan, &Path)>,
        early: Option<&Early>,
        notes: &mut dyn FnMut(Note),
    ) -> Result<Planned, Error> {
        self.plan_by(notes, |s| {
            check_library(s.library)?;
            // Kept tables are only ever taken for the library they were made of.
            let planner = if std::ptr::eq(Arc::as_ptr(shared), s.library) {
                planners.planner(shared, s.method)
            } else {
                (s.method.spec().build)(s.library)
            };
            match (previous, early) {
                (Some((plan, before)), _) => {
                    replan_early(&*planner, s.path, s.method, plan, before, early).map(|r| r.plan)
                }
                (None, Some(early)) => planner.plan_after_early(s.path, &[], early),
                (None, None) => planner.plan(s.path),
            }
        })
    }

    /// `plan` of this session's path scored as [`Session::plan`] scores its own, `runtime_ms` its planning time.
    pub fn scored(&self, plan: Plan, runtime_ms: f64) -> Planned {
        let mut metrics = measure(&plan, self.path, runtime_ms);
        metrics.warnings = lag_warnings(&plan, self.path, self.library);
        Planned { plan, metrics }
    }

    fn plan_by(
        &self,
        notes: &mut dyn FnMut(Note),
        planner: impl FnOnce(&Self) -> Result<Plan, crate::planning::PlanError>,
    ) -> Result<Planned, Error> {
        let expected_s = estimated_runtime_s(self.library, self.path, self.method);
        if expected_s > 1.0 {
            notes(Note::SlowPlanning {
                path_s: self.path.duration_s(),
                steps: self.library.steps.len(),
                method: self.method,
                expected_s,
            });
        }
        let started = Instant::now();
        let plan = planner(self)?;
        let planned = self.scored(plan, started.elapsed().as_secs_f64() * 1e3);
        let plan = &planned.plan;
        if let Some(first) = plan.steps.first()
            && first.start_s < self.path.start_s() - 1e-3
        {
            notes(Note::JoinedUnderWay { lead_s: self.path.start_s() - first.start_s });
        }
        if self.path.constraints().ends_under_way && plan.end_s() > self.path.end_s() + 1e-3 {
            notes(Note::WalksOnPastEnd { tail_s: plan.end_s() - self.path.end_s() });
        }
        Ok(planned)
    }

    /// Stitches `plan` (made by [`Session::plan`]) onto `character` and scores the walk against the path.
    pub fn stitch(
        &self,
        plan: &Plan,
        character: &Character,
        map: &BoneMap,
        options: &StitchOptions,
    ) -> Result<Stitched, Error> {
        let started = Instant::now();
        let walk = stitch(self.library, plan, character, map, options)?;
        let stitch_ms = started.elapsed().as_secs_f64() * 1e3;
        let metrics = measure_walk(&walk, character, self.path);
        Ok(Stitched { walk, metrics, stitch_ms })
    }

    /// Plans, stitches and measures in one go.
    pub fn walk(
        &self,
        character: &Character,
        map: &BoneMap,
        options: &StitchOptions,
        notes: &mut dyn FnMut(Note),
    ) -> Result<(Planned, Stitched), Error> {
        let planned = self.plan(notes)?;
        let stitched = self.stitch(&planned.plan, character, map, options)?;
        Ok((planned, stitched))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::walk::character::Warning as CharacterWarning;

    fn assets() -> PathBuf {
        FsPath::new(env!("CARGO_MANIFEST_DIR")).join("assets")
    }

    #[test]
    fn one_session_plans_stitches_and_measures() {
        let source = LibrarySource::of(&[assets().join("mocap/cmu-07")]).expect("captures");
        assert_eq!(source.files(), 12);
        let (library, skipped) = source.load(&BuildOptions::default(), &|_| {}).expect("builds");
        assert!(skipped.is_empty());
        let mut notes = Vec::new();
        let library = prepare(library, Method::BEST, &mut |n| notes.push(n));
        assert!(library.steps.iter().any(|s| s.mirrored), "best plans with the mirror image");
        let path = crate::planning::path::PathFile::resolve("line").expect("built in");
        let rig =
            Rig::from_file(&assets().join("characters/CesiumMan.glb"), None, &mut |n| notes.push(n)).expect("loads");
        let session = Session::new(&library, &path, Method::BEST);
        let (planned, stitched) =
            session.walk(&rig.character, &rig.map, &StitchOptions::default(), &mut |n| notes.push(n)).expect("walks");
        assert!(notes.is_empty(), "{notes:?}");
        assert_eq!(planned.metrics.steps, planned.plan.steps.len());
        assert_eq!(planned.metrics.method, "best");
        assert_eq!(stitched.metrics.frames, stitched.walk.poses.len());
        // The same inputs give the same walk: the commands and the viewer that share this agree.
        let again = session.stitch(&planned.plan, &rig.character, &rig.map, &StitchOptions::default()).expect("again");
        assert_eq!(again.walk.poses, stitched.walk.poses);
    }

    #[test]
    fn notes_read_as_the_command_line_prints_them() {
        let slow = Note::SlowPlanning { path_s: 60.0, steps: 590, method: Method::BEAM, expected_s: 3.4 };
        assert_eq!(slow.to_string(), "planning 60 s of path with 590 steps (beam) takes about 3 s");
        assert_eq!(slow.level(), "note");
        let odd = Note::Character { file: "a.glb".into(), warning: CharacterWarning::NoNormals { primitives: 2 } };
        assert_eq!(format!("{}: {odd}", odd.level()), "warning: a.glb: 2 primitives have no normals: lit as flat");
        let joined = Note::JoinedUnderWay { lead_s: 0.36 };
        assert_eq!(joined.level(), "note");
        assert!(joined.to_string().contains("began 0.36 s before the path's start"), "{joined}");
        let on = Note::WalksOnPastEnd { tail_s: 0.42 };
        assert_eq!(on.level(), "note");
        assert!(on.to_string().contains("ends 0.42 s after it"), "{on}");
    }
}
