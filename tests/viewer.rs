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
    // The screenshot has the interface too: the light panel fills most of the left 260 columns.
    let panel =
        (0..720).flat_map(|y| (0..260).map(move |x| (x, y))).filter(|&(x, y)| img.get_pixel(x, y)[0] > 235).count();
    assert!(panel > 260 * 720 / 2, "panel pixels {panel}");
}

/// The bundled Bandai walks and CesiumMan on the built-in line, settled (first refit done).
fn settled_viewer() -> footfall::app::viewer::Viewer {
    use footfall::app::viewer::{Viewer, ViewerInputs};
    let line = footfall::core::path::PathFile::builtin("line").expect("line");
    let points = line.points().iter().map(|p| p.position).collect();
    let assets = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets");
    let mut viewer = Viewer::new(ViewerInputs::bundled(&assets, &["bandai"], points).expect("inputs"));
    assert!(viewer.settle(120.0), "first refit");
    viewer
}

#[test]
fn the_library_panel_re_extracts_and_bad_sources_leave_the_session_as_it_was() {
    let mut viewer = settled_viewer();
    let before = viewer.library.steps.len();
    let plan_before = viewer.fitted.as_ref().map(|f| f.plan.steps.clone()).expect("fitted");
    // A stricter contact threshold finds fewer planted feet, so fewer steps; the walk is replanned on them.
    viewer.setup.options.load.contact.speed_threshold_mps = 0.15;
    viewer.library_changed();
    assert!(viewer.settle(120.0));
    let after = viewer.library.steps.len();
    assert!(after < before && after > 0, "{before} -> {after} steps");
    assert!(viewer.library_summary.contains("mirrored"), "{}", viewer.library_summary);
    let plan_after = viewer.fitted.as_ref().map(|f| f.plan.steps.clone()).expect("refitted");
    assert_ne!(plan_before, plan_after, "the walk was replanned on the new library");
    // No data set ticked: an error, and the library and walk stay.
    viewer.setup.datasets.iter_mut().for_each(|d| d.2 = false);
    viewer.library_changed();
    assert!(viewer.settle(120.0));
    assert_eq!(viewer.library.steps.len(), after);
    assert!(viewer.error.as_deref().is_some_and(|e| e.starts_with("library unchanged")), "{:?}", viewer.error);
    // A malformed capture: the rebuild fails naming the file, and the library stays.
    let bad = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bvh_bad/bad_channel_count.bvh");
    viewer.setup.datasets[0].2 = true;
    viewer.add_capture(bad);
    assert!(viewer.settle(120.0));
    assert_eq!(viewer.library.steps.len(), after);
    assert!(viewer.error.as_deref().is_some_and(|e| e.contains("bad_channel_count.bvh")), "{:?}", viewer.error);
    viewer.add_capture("no/such/folder".into());
    assert!(viewer.error.as_deref().is_some_and(|e| e.contains("no such file")), "{:?}", viewer.error);
}

#[test]
fn the_character_can_be_switched_and_a_broken_one_is_refused() {
    let mut viewer = settled_viewer();
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let broken = dir.join("tests/gltf_bad/no_skin.gltf");
    assert!(broken.exists(), "{}", broken.display());
    viewer.choose_character(broken);
    assert!(viewer.settle(60.0));
    assert!(viewer.error.as_deref().is_some_and(|e| e.starts_with("character unchanged")), "{:?}", viewer.error);
    assert!(viewer.character_file.ends_with("CesiumMan.glb"));
    let figure = dir.join("assets/characters/RiggedFigure/RiggedFigure.gltf");
    viewer.choose_character(figure.clone());
    assert!(viewer.settle(60.0));
    assert_eq!(viewer.character_file, figure);
    assert!(viewer.error.is_none(), "{:?}", viewer.error);
    let walk = &viewer.fitted.as_ref().expect("refitted").walk;
    assert_eq!(walk.poses[0].len(), viewer.character.nodes.len(), "the walk was stitched onto the new rig");
    // RiggedSimple loads but has no legs to map: the trial stitch fails, and RiggedFigure and its walk stay.
    viewer.choose_character(dir.join("assets/characters/RiggedSimple/RiggedSimple.gltf"));
    assert!(viewer.settle(60.0));
    assert!(viewer.error.as_deref().is_some_and(|e| e.contains("no legs found")), "{:?}", viewer.error);
    assert_eq!(viewer.character_file, figure);
    let f = viewer.fitted.as_ref().expect("the old walk stays");
    assert!(std::sync::Arc::ptr_eq(&f.character, &viewer.character));
    assert_eq!(f.walk.poses[0].len(), viewer.character.nodes.len());
}

