//! `render --follow` over a sequence: the camera rides a smoothed ground track of the character's hips, so the
//! character stays in the middle of every frame and the camera's path is smooth (none of the gait's sway or bob).
//! The cameras are worked out on the CPU the way the render command does; the command itself is then run on the GPU
//! and the drawn skeleton is found in the middle of every frame it writes.

use footfall::planning::path::PathFile;
use footfall::planning::{Method, fit};
use footfall::scene::camera::{FollowTrack, OrbitCamera};
use footfall::walk::character::Character;
use footfall::walk::node_track;
use footfall::walk::retarget::{Role, character_map};
use footfall::walk::stitch::{StitchOptions, stitch};
use glam::Vec3;

/// Frames of the spiral (a turning walk, where a camera framed once loses the character) seen by a follow camera.
struct Followed {
    /// Per frame: the camera, and the hips' world position.
    frames: Vec<(OrbitCamera, Vec3)>,
    aspect: f32,
    dt_s: f32,
}

fn follow_the_spiral(fps: f32, seconds: f32) -> Followed {
    let library = crate::common::prepared("bandai");
    let path = PathFile::resolve("spiral").expect("built in");
    let plan = fit(library, &path, Method::BEST).expect("plans");
    let character = Character::load(&crate::common::root().join("assets/characters/CesiumMan.glb")).expect("loads");
    let map = character_map(&character, None).expect("maps");
    let walk = stitch(library, &plan, &character, &map, &StitchOptions::default()).expect("stitches");
    let aspect = 16.0 / 9.0;
    // As `render --follow`, framed at the first frame and carried along; framed tighter, on the skin's joints alone
    // (the command frames the skinned mesh, head included).
    let world = character.world_from_nodes(&walk.poses[walk.frame_at(0.0)], walk.world_from_model);
    let joints: Vec<Vec3> = character.joints.iter().map(|&j| world[j].w_axis.truncate()).collect();
    let mut camera = OrbitCamera::default();
    camera.frame_all(&joints, aspect);
    let hips = node_track(&walk, &character, map.get(Role::Hips).expect("hips"));
    let track = FollowTrack::new(&hips, walk.fps, walk.start_s);
    let frames = (0..=(seconds * fps) as usize)
        .map(|k| {
            let t = k as f32 / fps;
            (track.carry(&camera, 0.0, t), hips[walk.frame_at(t)])
        })
        .collect();
    Followed { frames, aspect, dt_s: 1.0 / fps }
}

fn accelerations(points: &[Vec3], dt_s: f32) -> Vec<f32> {
    points.windows(3).map(|w| (w[0] - 2.0 * w[1] + w[2]).length() / (dt_s * dt_s)).collect()
}

#[test]
fn the_follow_camera_keeps_the_hips_centred_and_moves_smoothly() {
    let seen = follow_the_spiral(15.0, 20.0);
    let ndc: Vec<Vec3> =
        seen.frames.iter().map(|(c, hips)| c.clip_from_world(seen.aspect).project_point3(*hips)).collect();
    let worst_x = ndc.iter().map(|p| p.x.abs()).fold(0.0, f32::max);
    let worst_y = ndc.iter().map(|p| p.y.abs()).fold(0.0, f32::max);
    // Bandai's stitched hips surge between 0.2 and 2 m/s on this 0.5 m/s path and the camera rides through that,
    // so they wander up to about 0.2 m around the picture's middle: the middle third of a 1.4 m close-up.
    assert!(worst_x < 0.3 && worst_y < 0.4, "hips up to {worst_x} (x) and {worst_y} (y) from the centre");
    let ground =
        seen.frames.iter().map(|(c, h)| ((*h - c.target) * Vec3::new(1.0, 0.0, 1.0)).length()).fold(0.0, f32::max);
    assert!(ground < 0.3, "hips up to {ground} m from the camera's target on the ground");
    // A camera framed once: the character walks out of the picture.
    let fixed = seen.frames[0].0;
    let lost = seen.frames.iter().filter(|(_, h)| fixed.clip_from_world(seen.aspect).project_point3(*h).x.abs() > 1.0);
    assert!(lost.count() > 100, "the spiral leaves a fixed close-up");
    // Smooth: the target accelerates as the walk's course does (the spiral tightens to under a metre's radius and
    // the steps' pace changes), never with the gait: a small fraction of the hips' own acceleration.
    let targets: Vec<Vec3> = seen.frames.iter().map(|(c, _)| c.target).collect();
    let hips: Vec<Vec3> = seen.frames.iter().map(|(_, h)| *h).collect();
    let camera = accelerations(&targets, seen.dt_s).into_iter().fold(0.0, f32::max);
    let raw = accelerations(&hips, seen.dt_s).into_iter().fold(0.0, f32::max);
    eprintln!(
        "follow camera: hips within {worst_x:.3}, {worst_y:.3} of the centre (ndc), {ground:.3} m from the target; \
         acceleration at most {camera:.3} m/s^2 (hips {raw:.3})"
    );
    assert!(camera < 2.5, "camera acceleration up to {camera} m/s^2");
    assert!(camera < 0.15 * raw, "camera {camera} against the hips' {raw} m/s^2");
}

#[cfg(feature = "render")]
#[test]
fn a_followed_sequence_and_gif_keep_the_character_in_the_middle() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_footfall"))
        .args(["render", "--library", "assets/mocap/bandai", "--path", "spiral", "--follow", "--no-mesh"])
        .args(["--skeleton", "--size", "192x108", "--fps", "1", "--frames", "12", "--out-dir"])
        .arg(dir.path())
        .arg("--gif")
        .arg(dir.path().join("follow.gif"))
        .current_dir(crate::common::root())
        .env("WGPU_BACKEND", "vulkan")
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let gif = std::fs::File::open(dir.path().join("follow.gif")).expect("a GIF");
    let decoder = image::codecs::gif::GifDecoder::new(std::io::BufReader::new(gif)).expect("decodes");
    assert_eq!(image::AnimationDecoder::into_frames(decoder).count(), 12, "the GIF's frames are the sequence's");
    // Its frames are the sequence's, which keep their colours exactly (a GIF's palette shifts them).
    for k in 0..12 {
        let img = image::open(dir.path().join(format!("frame_{k:04}.png"))).expect("a frame").to_rgb8();
        // The skeleton is the only green in the picture.
        let green: Vec<(f32, f32)> = img
            .enumerate_pixels()
            .filter(|(_, _, p)| {
                let [r, g, b] = p.0.map(i32::from);
                g > r + 50 && g > b + 30
            })
            .map(|(x, y, _)| (x as f32, y as f32))
            .collect();
        let n = green.len() as f32;
        let (cx, cy) = green.iter().fold((0.0, 0.0), |(x, y), p| (x + p.0 / n, y + p.1 / n));
        let (w, h) = img.dimensions();
        let (dx, dy) = (cx / w as f32 - 0.5, cy / h as f32 - 0.5);
        eprintln!("frame {k}: {} green pixels, centre off by {dx:.3}, {dy:.3}", green.len());
        assert!(green.len() > 30, "frame {k}: the skeleton is not in the picture ({} green pixels)", green.len());
        assert!(dx.abs() < 0.1 && dy.abs() < 0.15, "frame {k}: the skeleton's centre is off by {dx:.2}, {dy:.2}");
    }
}
