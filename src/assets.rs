//! Where the bundled captures and character come from, so that a copied or `cargo install`ed binary works on its
//! own. In order: a folder the user names (`--assets DIR`, else the `FOOTFALL_ASSETS` environment variable), where
//! anything missing is an error naming where it looked; then `./assets` (a checkout of this repository); then copies
//! built into the binary.
//!
//! The built-in copies are the bundled BVH captures themselves and CesiumMan.glb, not a prebuilt step library: steps
//! are cut from them at run time by the same code as from files on disk (about 40 ms for all 52), so they cannot go
//! stale when extraction changes, and the viewer's live re-extraction with new parameters works on them as on a
//! folder. They are known by paths under [`BUILT_IN`] (`<built-in>/mocap/bandai/...`), which label them in messages
//! and plan files and which the functions here resolve; nothing is written to disk.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use rayon::prelude::*;

use crate::Error;
use crate::motion::Error as MotionError;
use crate::motion::library::{self, BuildOptions, FileResult, Library};
use crate::motion::steps::extract_steps;
use crate::motion::take::{LoadOptions, Take};
use crate::walk::character::{Character, CharacterError};

/// The environment variable naming an assets folder, used when `--assets` is not given.
pub const ENV_VAR: &str = "FOOTFALL_ASSETS";
/// First component of the paths the built-in copies are known by: a name no real folder is likely to have (`<` is not
/// even allowed in Windows file names), so these do not shadow files on disk.
pub const BUILT_IN: &str = "<built-in>";

macro_rules! captures {
    ($($set:literal / $file:literal),* $(,)?) => {
        captures!("mocap": $($set / $file),*)
    };
    ($root:literal: $($set:literal / $file:literal),* $(,)?) => {
        &[$(($set, $file, include_bytes!(concat!("../assets/", $root, "/", $set, "/", $file)))),*]
    };
}

/// The bundled captures (data set, file, contents), sorted as a folder listing sorts them; a test checks that this is
/// exactly what `assets/mocap` holds.
static CAPTURES: &[(&str, &str, &[u8])] = captures![
    "bandai" / "dataset-2_walk-turn-left_normal_001.bvh",
    "bandai" / "dataset-2_walk-turn-left_normal_002.bvh",
    "bandai" / "dataset-2_walk-turn-left_normal_003.bvh",
    "bandai" / "dataset-2_walk-turn-left_normal_004.bvh",
    "bandai" / "dataset-2_walk-turn-left_normal_005.bvh",
    "bandai" / "dataset-2_walk-turn-left_normal_006.bvh",
    "bandai" / "dataset-2_walk-turn-left_normal_007.bvh",
    "bandai" / "dataset-2_walk-turn-left_normal_008.bvh",
    "bandai" / "dataset-2_walk-turn-left_normal_009.bvh",
    "bandai" / "dataset-2_walk-turn-left_normal_010.bvh",
    "bandai" / "dataset-2_walk-turn-right_normal_001.bvh",
    "bandai" / "dataset-2_walk-turn-right_normal_002.bvh",
    "bandai" / "dataset-2_walk-turn-right_normal_003.bvh",
    "bandai" / "dataset-2_walk-turn-right_normal_004.bvh",
    "bandai" / "dataset-2_walk-turn-right_normal_005.bvh",
    "bandai" / "dataset-2_walk-turn-right_normal_006.bvh",
    "bandai" / "dataset-2_walk-turn-right_normal_007.bvh",
    "bandai" / "dataset-2_walk-turn-right_normal_008.bvh",
    "bandai" / "dataset-2_walk-turn-right_normal_009.bvh",
    "bandai" / "dataset-2_walk-turn-right_normal_010.bvh",
    "bandai" / "dataset-2_walk_normal_001.bvh",
    "bandai" / "dataset-2_walk_normal_002.bvh",
    "bandai" / "dataset-2_walk_normal_003.bvh",
    "bandai" / "dataset-2_walk_normal_004.bvh",
    "bandai-1" / "dataset-1_walk-back_active_001.bvh",
    "bandai-1" / "dataset-1_walk-back_happy_001.bvh",
    "bandai-1" / "dataset-1_walk-back_proud_001.bvh",
    "bandai-1" / "dataset-1_walk-back_tired_001.bvh",
    "bandai-1" / "dataset-1_walk-left_active_001.bvh",
    "bandai-1" / "dataset-1_walk-left_happy_001.bvh",
    "bandai-1" / "dataset-1_walk-left_proud_001.bvh",
    "bandai-1" / "dataset-1_walk-left_tired_001.bvh",
    "bandai-1" / "dataset-1_walk-right_active_001.bvh",
    "bandai-1" / "dataset-1_walk-right_happy_001.bvh",
    "bandai-1" / "dataset-1_walk-right_proud_001.bvh",
    "bandai-1" / "dataset-1_walk-right_tired_001.bvh",
    "cmu-03" / "003_01.bvh",
    "cmu-03" / "003_02.bvh",
    "cmu-07" / "007_01.bvh",
    "cmu-07" / "007_02.bvh",
    "cmu-07" / "007_03.bvh",
    "cmu-07" / "007_04.bvh",
    "cmu-07" / "007_05.bvh",
    "cmu-07" / "007_06.bvh",
    "cmu-07" / "007_07.bvh",
    "cmu-07" / "007_08.bvh",
    "cmu-07" / "007_09.bvh",
    "cmu-07" / "007_10.bvh",
    "cmu-07" / "007_11.bvh",
    "cmu-07" / "007_12.bvh",
    "cmu-131" / "131_01.bvh",
    "cmu-131" / "131_02.bvh",
];

