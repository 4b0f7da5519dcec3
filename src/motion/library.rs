//! A library of steps built from many captures, saved and loaded as one versioned binary file.

use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::files::write_atomically;
use crate::motion::contact::Span;
use crate::motion::feet::{Feet, Side};
use crate::motion::skeleton::Skeleton;
use crate::motion::steps::{Extraction, Gait, Step, StepParams, extract_steps};
use crate::motion::take::{LoadOptions, Take};
use crate::motion::units::Units;
use crate::motion::warning::Warning;
use crate::motion::{Error, LibraryFileError};

/// First bytes of a saved library.
pub const MAGIC: &[u8; 8] = b"FOOTFALL";
/// Version of the saved layout; bumped whenever [`Library`] changes shape (3: steps say whether they start or end at
/// rest; 4: steps carry their gait, walk or run; 5: sources' warnings are data, not sentences).
pub const FORMAT_VERSION: u32 = 5;
/// File extension for saved libraries.
pub const EXTENSION: &str = "fflib";

/// What the library knows about one capture file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Source {
    /// The file, as it was given.
    pub path: PathBuf,
    /// Its data set: the folder it sits in.
    pub dataset: String,
    /// Its skeleton, metres.
    pub skeleton: Skeleton,
    /// Foot and pelvis joints.
    pub feet: Feet,
    /// Joints whose translation each step stores per frame (see [`Take::translating_joints`]).
    pub translating_joints: Vec<usize>,
    /// Frames in the file.
    pub frames: usize,
    /// Frames per second.
    pub fps: f32,
    /// Unit the file was read in.
    pub units: Units,
    /// True if the unit was inferred.
    pub units_inferred: bool,
    /// Frames dropped as jumps.
    pub dropped_frames: usize,
    /// Swings not kept because a piece of motion starts or ends within them.
    pub cut_off_swings: usize,
    /// Swings not kept because the other foot was also off the ground.
    pub unsupported_swings: usize,
    /// Warnings raised while reading it.
    pub warnings: Vec<Warning>,
}

/// Steps from many captures.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Library {
    /// Captures, indexed by [`Step::source`].
    pub sources: Vec<Source>,
    /// Every step, grouped by source and in time order within each.
    pub steps: Vec<Step>,
}

/// Options for building a library.
#[derive(Clone, Debug, Default)]
pub struct BuildOptions {
    /// How each file is read.
    pub load: LoadOptions,
    /// How steps are cut.
    pub steps: StepParams,
    /// Skip files that fail to read (with a warning) instead of failing the whole build.
    pub skip_bad: bool,
}

