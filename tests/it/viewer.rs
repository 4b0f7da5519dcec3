//! `footfall view` in a real window under Xvfb on lavapipe: it opens, draws, takes scripted input (three control
//! points added, then play), writes a screenshot through the headless path and exits cleanly.
#![cfg(feature = "render")]

use std::process::Command;

/// Runs `view --empty` on the Bandai library under Xvfb with `script`, then a screenshot and quit; it must exit 0.
/// Returns its stderr and the screenshot.
fn view_empty(script: &str) -> (String, image::RgbImage) {
    view_with(&["--empty"], script)
}

/// Runs `view ARGS` on the Bandai library under Xvfb with `script`, then a screenshot and quit; it must exit 0.
/// Returns its stderr and the screenshot.
fn view_with(args: &[&str], script: &str) -> (String, image::RgbImage) {
    let xvfb = Command::new("xvfb-run").arg("--help").output();
    assert!(xvfb.is_ok(), "xvfb-run is missing: apt-get install xvfb xauth (./scripts/test.sh does)");
    let dir = tempfile::tempdir().expect("temp dir");
    let shot = dir.path().join("view.png");
    let script = format!("{script}; screenshot {}; quit", shot.to_str().expect("utf-8 temp path"));
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1280x720x24"])
        .arg(env!("CARGO_BIN_EXE_footfall"))
        .arg("view")
        .args(args)
        .args(["--library", "assets/mocap/bandai", "--script", &script])
        .current_dir(crate::common::root())
        .env("WGPU_BACKEND", "vulkan")
        .output()
        .expect("runs");
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    (stderr, image::open(&shot).expect("screenshot written").to_rgb8())
}

#[test]
fn the_window_opens_draws_takes_input_and_exits() {
    if std::env::var_os("FOOTFALL_SKIP_GPU_TESTS").is_some_and(|v| v == "1") {
        eprintln!("FOOTFALL_SKIP_GPU_TESTS=1: viewer test skipped on request");
        return;
    }
    let (stderr, img) = view_empty("add 0,0; add 1.2,0; add 2.4,0.6; frame; play; wait 20");
    assert!(stderr.contains("first frame after"), "{stderr}");
    assert_eq!(img.dimensions(), (1280, 720));
    // The three points became a path: near-black path and control-point dots (partly under the plan's white root
    // line and the character) and the left foot's blue footprints are in the picture.
    let dark = img.pixels().filter(|p| p[0] < 60 && p[1] < 60 && p[2] < 70).count();
    let blue = img.pixels().filter(|p| p[2] > 150 && p[0] < 120 && p[1] < 150).count();
    assert!(dark > 15 && blue > 500, "dark {dark}, blue {blue}");
    // The screenshot has the interface too: the light panel fills most of the left 260 columns.
    let panel =
        (0..720).flat_map(|y| (0..260).map(move |x| (x, y))).filter(|&(x, y)| img.get_pixel(x, y)[0] > 235).count();
    assert!(panel > 260 * 720 / 2, "panel pixels {panel}");
}

/// The bundled Bandai walks and CesiumMan on the built-in line, settled (first refit done).
fn settled_viewer() -> footfall::app::viewer::Viewer {
    use footfall::app::viewer::{Viewer, ViewerInputs};
    let line = footfall::planning::path::PathFile::builtin("line").expect("line");
    let points = line.points().iter().map(|p| p.position).collect();
    let assets = crate::common::root().join("assets");
    let mut viewer = Viewer::new(ViewerInputs::bundled(&assets, &["bandai"], points).expect("inputs"));
    assert!(viewer.settle(120.0), "first refit");
    viewer
}

