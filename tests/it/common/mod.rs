//! Helpers shared by the test modules: where the repository and its bundled data are, and step libraries of the
//! bundled captures, each built once for the whole test binary (every module used to build its own: the whole
//! bundled library four times over).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, OnceLock};

use footfall::motion::library::{BuildOptions, Library};
use footfall::planning::{Method, prepare_library};

#[cfg(feature = "render")]
pub mod snapshot;

/// The repository: tests read `assets/` and `tests/` from here, never `../shared`.
pub fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The Python of the venv `scripts/test.sh` makes (`FOOTFALL_PYTHON`), with the independent readers the tests judge
/// exports by (bvhio, pygltflib, Pillow); panics with the fix where it is missing: these tests never skip silently.
pub fn python() -> PathBuf {
    let python =
        std::env::var_os("FOOTFALL_PYTHON").map(PathBuf::from).unwrap_or_else(|| root().join("target/py/bin/python"));
    assert!(
        python.exists(),
        "{} missing: run ./scripts/test.sh (it makes a venv with bvhio, pygltflib and pillow)",
        python.display()
    );
    python
}

/// A bundled data set's folder under `assets/mocap` (`""`: the folder of them all).
pub fn mocap(dataset: &str) -> PathBuf {
    root().join("assets/mocap").join(dataset)
}

/// A bundled character's file under `assets/characters`.
pub fn character_file(rel: &str) -> PathBuf {
    root().join("assets/characters").join(rel)
}

/// The library of `paths` (capture files or folders), read with the default options.
pub fn build(paths: &[PathBuf]) -> Library {
    Library::build(paths, &BuildOptions::default(), &|_| {}).expect("the captures build").0
}

/// Bundled data set `dataset` (`""`: all of them) as captured; built once, shared by every test.
pub fn captured(dataset: &str) -> &'static Library {
    static CAPTURED: Cache = OnceLock::new();
    cached(&CAPTURED, dataset, || build(&[mocap(dataset)]))
}

/// The same, ready for every planner (mirrored steps appended, as `best` plans with); built once.
pub fn prepared(dataset: &str) -> &'static Library {
    static PREPARED: Cache = OnceLock::new();
    cached(&PREPARED, dataset, || prepare_library(captured(dataset).clone(), Method::BEST).0)
}

/// Libraries by data set, each behind its own once-cell so building one does not hold up tests that want another.
type Cache = OnceLock<Mutex<HashMap<String, &'static OnceLock<Library>>>>;

fn cached(cache: &'static Cache, key: &str, make: impl FnOnce() -> Library) -> &'static Library {
    let cell = {
        // A test that panicked while holding the lock left the map as it was: still usable.
        let mut map = cache.get_or_init(Default::default).lock().unwrap_or_else(|p| p.into_inner());
        *map.entry(key.to_string()).or_insert_with(|| Box::leak(Box::new(OnceLock::new())))
    };
    cell.get_or_init(make)
}

/// Asserts that `output` (a command's stdout or stderr) has a line that is exactly `expected`. The command line's
/// words are what its user reads, so tests compare whole lines: a fragment would pass with the rest of the line
/// wrong.
#[track_caller]
pub fn assert_line(output: &str, expected: &str) {
    assert!(output.lines().any(|l| l == expected), "no line\n  {expected}\nin:\n{output}");
}

/// The one line a command printed on stderr (a failed command prints its error so), without the newline; panics
/// where it printed none or more than one.
#[track_caller]
pub fn only_stderr_line(out: &std::process::Output) -> String {
    let stderr = String::from_utf8_lossy(&out.stderr);
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "one line on stderr expected, got:\n{stderr}");
    lines[0].to_string()
}
