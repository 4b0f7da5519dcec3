//! The real renderer, headless on lavapipe (or any adapter), against committed golden images.
//!
//! Goldens live in `tests/snapshots/` (scenes at most 320×180, the viewer's full interface 640×360). A mismatch writes `NAME.new.png` and `NAME.diff.png` beside
//! the golden and prints their paths; after looking at the new image, `UPDATE_SNAPSHOTS=1 cargo test --test it render::`
//! makes it the golden. With no GPU adapter these tests fail with the packages to install; only an explicit
//! `FOOTFALL_SKIP_GPU_TESTS=1` skips them, and says so.
#![cfg(feature = "render")]

use std::sync::{Mutex, OnceLock};

use footfall::motion::feet::Side;
use footfall::planning::path::PathFile;
use footfall::planning::{Method, fit};
use footfall::render::{Frame, GpuContext, Headless, RenderError};
use footfall::scene::build::{Layers, Moment, PosedCharacter, build_scene, place_model};
use footfall::scene::camera::OrbitCamera;
use footfall::scene::{Dot, FootprintMark, Polyline, Scene, srgb};
use footfall::walk::character::Character;
use footfall::walk::retarget::character_map;
use footfall::walk::stitch::{StitchOptions, stitch};
use glam::{Vec2, Vec3};

use crate::common::snapshot;
use snapshot::{MAX_P995_DELTA_E, assert_snapshot, assert_snapshot_within, check_snapshot, delta_e};

use crate::common::root;

/// The bundled data: `FOOTFALL_ASSETS` where it is set (to tell a change of data from a change of drawing), else
/// the repository's `assets/`.
fn assets() -> std::path::PathBuf {
    std::env::var_os("FOOTFALL_ASSETS").map_or_else(|| root().join("assets"), std::path::PathBuf::from)
}

/// True (with a notice) when the person running the tests asked to skip GPU tests.
fn skipped() -> bool {
    let skip = std::env::var_os("FOOTFALL_SKIP_GPU_TESTS").is_some_and(|v| v == "1");
    if skip {
        eprintln!("FOOTFALL_SKIP_GPU_TESTS=1: GPU snapshot test skipped on request");
    }
    skip
}

/// One GPU for every test in this file (lavapipe is slow to start and tests run in parallel).
fn gpu() -> &'static Mutex<Headless> {
    static GPU: OnceLock<Mutex<Headless>> = OnceLock::new();
    GPU.get_or_init(|| {
        // Snapshots pin Vulkan: GL on the same driver differs by a pixel here and there.
        let ctx = GpuContext::headless_on(Some(wgpu::Backends::VULKAN))
            .unwrap_or_else(|e| panic!("GPU tests need an adapter: {e}"));
        eprintln!("rendering on {}", ctx.describe());
        Mutex::new(Headless::with_context(ctx))
    })
}

fn render(scene: &Scene, width: u32, height: u32) -> Frame {
    let mut gpu = gpu().lock().unwrap_or_else(|p| p.into_inner());
    gpu.render(scene, width, height).expect("renders")
}

/// Pixels whose colour passes `test`.
fn count(frame: &Frame, test: impl Fn(u8, u8, u8) -> bool) -> usize {
    frame.rgba8.chunks_exact(4).filter(|p| test(p[0], p[1], p[2])).count()
}

