//! The hero and follow shots measured in the pictures they give, not goldens alone: the character's extent in pixels
//! (what a render with its mesh changes over one without), every footprint's (what the footprints change), and that
//! the footprints are drawn over the path's lines. The cameras come from `scene::shot`, as `render` frames them.
#![cfg(feature = "render")]

use std::path::Path;
use std::sync::{Mutex, OnceLock};

use footfall::planning::footprint::FootOutline;
use footfall::planning::path::{Path as WalkPath, PathFile};
use footfall::planning::plan::Plan;
use footfall::planning::{Method, fit};
use footfall::render::{Frame, GpuContext, Headless};
use footfall::scene::Scene;
use footfall::scene::build::{Layers, Moment, PosedCharacter, build_scene};
use footfall::scene::camera::OrbitCamera;
use footfall::scene::framing::{FOLLOW_MARGIN, MIN_BODY_SHARE};
use footfall::scene::shot::{Camerawork, WalkShot};
use footfall::walk::Walk;
use footfall::walk::character::Character;
use footfall::walk::retarget::{BoneMap, Role, character_map};
use footfall::walk::stitch::{StitchOptions, stitch};
use glam::{Vec2, Vec3};

fn gpu() -> &'static Mutex<Headless> {
    static GPU: OnceLock<Mutex<Headless>> = OnceLock::new();
    GPU.get_or_init(|| {
        let ctx = GpuContext::headless_on(Some(wgpu::Backends::VULKAN))
            .unwrap_or_else(|e| panic!("GPU tests need an adapter: {e}"));
        Mutex::new(Headless::with_context(ctx))
    })
}

/// A walk as `render` draws it: the bandai captures (a quarter of the bundled library, for time) on CesiumMan.
struct Walked {
    path: WalkPath,
    plan: Plan,
    character: Character,
    map: BoneMap,
    walk: Walk,
}

fn walked(name: &str) -> Walked {
    let library = crate::common::prepared("bandai");
    let path = PathFile::resolve(name).expect("built in");
    let plan = fit(library, &path, Method::BEST).expect("plans");
    let character = Character::load(&crate::common::root().join("assets/characters/CesiumMan.glb")).expect("loads");
    let map = character_map(&character, None).expect("maps");
    let walk = stitch(library, &plan, &character, &map, &StitchOptions::default()).expect("stitches");
    Walked { path, plan, character, map, walk }
}

impl Walked {
    fn scene(&self, t: f32, layers: &Layers, camera: OrbitCamera) -> Scene {
        let posed = PosedCharacter {
            character: &self.character,
            pose: self.walk.poses[self.walk.frame_at(t)].clone(),
            world_from_model: self.walk.world_from_model,
        };
        let moment = Moment { path: Some(&self.path), plan: Some(&self.plan), character: Some(posed), time_s: t };
        build_scene(&moment, layers, camera)
    }

    /// The cameras of frames at `times`, as `render` works them out.
    fn camerawork(&self, times: &[f32], follow: bool, aspect: f32) -> Camerawork {
        let shot = WalkShot { character: &self.character, walk: &self.walk, plan: &self.plan };
        let first = self.scene(times[0], &Layers::default(), OrbitCamera::default());
        shot.camerawork(&first, times, follow, self.map.get(Role::Hips), aspect)
    }

    fn render(&self, t: f32, layers: &Layers, work: &Camerawork, size: (u32, u32)) -> Frame {
        let scene = work.scene(t, |camera| self.scene(t, layers, camera));
        let mut gpu = gpu().lock().unwrap_or_else(|p| p.into_inner());
        gpu.render(&scene, size.0, size.1).expect("renders")
    }
}

/// With `FOOTFALL_FRAMING_DUMP=DIR`, writes `frame` there as NAME.png, to look at.
fn dump(name: &str, frame: &Frame) {
    if let Some(dir) = std::env::var_os("FOOTFALL_FRAMING_DUMP") {
        let file = Path::new(&dir).join(format!("{name}.png"));
        image::save_buffer(&file, &frame.rgba8, frame.width, frame.height, image::ExtendedColorType::Rgba8)
            .expect("written");
    }
}

/// Pixels where two pictures differ by more than `threshold` in some channel.
fn changed(a: &Frame, b: &Frame, threshold: u8) -> Vec<bool> {
    a.rgba8
        .chunks_exact(4)
        .zip(b.rgba8.chunks_exact(4))
        .map(|(p, q)| (0..3).any(|i| p[i].abs_diff(q[i]) > threshold))
        .collect()
}

