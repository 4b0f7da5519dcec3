//! `footfall render`: headless frames, sequences and GIFs of a walk through the one draw path.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, bail};
use clap::Args;
use footfall::Error;
use footfall::files::write_atomically;
use footfall::motion::library::Library;
use footfall::motion::take::{LoadOptions, Take};
use footfall::planning::path::PathFile;
use footfall::planning::{Method, fit, prepare_library};
use footfall::render::{Frame, Headless};
use footfall::scene::Scene;
use footfall::scene::build::{Layers, Moment, PosedCharacter, build_scene};
use footfall::scene::camera::{FollowTrack, OrbitCamera};
use footfall::walk::character::{Character, Transform};
use footfall::walk::export::{
    BvhUnits, bvh_on_most_used_skeleton, skeleton_walk, standing_take, stitch_onto_skeleton, write_bvh, write_glb,
};
use footfall::walk::metrics::measure_walk;
use footfall::walk::retarget::{Role, character_map};
use footfall::walk::stitch::{StitchOptions, node_track, stitch};

/// A frame size, `WxH`.
#[derive(Clone, Copy, Debug)]
pub struct Size(pub u32, pub u32);

impl std::str::FromStr for Size {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let (w, h) = s.split_once(['x', 'X']).ok_or_else(|| format!("'{s}' is not WIDTHxHEIGHT, e.g. 960x540"))?;
        let parse = |v: &str| v.trim().parse::<u32>().ok().filter(|&n| (1..=8192).contains(&n));
        match (parse(w), parse(h)) {
            (Some(w), Some(h)) => Ok(Size(w, h)),
            _ => Err(format!("'{s}': width and height must be whole numbers from 1 to 8192")),
        }
    }
}

/// A camera, `YAW,PITCH,DISTANCE` in degrees, degrees and metres.
#[derive(Clone, Copy, Debug)]
pub struct CameraArg(pub f32, pub f32, pub f32);

impl std::str::FromStr for CameraArg {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let v: Vec<f32> = s.split(',').filter_map(|x| x.trim().parse().ok()).filter(|x: &f32| x.is_finite()).collect();
        match v[..] {
            [yaw, pitch, dist] if dist > 0.0 => Ok(CameraArg(yaw, pitch, dist)),
            _ => Err(format!("'{s}' is not YAW_DEG,PITCH_DEG,DISTANCE_M (e.g. -50,25,8)")),
        }
    }
}

/// Options of `footfall render`.
#[derive(Args)]
pub struct RenderArgs {
    /// A saved library, or BVH files or folders; default: the bundled assets/mocap.
    #[arg(long, num_args = 1..)]
    pub library: Vec<PathBuf>,
    /// A built-in path (line, spiral, long) or a path JSON file.
    #[arg(long, default_value = "line")]
    pub path: String,
    /// Planner.
    #[arg(long, default_value = "best")]
    pub method: Method,
    /// A rigged glTF/GLB character; default: the bundled CesiumMan.
    #[arg(long)]
    pub character: Option<PathBuf>,
    /// Time shown, s.
    #[arg(long, default_value_t = 0.0)]
    pub time: f32,
    /// Frame size.
    #[arg(long, default_value = "960x540")]
    pub size: Size,
    /// Camera as YAW_DEG,PITCH_DEG,DISTANCE_M around the scene's centre; default: everything framed.
    #[arg(long)]
    pub camera: Option<CameraArg>,
    /// Centre the camera on the character instead of the whole walk; in a sequence or GIF it follows the character
    /// (its hips' ground track, smoothed over about a second, so the gait does not shake it).
    #[arg(long)]
    pub follow: bool,
    /// A JSON bone map for the character (`{"names": {"left_foot": "..."}, "indices": {"hips": 0}}`).
    #[arg(long)]
    pub bone_map: Option<PathBuf>,
    /// Stitch without foot locking.
    #[arg(long)]
    pub no_lock: bool,
    /// Hide the character's mesh (with --skeleton, shows the bones alone).
    #[arg(long)]
    pub no_mesh: bool,
    /// Draw the skeleton as lines as well.
    #[arg(long)]
    pub skeleton: bool,
    /// Write one frame (at --time) to this PNG.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write this many frames from --time on into --out-dir.
    #[arg(long)]
    pub frames: Option<u32>,
    /// Frames per second of sequences and GIFs.
    #[arg(long, default_value_t = 15.0)]
    pub fps: f32,
    /// Folder for a sequence (frame_0000.png, ...).
    #[arg(long)]
    pub out_dir: Option<PathBuf>,
    /// Write the whole walk (or --frames frames) as an animated GIF.
    #[arg(long)]
    pub gif: Option<PathBuf>,
    /// Print GPU set-up and per-frame times.
    #[arg(long)]
    pub timings: bool,
}