fn overlay_scene() -> Scene {
    let mut scene = Scene {
        camera: OrbitCamera::new(Vec3::new(0.4, 0.0, 0.05), -std::f32::consts::FRAC_PI_2, 1.2, 2.0),
        ..Scene::default()
    };
    for k in 0..4 {
        let side = if k % 2 == 0 { Side::Right } else { Side::Left };
        let z = if side == Side::Right { 0.12 } else { -0.12 };
        scene.footprints.push(FootprintMark {
            position: Vec2::new(-0.3 + 0.45 * k as f32, z),
            yaw: 0.1 * k as f32 - 0.1,
            side,
            highlight: k == 2,
            running: false,
            color: None,
        });
    }
    scene.lines.push(Polyline {
        points: (0..=20).map(|i| Vec3::new(-0.6 + 0.1 * i as f32, 0.0, 0.25 * (0.3 * i as f32).sin())).collect(),
        color: srgb(25, 25, 30, 1.0),
        width_px: 2.5,
    });
    scene.lines.push(Polyline {
        points: vec![Vec3::new(-0.6, 0.0, -0.35), Vec3::new(1.6, 0.0, 0.3)],
        color: srgb(35, 85, 215, 0.9),
        width_px: 6.0,
    });
    scene.dots.extend((0..3).map(|i| Dot {
        position: Vec3::new(-0.5 + 0.9 * i as f32, 0.0, 0.4),
        color: srgb(220, 30, 30, 1.0),
        diameter_px: 12.0,
    }));
    scene
}

#[test]
fn overlays_draw_footprints_lines_and_dots() {
    if skipped() {
        return;
    }
    let frame = render(&overlay_scene(), 256, 160);
    assert_snapshot("overlays", &frame);
    // Both sides' prints, the highlight rim, and the red dots are there in their colours.
    // Both sides' prints (blue left, orange right, blended over the ground), the highlight rim and the red dots.
    let orange = count(&frame, |r, g, b| r > 190 && (95..160).contains(&g) && b < 110);
    let red = count(&frame, |r, g, b| r > 180 && g < 80 && b < 80);
    let rim = count(&frame, |r, g, b| r > 200 && g > 165 && b < 130);
    let blue = count(&frame, |r, g, b| b > 150 && r < 120 && g < 150);
    assert!(orange > 80 && red > 150 && rim > 5 && blue > 400, "orange {orange}, red {red}, rim {rim}, blue {blue}");
}

#[test]
fn rendering_is_deterministic_and_empty_scenes_show_ground_and_sky() {
    if skipped() {
        return;
    }
    let scene = overlay_scene();
    assert_eq!(render(&scene, 128, 96).rgba8, render(&scene, 128, 96).rgba8);
    let empty = Scene::default();
    let frame = render(&empty, 64, 48);
    let top = &frame.rgba8[..4];
    let bottom = &frame.rgba8[frame.rgba8.len() - 4..];
    assert!(top[..3].iter().zip(&bottom[..3]).any(|(a, b)| a.abs_diff(*b) > 8), "sky above, ground below");
}

fn cesium_man() -> Character {
    Character::load(&assets().join("characters/CesiumMan.glb")).expect("bundled character")
}

#[test]
fn cesium_man_walking_is_skinned_textured_and_lit() {
    if skipped() {
        return;
    }
    let c = cesium_man();
    let world_from_model = place_model(Vec2::ZERO, Vec2::X, c.rest_facing_yaw(), c.rest_floor_m());
    let moment = Moment {
        character: Some(PosedCharacter { character: &c, pose: c.animated_pose(0, 0.75), world_from_model }),
        ..Moment::default()
    };
    let camera = OrbitCamera::new(Vec3::new(0.0, 0.75, 0.0), -1.2, 0.2, 2.6);
    let scene = build_scene(&moment, &Layers::default(), camera);
    let frame = render(&scene, 160, 180);
    assert_snapshot("cesium_man_walk", &frame);
    // The texture's white and blue, not the flat base colour, cover a good part of the frame.
    let figure = frame.rgba8.chunks_exact(4).filter(|p| p[2] > 170 && p[0] < 150).count();
    assert!(figure > 300, "{figure} blue texture pixels");
}