/// The bundled running captures (data set, file, contents), sorted; a test checks that this is exactly what
/// `assets/running` holds. They are kept apart from `assets/mocap`, the walking library every walking path is planned
/// with, and join it only for a path fast enough to run ([`needs_running`]), so walks plan exactly as before.
static RUNNING: &[(&str, &str, &[u8])] = captures!["running":
    "bandai-run" / "dataset-1_dash_angry_001.bvh",
    "bandai-run" / "dataset-1_dash_chimpira_001.bvh",
    "bandai-run" / "dataset-1_dash_musical_001.bvh",
    "bandai-run" / "dataset-2_run_active_002.bvh",
    "bandai-run" / "dataset-2_run_active_005.bvh",
    "bandai-run" / "dataset-2_run_active_007.bvh",
    "bandai-run" / "dataset-2_run_active_015.bvh",
    "bandai-run" / "dataset-2_run_active_017.bvh",
    "bandai-run" / "dataset-2_run_active_030.bvh",
    "bandai-run" / "dataset-2_run_active_033.bvh",
    "bandai-run" / "dataset-2_run_active_038.bvh",
    "bandai-run" / "dataset-2_run_active_045.bvh",
    "bandai-run" / "dataset-2_run_normal_001.bvh",
    "bandai-run" / "dataset-2_run_normal_002.bvh",
    "bandai-run" / "dataset-2_run_normal_003.bvh",
    "bandai-run" / "dataset-2_run_normal_004.bvh",
    "bandai-run" / "dataset-2_run_normal_012.bvh",
    "bandai-run" / "dataset-2_run_normal_013.bvh",
    "bandai-run" / "dataset-2_run_normal_018.bvh",
    "bandai-run" / "dataset-2_run_normal_022.bvh",
    "bandai-run" / "dataset-2_run_normal_025.bvh",
    "bandai-run" / "dataset-2_run_normal_028.bvh",
    "bandai-run" / "dataset-2_run_normal_030.bvh",
    "bandai-run" / "dataset-2_run_normal_033.bvh",
    "bandai-run" / "dataset-2_run_normal_044.bvh",
];

/// Where the default character sits under an assets folder.
const CHARACTER: &str = "characters/CesiumMan.glb";
static CESIUM_MAN: &[u8] = include_bytes!("../assets/characters/CesiumMan.glb");

/// A folder the user named, and how they named it (for messages).
#[derive(Clone, Debug)]
struct Chosen {
    dir: PathBuf,
    how: &'static str,
}

/// Where this run takes its default captures and character from.
#[derive(Clone, Debug)]
pub struct Assets {
    chosen: Option<Chosen>,
    /// The working folder's assets folder, used for what it holds.
    here: PathBuf,
}

static CURRENT: OnceLock<Assets> = OnceLock::new();