/// Options of `footfall walk`.
#[derive(Args)]
pub struct WalkArgs {
    /// A saved library, or BVH files or folders; default: the bundled assets/mocap.
    #[arg(long, num_args = 1..)]
    pub library: Vec<PathBuf>,
    /// A built-in path (line, spiral, long) or a path JSON file.
    #[arg(long, default_value = "line")]
    pub path: String,
    /// Planner.
    #[arg(long, default_value = "best")]
    pub method: Method,
    /// A rigged glTF/GLB character; default: the bundled CesiumMan.
    #[arg(long)]
    pub character: Option<PathBuf>,
    /// A JSON bone map for the character (default: `<character>.bonemap.json` beside it, else found by name).
    #[arg(long)]
    pub bone_map: Option<PathBuf>,
    /// Write the walk as a GLB: the character with one animation.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Draw the whole walk as an animated GIF.
    #[arg(long)]
    pub gif: Option<PathBuf>,
    /// Write the walk as BVH, retargeted onto one skeleton (see --bvh-skeleton).
    #[arg(long)]
    pub bvh: Option<PathBuf>,
    /// The skeleton the BVH is written on: a BVH file's skeleton, or `character` for the character's own
    /// joints; default: the skeleton of the data set that gave the plan most of its steps.
    #[arg(long, value_name = "FILE.bvh|character")]
    pub bvh_skeleton: Option<PathBuf>,
    /// Length unit of the written BVH (many tools assume cm).
    #[arg(long, default_value = "m", value_name = "m|cm")]
    pub bvh_units: BvhUnits,
    /// Stitch without foot locking.
    #[arg(long)]
    pub no_lock: bool,
    /// Print the metrics as JSON.
    #[arg(long)]
    pub json: bool,
    /// Print the bone map used (role → joint, and the roles left unmapped); alone, only that.
    #[arg(long)]
    pub print_bone_map: bool,
}

/// Runs `footfall walk`.
pub fn walk(args: WalkArgs, library: impl FnOnce(&[PathBuf]) -> Result<Library, Error>) -> anyhow::Result<()> {
    if args.out.is_none() && args.gif.is_none() && args.bvh.is_none() && !args.json && !args.print_bone_map {
        bail!(Error::input(
            "walk",
            "nothing to do: give --out WALK.glb, --bvh WALK.bvh, --gif WALK.gif, --json or --print-bone-map"
        ));
    }
    let path = PathFile::resolve(&args.path)?;
    let (library, notes) = prepare_library(library(&args.library)?, args.method);
    notes.iter().for_each(|n| eprintln!("note: {n}"));
    footfall::studies::experiment::warn_if_slow(&library, &path, args.method);
    let plan = fit(&library, &path, args.method).map_err(Error::from)?;
    let character = load_character(args.character.as_deref())?;
    let map = character_map(&character, args.bone_map.as_deref())?;
    if args.print_bone_map {
        let labels: Vec<String> = (0..character.nodes.len()).map(|i| character.node_label(i)).collect();
        let text = format!("bone map of {}:\n{}", character.path.display(), map.describe(&labels));
        // Beside --json the map goes to stderr, so stdout stays one JSON document.
        if args.json {
            eprint!("{text}")
        } else {
            print!("{text}")
        }
        if args.out.is_none() && args.gif.is_none() && args.bvh.is_none() && !args.json {
            return Ok(());
        }
    }
    let started = Instant::now();
    let walk =
        stitch(&library, &plan, &character, &map, &StitchOptions { lock_feet: !args.no_lock, ..Default::default() })?;
    let stitch_ms = started.elapsed().as_secs_f64() * 1e3;
    let metrics = measure_walk(&walk, &character, &path);
    if let Some(out) = &args.out {
        write_glb(&character, &walk, out)?;
    }
    if let Some(bvh) = &args.bvh {
        let options = StitchOptions { lock_feet: !args.no_lock, ..Default::default() };
        let on_skeleton = match args.bvh_skeleton.as_deref() {
            Some(p) if p == Path::new("character") => skeleton_walk(&character, &walk, None),
            Some(file) => {
                let take = Take::load(file, &LoadOptions::default())?;
                let target = standing_take(&take);
                stitch_onto_skeleton(&library, &plan, &target, Some(&take.clip.skeleton.end_sites), &options)?.0
            }
            None => bvh_on_most_used_skeleton(&library, &plan, &options)?.0,
        };
        write_bvh(&on_skeleton, args.bvh_units, bvh)?;
    }
    if let Some(gif) = &args.gif {
        let render = RenderArgs {
            library: args.library.clone(),
            path: args.path.clone(),
            method: args.method,
            character: args.character.clone(),
            time: 0.0,
            size: Size(480, 270),
            camera: None,
            follow: false,
            bone_map: args.bone_map.clone(),
            no_lock: args.no_lock,
            no_mesh: false,
            skeleton: false,
            out: None,
            frames: None,
            fps: 15.0,
            out_dir: None,
            gif: Some(gif.clone()),
            timings: false,
        };
        run(render, |_| Ok(library.clone()))?;
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&metrics).context("encoding the metrics")?);
    } else {
        let missing = map.missing();
        println!(
            "{} on {}: {} frames ({:.1} s at {} fps), stitched and retargeted in {stitch_ms:.0} ms",
            character.path.display(),
            path.name(),
            metrics.frames,
            metrics.duration_s,
            walk.fps
        );
        // A score that could not be measured is NaN in the metrics; it is said so, never shown as a number.
        let shown =
            |v: f32, digits: usize| if v.is_nan() { "not measured".to_string() } else { format!("{v:.digits$}") };
        println!(
            "  foot skate {} mm/frame (height-weighted sliding {}), largest seam jump {}x the median frame \
             motion, path error {:.3} m, feet below floor {:.1} mm",
            shown(metrics.foot_skate_mm_per_frame, 2),
            shown(metrics.foot_slide_mm_per_frame, 2),
            shown(metrics.max_seam_jump_ratio, 2),
            metrics.mean_path_error_m,
            metrics.feet_below_floor_mm
        );
        if !missing.is_empty() {
            println!("  unmapped roles (keep their bind pose): {missing:?}");
        }
        for file in [&args.out, &args.bvh].into_iter().flatten() {
            println!("walk written to {}", file.display());
        }
    }
    Ok(())
}

