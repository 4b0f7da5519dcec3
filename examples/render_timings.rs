//! Frame timings of the headless renderer: the whole library fitted to `long`, its footprints repeated up to 200,
//! CesiumMan on the path, at 1280×720 and at the 320×180 snapshot size.
//!
//! `cargo run --release --example render_timings`

use std::path::Path;
use std::time::Instant;

use footfall::motion::library::{BuildOptions, Library};
use footfall::planning::path::PathFile;
use footfall::planning::{Method, fit};
use footfall::render::{GpuContext, Headless};
use footfall::scene::FootprintMark;
use footfall::scene::build::{Layers, Moment, PosedCharacter, build_scene, place_model};
use footfall::scene::camera::OrbitCamera;
use footfall::walk::character::Character;
use glam::Vec2;

fn main() -> anyhow::Result<()> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let (library, _) = Library::build(&[root.join("assets/mocap")], &BuildOptions::default(), &|_| {})?;
    let path = PathFile::builtin("long").expect("built-in");
    let plan = fit(&library, &path, Method::GREEDY)?;
    let character = Character::load(&root.join("assets/characters/CesiumMan.glb"))?;
    let start = path.at(10.0);
    let world_from_model = place_model(start.position, start.tangent, character.rest_facing_yaw(), 0.0);
    let setup = Instant::now();
    let mut gpu = Headless::with_context(GpuContext::headless()?);
    let setup_ms = setup.elapsed().as_secs_f64() * 1e3;
    println!("GPU: {}; device and pipelines {setup_ms:.0} ms", gpu.ctx.describe());
    for (width, height) in [(1280u32, 720u32), (320, 180)] {
        let mut times = Vec::new();
        let mut readback = Vec::new();
        let mut first = None;
        for k in 0..40 {
            let t = 10.0 + k as f32 / 30.0;
            let posed = PosedCharacter { character: &character, pose: character.animated_pose(0, t), world_from_model };
            let moment = Moment { path: Some(&path), plan: Some(&plan), character: Some(posed), time_s: t };
            let camera = OrbitCamera::new(glam::Vec3::new(start.position.x, 0.0, start.position.y), -0.8, 0.7, 9.0);
            let mut scene = build_scene(&moment, &Layers::default(), camera);
            let base = scene.footprints.clone();
            let mut shift = 0.0;
            while scene.footprints.len() < 200 {
                shift += 0.35;
                let more = base.iter().map(|f| FootprintMark { position: f.position + Vec2::new(0.0, shift), ..*f });
                scene.footprints.extend(more);
            }
            scene.footprints.truncate(200);
            let began = Instant::now();
            gpu.render(&scene, width, height)?;
            let ms = began.elapsed().as_secs_f64() * 1e3;
            if first.is_none() {
                first = Some(ms);
            } else {
                times.push(ms);
                readback.push(gpu.last.readback_ms);
            }
        }
        let median = |v: &mut Vec<f64>| {
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        };
        println!(
            "{width}x{height}, 200 footprints + character: first frame {:.1} ms, median {:.1} ms of which readback {:.1} ms",
            first.unwrap_or(0.0),
            median(&mut times),
            median(&mut readback)
        );
    }
    Ok(())
}
