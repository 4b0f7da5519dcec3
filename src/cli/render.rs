//! `footfall render`: headless frames, sequences and GIFs of a walk through the one draw path; `walk --gif` draws
//! its walk here too.

use std::path::{Path as FsPath, PathBuf};
use std::time::Instant;

use anyhow::{Context, bail};
use clap::Args;
use footfall::app::legend::{Legend, LegendOverlay};
use footfall::files::write_atomically;
use footfall::planning::Method;
use footfall::planning::path::Path;
use footfall::planning::plan::Plan;
use footfall::render::{Frame, Headless, animation, render_offscreen_part, render_offscreen_with};
use footfall::scene::build::{Layers, Moment, PosedCharacter, build_scene};
use footfall::scene::camera::OrbitCamera;
use footfall::scene::moving::PixelRect;
use footfall::scene::shot::{Camerawork, WalkShot};
use footfall::session::{Session, prepare};
use footfall::walk::Walk;
use footfall::walk::character::Character;
use footfall::walk::retarget::{BoneMap, Role};
use footfall::walk::stitch::StitchOptions;

use super::{CharacterArgs, LibraryArgs, PathArgs, ReadArgs, Usage, print_note};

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
        let v: Option<Vec<f32>> =
            s.split(',').map(|x| x.trim().parse::<f32>().ok().filter(|x| x.is_finite())).collect();
        match v.as_deref() {
            Some(&[yaw, pitch, dist]) if dist > 0.0 => Ok(CameraArg(yaw, pitch, dist)),
            Some(&[_, _, dist]) => Err(format!("'{s}': the distance, {dist}, must be more than 0 m")),
            _ => Err(format!("'{s}' is not YAW_DEG,PITCH_DEG,DISTANCE_M: three numbers (e.g. -50,25,8)")),
        }
    }
}

/// `--fps`: a positive, finite frame rate.
fn frame_rate(s: &str) -> Result<f32, String> {
    match s.trim().parse::<f32>() {
        Ok(fps) if fps.is_finite() && fps > 0.0 => Ok(fps),
        _ => Err(format!("{s} is not a positive frame rate")),
    }
}

/// A time to show, s: a number.
fn time_shown(s: &str) -> Result<f32, String> {
    match s.trim().parse::<f32>() {
        Ok(t) if t.is_finite() => Ok(t),
        _ => Err(format!("{s} is not a time in seconds")),
    }
}

/// Options of `footfall render`.
#[derive(Args)]
pub struct RenderArgs {
    #[command(flatten)]
    pub library: LibraryArgs,
    #[command(flatten)]
    pub path: PathArgs,
    /// Planner.
    #[arg(long, default_value = "best", value_parser = super::methods())]
    pub method: Method,
    #[command(flatten)]
    pub character: CharacterArgs,
    /// Time shown, s, on the path's clock (0: its first point; a walk joined under way starts a little before, and
    /// past either end of the walk its first or last frame is shown).
    #[arg(long, default_value_t = 0.0, value_parser = time_shown, allow_negative_numbers = true)]
    pub time: f32,
    /// Frame size.
    #[arg(long, default_value = "960x540")]
    pub size: Size,
    /// Camera as YAW_DEG,PITCH_DEG,DISTANCE_M about what the framed view centres on, 0.9 m up (with --follow it goes
    /// on following); default: everything framed.
    #[arg(long)]
    pub camera: Option<CameraArg>,
    /// Centre the camera on the character instead of the whole walk; in a sequence or GIF it follows the character
    /// (its hips' ground track, smoothed over about a second, so the gait does not shake it).
    #[arg(long)]
    pub follow: bool,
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
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    pub frames: Option<u32>,
    /// Frames per second of sequences and GIFs.
    #[arg(long, default_value_t = 15.0, value_parser = frame_rate)]
    pub fps: f32,
    /// Folder for a sequence (frame_0000.png, ...).
    #[arg(long)]
    pub out_dir: Option<PathBuf>,
    /// Write the whole walk (or --frames frames) as an animated GIF.
    #[arg(long)]
    pub gif: Option<PathBuf>,
    /// Write the whole walk (or --frames frames) as an animated PNG (.apng or .png): every colour kept, where a
    /// GIF has 255; larger, and played by browsers and GitHub as a GIF is.
    #[arg(long)]
    pub apng: Option<PathBuf>,
    /// Print GPU set-up and per-frame times.
    #[arg(long)]
    pub timings: bool,
    /// Say in a corner of every picture what its colours and shapes are (footprints, path, pelvis track, and what
    /// the path asks).
    #[arg(long)]
    pub legend: bool,
    #[command(flatten)]
    pub read: ReadArgs,
}