/// The character asked for, else the default one (--assets, FOOTFALL_ASSETS, ./assets, else built into the binary).
fn load_character(chosen: Option<&Path>) -> Result<Character, Error> {
    let file = match chosen {
        Some(file) => file.to_path_buf(),
        None => footfall::assets::current().character()?,
    };
    Ok(footfall::assets::load_character(&file)?)
}

/// What --follow frames: the character's skin in `pose`, its vertices skinned on the CPU (its joints alone would
/// leave the head out: CesiumMan's top joint is 0.4 m below the top of its head), else its joints; drawn or not.
fn character_points(character: &Character, pose: &[Transform], world_from_model: glam::Mat4) -> Vec<glam::Vec3> {
    let mut points = Vec::new();
    for m in character.instances(pose, world_from_model) {
        for ((p, joints), weights) in m.mesh.positions.iter().zip(&m.mesh.joints).zip(&m.mesh.weights) {
            let rest = glam::Vec3::from(*p);
            let skinned: glam::Vec3 = joints
                .iter()
                .zip(weights)
                .filter_map(|(&j, &w)| m.joint_matrices.get(j as usize).map(|matrix| matrix.transform_point3(rest) * w))
                .sum();
            points.push(skinned);
        }
    }
    if points.is_empty() {
        let world = character.world_from_nodes(pose, world_from_model);
        points = character.joints.iter().map(|&j| world[j].w_axis.truncate()).collect();
    }
    points
}

fn write_frame(frame: &Frame, file: &Path) -> Result<(), Error> {
    let rgb: Vec<u8> = frame.rgba8.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect();
    footfall::plot::write_png(file, &rgb, frame.width, frame.height)
}

fn write_gif(frames: &[Frame], fps: f32, file: &Path) -> anyhow::Result<()> {
    use image::codecs::gif::{GifEncoder, Repeat};
    let mut bytes = Vec::new();
    {
        let mut encoder = GifEncoder::new_with_speed(&mut bytes, 10);
        encoder.set_repeat(Repeat::Infinite).context("GIF encoder")?;
        let delay = image::Delay::from_numer_denom_ms((1000.0 / fps).round() as u32, 1);
        for f in frames {
            let img = image::RgbaImage::from_raw(f.width, f.height, f.rgba8.clone()).context("frame buffer size")?;
            encoder.encode_frame(image::Frame::from_parts(img, 0, 0, delay)).context("encoding a GIF frame")?;
        }
    }
    write_atomically(file, &bytes)?;
    Ok(())
}

