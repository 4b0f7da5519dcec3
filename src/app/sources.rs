//! Where the viewer's step library and character come from, and how they are rebuilt when the user changes them:
//! plain data and functions, run on worker threads by the viewer and tested without a window.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::jobs::JobError;
use crate::motion::library::{BuildOptions, Library};
use crate::planning::Method;
use crate::session::{LibrarySource, Rig, prepare};

/// The captures a library is built from and how steps are cut from them.
#[derive(Clone, Debug)]
pub struct LibrarySetup {
    /// Bundled data sets (subfolders of the mocap folder): name, folder, chosen.
    pub(super) datasets: Vec<(String, PathBuf, bool)>,
    /// Bundled running data sets (subfolders of the running folder), as `datasets`: offered where no other library
    /// was named, ticked where the library started with them, and by themselves once the path runs
    /// ([`LibrarySetup::join_running`]).
    pub(super) running: Vec<(String, PathBuf, bool)>,
    /// True until the user ticks or unticks a running set: until then a path that runs ticks them all.
    pub(super) running_auto: bool,
    /// True from [`LibrarySetup::join_running`] ticking them until a library built with them lands or fails.
    pub(super) running_joining: bool,
    /// Other BVH files or folders the user opened.
    pub(super) extra: Vec<PathBuf>,
    /// A saved library the session started from, used while nothing else is chosen.
    pub(super) saved: Option<PathBuf>,
    /// Contact detection, cleaning and step cutting.
    pub(super) options: BuildOptions,
}

/// A library ready to plan with (mirrored steps appended), and what it holds.
// The viewer, built with the renderer only, is what reads the fields.
#[cfg_attr(not(feature = "render"), allow(dead_code))]
pub struct BuiltLibrary {
    /// The steps.
    pub(super) library: Arc<Library>,
    /// One line on what it holds.
    pub(super) summary: String,
    /// Files skipped or other notes.
    pub(super) notes: Vec<String>,
    /// Time the build took, ms.
    pub(super) build_ms: f64,
}

impl BuiltLibrary {
    /// The steps, and the captures they came from.
    pub fn library(&self) -> &Library {
        &self.library
    }

    /// One line on what it holds.
    pub fn summary(&self) -> &str {
        &self.summary
    }
}

impl LibrarySetup {
    /// Bundled data sets (subfolders of the mocap folder): name, folder, chosen.
    pub fn datasets(&self) -> &[(String, PathBuf, bool)] {
        &self.datasets
    }

    /// Ticks data set `i` (in [`LibrarySetup::datasets`]' order), or unticks it.
    pub fn set_chosen(&mut self, i: usize, on: bool) {
        if let Some(d) = self.datasets.get_mut(i) {
            d.2 = on;
        }
    }

    /// Bundled running data sets: name, folder, chosen.
    pub fn running(&self) -> &[(String, PathBuf, bool)] {
        &self.running
    }

    /// Ticks running data set `i`, or unticks it: the user's choice, which a path that runs no longer overrides.
    pub fn set_running_chosen(&mut self, i: usize, on: bool) {
        if let Some(d) = self.running.get_mut(i) {
            d.2 = on;
            self.running_auto = false;
        }
    }

    /// The running data sets under `running_root` (each subfolder with BVH files in it), all ticked where `on`.
    pub fn with_running(mut self, running_root: &Path, on: bool) -> Self {
        let folders = crate::assets::list_datasets(running_root).unwrap_or_default();
        self.running = folders.into_iter().map(|(name, f)| (name, f, on)).collect();
        self
    }

    /// Ticks every running set where a path that runs asks for them: true if that changed the choice (the library
    /// is then to be rebuilt). Not where the user has ticked or unticked one, nor where one is ticked already, nor
    /// where none is offered (the library was named, or a saved one is used).
    pub fn join_running(&mut self) -> bool {
        if !self.offers_running() {
            return false;
        }
        self.running.iter_mut().for_each(|d| d.2 = true);
        self.running_joining = true;
        true
    }

    /// True where [`Self::join_running`] would tick the running sets: offered, none ticked, the user has not chosen, and
    /// no saved library stands in.
    pub fn offers_running(&self) -> bool {
        self.running_auto && !self.running.is_empty() && !self.running.iter().any(|d| d.2) && self.saved.is_none()
    }