#[test]
fn the_library_panel_re_extracts_and_bad_sources_leave_the_session_as_it_was() {
    let mut viewer = settled_viewer();
    let before = viewer.library().steps.len();
    let plan_before = viewer.fitted().map(|f| f.plan().steps.clone()).expect("fitted");
    // A stricter contact threshold finds fewer planted feet, so fewer steps; the walk is replanned on them.
    viewer.setup_mut().options_mut().load.contact.speed_threshold_mps = 0.15;
    viewer.library_changed();
    assert!(viewer.settle(120.0));
    let after = viewer.library().steps.len();
    assert!(after < before && after > 0, "{before} -> {after} steps");
    assert!(viewer.library().steps.iter().any(|s| s.mirrored), "{}", viewer.library_summary());
    let plan_after = viewer.fitted().map(|f| f.plan().steps.clone()).expect("refitted");
    assert_ne!(plan_before, plan_after, "the walk was replanned on the new library");
    // No data set ticked: an error, and the library and walk stay.
    (0..viewer.setup().datasets().len()).for_each(|i| viewer.setup_mut().set_chosen(i, false));
    viewer.library_changed();
    assert!(viewer.settle(120.0));
    assert_eq!(viewer.library().steps.len(), after);
    assert!(viewer.error().is_some_and(|e| e.starts_with("library unchanged")), "{:?}", viewer.error());
    // A malformed capture: the rebuild fails naming the file, and the library stays.
    let bad_file = crate::common::root().join("tests/bvh_bad/bad_channel_count.bvh");
    viewer.setup_mut().set_chosen(0, true);
    viewer.add_capture(bad_file.clone());
    assert!(viewer.settle(120.0));
    assert_eq!(viewer.library().steps.len(), after);
    assert_eq!(
        viewer.error(),
        Some(
            format!("library unchanged: {}:5: expected a channel count from 0 to 6, found '9'", bad_file.display())
                .as_str()
        )
    );
    viewer.add_capture("no/such/folder".into());
    assert_eq!(viewer.error(), Some("no/such/folder: no such file or folder"));
}