/// Runs `footfall render` with a library from `library`.
pub fn run(args: RenderArgs, library: impl FnOnce(&[PathBuf]) -> Result<Library, Error>) -> anyhow::Result<()> {
    if args.out.is_none() && args.gif.is_none() && args.out_dir.is_none() {
        bail!(Error::input(
            "render",
            "nothing to write: give --out FRAME.png, --out-dir DIR (with --frames) or --gif FILE"
        ));
    }
    if !(args.fps.is_finite() && args.fps > 0.0) {
        bail!(Error::input("--fps", format!("{} is not a positive frame rate", args.fps)));
    }
    let path = PathFile::resolve(&args.path)?;
    let (library, notes) = prepare_library(library(&args.library)?, args.method);
    notes.iter().for_each(|n| eprintln!("note: {n}"));
    footfall::studies::experiment::warn_if_slow(&library, &path, args.method);
    let plan = fit(&library, &path, args.method).map_err(Error::from)?;
    let character = load_character(args.character.as_deref())?;
    for w in &character.warnings {
        eprintln!("warning: {}: {w}", character.path.display());
    }
    let map = character_map(&character, args.bone_map.as_deref())?;
    let walk =
        stitch(&library, &plan, &character, &map, &StitchOptions { lock_feet: !args.no_lock, ..Default::default() })?;
    let layers = Layers { skeleton: args.skeleton, mesh: !args.no_mesh, ..Layers::default() };
    let Size(width, height) = args.size;
    let aspect = width as f32 / height as f32;
    let scene_at = |t: f32, camera: OrbitCamera| -> Scene {
        let pose = walk.poses[walk.frame_at(t)].clone();
        let posed = PosedCharacter { character: &character, pose, world_from_model: walk.world_from_model };
        let moment = Moment { path: Some(&path), plan: Some(&plan), character: Some(posed), time_s: t };
        build_scene(&moment, &layers, camera)
    };
    // Framed on the walk (or with --follow, the character) at --time.
    let mut camera = OrbitCamera::default();
    let first = scene_at(args.time, camera);
    if args.follow {
        camera.frame_all(
            &character_points(&character, &walk.poses[walk.frame_at(args.time)], walk.world_from_model),
            aspect,
        );
    } else {
        camera.frame_all(&first.points(), aspect);
    }
    if let Some(CameraArg(yaw, pitch, dist)) = args.camera {
        camera = OrbitCamera::new(camera.target, yaw.to_radians(), pitch.to_radians(), dist);
    }
    // --follow over a sequence or GIF: the camera rides a smoothed ground track of the hips, so the character stays
    // framed while the gait's sway and bob do not shake the picture.
    let follow = match (args.follow, map.get(Role::Hips)) {
        (true, Some(hips)) => Some(FollowTrack::new(&node_track(&walk, &character, hips), walk.fps, walk.start_s)),
        _ => None,
    };
    let camera_at = |t: f32| follow.as_ref().map_or(camera, |f| f.carry(&camera, args.time, t));
    let setup = Instant::now();
    let mut gpu = Headless::new()?;
    let setup_ms = setup.elapsed().as_secs_f64() * 1e3;
    println!("rendering on {}", gpu.ctx.describe());
    let mut frame_ms = Vec::new();
    let mut render = |t: f32| -> anyhow::Result<Frame> {
        let scene = scene_at(t, camera_at(t));
        let start = Instant::now();
        let frame = gpu.render(&scene, width, height)?;
        frame_ms.push(start.elapsed().as_secs_f64() * 1e3);
        Ok(frame)
    };
    if let Some(out) = &args.out {
        write_frame(&render(args.time)?, out)?;
        println!("frame at {:.2} s ({width}x{height}) written to {}", args.time, out.display());
    }
    if let Some(dir) = &args.out_dir {
        let n = args.frames.unwrap_or(1);
        std::fs::create_dir_all(dir).map_err(|e| Error::write(dir, &e))?;
        for k in 0..n {
            let frame = render(args.time + k as f32 / args.fps)?;
            write_frame(&frame, &dir.join(format!("frame_{k:04}.png")))?;
        }
        println!("{n} frames at {} fps written to {}", args.fps, dir.display());
    }
    if let Some(gif) = &args.gif {
        let duration = plan.duration_s().max(path.duration_s());
        let n = args.frames.unwrap_or((duration * args.fps).ceil() as u32).max(1);
        let frames: Vec<Frame> =
            (0..n).map(|k| render(args.time + k as f32 / args.fps)).collect::<anyhow::Result<_>>()?;
        write_gif(&frames, args.fps, gif)?;
        println!("{n} frames ({:.1} s at {} fps) written to {}", n as f32 / args.fps, args.fps, gif.display());
    }
    if args.timings {
        let mut sorted = frame_ms.clone();
        sorted.sort_by(f64::total_cmp);
        let median = sorted.get(sorted.len() / 2).copied().unwrap_or(0.0);
        println!(
            "set-up {setup_ms:.0} ms; {} frames at {width}x{height}: first {:.1} ms, median {median:.1} ms",
            frame_ms.len(),
            frame_ms.first().copied().unwrap_or(0.0)
        );
    }
    Ok(())
}