/// Sets where this process takes its defaults from: the caller's folder (`named`: the folder and how the user named
/// it, for messages: the command line's `--assets`), else [`ENV_VAR`], else `./assets` and the built-in copies. A
/// named folder that does not exist is an error naming it and how it was named.
pub fn configure(named: Option<(&Path, &'static str)>) -> Result<&'static Assets, Error> {
    let assets = Assets::locate(named, std::env::var_os(ENV_VAR).map(PathBuf::from))?;
    Ok(CURRENT.get_or_init(|| assets))
}

/// The configured assets, or (where [`configure`] was not called, or failed) `./assets` and the built-in copies.
pub fn current() -> &'static Assets {
    CURRENT.get_or_init(|| Assets { chosen: None, here: PathBuf::from("assets") })
}

impl Assets {
    /// Resolves the lookup order from the caller's folder (with how the user named it) and the environment's value.
    pub fn locate(named: Option<(&Path, &'static str)>, env: Option<PathBuf>) -> Result<Self, Error> {
        let chosen = match (named, env.filter(|e| !e.as_os_str().is_empty())) {
            (Some((dir, how)), _) => Some(Chosen { dir: dir.to_path_buf(), how }),
            (None, Some(dir)) => Some(Chosen { dir, how: ENV_VAR }),
            (None, None) => None,
        };
        if let Some(c) = &chosen
            && !c.dir.is_dir()
        {
            return Err(Error::input(
                &c.dir,
                format!(
                    "no such folder (given by {}); footfall looked there for mocap/ (the captures) and {CHARACTER}",
                    c.how
                ),
            ));
        }
        Ok(Self { chosen, here: PathBuf::from("assets") })
    }

    /// The folder of bundled data sets (one subfolder each): the named folder's `mocap`, else `./assets/mocap`, else
    /// the built-in captures.
    pub fn mocap(&self) -> Result<PathBuf, Error> {
        self.find(
            "mocap",
            Path::is_dir,
            "no captures here: expected a folder of data sets, one subfolder of BVH files each",
        )
    }

    /// The folder of bundled running captures (one subfolder per data set): the named folder's `running`, else
    /// `./assets/running`, else the built-in ones.
    pub fn running(&self) -> Result<PathBuf, Error> {
        self.find("running", Path::is_dir, "no running captures here: expected a folder of data sets of BVH files")
    }

    /// The default character: the named folder's `characters/CesiumMan.glb`, else `./assets`'s, else the built-in
    /// copy.
    pub fn character(&self) -> Result<PathBuf, Error> {
        self.find(CHARACTER, Path::is_file, "no such file: expected the default character, CesiumMan.glb")
    }

    /// The folder the viewer lists bundled characters from (the built-in one lists CesiumMan).
    pub fn characters(&self) -> PathBuf {
        let dir = self.chosen.as_ref().map_or(&self.here, |c| &c.dir).join("characters");
        if dir.is_dir() { dir } else { Path::new(BUILT_IN).join("characters") }
    }

    fn find(&self, rel: &str, exists: fn(&Path) -> bool, missing: &str) -> Result<PathBuf, Error> {
        if let Some(c) = &self.chosen {
            let p = c.dir.join(rel);
            return if exists(&p) {
                Ok(p)
            } else {
                Err(Error::input(&p, format!("{missing} (looked here as {} names {})", c.how, c.dir.display())))
            };
        }
        let here = self.here.join(rel);
        Ok(if exists(&here) { here } else { Path::new(BUILT_IN).join(rel) })
    }
}

/// True where `path` is fast enough somewhere for the planner to run ([`crate::planning::gait`]): the default
/// library then takes in the bundled running captures beside the walking ones.
pub fn needs_running(path: &crate::planning::path::Path) -> bool {
    use crate::planning::gait::{RUN_FROM_MPS, pace_mps};
    let table = path.sampled(crate::planning::PATH_TABLE_HZ);
    let (start, end) = (path.start_s(), path.end_s());
    let mut t = start;
    while t < end {
        if pace_mps(&table, t, end) >= RUN_FROM_MPS {
            return true;
        }
        t += 0.1;
    }
    false
}

/// True for the paths the built-in copies are known by.
pub fn is_built_in(path: &Path) -> bool {
    path.starts_with(BUILT_IN)
}

/// The built-in captures at or under `path` (a file or folder below `<built-in>/mocap`), with their contents; None
/// where `path` is not a built-in path.
fn built_in_captures(path: &Path) -> Option<Vec<(PathBuf, &'static [u8])>> {
    let rel = path.strip_prefix(BUILT_IN).ok()?;
    let under = |root: &'static str| {
        move |(set, file, bytes): &(&str, &str, &'static [u8])| (Path::new(root).join(set).join(file), *bytes)
    };
    Some(
        CAPTURES
            .iter()
            .map(under("mocap"))
            .chain(RUNNING.iter().map(under("running")))
            .filter(|(p, _)| p.starts_with(rel))
            .map(|(p, bytes)| (Path::new(BUILT_IN).join(p), bytes))
            .collect(),
    )
}

fn built_in_bytes(path: &Path) -> Option<&'static [u8]> {
    built_in_captures(path)?.into_iter().find(|(p, _)| p == path).map(|(_, bytes)| bytes)
}

/// Like [`library::collect_bvh_files`], and built-in paths list the built-in captures under them.
pub fn collect_bvh_files(paths: &[PathBuf]) -> Result<Vec<PathBuf>, MotionError> {
    let mut out = Vec::new();
    for path in paths {
        match built_in_captures(path) {
            Some(found) if found.is_empty() => {
                let sets: Vec<String> = list_datasets(&Path::new(BUILT_IN).join("mocap"))
                    .unwrap_or_default()
                    .into_iter()
                    .map(|(_, folder)| folder.display().to_string())
                    .collect();
                let names: Vec<&str> = sets.iter().filter_map(|s| Path::new(s).file_name()?.to_str()).collect();
                let typed = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
                let guess = crate::files::closest_name(&typed, &names).map_or_else(String::new, |n| {
                    format!("did you mean {}? ", Path::new(BUILT_IN).join("mocap").join(n).display())
                });
                return Err(MotionError::input(
                    path,
                    format!("no such built-in capture; {guess}the built-in data sets are {}", sets.join(", ")),
                ));
            }
            Some(found) => out.extend(found.into_iter().map(|(p, _)| p)),
            None => out.extend(library::collect_bvh_files(std::slice::from_ref(path))?),
        }
    }
    Ok(out)
}

/// Like [`Take::load`], and a built-in path reads the built-in capture.
pub fn load_take(path: &Path, options: &LoadOptions) -> Result<Take, MotionError> {
    match built_in_bytes(path) {
        Some(bytes) => Take::from_bytes(bytes, path, options),
        None => Take::load(path, options),
    }
}

/// Like [`Library::build`], and built-in paths read the built-in captures.
pub fn build_library(
    paths: &[PathBuf],
    options: &BuildOptions,
    progress: &(dyn Fn(&Path) + Sync),
) -> Result<(Library, Vec<MotionError>), MotionError> {
    if !paths.iter().any(|p| is_built_in(p)) {
        return Library::build(paths, options, progress);
    }
    // Library::build reads from disk only; the same per-file work, with built-in files read from memory.
    let files = collect_bvh_files(paths)?;
    let results: Vec<FileResult> = files
        .par_iter()
        .map(|path| {
            let outcome = load_take(path, &options.load).map(|take| {
                let extraction = extract_steps(&take, 0, &options.steps);
                (take, extraction)
            });
            progress(path);
            FileResult { path: path.clone(), outcome }
        })
        .collect();
    Library::from_results(results, options.skip_bad)
}

/// Like [`library::list_datasets`]; `<built-in>/mocap` lists the built-in data sets.
pub fn list_datasets(root: &Path) -> Result<Vec<(String, PathBuf)>, MotionError> {
    if !is_built_in(root) {
        return library::list_datasets(root);
    }
    let mut sets: Vec<(String, PathBuf)> = Vec::new();
    for (p, _) in built_in_captures(root).unwrap_or_default() {
        let Some(set) = p.parent() else { continue };
        let name = set.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        if set.parent() == Some(root) && !sets.iter().any(|s| s.0 == name) {
            sets.push((name, set.to_path_buf()));
        }
    }
    Ok(sets)
}

/// The contents of a built-in file (a capture, or CesiumMan) by its built-in path, for code that goes back to the
/// file a character or capture came from; None for any other path.
pub fn built_in_file(path: &Path) -> Option<&'static [u8]> {
    if path == Path::new(BUILT_IN).join(CHARACTER) { Some(CESIUM_MAN) } else { built_in_bytes(path) }
}