/// The bundled library's greedy plan of `line` at 1 s, CesiumMan standing at its start in the first pose of its
/// clip, seen by each camera (with the character where the flag says so).
fn line_walk_scenes<const N: usize>(cameras: [(OrbitCamera, bool); N]) -> [Scene; N] {
    let library = crate::common::build(&[assets().join("mocap")]);
    let path = PathFile::builtin("line").expect("line");
    let plan = fit(&library, &path, Method::GREEDY).expect("plan");
    let c = cesium_man();
    let start = path.at(0.0);
    let world_from_model = place_model(start.position, start.tangent, c.rest_facing_yaw(), c.rest_floor_m());
    cameras.map(|(camera, with_character)| {
        let posed = PosedCharacter { character: &c, pose: c.animated_pose(0, 0.5), world_from_model };
        let moment =
            Moment { path: Some(&path), plan: Some(&plan), character: with_character.then_some(posed), time_s: 1.0 };
        build_scene(&moment, &Layers::default(), camera)
    })
}

#[test]
fn the_walk_scene_from_real_data() {
    if skipped() {
        return;
    }
    let top = OrbitCamera::new(Vec3::new(2.2, 0.0, 0.0), -std::f32::consts::FRAC_PI_2, 1.5, 4.2);
    let [scene, top] =
        line_walk_scenes([(OrbitCamera::new(Vec3::new(1.6, 0.3, 0.0), -1.1, 0.8, 4.2), true), (top, false)]);
    assert_eq!(scene.footprints.iter().filter(|f| f.highlight).count(), 2, "the step under way at 1 s");
    let frame = render(&scene, 320, 180);
    assert_snapshot("orbit_walk_line", &frame);
    // Top view of the same path and footprints, no character.
    let frame = render(&top, 320, 180);
    assert_snapshot("top_path_footprints", &frame);
    let prints = count(&frame, |r, g, b| (r > 190 && (95..160).contains(&g) && b < 110) || (b > 150 && r < 120));
    assert!(prints > 150, "{prints} footprint pixels seen from above");
}

/// Pixels of what a path asks, as the scene draws them over the ground: keep-out ground's pink (red blended over
/// the ground; the control points are a purer red), the stance's violet, the stones' rims (green once stepped on,
/// else slate) and the facings' teal.
fn asked_pixels(frame: &Frame) -> [usize; 4] {
    let near = |c: (u8, u8, u8), d: u8| {
        move |r: u8, g: u8, b: u8| r.abs_diff(c.0) < d && g.abs_diff(c.1) < d && b.abs_diff(c.2) < d
    };
    let (green, slate) = (near((25, 160, 60), 30), near((55, 58, 66), 12));
    [
        count(frame, |r, g, b| r > 195 && (130..200).contains(&g) && (120..195).contains(&b) && r > g + 20),
        count(frame, |r, g, b| r > 110 && b > 150 && g < 120),
        count(frame, |r, g, b| green(r, g, b) || slate(r, g, b)),
        count(frame, |r, g, b| r < 60 && g > 100 && b > 100 && g.abs_diff(b) < 40),
    ]
}