    /// After a rebuild: where it had ticked the running sets by itself and failed, unticks them and stops ticking them
    /// (true: it did), so the next rebuild the user asks for is not refused for them too.
    pub fn rebuilt(&mut self, ok: bool) -> bool {
        let undo = std::mem::take(&mut self.running_joining) && !ok;
        if undo {
            self.running.iter_mut().for_each(|d| d.2 = false);
            self.running_auto = false;
        }
        undo
    }

    /// True while the running sets ticked by [`Self::join_running`] wait for their library.
    pub fn running_joining(&self) -> bool {
        self.running_joining
    }

    /// Other BVH files or folders the user opened.
    pub fn extra(&self) -> &[PathBuf] {
        &self.extra
    }

    /// Contact detection, cleaning and step cutting, to change before the next build.
    pub fn options_mut(&mut self) -> &mut BuildOptions {
        &mut self.options
    }

    /// The data sets under `mocap_root` (each subfolder with BVH files in it), the ones in `chosen` ticked; a chosen
    /// path that is not one of them is kept as an extra source.
    pub fn discover(mocap_root: &Path, chosen: &[PathBuf], options: BuildOptions) -> Self {
        let folders = crate::assets::list_datasets(mocap_root).unwrap_or_default();
        let same = |a: &Path, b: &Path| {
            a == b || a.canonicalize().ok().zip(b.canonicalize().ok()).is_some_and(|(x, y)| x == y)
        };
        let whole_root = chosen.is_empty() || chosen.iter().any(|c| same(c, mocap_root));
        let datasets = folders
            .into_iter()
            .map(|(name, f)| {
                let on = whole_root || chosen.iter().any(|c| same(c, &f));
                (name, f, on)
            })
            .collect::<Vec<_>>();
        let saved = match chosen {
            [one] if Library::is_library_file(one) => Some(one.clone()),
            _ => None,
        };
        let extra = chosen
            .iter()
            .filter(|c| saved.as_ref() != Some(*c) && !same(c, mocap_root) && !datasets.iter().any(|d| same(c, &d.1)))
            .cloned()
            .collect();
        let mut setup =
            Self { datasets, running: Vec::new(), running_auto: true, running_joining: false, extra, saved, options };
        if setup.saved.is_some() {
            setup.datasets.iter_mut().for_each(|d| d.2 = false);
        }
        setup
    }

    /// The BVH files and folders chosen now: walking sets, running sets, then the user's own.
    pub fn chosen(&self) -> Vec<PathBuf> {
        let sets = self.datasets.iter().chain(&self.running);
        sets.filter(|d| d.2).map(|d| d.1.clone()).chain(self.extra.iter().cloned()).collect()
    }

    /// Builds the library (the saved one when no captures are chosen), with its mirror image for the planners.
    pub fn build(&self) -> Result<BuiltLibrary, JobError> {
        let started = std::time::Instant::now();
        let chosen = self.chosen();
        let source = match (&self.saved, chosen.is_empty()) {
            (Some(saved), true) => LibrarySource::Saved(saved.clone()),
            (None, true) => return Err(JobError::NoCaptures),
            _ => LibrarySource::captures(&chosen)?,
        };
        let (library, skipped) = source.load(&self.options, &|_| {})?;
        let mut notes: Vec<String> = skipped.iter().map(ToString::to_string).collect();
        if library.steps.is_empty() {
            return Err(JobError::NoSteps { files: library.sources.len() });
        }
        // Mirrored steps are appended, so the library serves every planner the viewer offers.
        let library = prepare(library, Method::BEST, &mut |n| notes.push(n.to_string()));
        let summary = summary(&library);
        let build_ms = started.elapsed().as_secs_f64() * 1e3;
        Ok(BuiltLibrary { library: Arc::new(library), summary, notes, build_ms })
    }
}

/// What a library holds, in one line: captured steps, files, mirrored steps.
pub fn summary(library: &Library) -> String {
    let captured = library.steps.iter().filter(|s| !s.mirrored).count();
    let mirrored = library.steps.len() - captured;
    format!("{captured} steps from {} file(s), {mirrored} mirrored", library.sources.len())
}

/// Loads a glTF/GLB character and maps its bones (a map shipped beside it is used). Its loader's warnings are
/// dropped: the viewer has no place for them (the character panel shows the bone map).
pub fn load_character(file: &Path) -> Result<Rig, crate::Error> {
    Rig::from_file(file, None, &mut |_| {})
}