#[test]
fn dragging_the_panel_edge_widens_it_and_keeps_the_picture_beside_it() {
    let mut viewer = settled_viewer();
    let egui = egui::Context::default();
    viewer.set_viewport(glam::Vec2::new(1280.0, 720.0));
    let frame = |viewer: &mut footfall::app::viewer::Viewer, events: Vec<egui::Event>| {
        let input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(1280.0, 720.0))),
            events,
            ..Default::default()
        };
        // Nothing is drawn here; egui checks in debug builds that no texture change is dropped unread.
        egui.run_ui(input, |ui| viewer.ui(ui)).textures_delta.clear();
    };
    frame(&mut viewer, vec![]);
    frame(&mut viewer, vec![]);
    let (edge, shift) = (viewer.panel_px(), viewer.camera.shift_ndc_x);
    assert!((edge - footfall::app::panel::PANEL_WIDTH_PX).abs() < 16.0, "opens at its default width: {edge}");
    let button = |x: f32, pressed: bool| egui::Event::PointerButton {
        pos: egui::pos2(x, 360.0),
        button: egui::PointerButton::Primary,
        pressed,
        modifiers: egui::Modifiers::NONE,
    };
    frame(&mut viewer, vec![egui::Event::PointerMoved(egui::pos2(edge, 360.0))]);
    frame(&mut viewer, vec![button(edge, true)]);
    frame(&mut viewer, vec![egui::Event::PointerMoved(egui::pos2(edge + 200.0, 360.0))]);
    frame(&mut viewer, vec![button(edge + 200.0, false)]);
    frame(&mut viewer, vec![]);
    assert!(viewer.panel_px() > edge + 150.0, "dragged from {edge} to {}", viewer.panel_px());
    // The lens follows: the picture's centre is now in the middle of the narrower free space.
    let expected = viewer.panel_px() / 1280.0;
    assert!((viewer.camera.shift_ndc_x - expected).abs() < 1e-3, "shift {} for {expected}", viewer.camera.shift_ndc_x);
    assert!(viewer.camera.shift_ndc_x > shift + 0.1, "shift {shift} → {}", viewer.camera.shift_ndc_x);
    // Never past its widest.
    let wide = viewer.panel_px();
    frame(&mut viewer, vec![egui::Event::PointerMoved(egui::pos2(wide, 360.0))]);
    frame(&mut viewer, vec![button(wide, true)]);
    frame(&mut viewer, vec![egui::Event::PointerMoved(egui::pos2(1200.0, 360.0))]);
    frame(&mut viewer, vec![button(1200.0, false)]);
    frame(&mut viewer, vec![]);
    assert!(viewer.panel_px() <= 561.0, "at most 560: {}", viewer.panel_px());
}

#[test]
fn a_script_typo_is_an_error_before_any_window() {
    // No display is needed: the script is read before the library, the character or a window.
    let out = Command::new(env!("CARGO_BIN_EXE_footfall"))
        .args(["view", "--script", "add 0,0; wait 5; paly; quit"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .expect("runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("--script action 3 `paly`: expected one of add X,Z"), "{stderr}");
}
