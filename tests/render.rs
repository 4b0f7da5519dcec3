//! The real renderer, headless on lavapipe (or any adapter), against committed golden images.
//!
//! Goldens live in `tests/golden/`. A mismatch writes `NAME.new.png` and `NAME.diff.png` beside the golden; after
//! looking at the new image, `UPDATE_SNAPSHOTS=1 cargo test --test render` makes it the golden. With no GPU adapter
//! these tests fail, naming the packages to install: they never skip.
#![cfg(feature = "render")]

use std::path::Path;
use std::sync::{Mutex, OnceLock};

use footfall::core::camera::OrbitCamera;
use footfall::core::character::Character;
use footfall::core::feet::Side;
use footfall::core::fit::{Method, fit};
use footfall::core::library::{BuildOptions, Library};
use footfall::core::path::PathFile;
use footfall::core::scene::{Dot, FootprintMark, Polyline, Scene, srgb};
use footfall::core::scene_build::{Layers, Moment, PosedCharacter, build_scene, place_model};
use footfall::render::{Frame, GpuContext, Headless};
use glam::{Vec2, Vec3};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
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

fn save(frame: &Frame, file: &Path) {
    let img = image::RgbaImage::from_raw(frame.width, frame.height, frame.rgba8.clone()).expect("size");
    img.save(file).expect("writes PNG");
}

/// Compares with `tests/golden/NAME.png`: at most 0.5% of pixels may differ by more than 24 levels in a channel,
/// and the mean difference must stay under 1 level (a different Mesa moves a few edge pixels, not the picture).
fn assert_snapshot(name: &str, frame: &Frame) {
    let dir = root().join("tests/golden");
    let golden = dir.join(format!("{name}.png"));
    if std::env::var_os("UPDATE_SNAPSHOTS").is_some() {
        save(frame, &golden);
        return;
    }
    let expected = image::open(&golden)
        .unwrap_or_else(|e| panic!("{}: {e}; look at a new render, then UPDATE_SNAPSHOTS=1", golden.display()))
        .to_rgba8();
    assert_eq!((expected.width(), expected.height()), (frame.width, frame.height), "{name}: size");
    let mut differing = 0usize;
    let mut total = 0u64;
    let mut diff = Vec::with_capacity(frame.rgba8.len());
    for (a, b) in frame.rgba8.chunks_exact(4).zip(expected.as_raw().chunks_exact(4)) {
        let d = (0..3).map(|c| a[c].abs_diff(b[c])).max().unwrap_or(0);
        total += d as u64;
        differing += usize::from(d > 24);
        let v = (d as u32 * 8).min(255) as u8;
        diff.extend_from_slice(&[v, v, v, 255]);
    }
    let pixels = (frame.width * frame.height) as usize;
    let mean = total as f64 / pixels as f64;
    if differing * 200 > pixels || mean > 1.0 {
        save(frame, &dir.join(format!("{name}.new.png")));
        save(&Frame { width: frame.width, height: frame.height, rgba8: diff }, &dir.join(format!("{name}.diff.png")));
        panic!(
            "{name}: {differing} of {pixels} pixels differ, mean difference {mean:.2}; see {name}.new.png and {name}.diff.png"
        );
    }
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
    let scene = overlay_scene();
    assert_eq!(render(&scene, 128, 96).rgba8, render(&scene, 128, 96).rgba8);
    let empty = Scene::default();
    let frame = render(&empty, 64, 48);
    let top = &frame.rgba8[..4];
    let bottom = &frame.rgba8[frame.rgba8.len() - 4..];
    assert!(top[..3].iter().zip(&bottom[..3]).any(|(a, b)| a.abs_diff(*b) > 8), "sky above, ground below");
}

fn cesium_man() -> Character {
    Character::load(&root().join("assets/characters/CesiumMan.glb")).expect("bundled character")
}

#[test]
fn cesium_man_is_skinned_textured_and_lit() {
    let c = cesium_man();
    let world_from_model = place_model(Vec2::ZERO, Vec2::X, c.rest_facing_yaw(), c.rest_floor_m());
    let moment = Moment {
        character: Some(PosedCharacter { character: &c, pose: c.animated_pose(0, 0.75), world_from_model }),
        ..Moment::default()
    };
    let camera = OrbitCamera::new(Vec3::new(0.0, 0.75, 0.0), -1.2, 0.2, 2.6);
    let scene = build_scene(&moment, &Layers::default(), camera);
    let frame = render(&scene, 200, 240);
    assert_snapshot("cesium_man", &frame);
    // The texture's white and blue, not the flat base colour, cover a good part of the frame.
    let figure = frame.rgba8.chunks_exact(4).filter(|p| p[2] > 170 && p[0] < 150).count();
    assert!(figure > 500, "{figure} blue texture pixels");
}

#[test]
fn the_walk_scene_from_real_data() {
    let mocap = root().join("assets/mocap");
    let (library, _) = Library::build(&[mocap], &BuildOptions::default(), &|_| {}).expect("library");
    let path = PathFile::builtin("line").expect("line");
    let plan = fit(&library, &path, Method::Greedy).expect("plan");
    let c = cesium_man();
    let start = path.at(0.0);
    let world_from_model = place_model(start.position, start.tangent, c.rest_facing_yaw(), c.rest_floor_m());
    let moment = Moment {
        path: Some(&path),
        plan: Some(&plan),
        character: Some(PosedCharacter { character: &c, pose: c.animated_pose(0, 0.5), world_from_model }),
        time_s: 1.0,
    };
    let camera = OrbitCamera::new(Vec3::new(1.6, 0.3, 0.0), -1.1, 0.8, 4.2);
    let scene = build_scene(&moment, &Layers::default(), camera);
    assert_eq!(scene.footprints.iter().filter(|f| f.highlight).count(), 2, "the step under way at 1 s");
    let frame = render(&scene, 320, 200);
    assert_snapshot("walk_line", &frame);
}

#[test]
fn impossible_sizes_are_errors_not_panics() {
    let mut gpu = gpu().lock().unwrap_or_else(|p| p.into_inner());
    let err = gpu.render(&Scene::default(), 0, 10).expect_err("zero width");
    assert!(err.to_string().contains("0x10"), "{err}");
}