/// How a walk is drawn and where the pictures go.
pub struct Drawing {
    /// Time of the single frame, and of a sequence's or GIF's first, s.
    pub time_s: f32,
    /// Frame size.
    pub size: Size,
    /// A camera instead of one that frames everything.
    pub camera: Option<CameraArg>,
    /// Frame (and over time, follow) the character rather than the whole walk.
    pub follow: bool,
    /// What is drawn.
    pub layers: Layers,
    /// Frames of a sequence or GIF; default one, and the whole walk for a GIF.
    pub frames: Option<u32>,
    /// Frames per second of sequences and GIFs.
    pub fps: f32,
    /// One frame as PNG.
    pub out: Option<PathBuf>,
    /// A sequence of PNG frames.
    pub out_dir: Option<PathBuf>,
    /// An animated GIF.
    pub gif: Option<PathBuf>,
    /// An animated PNG.
    pub apng: Option<PathBuf>,
    /// Print GPU set-up and per-frame times.
    pub timings: bool,
    /// Draw the legend in a corner.
    pub legend: bool,
}

impl Drawing {
    /// Frames of the GIF: --frames, else the whole walk of `duration_s`.
    pub fn gif_frames(&self, duration_s: f32) -> u32 {
        self.frames.unwrap_or((duration_s * self.fps).ceil() as u32).max(1)
    }

    /// `walk --gif`: the whole walk, everything framed, at 480x270 and 15 fps.
    pub fn gif(file: PathBuf) -> Self {
        Self {
            time_s: 0.0,
            size: Size(480, 270),
            camera: None,
            follow: false,
            layers: Layers::default(),
            frames: None,
            fps: 15.0,
            out: None,
            out_dir: None,
            gif: Some(file),
            apng: None,
            timings: false,
            legend: false,
        }
    }
}

/// A walk with what it was made from, as drawn.
pub struct Shot<'a> {
    /// The path walked.
    pub path: &'a Path,
    /// The plan along it.
    pub plan: &'a Plan,
    /// The character walking.
    pub character: &'a Character,
    /// Its bone map (the hips, which --follow tracks).
    pub map: &'a BoneMap,
    /// The stitched walk.
    pub walk: &'a Walk,
}

/// Runs `footfall render`.
pub fn run(args: RenderArgs) -> anyhow::Result<()> {
    if args.out.is_none() && args.gif.is_none() && args.apng.is_none() && args.out_dir.is_none() {
        bail!(Usage::NothingToWrite);
    }
    super::check_outputs(&[
        ("--out", args.out.as_deref()),
        ("--gif", args.gif.as_deref()),
        ("--apng", args.apng.as_deref()),
    ])?;
    super::check_format("--out", args.out.as_deref(), "PNG", "png")?;
    super::check_format("--gif", args.gif.as_deref(), "GIF", "gif")?;
    if super::check_format("--apng", args.apng.as_deref(), "APNG", "apng").is_err() {
        super::check_format("--apng", args.apng.as_deref(), "APNG", "png")?;
    }
    let path = args.path.resolve()?;
    let library = prepare(args.library.load_for(&args.read, &path)?, args.method, &mut print_note);
    let session = Session::new(&library, &path, args.method);
    let planned = session.plan(&mut print_note)?;
    let rig = args.character.load()?;
    let options = StitchOptions { lock_feet: !args.no_lock, ..Default::default() };
    let stitched = session.stitch(&planned.plan, &rig.character, &rig.map, &options)?;
    let (start_s, end_s) = (stitched.walk.start_s, stitched.walk.start_s + stitched.walk.duration_s());
    if args.time > end_s {
        eprintln!("warning: --time {} s is past the walk's end ({end_s:.2} s): its last frame is shown", args.time);
    } else if args.time < start_s {
        eprintln!(
            "warning: --time {} s is before the walk's start ({start_s:.2} s): its first frame is shown",
            args.time
        );
    }
    let shot =
        Shot { path: &path, plan: &planned.plan, character: &rig.character, map: &rig.map, walk: &stitched.walk };
    let drawing = Drawing {
        time_s: args.time,
        size: args.size,
        camera: args.camera,
        follow: args.follow,
        layers: Layers { skeleton: args.skeleton, mesh: !args.no_mesh, ..Layers::default() },
        frames: args.frames,
        fps: args.fps,
        out: args.out,
        out_dir: args.out_dir,
        gif: args.gif,
        apng: args.apng,
        timings: args.timings,
        legend: args.legend,
    };
    draw(&shot, &drawing)
}