/// Bounds (x0, y0, x1, y1) of the marked pixels of a `width`-wide mask, if any.
fn bounds(mask: &[bool], width: u32) -> Option<(u32, u32, u32, u32)> {
    let mut out: Option<(u32, u32, u32, u32)> = None;
    for (i, _) in mask.iter().enumerate().filter(|(_, m)| **m) {
        let (x, y) = (i as u32 % width, i as u32 / width);
        out = Some(out.map_or((x, y, x, y), |(a, b, c, d)| (a.min(x), b.min(y), c.max(x), d.max(y))));
    }
    out
}

/// Pixels of `frame` the quad `corners` (ground points) covers, as seen by `camera`: inside its projection.
fn covered(camera: &OrbitCamera, corners: [Vec2; 4], size: (u32, u32)) -> Vec<usize> {
    let m = camera.clip_from_world(size.0 as f32 / size.1 as f32);
    let px: Vec<Vec2> = corners
        .iter()
        .map(|c| {
            let ndc = m.project_point3(Vec3::new(c.x, 0.0, c.y));
            Vec2::new((ndc.x + 1.0) * 0.5 * size.0 as f32, (1.0 - ndc.y) * 0.5 * size.1 as f32)
        })
        .collect();
    let (lo, hi) = px.iter().fold((Vec2::MAX, Vec2::MIN), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
    let inside = |p: Vec2| {
        let sides: Vec<f32> = (0..4).map(|i| (px[(i + 1) % 4] - px[i]).perp_dot(p - px[i])).collect();
        sides.iter().all(|s| *s >= 0.0) || sides.iter().all(|s| *s <= 0.0)
    };
    let (x0, y0) = (lo.x.floor().max(0.0) as u32, lo.y.floor().max(0.0) as u32);
    let (x1, y1) = (hi.x.ceil().min(size.0 as f32 - 1.0) as u32, hi.y.ceil().min(size.1 as f32 - 1.0) as u32);
    let mut out = Vec::new();
    for y in y0..=y1.max(y0) {
        for x in x0..=x1.max(x0) {
            if x < size.0 && y < size.1 && inside(Vec2::new(x as f32 + 0.5, y as f32 + 0.5)) {
                out.push((y * size.0 + x) as usize);
            }
        }
    }
    out
}

/// What the hero shot of the line shows at 960x540 at time 0, measured in its pixels.
struct Measured {
    body_px: (u32, u32, u32, u32),
    prints: usize,
    seen: usize,
    least_print_px: usize,
}

fn measure_hero(w: &Walked, t: f32, size: (u32, u32)) -> (Measured, Camerawork) {
    let times: Vec<f32> = vec![t];
    let work = w.camerawork(&times, false, size.0 as f32 / size.1 as f32);
    let all = Layers::default();
    let full = w.render(t, &all, &work, size);
    dump("hero", &full);
    let no_mesh = w.render(t, &Layers { mesh: false, ..all }, &work, size);
    let no_prints = w.render(t, &Layers { footprints: false, ..all }, &work, size);
    let body = bounds(&changed(&full, &no_mesh, 12), size.0).expect("the character is in the picture");
    let print_mask = changed(&full, &no_prints, 20);
    let (camera, _) = work.at(t);
    let prints = w.plan.footprints();
    let areas: Vec<usize> = prints
        .iter()
        .map(|f| {
            covered(&camera, FootOutline::of(f.position, f.yaw).corners, size)
                .into_iter()
                .filter(|&i| print_mask[i])
                .count()
        })
        .collect();
    if std::env::var_os("FOOTFALL_FRAMING_DUMP").is_some() {
        for (k, f) in prints.iter().enumerate() {
            let quad = covered(&camera, FootOutline::of(f.position, f.yaw).corners, size);
            eprintln!("print {k} at {:?}: quad {} px, changed {}", f.position, quad.len(), areas[k]);
        }
    }
    // A print is seen where it changes at least 40 pixels (a 960x540 print is 100-300).
    let seen = areas.iter().filter(|&&a| a >= 40).count();
    let least_print_px = areas.iter().copied().min().unwrap_or(0);
    (Measured { body_px: body, prints: prints.len(), seen, least_print_px }, work)
}

#[test]
fn the_hero_shot_shows_the_character_large_and_every_footprint() {
    let w = walked("line");
    let size = (960, 540);
    let (m, work) = measure_hero(&w, 0.0, size);
    let (x0, y0, x1, y1) = m.body_px;
    let height = y1 - y0 + 1;
    eprintln!(
        "hero line at 960x540: character {height} px tall ({:.0}% of the height) at x {x0}..{x1}, y {y0}..{y1}; \
         {} of {} footprints seen, the least {} px; framed as {:.3} of the height; camera {:?}",
        100.0 * height as f32 / size.1 as f32,
        m.seen,
        m.prints,
        m.least_print_px,
        work.framing.body_share,
        work.camera
    );
    assert!(height as f32 >= MIN_BODY_SHARE * size.1 as f32, "the character is {height} px tall");
    assert!(y0 >= 10 && y1 < size.1 - 10 && x0 >= 10 && x1 < size.0 - 10, "the character clear of the edges");
    assert_eq!(m.seen, m.prints, "every footprint in view and large enough to see");
    // The framing's own projection agrees with the pixels within a few percent.
    assert!((work.framing.body_share - height as f32 / size.1 as f32).abs() < 0.04, "{}", work.framing.body_share);
    // A three-quarter view: the eye 25-65 degrees round from the walk's direction (+X on the line).
    let bearing = work.camera.yaw.to_degrees().rem_euclid(180.0);
    let off = bearing.min(180.0 - bearing);
    assert!((25.0..=65.0).contains(&off), "the eye {off} deg round from the walk's line");
}

#[test]
fn the_follow_shot_keeps_the_whole_body_clear_of_the_edges() {
    let w = walked("zigzag");
    let size = (480, 270);
    let fps = 2.0;
    let times: Vec<f32> = (0..(w.plan.duration_s() * fps) as usize).map(|k| k as f32 / fps).collect();
    let work = w.camerawork(&times, true, size.0 as f32 / size.1 as f32);
    let all = Layers::default();
    let mut worst = 1.0f32;
    for &t in &times {
        let full = w.render(t, &all, &work, size);
        dump(&format!("follow_{t:05.2}"), &full);
        let bare = w.render(t, &Layers { mesh: false, ..all }, &work, size);
        let (x0, y0, x1, y1) = bounds(&changed(&full, &bare, 12), size.0).expect("the character in view");
        let (w_px, h_px) = (size.0 as f32, size.1 as f32);
        let margins = [y0 as f32 / h_px, 1.0 - (y1 + 1) as f32 / h_px, x0 as f32 / w_px, 1.0 - (x1 + 1) as f32 / w_px];
        let least = margins.iter().copied().fold(1.0, f32::min);
        worst = worst.min(least);
        assert!(least >= FOLLOW_MARGIN, "at {t} s the body is {least:.3} of the picture from an edge: {margins:?}");
        assert!((y1 - y0) as f32 >= 0.3 * h_px, "at {t} s the body is only {} px tall", y1 - y0);
    }
    eprintln!(
        "follow zigzag: {} frames, the body at least {:.1}% of the picture from every edge",
        times.len(),
        100.0 * worst
    );
    // The path ahead: the next second of it is in the picture.
    for &t in &times {
        let (camera, _) = work.at(t);
        let m = camera.clip_from_world(size.0 as f32 / size.1 as f32);
        let ahead = w.path.at((t + 1.0).min(w.path.start_s() + w.path.duration_s())).position;
        let ndc = m.project_point3(Vec3::new(ahead.x, 0.0, ahead.y));
        assert!(ndc.x.abs() <= 1.0 && ndc.y.abs() <= 1.0, "at {t} s the path a second ahead is out of view: {ndc}");
    }
}

#[test]
fn footprints_are_drawn_over_the_path_and_root_lines() {
    use footfall::motion::feet::Side;
    use footfall::scene::build::{footprint_color, path_color, root_color};
    use footfall::scene::{FootprintMark, Polyline};
    // Seen from above, a left print with the path's and the root's lines, wide, across its middle.
    let camera = OrbitCamera::new(Vec3::ZERO, -std::f32::consts::FRAC_PI_2, 1.5, 1.2);
    let mut scene = Scene { camera, ..Scene::default() };
    scene.footprints.push(FootprintMark {
        position: Vec2::ZERO,
        yaw: 0.0,
        side: Side::Left,
        highlight: false,
        running: false,
        color: None,
    });
    for (color, z) in [(path_color(), -0.01), (root_color(), 0.01)] {
        let points = vec![Vec3::new(-0.5, 0.0, z), Vec3::new(0.5, 0.0, z)];
        scene.lines.push(Polyline { points, color, width_px: 8.0 });
    }
    let frame = {
        let mut gpu = gpu().lock().unwrap_or_else(|p| p.into_inner());
        gpu.render(&scene, 200, 200).expect("renders")
    };
    dump("print_over_lines", &frame);
    // The print's middle (its ankle is at the origin; the lines cross it there) is the left foot's blue.
    let blue = footprint_color(Side::Left).map(|c| (c.powf(1.0 / 2.2) * 255.0) as i32);
    let at = |x: u32, y: u32| {
        let i = 4 * (y * 200 + x) as usize;
        [frame.rgba8[i], frame.rgba8[i + 1], frame.rgba8[i + 2]].map(i32::from)
    };
    for x in [100, 110, 120] {
        let p = at(x, 100);
        assert!(
            p[2] > p[0] + 60 && (p[2] - blue[2]).abs() < 40,
            "pixel ({x}, 100) is {p:?}, not the print's blue {blue:?}"
        );
    }
}