/// The data sets under `root`: each subfolder holding BVH files, as (name, folder), sorted by name.
pub fn list_datasets(root: &Path) -> Result<Vec<(String, PathBuf)>, Error> {
    let mut folders: Vec<PathBuf> = std::fs::read_dir(root)
        .map_err(|e| Error::read(root, &e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_dir())
        .collect();
    folders.sort();
    let mut out = Vec::new();
    for folder in folders {
        if !collect_bvh_files(std::slice::from_ref(&folder))?.is_empty() {
            let name = folder.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            out.push((name, folder));
        }
    }
    Ok(out)
}

/// Lists the `.bvh` files under each path (files as given, folders searched recursively), sorted per folder, each
/// once: a file named twice, or also inside a folder given, would count its steps twice.
pub fn collect_bvh_files(paths: &[PathBuf]) -> Result<Vec<PathBuf>, Error> {
    let mut seen = std::collections::HashSet::new();
    Ok(collect_listed(paths)?
        .into_iter()
        .filter(|p| seen.insert(std::fs::canonicalize(p).unwrap_or_else(|_| p.clone())))
        .collect())
}

/// A capture or folder that cannot be read, with the nearest name beside it where it was mistyped
/// (`assets/mocap/bandia`: did you mean `assets/mocap/bandai`?).
fn missing_input(path: &Path, e: &std::io::Error) -> Error {
    let parent = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let (Some(name), Ok(entries)) = (path.file_name(), std::fs::read_dir(parent)) else { return Error::read(path, e) };
    let names: Vec<String> =
        entries.filter_map(|e| e.ok()).map(|e| e.file_name().to_string_lossy().into_owned()).collect();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    match crate::files::closest_name(&name.to_string_lossy(), &refs) {
        Some(near) if e.kind() == std::io::ErrorKind::NotFound => {
            Error::input(path, format!("cannot read: {e}; did you mean {}?", parent.join(near).display()))
        }
        _ => Error::read(path, e),
    }
}

fn collect_listed(paths: &[PathBuf]) -> Result<Vec<PathBuf>, Error> {
    let mut out = Vec::new();
    for path in paths {
        let meta = std::fs::metadata(path).map_err(|e| missing_input(path, &e))?;
        if meta.is_file() {
            out.push(path.clone());
            continue;
        }
        let mut stack = vec![path.clone()];
        let mut found = Vec::new();
        while let Some(dir) = stack.pop() {
            let entries = std::fs::read_dir(&dir).map_err(|e| Error::read(&dir, &e))?;
            for entry in entries {
                let entry = entry.map_err(|e| Error::read(&dir, &e))?;
                let p = entry.path();
                if p.is_dir() {
                    stack.push(p);
                } else if p.extension().is_some_and(|e| e.eq_ignore_ascii_case("bvh")) {
                    found.push(p);
                }
            }
        }
        if found.is_empty() {
            return Err(Error::input(path, "no .bvh files in this folder"));
        }
        found.sort();
        out.extend(found);
    }
    Ok(out)
}

/// Why a file that was read gave no step, where nothing has said so yet: a capture standing still or shuffling in
/// place reads as nothing at all otherwise.
/// A library file that cannot be used, and why.
fn corrupt(path: &Path, problem: LibraryFileError) -> Error {
    Error::Library { path: path.to_path_buf(), problem }
}

fn no_steps_warning(extraction: &Extraction, segments: &[Span], contacts: &[Vec<Span>; 2]) -> Option<Warning> {
    if !extraction.steps.is_empty() || segments.is_empty() {
        return None;
    }
    let lifts = contacts.iter().map(|c| c.len().saturating_sub(1)).sum::<usize>();
    Some(if lifts == 0 {
        Warning::NoLiftOff
    } else {
        Warning::NoStep { lifts, cut_off: extraction.cut_off, unsupported: extraction.no_support }
    })
}

/// One file's contribution to a library build.
pub struct FileResult {
    /// The file.
    pub path: PathBuf,
    /// Its take and steps, or why it failed.
    pub outcome: Result<(Take, Extraction), Error>,
}

impl Library {
    /// Builds a library from files and folders, reading files in parallel; `progress` is called once per file done.
    pub fn build(
        paths: &[PathBuf],
        options: &BuildOptions,
        progress: &(dyn Fn(&Path) + Sync),
    ) -> Result<(Self, Vec<Error>), Error> {
        let files = collect_bvh_files(paths)?;
        let results: Vec<FileResult> = files
            .par_iter()
            .map(|path| {
                let outcome = Take::load(path, &options.load).map(|take| {
                    let extraction = extract_steps(&take, 0, &options.steps);
                    (take, extraction)
                });
                progress(path);
                FileResult { path: path.clone(), outcome }
            })
            .collect();
        Self::from_results(results, options.skip_bad)
    }

    /// Assembles per-file results, in the order given; fails on the first bad file unless `skip_bad`, else returns
    /// the errors of the files skipped (typed: the caller words them, with its own hints).
    pub fn from_results(results: Vec<FileResult>, skip_bad: bool) -> Result<(Self, Vec<Error>), Error> {
        let mut library = Library::default();
        let mut skipped = Vec::new();
        for result in results {
            let (take, extraction) = match result.outcome {
                Ok(ok) => ok,
                Err(e) if skip_bad => {
                    skipped.push(e);
                    continue;
                }
                Err(e) => return Err(e),
            };
            let source = library.sources.len();
            let dataset = result
                .path
                .parent()
                .and_then(|p| p.file_name())
                .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
            library.sources.push(Source {
                path: result.path,
                dataset,
                skeleton: take.clip.skeleton,
                feet: take.feet,
                translating_joints: take.translating_joints,
                frames: take.poses.frame_count(),
                fps: 1.0 / take.clip.frame_time_s,
                units: take.units,
                units_inferred: take.units_inferred,
                dropped_frames: take.dropped_frames.len(),
                cut_off_swings: extraction.cut_off,
                unsupported_swings: extraction.no_support,
                warnings: take
                    .warnings
                    .into_iter()
                    .chain(no_steps_warning(&extraction, &take.segments, &take.contacts))
                    .collect(),
            });
            library.steps.extend(extraction.steps.into_iter().map(|mut s| {
                s.source = source;
                s
            }));
        }
        Ok((library, skipped))
    }

    /// Steps of one source.
    pub fn steps_of(&self, source: usize) -> impl Iterator<Item = &Step> {
        self.steps.iter().filter(move |s| s.source == source)
    }

    /// Number of steps whose swing foot is `side`.
    pub fn count(&self, side: Side) -> usize {
        self.steps.iter().filter(|s| s.swing == side).count()
    }

    /// Serialises to bytes: magic, format version, then the postcard encoding.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(16 + self.steps.iter().map(|s| s.pose_rotations.len() * 16).sum::<usize>());
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        // Serialising plain data into a Vec cannot fail. The steps' gaits follow the steps, in their order.
        let gaits: Vec<Gait> = self.steps.iter().map(|s| s.gait).collect();
        out = postcard::to_extend(&(&self.sources, &self.steps, gaits), out).unwrap_or_default();
        out
    }

    /// Parses bytes written by [`Self::to_bytes`]; `path` labels errors.
    pub fn from_bytes(bytes: &[u8], path: &Path) -> Result<Self, Error> {
        if bytes.len() < 12 || &bytes[..8] != MAGIC {
            return Err(corrupt(path, LibraryFileError::NotALibrary));
        }
        let version = u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]);
        if version != FORMAT_VERSION {
            return Err(corrupt(path, LibraryFileError::Version { found: version, expected: FORMAT_VERSION }));
        }
        let (sources, mut steps, gaits): (Vec<Source>, Vec<Step>, Vec<Gait>) =
            postcard::from_bytes(&bytes[12..]).map_err(|e| corrupt(path, LibraryFileError::Corrupt(e.to_string())))?;
        if gaits.len() != steps.len() {
            return Err(corrupt(path, LibraryFileError::GaitCount { gaits: gaits.len(), steps: steps.len() }));
        }
        for (step, gait) in steps.iter_mut().zip(gaits) {
            step.gait = gait;
        }
        let library = Library { sources, steps };
        library.validate(path)?;
        Ok(library)
    }

    /// Checks cross-references so a damaged file cannot cause out-of-range indexing later.
    fn validate(&self, path: &Path) -> Result<(), Error> {
        for (i, source) in self.sources.iter().enumerate() {
            let k = &source.skeleton;
            let n = k.names.len();
            let feet = &source.feet;
            let joints_ok = k.parents.len() == n
                && k.rest_translations.len() == n
                && k.end_sites.len() == n
                && k.parents.iter().enumerate().all(|(j, p)| p.is_none_or(|p| p < j))
                && feet.pelvis < n
                && feet.feet.iter().all(|f| f.ankle < n && f.hip < n && f.toe.is_none_or(|t| t < n));
            if !joints_ok {
                return Err(corrupt(path, LibraryFileError::Skeleton { source_index: i }));
            }
        }
        for (i, s) in self.steps.iter().enumerate() {
            let Some(source) = self.sources.get(s.source) else {
                return Err(corrupt(
                    path,
                    LibraryFileError::StepSource { step: i, source_index: s.source, sources: self.sources.len() },
                ));
            };
            let n = s.end_frame.saturating_sub(s.first_frame);
            let joints = source.skeleton.joint_count();
            // Found by fuzzing: a touchdown outside the step underflowed the landing time.
            if n == 0
                || s.touchdown_frame <= s.first_frame
                || s.touchdown_frame > s.end_frame
                || !(s.frame_time_s.is_finite() && s.frame_time_s > 0.0)
                || s.root.len() != n
                || s.root_height_m.len() != n
                || s.root_heading.len() != n
                || s.pose_translations.len() != n * source.translating_joints.len()
                || source.translating_joints.iter().any(|&j| j >= joints)
                || s.pose_rotations.len() != n * joints
            {
                return Err(corrupt(path, LibraryFileError::StepFrames { step: i }));
            }
        }
        Ok(())
    }

    /// Loads a saved library.
    pub fn load(path: &Path) -> Result<Self, Error> {
        let bytes = std::fs::read(path).map_err(|e| Error::read(path, &e))?;
        Self::from_bytes(&bytes, path)
    }

    /// True if the file at `path` starts like a saved library.
    pub fn is_library_file(path: &Path) -> bool {
        let mut head = [0u8; 8];
        std::fs::File::open(path)
            .and_then(|mut f| std::io::Read::read_exact(&mut f, &mut head))
            .is_ok_and(|_| &head == MAGIC)
    }

    /// Saves atomically: writes a temporary file beside `path`, then renames it into place.
    pub fn save(&self, path: &Path) -> Result<(), Error> {
        Ok(write_atomically(path, &self.to_bytes())?)
    }
}