#[test]
fn the_character_can_be_switched_and_a_broken_one_is_refused() {
    let mut viewer = settled_viewer();
    let dir = crate::common::root();
    let broken = dir.join("tests/gltf_bad/no_skin.gltf");
    assert!(broken.exists(), "{}", broken.display());
    viewer.choose_character(broken);
    assert!(viewer.settle(60.0));
    assert!(viewer.error().is_some_and(|e| e.starts_with("character unchanged")), "{:?}", viewer.error());
    assert!(viewer.character_file().ends_with("CesiumMan.glb"));
    let figure = dir.join("assets/characters/RiggedFigure/RiggedFigure.gltf");
    viewer.choose_character(figure.clone());
    assert!(viewer.settle(60.0));
    assert_eq!(viewer.character_file(), figure);
    assert!(viewer.error().is_none(), "{:?}", viewer.error());
    let walk = viewer.fitted().expect("refitted").walk();
    assert_eq!(walk.poses[0].len(), viewer.character().nodes.len(), "the walk was stitched onto the new rig");
    // RiggedSimple loads but has no legs to map: the trial stitch fails, and RiggedFigure and its walk stay.
    viewer.choose_character(dir.join("assets/characters/RiggedSimple/RiggedSimple.gltf"));
    assert!(viewer.settle(60.0));
    let simple = dir.join("assets/characters/RiggedSimple/RiggedSimple.gltf");
    // The library's words alone: the viewer has no --bone-map to name.
    let said = format!(
        "character unchanged: {}: no legs found: missing Hips, LeftUpperLeg, LeftLowerLeg, LeftFoot, RightUpperLeg, \
         RightLowerLeg, RightFoot (joints: unnamed)",
        simple.display()
    );
    assert_eq!(viewer.error(), Some(said.as_str()));
    assert_eq!(viewer.character_file(), figure);
    let f = viewer.fitted().expect("the old walk stays");
    assert!(std::sync::Arc::ptr_eq(f.character(), viewer.character()));
    assert_eq!(f.walk().poses[0].len(), viewer.character().nodes.len());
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
    let (edge, shift) = (viewer.panel_px(), viewer.camera().shift_ndc_x);
    assert!((edge - footfall::app::viewer::PANEL_WIDTH_PX).abs() < 16.0, "opens at its default width: {edge}");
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
    assert!(
        (viewer.camera().shift_ndc_x - expected).abs() < 1e-3,
        "shift {} for {expected}",
        viewer.camera().shift_ndc_x
    );
    assert!(viewer.camera().shift_ndc_x > shift + 0.1, "shift {shift} → {}", viewer.camera().shift_ndc_x);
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
        .current_dir(crate::common::root())
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .expect("runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    // The core says which action is wrong; the command line names the flag it came in.
    assert_eq!(
        crate::common::only_stderr_line(&out),
        "error: --script action 3 `paly`: expected one of add X,Z | play | pause | frame | camera \
         YAW,PITCH,DIST[,X,Z] | time SECONDS | hover FOOTPRINT | numbers | only SECTION | wait FRAMES | drop FILE | \
         path NAME | tool points|stance|start|circle|rectangle|stone | click X,Z | drag X,Z X,Z | keepout X,Z,R | \
         rect X,Z,X,Z | stone X,Z[,left|right] | stance|start X,Z,DEG[,WIDTH] | facing I,DEG|none | select point \
         I|region I|stone I|stance|start | delete | undo | redo | save FILE | screenshot FILE | quit"
    );
}

#[test]
fn dropped_files_open_with_the_loaders_of_their_fields() {
    let mut viewer = settled_viewer();
    let dir = tempfile::tempdir().expect("temp dir");
    // A user's folder of captures (not a bundled one): its steps join the library.
    let captures = dir.path().join("my captures");
    std::fs::create_dir(&captures).expect("folder");
    for entry in std::fs::read_dir(crate::common::root().join("assets/mocap/cmu-07")).expect("cmu-07") {
        let file = entry.expect("entry").path();
        if file.extension().is_some_and(|e| e == "bvh") {
            std::fs::copy(&file, captures.join(file.file_name().expect("name"))).expect("copy");
        }
    }
    let before = viewer.library().steps.len();
    viewer.drop_file(captures.clone());
    assert!(viewer.settle(120.0));
    assert!(viewer.error().is_none(), "{:?}", viewer.error());
    assert!(viewer.library().steps.len() > before, "{before} -> {} steps", viewer.library().steps.len());
    assert_eq!(viewer.setup().extra(), [captures]);
    // A bundled data set's folder ticks its box instead of adding its files twice.
    let cmu03 = crate::common::root().join("assets/mocap/cmu-03");
    viewer.drop_file(cmu03.clone());
    assert!(viewer.settle(120.0));
    assert!(viewer.setup().datasets().iter().any(|d| d.1 == cmu03 && d.2), "cmu-03 ticked");
    assert_eq!(viewer.setup().extra().len(), 1);
    // A GLB character (the extension's case does not matter): tried, then switched to.
    let rig = dir.path().join("my rig.GLB");
    std::fs::copy(crate::common::root().join("assets/characters/CesiumMan.glb"), &rig).expect("copy");
    viewer.drop_file(crate::common::root().join("assets/characters/RiggedFigure/RiggedFigure.gltf"));
    assert!(viewer.settle(60.0));
    assert!(viewer.character_file().ends_with("RiggedFigure.gltf"), "{}", viewer.character_file().display());
    viewer.drop_file(rig.clone());
    assert!(viewer.settle(60.0));
    assert_eq!(viewer.character_file(), rig);
    assert!(viewer.error().is_none(), "{:?}", viewer.error());
    // A path JSON: the path replaces the drawn one and is walked.
    let zigzag = footfall::planning::path::PathFile::builtin("zigzag").expect("zigzag");
    let file = dir.path().join("zigzag.json");
    footfall::planning::path::PathFile::save(&zigzag, &file).expect("saved");
    viewer.drop_file(file.clone());
    assert!(viewer.settle(120.0));
    let points: Vec<glam::Vec2> = zigzag.points().iter().map(|p| p.position).collect();
    assert_eq!(viewer.state().points(), points);
    assert_eq!(viewer.path_file(), file.display().to_string());
    assert!(viewer.fitted().is_some_and(|f| f.path().points().len() == points.len()));
    // Anything else says what the viewer opens, naming the file; a broken file of a known kind names its problem.
    viewer.drop_file(crate::common::root().join("Cargo.toml"));
    let e = viewer.error().unwrap_or_default().to_string();
    assert_eq!(
        e,
        format!(
            "{}: not a file the viewer opens; drop BVH files or folders of them (library), a glTF/GLB character or a \
             path JSON file",
            crate::common::root().join("Cargo.toml").display()
        )
    );
    let broken = dir.path().join("broken.json");
    std::fs::write(&broken, "{ not json").expect("write");
    viewer.drop_file(broken);
    let said = format!(
        "{}: line 1, column 3: key must be a string; expected a path {{\"control_points\": [{{\"x\": .., \"z\": .., \
         \"time_s\": ..}}, ..]}}",
        dir.path().join("broken.json").display()
    );
    assert_eq!(viewer.error(), Some(said.as_str()));
    assert_eq!(viewer.state().points(), points, "the path stays");
    viewer.drop_file(dir.path().join("gone.bvh"));
    assert_eq!(
        viewer.error(),
        Some(format!("{}: no such file or folder", dir.path().join("gone.bvh").display()).as_str())
    );
}

#[test]
fn saves_never_replace_a_file_the_user_did_not_choose() {
    use footfall::app::viewer::{Dialog, SaveKind};
    let mut viewer = settled_viewer();
    let dir = tempfile::tempdir().expect("temp dir");
    let glb = dir.path().join("walk.glb");
    viewer.set_save_field(SaveKind::Glb, glb.display().to_string());
    viewer.save(SaveKind::Glb);
    assert!(viewer.error().is_none(), "{:?}", viewer.error());
    let bytes = std::fs::read(&glb).expect("written");
    assert_eq!(&bytes[..4], b"glTF");
    assert_eq!(viewer.status(), format!("walk GLB written to {}", glb.display()));
    // Written by this session: saved again without asking.
    std::fs::write(&glb, "older").expect("write");
    viewer.save(SaveKind::Glb);
    assert_ne!(std::fs::read(&glb).expect("read"), b"older");
    // Somebody else's file: the first press only asks, the second replaces it.
    let theirs = dir.path().join("theirs.bvh");
    std::fs::write(&theirs, "keep me").expect("write");
    viewer.set_save_field(SaveKind::Bvh, theirs.display().to_string());
    viewer.save(SaveKind::Bvh);
    assert_eq!(std::fs::read(&theirs).expect("read"), b"keep me");
    assert_eq!(viewer.overwrite_asked(), Some(&(SaveKind::Bvh, theirs.clone())));
    viewer.save(SaveKind::Bvh);
    assert!(viewer.error().is_none(), "{:?}", viewer.error());
    assert!(std::fs::read_to_string(&theirs).expect("read").starts_with("HIERARCHY"));
    assert!(viewer.overwrite_asked().is_none());
    // A file chosen in a save dialog (which asks before replacing) is written at once.
    let chosen = dir.path().join("chosen.glb");
    std::fs::write(&chosen, "old").expect("write");
    viewer.dialog_chosen(Dialog::Save(SaveKind::Glb, Some(chosen.clone())));
    assert_eq!(&std::fs::read(&chosen).expect("read")[..4], b"glTF");
    assert_eq!(viewer.save_field(SaveKind::Glb), chosen.display().to_string());
    // A name typed in the dialog without an extension gets one; a file of that name was not the one confirmed.
    let bare = dir.path().join("bare");
    std::fs::write(dir.path().join("bare.glb"), "old").expect("write");
    viewer.dialog_chosen(Dialog::Save(SaveKind::Glb, Some(bare)));
    assert_eq!(std::fs::read(dir.path().join("bare.glb")).expect("read"), b"old");
    assert!(viewer.overwrite_asked().is_some());
    // The screenshot goes to the window, which draws it at the end of the frame; no dialog answer, no file.
    viewer.set_save_field(SaveKind::Screenshot, dir.path().join("view.png").display().to_string());
    viewer.save(SaveKind::Screenshot);
    assert_eq!(viewer.screenshot_wanted(), Some(dir.path().join("view.png").as_path()));
    viewer.dialog_chosen(Dialog::Save(SaveKind::Screenshot, None));
    assert!(viewer.status().starts_with("no file chosen"), "{}", viewer.status());
}

#[test]
fn the_first_walk_in_an_empty_scene_is_framed_once() {
    use footfall::app::viewer::{Viewer, ViewerInputs};
    let inputs = ViewerInputs::bundled(&crate::common::root().join("assets"), &["bandai"], vec![]).expect("inputs");
    let mut viewer = Viewer::new(inputs);
    viewer.set_viewport(glam::Vec2::new(1280.0, 720.0));
    assert!(viewer.settle(60.0));
    // Looking around before drawing does not count as a view to keep.
    viewer.camera_mut().orbit(0.3, 0.1);
    viewer.camera_mut().zoom(0.5);
    let before = *viewer.camera();
    for p in [glam::Vec2::ZERO, glam::Vec2::new(1.5, 0.3), glam::Vec2::new(4.0, 2.8)] {
        viewer.update(0.0);
        let now = viewer.now();
        viewer.state_mut().add_point(p, now);
    }
    assert!(viewer.settle(120.0));
    let f = viewer.fitted().expect("walked");
    assert_ne!(*viewer.camera(), before, "framed");
    // Every footprint in the picture beside the panel.
    let prints: Vec<glam::Vec3> =
        f.plan().footprints().iter().map(|p| glam::Vec3::new(p.position.x, 0.0, p.position.y)).collect();
    for p in &prints {
        let at = viewer.screen_of(*p).expect("in front");
        assert!(at.x > viewer.panel_px() && at.x < 1280.0 && at.y > 0.0 && at.y < 720.0, "{p} at {at}");
    }
    // As `F` frames it (the same centre and view direction), but no closer than the view the window opened with.
    let framed = *viewer.camera();
    viewer.frame_all();
    assert!(
        (framed.target - viewer.camera().target).length() < 1e-4,
        "{} vs {}",
        framed.target,
        viewer.camera().target
    );
    assert_eq!((framed.yaw, framed.pitch), (viewer.camera().yaw, viewer.camera().pitch));
    let opened = footfall::scene::camera::OrbitCamera::default().distance_m;
    assert!(framed.distance_m >= viewer.camera().distance_m && framed.distance_m >= opened, "{}", framed.distance_m);
    *viewer.camera_mut() = framed;
    // Once: later walks, even after the path went down to one point and back, keep the camera the user set.
    viewer.camera_mut().orbit(-0.5, 0.2);
    let moved = *viewer.camera();
    let now = viewer.now();
    viewer.state_mut().add_point(glam::Vec2::new(5.0, 5.0), now);
    assert!(viewer.settle(120.0));
    for _ in 0..3 {
        let now = viewer.now();
        viewer.state_mut().delete_point(0, now);
    }
    assert!(viewer.settle(60.0));
    let now = viewer.now();
    viewer.state_mut().add_point(glam::Vec2::new(-2.0, 0.0), now);
    assert!(viewer.settle(120.0));
    assert!(viewer.fitted().is_some());
    assert_eq!(*viewer.camera(), moved);
}

#[test]
fn a_camera_moved_before_the_first_walk_lands_is_left_alone() {
    use footfall::app::viewer::{Viewer, ViewerInputs};
    let inputs = ViewerInputs::bundled(&crate::common::root().join("assets"), &["bandai"], vec![]).expect("inputs");
    let mut viewer = Viewer::new(inputs);
    assert!(viewer.settle(60.0));
    for p in [glam::Vec2::ZERO, glam::Vec2::new(2.0, 0.0)] {
        viewer.update(0.0);
        let now = viewer.now();
        viewer.state_mut().add_point(p, now);
    }
    // The user zooms out while the first refit is still to come.
    viewer.update(0.0);
    viewer.camera_mut().zoom(2.0);
    let moved = *viewer.camera();
    assert!(viewer.settle(120.0));
    assert!(viewer.fitted().is_some());
    assert_eq!(*viewer.camera(), moved);
}

#[test]
fn a_character_dropped_onto_the_window_walks_the_first_path_framed() {
    if std::env::var_os("FOOTFALL_SKIP_GPU_TESTS").is_some_and(|v| v == "1") {
        eprintln!("FOOTFALL_SKIP_GPU_TESTS=1: viewer test skipped on request");
        return;
    }
    // `drop` takes the path a dropped file event carries, through the same call as the window's event.
    let (_, img) = view_empty(
        "drop assets/characters/RiggedFigure/RiggedFigure.gltf; add 0,0; add 1.5,0.3; drop Cargo.toml; wait 5",
    );
    // Framed beside the panel: the left footprints' blue is all in the scene, none under the panel.
    let blue = |x: u32, y: u32| {
        let p = img.get_pixel(x, y);
        p[2] > 150 && p[0] < 120 && p[1] < 150
    };
    // The panel's selected buttons are blue too, so only the scene beside it is counted.
    let pixels: Vec<(u32, u32)> =
        (0..720).flat_map(|y| (280..1280).map(move |x| (x, y))).filter(|&(x, y)| blue(x, y)).collect();
    let in_scene = pixels.len();
    assert!(in_scene > 60, "blue in the scene {in_scene}");
    // Centred in the space beside the panel (about x 780, y 360), not left where the camera opened.
    let (cx, cy) = pixels.iter().fold((0.0, 0.0), |(x, y), p| (x + p.0 as f64, y + p.1 as f64));
    let (cx, cy) = (cx / in_scene as f64, cy / in_scene as f64);
    assert!((cx - 780.0).abs() < 150.0 && (cy - 360.0).abs() < 150.0, "blue centred at {cx:.0}, {cy:.0}");
    // The dropped Cargo.toml's message is in red at the top of the panel.
    let red = (40..100).flat_map(|y| (0..270).map(move |x| (x, y))).filter(|&(x, y)| {
        let p = img.get_pixel(x, y);
        p[0] > 150 && p[1] < 90 && p[2] < 90
    });
    assert!(red.count() > 100, "the error for the dropped Cargo.toml");
}

#[test]
fn the_walk_is_refitted_on_what_the_path_asks_as_it_is_edited() {
    use footfall::app::state::{Item, Tool};
    use footfall::app::viewer::{Viewer, ViewerInputs};
    use footfall::planning::path::{PathFile, Region};
    use glam::Vec2;
    let door = PathFile::builtin("door").expect("door");
    let points = door.points().iter().map(|p| p.position).collect();
    let inputs = ViewerInputs::bundled(&crate::common::root().join("assets"), &["bandai"], points)
        .expect("inputs")
        .with_path(&door);
    let mut viewer = Viewer::new(inputs);
    assert!(viewer.settle(120.0), "first refit");
    let asked = |v: &Viewer| v.fitted().expect("fitted").path().constraints().clone();
    assert!(asked(&viewer).stance.is_some() && asked(&viewer).keep_out.len() == 1, "the door's stance and sweep");
    // Drawn from the edited state: the sweep filled, the stance's two ghost feet among the footprints.
    let scene = viewer.scene();
    assert_eq!(scene.fills.len(), 1);
    let ghost = Some(footfall::scene::build::stance_color());
    assert_eq!(scene.footprints.iter().filter(|f| f.color == ghost).count(), 2);
    // A disc drawn with the circle tool is in the next walk's path; undone, it is gone again.
    let now = viewer.now();
    viewer.state_mut().set_tool(Tool::Circle);
    let mut grab = viewer.state_mut().press(Vec2::new(3.0, 0.8), 0.1, now).expect("a new disc");
    viewer.state_mut().drag(&mut grab, Vec2::new(3.0, 1.1), now);
    assert_eq!(viewer.scene().fills.len(), 2, "shown at once, before the refit");
    assert!(viewer.settle(120.0));
    assert_eq!(asked(&viewer).keep_out[1], Region::Circle { centre: Vec2::new(3.0, 0.8), radius_m: 0.3 });
    // Turning the stance with its handle refits too, and the walk's last footprints face its new way.
    viewer.state_mut().set_tool(Tool::Stance);
    let stance = viewer.state().constraints().stance.expect("stance");
    let handle = footfall::app::state::stance_handle(&stance);
    let now = viewer.now();
    let mut grab = viewer.state_mut().press(handle, 0.1, now).expect("the stance's handle");
    viewer.state_mut().drag(&mut grab, handle + Vec2::new(-0.55, -0.55), now);
    assert_eq!(viewer.state().item(), Some(Item::Stance));
    assert!(viewer.settle(120.0));
    let turned = asked(&viewer).stance.expect("stance").facing_rad;
    assert!((turned.to_degrees() - 90.0).abs() < 1.0, "faces −Z now: {}°", turned.to_degrees());
    let now = viewer.now();
    assert!(viewer.state_mut().undo(now) && viewer.state_mut().undo(now));
    assert!(viewer.settle(120.0));
    let back = asked(&viewer);
    assert_eq!((back.keep_out.len(), back.stance.map(|s| s.facing_rad)), (1, Some(0.0)));
    // Saved, it comes back with what it asks when the file is dropped onto the window.
    let now = viewer.now();
    viewer.state_mut().add_stone(Vec2::new(2.0, 0.15), Some(footfall::motion::feet::Side::Right), now);
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join("door edited.json");
    viewer.set_path_file(file.display().to_string());
    viewer.save_path_file();
    assert!(viewer.error().is_none(), "{:?}", viewer.error());
    let edited = viewer.state().constraints();
    viewer.replace_path(&PathFile::builtin("line").expect("line"), viewer.now());
    assert!(viewer.state().constraints().is_empty());
    viewer.drop_file(file);
    assert_eq!(viewer.state().constraints(), edited);
    // The built-in course buttons load what a course asks, not just its points.
    viewer.replace_path(&PathFile::builtin("stones").expect("stones"), viewer.now());
    assert!(viewer.settle(120.0));
    assert_eq!(asked(&viewer).stones.len(), 6);
    assert!(asked(&viewer).stance.is_none() && asked(&viewer).keep_out.is_empty());
}

#[test]
fn the_door_course_is_edited_in_the_window_and_saved_with_what_it_asks() {
    if std::env::var_os("FOOTFALL_SKIP_GPU_TESTS").is_some_and(|v| v == "1") {
        eprintln!("FOOTFALL_SKIP_GPU_TESTS=1: viewer test skipped on request");
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let saved = dir.path().join("edited.json");
    // A disc and a stone added, a facing asked, the file saved, then the stance tool open on the stance.
    let script = format!(
        "keepout 3,0.8,0.3; stone 2,0.15,left; facing 2,20; save {}; tool stance; select stance; \
         only where to step; camera -105,55,5.5,5.2,-0.3; wait 3",
        saved.display()
    );
    let (_, img) = view_with(&["--path", "door"], &script);
    let file = footfall::planning::path::PathFile::load(&saved).expect("saved and loads");
    let c = file.constraints();
    assert_eq!((c.keep_out.len(), c.stones.len()), (2, 1), "the door's sweep, the disc, the stone");
    assert_eq!(c.stones[0].side, Some(footfall::motion::feet::Side::Left));
    assert!(c.facing_at_point(2).is_some_and(|f| (f.to_degrees() - 20.0).abs() < 1e-3));
    let stance = c.stance.expect("the stance");
    assert!((stance.left.distance(stance.right) - 0.2).abs() < 1e-4 && stance.facing_rad == 0.0);
    // In the scene beside the panel: the keep-out pink, the stance's violet arrow and the selection's yellow ring.
    let scene = |test: &dyn Fn(&image::Rgb<u8>) -> bool| {
        (0..720).flat_map(|y| (300..1280).map(move |x| (x, y))).filter(|&(x, y)| test(img.get_pixel(x, y))).count()
    };
    let pink = scene(&|p| p[0] > 195 && (130..200).contains(&p[1]) && (120..195).contains(&p[2]) && p[0] > p[1] + 20);
    let violet = scene(&|p| p[0] > 110 && p[2] > 150 && p[1] < 120);
    let yellow = scene(&|p| p[0] > 230 && p[1] > 170 && p[2] < 90);
    assert!(pink > 5000 && violet > 100 && yellow > 150, "pink {pink}, violet {violet}, yellow {yellow}");
    // The panel's where-to-step section is open with the stance tool chosen: its button, second in the tool row,
    // is the selection's light blue. Searched down the whole panel: the status line above it wraps to two lines
    // when it holds a warning, which moves the row.
    let chosen: Vec<(u32, u32)> = (0..275)
        .flat_map(|x| (40..720).map(move |y| (x, y)))
        .filter(|&(x, y)| {
            let p = img.get_pixel(x, y);
            p[2] > 240 && p[0] < 170 && p[1] > 190
        })
        .collect();
    let mean_x = chosen.iter().map(|&(x, _)| x as f32).sum::<f32>() / chosen.len().max(1) as f32;
    assert!(
        chosen.len() > 500 && (85.0..140.0).contains(&mean_x),
        "the stance tool's button: {} px, x {mean_x}",
        chosen.len()
    );
}

#[test]
fn a_drag_shows_the_first_walk_while_the_planner_refines_it_and_a_newer_edit_cancels_the_refinement() {
    use footfall::app::viewer::Viewer;
    use footfall::planning::plan::Plan;
    let mut viewer = settled_viewer();
    let settled = viewer.fitted().expect("walked").plan().clone();
    // Dated a second back, so that the refit is due at the next update rather than after the debounce.
    let drag = |viewer: &mut Viewer, dz: f32| {
        let now = viewer.now() - 1.0;
        let p = viewer.state().point(2).expect("point 2") + glam::Vec2::new(0.0, dz);
        viewer.state_mut().begin_drag(2, now);
        viewer.state_mut().drag_to(2, p, now);
        viewer.state().path().expect("a path")
    };
    let shown_path = |viewer: &Viewer| viewer.fitted().map(|f| f.path().points().to_vec());
    // Polls until a walk of `dragged` is shown while the planner is still at work: the first walk. Every walk shown
    // meanwhile is the plan `before` (what was shown when the drag began).
    let first_walk = |viewer: &mut Viewer, dragged: &footfall::planning::path::Path, before: &Plan| {
        let until = viewer.now() + 120.0;
        loop {
            viewer.update(0.0);
            let shown = shown_path(viewer).expect("a walk");
            if shown == dragged.points() {
                assert!(viewer.refitting(), "the final walk came before a first one");
                assert!(viewer.status().ends_with(", refining…"), "{}", viewer.status());
                return viewer.fitted().expect("shown").plan().clone();
            }
            assert!(viewer.fitted().map(|f| f.plan()) == Some(before), "a walk other than the one shown before");
            assert!(viewer.now() < until, "no first walk of the dragged path in 120 s");
            assert!(viewer.busy(), "the refit ended without a walk of the dragged path");
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
    };
    // Near the start, so that most of the path is left to plan (a first walk is only sent then); by half a metre,
    // where the wide search's final plan differs from the first walk, so that a refinement left to finish would show.
    let dragged = drag(&mut viewer, 0.5);
    let first = first_walk(&mut viewer, &dragged, &settled);
    assert_ne!(first, settled);
    // A newer edit while it refines: the refinement is cancelled, so no walk of the first drag is shown again, and
    // the newer path is planned at once.
    let dragged_again = drag(&mut viewer, 0.3);
    let second = first_walk(&mut viewer, &dragged_again, &first);
    assert_ne!(second, first);
    assert!(viewer.settle(120.0));
    assert!(!viewer.status().contains("refining"), "{}", viewer.status());
    assert_eq!(shown_path(&viewer).expect("a walk"), dragged_again.points(), "the last edit's walk");
    // In the end the planner's own walk is shown, measured: here the wide search's, not the first walk.
    let method = footfall::planning::Method::BEST;
    let own = footfall::planning::replan::replan(viewer.library(), &dragged_again, method, &first, &dragged)
        .expect("replans")
        .plan;
    assert_ne!(own, second, "on this drag the wide search refines the first walk");
    let f = viewer.fitted().expect("a walk");
    assert!(f.plan() == &own, "the walk shown is not the planner's own");
    assert!(f.walk_metrics().is_some(), "the walk shown was not measured");
}

#[test]
fn view_timings_time_each_refit_from_its_start_and_from_the_edit() {
    use footfall::app::viewer::{Viewer, ViewerInputs};
    let line = footfall::planning::path::PathFile::builtin("line").expect("line");
    let points = line.points().iter().map(|p| p.position).collect();
    let assets = crate::common::root().join("assets");
    let inputs = ViewerInputs::bundled(&assets, &["bandai"], points).expect("inputs").with_timings(true);
    let mut viewer = Viewer::new(inputs);
    assert!(viewer.settle(120.0), "first refit");
    // An edit dated half a second back: the refit is due at once, and its first walk comes at least that long
    // after the edit.
    let now = viewer.now() - 0.5;
    let p = viewer.state().point(2).expect("point 2") + glam::Vec2::new(0.0, 0.4);
    viewer.state_mut().begin_drag(2, now);
    viewer.state_mut().drag_to(2, p, now);
    assert!(viewer.settle(120.0));
    let times = viewer.refit_times();
    assert_eq!(times.len(), 2, "{times:?}");
    for t in times {
        assert!(t.first_ms > 0.0 && t.first_ms <= t.final_ms, "{t:?}");
    }
    assert!(times[1].edit_to_first_ms >= times[1].first_ms + 500.0, "{:?}", times[1]);
    // Not measured unless asked.
    assert!(settled_viewer().refit_times().is_empty());
}

#[test]
fn a_path_drawn_to_run_takes_the_bundled_running_captures_into_the_library_and_is_run() {
    use footfall::app::viewer::{Viewer, ViewerInputs};
    use footfall::motion::steps::Gait;
    use footfall::planning::path::PathFile;
    use footfall::planning::warning::Warning;
    let line = PathFile::builtin("line").expect("line");
    let points = line.points().iter().map(|p| p.position).collect();
    let inputs = ViewerInputs::bundled(&crate::common::root().join("assets"), &["bandai"], points).expect("inputs");
    let mut viewer = Viewer::new(inputs);
    assert!(viewer.settle(120.0), "first refit");
    // Offered, unticked, and not taken in for a walk: the walking library plans walks exactly as before.
    let running: Vec<(String, bool)> = viewer.setup().running().iter().map(|d| (d.0.clone(), d.2)).collect();
    assert_eq!(running, [("bandai-run".to_string(), false)]);
    let runs = |v: &Viewer| v.library().steps.iter().filter(|s| s.gait == Gait::Run).count();
    assert_eq!(runs(&viewer), 0);
    let walking = viewer.library().steps.len();
    // The jog button: the running sets are ticked by themselves and the jog is run, with no warning of walking
    // where the path runs.
    let jog = PathFile::builtin("jog").expect("jog");
    viewer.replace_path(&jog, viewer.now());
    assert!(viewer.settle(120.0), "the rebuild and the refit");
    assert!(viewer.setup().running()[0].2, "ticked");
    assert!(viewer.status().ends_with(" s run"), "a run is called one: {}", viewer.status());
    assert!(runs(&viewer) > 100, "{} running steps of {}", runs(&viewer), viewer.library().steps.len());
    let fitted = viewer.fitted().expect("fitted");
    assert_eq!(fitted.path().end_s(), jog.end_s(), "the jog planned");
    let gaits: Vec<Gait> = fitted.plan().steps.iter().map(|p| viewer.library().steps[p.library_step].gait).collect();
    assert!(gaits.iter().all(|&g| g == Gait::Run), "{gaits:?}");
    let warnings = &fitted.plan_metrics().warnings;
    let walks_where_it_runs = |w: &Warning| matches!(w, Warning::WalksWhereItRuns { .. });
    assert!(!warnings.iter().any(walks_where_it_runs), "{warnings:?}");
    // Unticked by hand, they stay out even for a path that runs: the warning says what the walking library does.
    viewer.setup_mut().set_running_chosen(0, false);
    viewer.library_changed();
    assert!(viewer.settle(120.0));
    assert_eq!((runs(&viewer), viewer.library().steps.len()), (0, walking));
    let warnings = &viewer.fitted().expect("refitted").plan_metrics().warnings;
    assert!(warnings.iter().any(walks_where_it_runs), "{warnings:?}");
}