/// Loads a character from a file, or the built-in CesiumMan from its built-in path.
pub fn load_character(path: &Path) -> Result<Character, CharacterError> {
    match built_in_file(path) {
        Some(bytes) => Character::from_slice(bytes, path),
        None => Character::load(path),
    }
}

/// The built-in characters, as the viewer's list of bundled ones.
pub fn built_in_characters() -> Vec<PathBuf> {
    vec![Path::new(BUILT_IN).join(CHARACTER)]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn repo_assets() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("assets")
    }

    /// Checks that `list` is exactly the BVH files under `assets/<root>`, sorted, with their contents.
    fn built_in_list_is_the_folder(root: &str, list: &[(&str, &str, &[u8])]) {
        let on_disk = library::collect_bvh_files(&[repo_assets().join(root)]).expect("assets folder");
        let rel: Vec<String> = on_disk
            .iter()
            .map(|p| p.strip_prefix(repo_assets()).expect("under assets").to_string_lossy().replace('\\', "/"))
            .collect();
        let built_in: Vec<String> = list.iter().map(|(s, f, _)| format!("{root}/{s}/{f}")).collect();
        assert_eq!(built_in, rel, "src/assets.rs must list every BVH file in assets/{root}, sorted");
        for (s, f, bytes) in list {
            let disk = std::fs::read(repo_assets().join(root).join(s).join(f)).expect("readable");
            assert!(disk == *bytes, "{s}/{f} differs from its built-in copy");
        }
    }

    #[test]
    fn the_built_in_captures_are_exactly_the_assets_folder() {
        built_in_list_is_the_folder("mocap", CAPTURES);
        let glb = std::fs::read(repo_assets().join(CHARACTER)).expect("CesiumMan.glb");
        assert!(glb == CESIUM_MAN);
        // Code that goes back to a character's or capture's file finds the built-in ones by their paths.
        assert!(built_in_file(&Path::new(BUILT_IN).join(CHARACTER)) == Some(CESIUM_MAN));
        let capture = Path::new(BUILT_IN).join("mocap/cmu-03/003_02.bvh");
        let bytes = CAPTURES.iter().find(|(s, f, _)| (*s, *f) == ("cmu-03", "003_02.bvh")).map(|c| c.2.len());
        assert_eq!(built_in_file(&capture).map(<[u8]>::len), bytes);
        assert!(built_in_file(&Path::new(BUILT_IN).join("mocap/cmu-03")).is_none());
        assert!(built_in_file(&repo_assets().join(CHARACTER)).is_none(), "files on disk are read from disk");
    }

    #[test]
    fn the_built_in_running_captures_are_exactly_the_running_folder() {
        built_in_list_is_the_folder("running", RUNNING);
        let listed = collect_bvh_files(&[Path::new(BUILT_IN).join("running")]).expect("built-in running");
        assert_eq!(listed.len(), RUNNING.len());
    }

    #[test]
    fn built_in_captures_give_the_same_steps_as_the_folder() {
        let built_in = Path::new(BUILT_IN).join("mocap/cmu-03");
        let sets = list_datasets(&Path::new(BUILT_IN).join("mocap")).expect("lists");
        let names: Vec<&str> = sets.iter().map(|s| s.0.as_str()).collect();
        assert_eq!(names, ["bandai", "bandai-1", "cmu-03", "cmu-07", "cmu-131"]);
        assert_eq!(sets[2].1, built_in);
        let options = BuildOptions::default();
        let (a, _) = build_library(&[built_in], &options, &|_| {}).expect("built-in builds");
        let (b, _) = build_library(&[repo_assets().join("mocap/cmu-03")], &options, &|_| {}).expect("folder builds");
        assert_eq!(a.steps, b.steps);
        assert_eq!(a.sources.len(), 2);
        assert!(a.sources[0].path.starts_with(BUILT_IN) && a.sources[0].dataset == "cmu-03");
        assert!(build_library(&[Path::new(BUILT_IN).join("mocap/nope")], &options, &|_| {}).is_err());
    }

    #[test]
    fn the_lookup_order_and_where_it_looked() {
        let implicit = Assets::locate(None, None).expect("no folder named");
        let dir = tempfile::tempdir().expect("temp dir");
        let by_env = Assets::locate(None, Some(dir.path().to_path_buf())).expect("exists");
        let err = by_env.mocap().expect_err("empty folder").to_string();
        assert!(err.contains(&dir.path().join("mocap").display().to_string()) && err.contains(ENV_VAR), "{err}");
        std::fs::create_dir_all(dir.path().join("mocap/set")).expect("mkdir");
        assert_eq!(by_env.mocap().expect("found"), dir.path().join("mocap"));
        // The caller's folder wins over the environment, and is named as the caller says the user gave it.
        let named = Some((Path::new("/nonexistent"), "the test"));
        let err = Assets::locate(named, Some(dir.path().into())).expect_err("missing").to_string();
        assert!(err.contains("/nonexistent") && err.contains("(given by the test)") && err.contains("mocap"), "{err}");
        // Without a named folder: ./assets where it holds the piece (the test runs in the repository), else built in.
        assert_eq!(implicit.mocap().expect("found"), Path::new("assets/mocap"));
        let elsewhere = Assets { chosen: None, here: dir.path().join("nothing") };
        assert!(is_built_in(&elsewhere.mocap().expect("built in")));
        let character = load_character(&elsewhere.character().expect("built in")).expect("loads");
        assert!(character.path.starts_with(BUILT_IN));
        assert_eq!(elsewhere.characters(), Path::new(BUILT_IN).join("characters"));
    }
}
