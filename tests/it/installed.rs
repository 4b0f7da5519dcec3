//! The binary away from its source folder, as after `cargo install`: run from an empty folder with no assets
//! reachable, its defaults (the bundled captures and CesiumMan) come from the copies built into it and give the same
//! walk as `./assets`; a folder the user names and that is not there is an error saying where it looked.

use std::path::Path;
use std::process::{Command, Output};

use footfall::app::sources::{LibrarySetup, bundled_characters, load_character};
use footfall::assets::BUILT_IN;
use footfall::motion::library::BuildOptions;

use crate::common::only_stderr_line;

fn footfall_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_footfall"))
        .args(args)
        .current_dir(dir)
        .env_remove(footfall::assets::ENV_VAR)
        .env("WGPU_BACKEND", "vulkan")
        .output()
        .expect("runs")
}

fn ok(out: &Output) -> String {
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[cfg(feature = "render")]
#[test]
fn the_main_command_works_from_an_empty_folder() {
    let empty = tempfile::tempdir().expect("temp dir");
    // The README's main command, smaller and shorter so the test is quick.
    let args = ["render", "--path", "line", "--size", "160x90", "--frames", "3"];
    let run = |dir: &Path| {
        let stdout = ok(&footfall_in(dir, &[&args[..], &["--out", "out/walk.png", "--gif", "out/walk.gif"]].concat()));
        assert!(stdout.contains("written to out/walk.gif"), "{stdout}");
        let png = image::open(dir.join("out/walk.png")).expect("a PNG").to_rgba8();
        assert_eq!(png.dimensions(), (160, 90));
        assert!(std::fs::metadata(dir.join("out/walk.gif")).expect("a GIF").len() > 1000);
        png
    };
    let alone = run(empty.path());
    assert!(!empty.path().join("assets").exists());
    // The same picture as from a checkout's ./assets: the built-in copies are those files.
    let checkout = tempfile::tempdir().expect("temp dir");
    std::os::unix::fs::symlink(crate::common::root().join("assets"), checkout.path().join("assets")).expect("link");
    let here = run(checkout.path());
    let differing = alone.pixels().zip(here.pixels()).filter(|(a, b)| a != b).count();
    assert_eq!(differing, 0, "{differing} pixels differ from the render with ./assets");
}

/// The GLB export goes back to the character's source document for what footfall does not read (extras,
/// extensions); for the built-in CesiumMan that is the bytes it was loaded from, not a file.
#[cfg(feature = "render")]
#[test]
fn the_walk_exports_from_an_empty_folder() {
    let empty = tempfile::tempdir().expect("temp dir");
    let stdout = ok(&footfall_in(empty.path(), &["walk", "--path", "line", "--out", "out/walk.glb"]));
    // The first line, but for how long stitching took.
    let first = stdout.lines().next().unwrap_or_default();
    let (said, timed) = first.rsplit_once(" in ").unwrap_or_default();
    assert_eq!(
        said,
        "<built-in>/characters/CesiumMan.glb on line: 603 frames (10.0 s at 60 fps), stitched and retargeted"
    );
    assert!(timed.strip_suffix(" ms").is_some_and(|ms| ms.parse::<u32>().is_ok()), "{stdout}");
    assert!(std::fs::metadata(empty.path().join("out/walk.glb")).expect("a GLB").len() > 100_000);
}

#[test]
fn a_named_assets_folder_that_is_not_there_says_where_it_looked() {
    let empty = tempfile::tempdir().expect("temp dir");
    let out = footfall_in(empty.path(), &["fit", "--path", "line", "--assets", "/nonexistent"]);
    assert_eq!(out.status.code(), Some(2), "{}", String::from_utf8_lossy(&out.stderr));
    // The core names the folder and what it looked for; the command line says which flag named it.
    assert_eq!(
        only_stderr_line(&out),
        "error: /nonexistent: no such folder (given by --assets); footfall looked there for mocap/ (the captures) and \
         characters/CesiumMan.glb"
    );
    let out = Command::new(env!("CARGO_BIN_EXE_footfall"))
        .args(["fit", "--path", "line"])
        .current_dir(empty.path())
        .env(footfall::assets::ENV_VAR, "/nowhere/assets")
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(
        only_stderr_line(&out),
        "error: /nowhere/assets: no such folder (given by FOOTFALL_ASSETS); footfall looked there for mocap/ (the \
         captures) and characters/CesiumMan.glb"
    );
    // A folder that is there but holds no captures: the place looked in is named.
    let dir = empty.path().to_str().expect("utf-8");
    let out = footfall_in(empty.path(), &["fit", "--path", "line", "--assets", dir]);
    assert_eq!(out.status.code(), Some(2), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(
        only_stderr_line(&out),
        format!(
            "error: {}: no captures here: expected a folder of data sets, one subfolder of BVH files each (looked \
             here as --assets names {dir})",
            empty.path().join("mocap").display()
        )
    );
    // Given explicitly, a library needs no assets folder.
    let bandai = crate::common::root().join("assets/mocap/bandai");
    let bandai = bandai.to_str().expect("utf-8");
    ok(&footfall_in(empty.path(), &["fit", "--path", "line", "--library", bandai, "--assets", dir]));
}

#[test]
fn the_viewers_data_sets_and_characters_work_from_the_built_in_copies() {
    let root = Path::new(BUILT_IN).join("mocap");
    let setup = LibrarySetup::discover(&root, &[], BuildOptions::default());
    let names: Vec<&str> = setup.datasets().iter().map(|d| d.0.as_str()).collect();
    assert_eq!(names, ["bandai", "bandai-1", "cmu-03", "cmu-07", "cmu-131"]);
    assert!(setup.datasets().iter().all(|d| d.2), "all ticked by default");
    let built = setup.build().expect("builds");
    assert_eq!(built.library().sources.len(), 52, "{}", built.summary());
    // Re-extraction with other parameters, one data set: as from a folder.
    let mut one = LibrarySetup::discover(&root, &[root.join("cmu-07")], BuildOptions::default());
    assert_eq!(one.chosen(), [root.join("cmu-07")]);
    one.options_mut().load.contact.speed_threshold_mps = 0.5;
    let rebuilt = one.build().expect("rebuilds");
    assert_eq!(rebuilt.library().sources.len(), 12, "{}", rebuilt.summary());
    let characters = bundled_characters(&Path::new(BUILT_IN).join("characters"));
    assert_eq!(characters.len(), 1);
    assert!(load_character(&characters[0]).is_ok());
}
