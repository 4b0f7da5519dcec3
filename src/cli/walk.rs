//! `footfall walk`: stitch the plan onto a character, measure the walk and export it (GLB, BVH) or draw it (GIF,
//! with the `render` feature).

use std::fmt;
use std::path::{Path as FsPath, PathBuf};

use anyhow::{Context, bail};
use clap::Args;
use footfall::motion::take::{LoadOptions, Take};
use footfall::planning::Method;
use footfall::session::{Planned, Session, Stitched, prepare};
use footfall::walk::export::{
    BvhUnits, bvh_on_most_used_skeleton, skeleton_walk, standing_take, stitch_onto_skeleton, write_bvh, write_glb,
};
use footfall::walk::metrics::WalkMetrics;
use footfall::walk::retarget::Role;
use footfall::walk::stitch::StitchOptions;

use super::{CharacterArgs, LibraryArgs, PathArgs, ReadArgs, Usage, print_note};

/// Options of `footfall walk`.
#[derive(Args)]
pub struct WalkArgs {
    #[command(flatten)]
    pub library: LibraryArgs,
    #[command(flatten)]
    pub path: PathArgs,
    /// Planner.
    #[arg(long, default_value = "best", value_parser = super::methods())]
    pub method: Method,
    #[command(flatten)]
    pub character: CharacterArgs,
    /// Write the walk as a GLB: the character with one animation.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Draw the whole walk as an animated GIF.
    #[cfg(feature = "render")]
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
    #[command(flatten)]
    pub read: ReadArgs,
}

impl WalkArgs {
    /// True when a file is to be written (a GLB, a BVH or a GIF).
    fn writes(&self) -> bool {
        #[cfg(feature = "render")]
        let gif = self.gif.is_some();
        #[cfg(not(feature = "render"))]
        let gif = false;
        self.out.is_some() || self.bvh.is_some() || gif
    }
}

/// What `walk` can be asked for; `--gif` only where footfall draws.
#[cfg(feature = "render")]
const OUTPUTS: &str = "--out WALK.glb, --bvh WALK.bvh, --gif WALK.gif, --json or --print-bone-map";
#[cfg(not(feature = "render"))]
const OUTPUTS: &str = "--out WALK.glb, --bvh WALK.bvh, --json or --print-bone-map";

/// A walk's scores as `walk` prints them.
pub struct WalkReport<'a> {
    /// The character's file.
    pub character: &'a FsPath,
    /// The path's name.
    pub path: &'a str,
    /// The scores.
    pub metrics: &'a WalkMetrics,
    /// Frames per second of the walk.
    pub fps: f32,
    /// Time stitching took, ms.
    pub stitch_ms: f64,
    /// Roles the character has no joint for.
    pub missing: &'a [Role],
}

impl fmt::Display for WalkReport<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let m = self.metrics;
        writeln!(
            f,
            "{} on {}: {} frames ({:.1} s at {} fps), stitched and retargeted in {:.0} ms",
            self.character.display(),
            self.path,
            m.frames,
            m.duration_s,
            self.fps,
            self.stitch_ms
        )?;
        // A score that could not be measured is NaN in the metrics; it is said so, never shown as a number.
        let shown =
            |v: f32, digits: usize| if v.is_nan() { "not measured".to_string() } else { format!("{v:.digits$}") };
        writeln!(
            f,
            "  foot skate {} mm/frame (height-weighted sliding {} mm/frame), largest seam jump {}x the median frame motion, \
             path error {:.3} m, feet below floor {:.1} mm (their skin {} mm)",
            shown(m.foot_skate_mm_per_frame, 2),
            shown(m.foot_slide_mm_per_frame, 2),
            shown(m.max_seam_jump_ratio, 2),
            m.mean_path_error_m,
            m.feet_below_floor_mm,
            shown(m.skin_below_floor_mm, 1)
        )?;
        if !m.not_measured.is_empty() {
            writeln!(f, "  the feet's scores not measured: {}", m.not_measured.join("; "))?;
        }
        if !self.missing.is_empty() {
            let names: Vec<String> = self.missing.iter().map(|r| r.name()).collect();
            writeln!(f, "  unmapped roles (keep their bind pose): {}", names.join(", "))?;
        }
        Ok(())
    }
}

/// Runs `footfall walk`.
pub fn run(args: WalkArgs) -> anyhow::Result<()> {
    if !args.writes() && !args.json && !args.print_bone_map {
        bail!(Usage::NothingToDo { give: OUTPUTS });
    }
    #[cfg(feature = "render")]
    let gif = args.gif.as_deref();
    #[cfg(not(feature = "render"))]
    let gif = None;
    super::check_outputs(&[("--out", args.out.as_deref()), ("--bvh", args.bvh.as_deref()), ("--gif", gif)])?;
    super::check_format("--gif", gif, "GIF", "gif")?;
    let path = args.path.resolve()?;
    let library = prepare(args.library.load_for(&args.read, &path)?, args.method, &mut print_note);
    let session = Session::new(&library, &path, args.method);
    let Planned { plan, .. } = session.plan(&mut print_note)?;
    let rig = args.character.load()?;
    let (character, map) = (&rig.character, &rig.map);
    if args.print_bone_map {
        let labels: Vec<String> = (0..character.nodes.len()).map(|i| character.node_label(i)).collect();
        let text = format!(
            "bone map of {}:\n{}{}",
            character.path.display(),
            map.describe(&labels),
            footfall::walk::retarget::describe_feet(character, map)
        );
        // Beside --json the map goes to stderr, so stdout stays one JSON document.
        if args.json {
            eprint!("{text}")
        } else {
            print!("{text}")
        }
        if !args.writes() && !args.json {
            return Ok(());
        }
    }
    let options = StitchOptions { lock_feet: !args.no_lock, ..Default::default() };
    let Stitched { walk, metrics, stitch_ms } = session.stitch(&plan, character, map, &options)?;
    // Whatever can fail on the user's input comes before the first file is written: the BVH's skeleton, then the
    // GIF (the slowest, written whole at its end); the GLB and the BVH only encode what is already there.
    let on_skeleton = match (&args.bvh, args.bvh_skeleton.as_deref()) {
        (None, _) => None,
        (Some(_), Some(p)) if p == FsPath::new("character") => Some(skeleton_walk(character, &walk, None)),
        (Some(_), Some(file)) => {
            let take = Take::load(file, &LoadOptions::default())?;
            let target = standing_take(&take);
            Some(stitch_onto_skeleton(&library, &plan, &target, Some(&take.clip.skeleton.end_sites), &options)?.0)
        }
        (Some(_), None) => Some(bvh_on_most_used_skeleton(&library, &plan, &options)?.0),
    };
    #[cfg(feature = "render")]
    if let Some(gif) = &args.gif {
        let shot = super::render::Shot { path: &path, plan: &plan, character, map, walk: &walk };
        super::render::draw(&shot, &super::render::Drawing::gif(gif.clone()))?;
    }
    if let Some(out) = &args.out {
        write_glb(character, &walk, out)?;
    }
    if let (Some(bvh), Some(on_skeleton)) = (&args.bvh, &on_skeleton) {
        write_bvh(on_skeleton, args.bvh_units, bvh)?;
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&metrics).context("encoding the metrics")?);
    } else {
        let missing = map.missing();
        let report = WalkReport {
            character: &character.path,
            path: path.name(),
            metrics: &metrics,
            fps: walk.fps,
            stitch_ms,
            missing: &missing,
        };
        print!("{report}");
        for file in [&args.out, &args.bvh].into_iter().flatten() {
            println!("walk written to {}", file.display());
        }
    }
    Ok(())
}
