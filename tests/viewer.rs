//! `footfall view` in a real window under Xvfb on lavapipe: it opens, draws, takes scripted input (three control
//! points added, then play), writes a screenshot through the headless path and exits cleanly.
#![cfg(feature = "render")]

use std::process::Command;

#[test]
fn the_window_opens_draws_takes_input_and_exits() {
    if std::env::var_os("FOOTFALL_SKIP_GPU_TESTS").is_some_and(|v| v == "1") {
        eprintln!("FOOTFALL_SKIP_GPU_TESTS=1: viewer test skipped on request");
        return;
    }
    let xvfb = Command::new("xvfb-run").arg("--help").output();
    assert!(xvfb.is_ok(), "xvfb-run is missing: apt-get install xvfb xauth (./scripts/test.sh does)");
    let dir = tempfile::tempdir().expect("temp dir");
    let shot = dir.path().join("view.png");
    let script = format!(
        "add 0,0; add 1.2,0; add 2.4,0.6; frame; play; wait 20; screenshot {}; quit",
        shot.to_str().expect("utf-8 temp path")
    );
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1280x720x24"])
        .arg(env!("CARGO_BIN_EXE_footfall"))
        .args(["view", "--empty", "--library", "assets/mocap/bandai", "--script", &script])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("WGPU_BACKEND", "vulkan")
        .output()
        .expect("runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(stderr.contains("first frame after"), "{stderr}");
    let img = image::open(&shot).expect("screenshot written").to_rgb8();
    assert_eq!(img.dimensions(), (1280, 720));
    // The three points became a path: red control-point dots (partly under the plan's blue root line and the
    // character, so only some of their ~190 pixels show) and blue footprints and root path are in the picture.
    let red = img.pixels().filter(|p| p[0] > 180 && p[1] < 80 && p[2] < 80).count();
    let blue = img.pixels().filter(|p| p[2] > 150 && p[0] < 120 && p[1] < 150).count();
    assert!(red > 15 && blue > 500, "red {red}, blue {blue}");
}