#[test]
fn each_course_from_above_with_what_it_asks() {
    use footfall::planning::path::COURSE_NAMES;
    if skipped() {
        return;
    }
    let mocap = assets().join("mocap");
    let library = crate::common::build(&[mocap]);
    let library = footfall::session::prepare(library, Method::BEST, &mut |_| {});
    let mut failures = Vec::new();
    for name in COURSE_NAMES {
        let path = PathFile::builtin(name).expect(name);
        let plan = fit(&library, &path, Method::BEST).expect(name);
        // No step under way: every footprint drawn alike.
        let moment = Moment { path: Some(&path), plan: Some(&plan), character: None, time_s: -1.0 };
        // The plan's root path would hide the footprints at this scale.
        let layers = Layers { root_path: false, ..Layers::default() };
        // Straight down with +X to the right and −Z up, framed on everything drawn.
        let mut camera = OrbitCamera::new(Vec3::ZERO, -std::f32::consts::FRAC_PI_2, 1.5, 5.0);
        camera.frame_all(&build_scene(&moment, &layers, camera).points(), 320.0 / 180.0);
        // A margin for the marks drawn around those points (a footprint reaches 20 cm past its ankle).
        camera.zoom(1.15);
        let frame = render(&build_scene(&moment, &layers, camera), 320, 180);
        if let Err(e) = check_snapshot(&format!("course_{name}"), &frame, (320, 180)) {
            failures.push(e);
        }
        let seen = asked_pixels(&frame);
        let c = path.constraints();
        let facings = c.facing_rad.iter().any(Option::is_some);
        let asks = [!c.keep_out.is_empty(), c.stance.is_some(), !c.stones.is_empty(), facings];
        // Anti-aliased edges of other marks pass for a few of these colours (keep-out's pink: up to 170 pixels on
        // courses without it); what is drawn gives hundreds (the curb, the smallest, about 320).
        if seen.iter().zip([250, 40, 40, 100]).map(|(n, least)| *n > least).ne(asks) {
            failures.push(format!("{name}: keep-out, stance, stone, facing pixels {seen:?}, expected {asks:?}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn cesium_man_walks_the_plan_mid_walk() {
    if skipped() {
        return;
    }
    let mocap = assets().join("mocap");
    let library = crate::common::build(&[mocap]);
    let path = PathFile::builtin("spiral").expect("spiral");
    let plan = fit(&library, &path, Method::GREEDY).expect("plan");
    let c = cesium_man();
    let map = character_map(&c, None).expect("map");
    let walk = stitch(&library, &plan, &c, &map, &StitchOptions::default()).expect("stitches");
    let t = 6.0;
    let pose = walk.poses[walk.frame_at(t)].clone();
    let posed = PosedCharacter { character: &c, pose, world_from_model: walk.world_from_model };
    let moment = Moment { path: Some(&path), plan: Some(&plan), character: Some(posed), time_s: t };
    let hips = c.world_from_nodes(&walk.poses[walk.frame_at(t)], walk.world_from_model)[walk.legs[0][0]].w_axis;
    let camera = OrbitCamera::new(Vec3::new(hips.x, 0.7, hips.z), -0.7, 0.3, 3.4);
    let frame = render(&build_scene(&moment, &Layers::default(), camera), 320, 180);
    assert_snapshot("cesium_man_walks_spiral", &frame);
}

#[test]
fn cesium_man_in_bind_pose() {
    if skipped() {
        return;
    }
    let c = cesium_man();
    let world_from_model = place_model(Vec2::ZERO, Vec2::X, c.rest_facing_yaw(), c.rest_floor_m());
    let posed = PosedCharacter { character: &c, pose: c.rest_pose(), world_from_model };
    let moment = Moment { character: Some(posed), ..Moment::default() };
    let camera = OrbitCamera::new(Vec3::new(0.0, 0.75, 0.0), -0.6, 0.15, 2.9);
    let frame = render(&build_scene(&moment, &Layers::default(), camera), 160, 180);
    assert_snapshot("cesium_man_bind_pose", &frame);
}

#[test]
fn impossible_sizes_are_errors_not_panics() {
    if skipped() {
        return;
    }
    let mut gpu = gpu().lock().unwrap_or_else(|p| p.into_inner());
    let err = gpu.render(&Scene::default(), 0, 10).expect_err("zero width");
    assert!(matches!(err, RenderError::Size { width: 0, height: 10, .. }), "{err}");
}

#[test]
fn the_comparison_catches_a_missing_footprint_but_not_a_rerender() {
    if skipped() {
        return;
    }
    let full = render(&overlay_scene(), 256, 160);
    let mut scene = overlay_scene();
    // The first print: orange, clear of the lines (the second is a blue print on the blue line).
    scene.footprints.remove(0);
    let less = render(&scene, 256, 160);
    let (w, h) = (full.width as usize, full.height as usize);
    let de = delta_e(&full.rgba8, &less.rgba8, w, h);
    let mut sorted = de.clone();
    sorted.sort_by(f32::total_cmp);
    assert!(sorted[(sorted.len() as f32 * 0.995) as usize] > MAX_P995_DELTA_E, "one footprint fewer must fail");
    let again = render(&overlay_scene(), 256, 160);
    assert!(delta_e(&full.rgba8, &again.rgba8, w, h).iter().all(|&d| d < 1e-3));
}

#[test]
fn the_viewers_full_interface_over_the_scene() {
    use footfall::app::shot::UiShooter;
    use footfall::app::viewer::{Viewer, ViewerInputs};
    if skipped() {
        return;
    }
    let line = PathFile::builtin("line").expect("line");
    let points = line.points().iter().map(|p| p.position).collect();
    let inputs = ViewerInputs::bundled(&assets(), &["bandai"], points).expect("bundled inputs");
    let mut viewer = Viewer::new(inputs);
    viewer.set_viewport(Vec2::new(640.0, 360.0));
    assert!(viewer.settle(120.0), "the first refit finishes");
    let steps = viewer.fitted().map(|f| f.plan().steps.len()).expect("fitted");
    // The planning time is the one figure that changes from run to run.
    if let Some(f) = viewer.fitted_mut() {
        f.plan_metrics_mut().runtime_ms = 10.0;
    }
    viewer.state_mut().playback_mut().seek(2.0);
    viewer.set_hovered(Some(3));
    viewer.set_step_numbers(true);
    let mut gpu = gpu().lock().unwrap_or_else(|p| p.into_inner());
    let mut shooter = UiShooter::new(&gpu.ctx);
    let frame = shooter.render(&mut gpu, &mut viewer, 640, 360).expect("renders");
    drop(gpu);
    // The panel is light grey with dark text (about 4 600 pixels); the scene beside it has the white root path and
    // the left foot's blue prints.
    let at = |x: usize, y: usize| &frame.rgba8[(y * 640 + x) * 4..(y * 640 + x) * 4 + 3];
    let dark_in_panel =
        (0..360).flat_map(|y| (0..260).map(move |x| (x, y))).filter(|&(x, y)| at(x, y)[0] < 150).count();
    let blue_in_scene = (0..360)
        .flat_map(|y| (280..640).map(move |x| (x, y)))
        .filter(|&(x, y)| at(x, y)[2] > 150 && at(x, y)[0] < 120)
        .count();
    let white_in_scene = (0..360)
        .flat_map(|y| (280..640).map(move |x| (x, y)))
        .filter(|&(x, y)| at(x, y).iter().all(|&c| c > 240))
        .count();
    assert!(
        dark_in_panel > 2000 && blue_in_scene > 60 && white_in_scene > 150,
        "text {dark_in_panel}, blue {blue_in_scene}, white {white_in_scene}, {steps} steps"
    );
    assert_snapshot_within("viewer_interface", &frame, (640, 360));
}

#[test]
fn a_frame_drawn_round_what_moves_over_its_still_background_is_the_whole_frame() {
    if skipped() {
        return;
    }
    // The GIF of a still camera is drawn this way: the ground, path and footprints once, then each frame only the
    // rectangle round the character, its shadows and the step under way (`Scene::moving_rect`).
    let [scene] = line_walk_scenes([(OrbitCamera::new(Vec3::new(2.6, 0.4, 0.0), -1.1, 0.7, 5.5), true)]);
    let (width, height) = (480, 270);
    let whole = render(&scene, width, height);
    let still = scene.still();
    assert!(scene.moves_only_over(&still));
    let background = render(&still, width, height);
    let rect = scene.moving_rect(width, height).expect("the character moves");
    assert!(rect.width * rect.height * 4 < width * height, "{rect:?} is a small part of the picture");
    let part = {
        let mut gpu = gpu().lock().unwrap_or_else(|p| p.into_inner());
        let Headless { ctx, renderer, .. } = &mut *gpu;
        footfall::render::render_offscreen_part(ctx, renderer, &scene, (width, height), rect).expect("renders").0
    };
    assert_eq!((part.width, part.height), (rect.width, rect.height));
    let mut composed = background.clone();
    composed.paste(&part, rect, 1);
    let differ = |a: &Frame, b: &Frame, by: u8| {
        a.rgba8
            .chunks_exact(4)
            .zip(b.rgba8.chunks_exact(4))
            .filter(|(p, q)| (0..3).any(|i| p[i].abs_diff(q[i]) > by))
            .count()
    };
    // What moved is there: the character and its shadow change thousands of pixels of the background.
    assert!(differ(&background, &whole, 20) > 1000, "{} pixels moved", differ(&background, &whole, 20));
    // And drawn in part it is the whole frame's, to a 255th where a triangle's edge rounds differently in the
    // part's coordinates (measured on lavapipe: no pixel off by more than 1).
    let off = differ(&composed, &whole, 2);
    if let Some(dir) = std::env::var_os("FOOTFALL_FRAME_DUMP") {
        for (name, f) in [("part_whole", &whole), ("part_composed", &composed), ("part_background", &background)] {
            let file = std::path::Path::new(&dir).join(format!("{name}.png"));
            image::save_buffer(file, &f.rgba8, f.width, f.height, image::ColorType::Rgba8).expect("writes");
        }
    }
    let worst = composed.rgba8.iter().zip(&whole.rgba8).map(|(a, b)| a.abs_diff(*b)).max().unwrap_or(0);
    eprintln!("drawn in part: {rect:?}, {off} pixels off by more than 2, worst channel {worst}");
    assert!(off <= 4, "{off} pixels of the composed frame differ from the whole one by more than 2 of 255");
    assert_eq!((rect.x % 2, rect.y % 2), (0, 0), "a part starts on even pixels, as the rasterizer's 2x2 blocks do");
}

#[test]
fn the_legend_says_which_pixels_it_covers() {
    if skipped() {
        return;
    }
    // A GIF drawn round what moves redraws the whole frame where its part would reach under the legend, so the
    // pixels the legend says it covers must hold every pixel it paints.
    use footfall::app::legend::{Legend, LegendOverlay};
    let [scene] = line_walk_scenes([(OrbitCamera::new(Vec3::new(2.6, 0.4, 0.0), -1.1, 0.7, 5.5), true)]);
    let (width, height) = (480, 270);
    let line = PathFile::builtin("line").expect("line");
    let mut gpu = gpu().lock().unwrap_or_else(|p| p.into_inner());
    let Headless { ctx, renderer, .. } = &mut *gpu;
    let mut legend = LegendOverlay::new(
        ctx,
        &Legend::of(&line, None, &Layers::default()),
        std::slice::from_ref(&scene),
        width,
        height,
    );
    let covers = legend.covers().expect("the legend knows where it is");
    let plain = footfall::render::render_offscreen(ctx, renderer, &scene, width, height).expect("renders").0;
    let with = footfall::render::render_offscreen_with(ctx, renderer, &scene, width, height, |view| {
        legend.paint(ctx, view, (width, height))
    })
    .expect("renders")
    .0;
    let (mut painted, mut outside) = (0, 0);
    let (mut lo, mut hi) = ((u32::MAX, u32::MAX), (0, 0));
    for (k, (a, b)) in plain.rgba8.chunks_exact(4).zip(with.rgba8.chunks_exact(4)).enumerate() {
        if a != b {
            painted += 1;
            let (x, y) = ((k as u32) % width, (k as u32) / width);
            (lo, hi) = ((lo.0.min(x), lo.1.min(y)), (hi.0.max(x), hi.1.max(y)));
            let inside =
                (covers.x..covers.x + covers.width).contains(&x) && (covers.y..covers.y + covers.height).contains(&y);
            outside += usize::from(!inside);
        }
    }
    assert!(painted > 2000, "{painted} pixels painted by the legend");
    assert_eq!(outside, 0, "{outside} of the legend's {painted} pixels lie outside {covers:?}: {lo:?} to {hi:?}");
    // And it says no more than it needs: its box with a pixel or two round it.
    let area = (covers.width * covers.height) as usize;
    assert!(area < painted * 13 / 10, "{covers:?} ({area} pixels) for {painted} painted");
}