/// The bundled characters: `.glb` and `.gltf` files in `root` and its subfolders, sorted.
pub fn bundled_characters(root: &Path) -> Vec<PathBuf> {
    if crate::assets::is_built_in(root) {
        return crate::assets::built_in_characters();
    }
    let mut out = Vec::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(dir) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&dir) else { continue };
        for p in entries.filter_map(|e| e.ok().map(|e| e.path())) {
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|e| e.eq_ignore_ascii_case("glb") || e.eq_ignore_ascii_case("gltf")) {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// The name shown for a file: its stem.
pub fn short_name(file: &Path) -> String {
    file.file_stem().map_or_else(|| file.display().to_string(), |n| n.to_string_lossy().into_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assets() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("assets")
    }

    #[test]
    fn data_sets_are_found_and_rebuilt_with_new_parameters() {
        let root = assets().join("mocap");
        let setup = LibrarySetup::discover(&root, &[root.join("bandai")], BuildOptions::default());
        let names: Vec<&str> = setup.datasets.iter().map(|d| d.0.as_str()).collect();
        assert_eq!(names, ["bandai", "bandai-1", "cmu-03", "cmu-07", "cmu-131"]);
        assert_eq!(setup.datasets.iter().filter(|d| d.2).count(), 1, "only the chosen set is ticked");
        assert!(setup.extra.is_empty());
        let built = setup.build().expect("builds");
        let steps = built.library.steps.iter().filter(|s| !s.mirrored).count();
        assert!(built.summary.starts_with(&format!("{steps} steps from 24 file(s)")), "{}", built.summary);
        // A contact threshold no planted foot is under finds no steps: a clear error, not an empty library.
        let mut strict = setup.clone();
        strict.options.load.contact.speed_threshold_mps = 0.0;
        assert!(matches!(strict.build(), Err(JobError::NoSteps { .. })));
        let mut none = setup;
        none.datasets.iter_mut().for_each(|d| d.2 = false);
        assert!(matches!(none.build(), Err(JobError::NoCaptures)), "nothing chosen");
    }

    #[test]
    fn a_path_that_runs_ticks_the_running_sets_unless_the_user_chose_them() {
        let root = assets().join("mocap");
        let running = assets().join("running");
        let setup = LibrarySetup::discover(&root, &[root.join("bandai")], BuildOptions::default())
            .with_running(&running, false);
        let names: Vec<&str> = setup.running().iter().map(|d| d.0.as_str()).collect();
        assert_eq!(names, ["bandai-run"]);
        assert_eq!(setup.chosen(), [root.join("bandai")], "offered unticked");
        let mut auto = setup.clone();
        assert!(auto.join_running());
        assert_eq!(auto.chosen(), [root.join("bandai"), running.join("bandai-run")], "walks first, as fit reads them");
        assert!(!auto.join_running(), "ticked already: nothing to rebuild");
        // Built: they stay. A failed build with them unticks them, and they are not ticked again.
        let mut failed = auto.clone();
        assert!(!auto.rebuilt(true) && auto.running()[0].2);
        assert!(failed.rebuilt(false) && !failed.running()[0].2 && !failed.join_running());
        assert!(!auto.rebuilt(false), "a later failure is not the join's");
        // Unticked by hand, or ticked and unticked: the user's choice stands.
        let mut user = setup.clone();
        user.set_running_chosen(0, false);
        assert!(!user.join_running() && user.chosen().len() == 1);
        // A saved library, or one named on the command line (no running sets offered), is left alone.
        let mut saved = setup.clone();
        saved.saved = Some(assets().join("x.fflib"));
        assert!(!saved.join_running());
        let mut named = LibrarySetup::discover(&root, &[root.join("bandai")], BuildOptions::default());
        assert!(!named.join_running() && named.running().is_empty());
    }

    #[test]
    fn bundled_characters_load_and_a_bad_one_is_an_error() {
        let found = bundled_characters(&assets().join("characters"));
        let names: Vec<String> = found.iter().map(|p| short_name(p)).collect();
        assert_eq!(names, ["CesiumMan", "RiggedFigure", "RiggedSimple"]);
        assert!(load_character(&found[1]).is_ok());
        assert!(load_character(&assets().join("mocap/README.iclone-upstream.md")).is_err());
    }
}