/// Draws `shot` on the headless GPU into the files `drawing` names, saying on stdout what was written.
pub fn draw(shot: &Shot, drawing: &Drawing) -> anyhow::Result<()> {
    let Shot { path, plan, character, map, walk } = *shot;
    let Size(width, height) = drawing.size;
    let aspect = width as f32 / height as f32;
    let scene_at = |t: f32, camera: OrbitCamera| {
        let pose = walk.poses[walk.frame_at(t)].clone();
        let posed = PosedCharacter { character, pose, world_from_model: walk.world_from_model };
        let moment = Moment { path: Some(path), plan: Some(plan), character: Some(posed), time_s: t };
        build_scene(&moment, &drawing.layers, camera)
    };
    let view = WalkShot { character, walk, plan };
    let first = scene_at(drawing.time_s, OrbitCamera::default());
    let (time_s, fps) = (drawing.time_s, drawing.fps);
    let at = |n: u32| -> Vec<f32> { (0..n).map(|k| time_s + k as f32 / fps).collect() };
    // Each output is framed for what it shows: a single frame for its moment (the character as large as the walk
    // allows), a sequence or GIF for all its frames (the character readable in every one).
    let mut framing_ms = 0.0;
    let mut camerawork = |times: &[f32]| {
        let start = Instant::now();
        let mut work = view.camerawork(&first, times, drawing.follow, map.get(Role::Hips), aspect);
        if let Some(CameraArg(yaw, pitch, dist)) = drawing.camera {
            work.angled(yaw.to_radians(), pitch.to_radians(), dist, drawing.follow);
        }
        framing_ms += start.elapsed().as_secs_f64() * 1e3;
        work
    };
    let setup = Instant::now();
    let mut gpu = Headless::new()?;
    let setup_ms = setup.elapsed().as_secs_f64() * 1e3;
    println!("rendering on {}", gpu.ctx.describe());
    let (mut frame_ms, mut readback_ms) = (Vec::new(), Vec::new());
    let legend_of = |gpu: &Headless, work: &Camerawork, times: &[f32]| {
        // The corner it hides least in: judged on a few of the pictures it goes on.
        let every = times.len().div_ceil(8).max(1);
        let scenes: Vec<_> =
            times.iter().step_by(every).map(|&t| work.scene(t, |camera| scene_at(t, camera))).collect();
        LegendOverlay::new(&gpu.ctx, &Legend::of(path, Some(plan), &drawing.layers), &scenes, width, height)
    };
    // A frame of `scene`, whole, or only its pixels `part` drawn over `background` (see the GIF's below).
    let mut render = |gpu: &mut Headless,
                      scene: &footfall::scene::Scene,
                      legend: &mut Option<LegendOverlay>,
                      part: Option<(PixelRect, &Frame)>| {
        let start = Instant::now();
        let Headless { ctx, renderer, .. } = gpu;
        let (frame, split) = match part {
            Some((rect, background)) => {
                let (drawn, split) = render_offscreen_part(ctx, renderer, scene, (width, height), rect)?;
                let mut frame = background.clone();
                frame.paste(&drawn, rect, 1);
                (frame, split)
            }
            None => render_offscreen_with(ctx, renderer, scene, width, height, |view| {
                if let Some(legend) = legend {
                    legend.paint(ctx, view, (width, height));
                }
            })?,
        };
        frame_ms.push(start.elapsed().as_secs_f64() * 1e3);
        readback_ms.push(split.readback_ms);
        anyhow::Ok(frame)
    };
    if let Some(out) = &drawing.out {
        let work = camerawork(&[time_s]);
        let mut legend = drawing.legend.then(|| legend_of(&gpu, &work, &[time_s]));
        let scene = work.scene(time_s, |camera| scene_at(time_s, camera));
        write_frame(&render(&mut gpu, &scene, &mut legend, None)?, out)?;
        // The moment shown: past either end of the walk, its first or last frame (warned about above).
        let shown_s = time_s.clamp(walk.start_s, walk.start_s + walk.duration_s());
        println!(
            "frame at {shown_s:.2} s ({width}x{height}) written to {}: the character {:.0}% of its height",
            out.display(),
            100.0 * work.framing.body_share
        );
    }
    // The frames at `times`, handed to `each` in order. Seen by a still camera, what does not move is drawn once,
    // and each frame only round what does (the character, its shadows, the step under way): the same pixels, within
    // a 255th where a triangle's edge rounds differently, in a tenth of the time or less. A frame whose part would
    // reach under the legend, or that shows more than that changing, is drawn whole.
    let mut sequence = |gpu: &mut Headless,
                        times: &[f32],
                        work: &Camerawork,
                        legend: &mut Option<LegendOverlay>,
                        each: &mut dyn FnMut(usize, Frame) -> anyhow::Result<()>|
     -> anyhow::Result<()> {
        let from_s = times.first().copied().unwrap_or(time_s);
        let still = work.track.is_none().then(|| work.scene(from_s, |camera| scene_at(from_s, camera)).still());
        let covers = legend.as_ref().map(LegendOverlay::covers);
        let background = match &still {
            Some(scene) if covers.is_none_or(|c| c.is_some()) => Some(render(gpu, scene, legend, None)?),
            _ => None,
        };
        for (k, &t) in times.iter().enumerate() {
            let scene = work.scene(t, |camera| scene_at(t, camera));
            let part = match (&still, &background) {
                (Some(still), Some(background)) if scene.moves_only_over(still) => scene
                    .moving_rect(width, height)
                    .filter(|rect| !covers.flatten().is_some_and(|c| c.overlaps(rect)))
                    .map(|rect| (rect, background)),
                _ => None,
            };
            each(k, render(gpu, &scene, legend, part)?)?;
        }
        Ok(())
    };
    if let Some(dir) = &drawing.out_dir {
        let times = at(drawing.frames.unwrap_or(1));
        let work = camerawork(&times);
        let mut legend = drawing.legend.then(|| legend_of(&gpu, &work, &times));
        std::fs::create_dir_all(dir).map_err(|e| footfall::Error::write(dir, &e))?;
        sequence(&mut gpu, &times, &work, &mut legend, &mut |k, frame| {
            Ok(write_frame(&frame, &dir.join(format!("frame_{k:04}.png")))?)
        })?;
        println!("{} frames at {fps} fps written to {}", times.len(), dir.display());
    }
    if drawing.gif.is_some() || drawing.apng.is_some() {
        let walk_s = plan.duration_s().max(path.duration_s());
        let times = at(drawing.gif_frames(walk_s));
        let work = camerawork(&times);
        let mut legend = drawing.legend.then(|| legend_of(&gpu, &work, &times));
        let mut frames = Vec::with_capacity(times.len());
        sequence(&mut gpu, &times, &work, &mut legend, &mut |_, frame| {
            frames.push(frame);
            Ok(())
        })?;
        let played_s = animation::delays_cs(frames.len(), fps).iter().map(|&d| f32::from(d)).sum::<f32>() / 100.0;
        let said = |file: &std::path::Path, bytes: &[u8], encode_s: f64| {
            println!(
                "{} frames at {fps} fps written to {} ({:.1} MB, encoded in {encode_s:.1} s): it plays {played_s:.2} \
                 s, the walk lasts {walk_s:.2} s",
                frames.len(),
                file.display(),
                bytes.len() as f64 / 1e6
            );
        };
        if let Some(gif) = &drawing.gif {
            let encoding = Instant::now();
            let bytes = animation::encode_gif(&frames, fps, work.track.is_some()).context("writing the GIF")?;
            let encode_s = encoding.elapsed().as_secs_f64();
            write_atomically(gif, &bytes)?;
            said(gif, &bytes, encode_s);
        }
        if let Some(file) = &drawing.apng {
            let encoding = Instant::now();
            let bytes = footfall::render::apng::encode_apng(&frames, fps).context("writing the animated PNG")?;
            let encode_s = encoding.elapsed().as_secs_f64();
            write_atomically(file, &bytes)?;
            said(file, &bytes, encode_s);
        }
    }
    if drawing.timings {
        let median = |times: &[f64]| {
            let mut sorted = times.to_vec();
            sorted.sort_by(f64::total_cmp);
            sorted.get(sorted.len() / 2).copied().unwrap_or(0.0)
        };
        let (median, readback) = (median(&frame_ms), median(&readback_ms));
        println!(
            "framing {framing_ms:.0} ms; set-up {setup_ms:.0} ms; {} frames at {width}x{height}: first {:.1} ms, \
             median {median:.1} ms (of which reading back {readback:.1} ms)",
            frame_ms.len(),
            frame_ms.first().copied().unwrap_or(0.0)
        );
    }
    Ok(())
}

fn write_frame(frame: &Frame, file: &FsPath) -> Result<(), footfall::Error> {
    let rgb: Vec<u8> = frame.rgba8.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect();
    footfall::plot::write_png(file, &rgb, frame.width, frame.height)
}
