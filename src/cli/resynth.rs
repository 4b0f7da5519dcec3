//! `footfall resynth`: leave-one-out resynthesis of every capture, as tables and figures.

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;
use footfall::Error;
use footfall::planning::{BeamOptions, Method};
use footfall::session::{LibrarySource, Rig};
use footfall::studies::resynth::{self, CaptureResult, ControlSpacing, ResynthOptions};

use super::{ReadArgs, file_name, load_library, mocap_or_default, print_note};

/// Options of `footfall resynth`.
#[derive(Args)]
pub struct ResynthArgs {
    /// Folder of the captures (every BVH file under it, recursively).
    #[arg(long)]
    pub mocap: Option<PathBuf>,
    /// Where the tables (resynth.md) and figures go.
    #[arg(long, default_value = "docs/evaluation")]
    pub out_dir: PathBuf,
    /// Planner.
    #[arg(long, default_value = "best", value_parser = super::methods())]
    pub method: Method,
    /// Control points on the capture's pelvis track: every so many seconds, or `footfalls`.
    #[arg(long, default_value = "0.5")]
    pub control: ControlSpacing,
    /// The character the walks are stitched onto; default: the bundled CesiumMan.
    #[arg(long)]
    pub character: Option<PathBuf>,
    /// Walk each capture only from its first step to its last, without the standing start and end.
    #[arg(long)]
    pub trim_to_steps: bool,
    /// Leave out the stance each capture starts in: the plan starts wherever the path's first point fits best.
    #[arg(long)]
    pub no_start_stance: bool,
    /// Start every capture standing in its first stance, even one that begins mid-walk (not under way).
    #[arg(long)]
    pub standing_start: bool,
    /// Stop at the path's end even where the capture ends mid-walk (not walking on past it).
    #[arg(long)]
    pub stop_at_end: bool,
    /// Under way, let the first step swing either foot (not the one the capture has in the air).
    #[arg(long)]
    pub either_foot: bool,
    /// Ask each capture's own cadence (steps per second), which the path alone does not carry.
    #[arg(long)]
    pub ask_cadence: bool,
    /// Average the pelvis track over this many seconds before placing control points (0: as captured).
    #[arg(long, default_value_t = 0.0)]
    pub smooth_s: f32,
    /// Scale the best planner's adaptation limits and pivot by this (1: as elsewhere; 0: steps as captured).
    #[arg(long, default_value_t = 1.0)]
    pub adapt_scale: f32,
    /// Turn about as along a curve: no wider bend and pivot where the path doubles back (the default before).
    #[arg(long)]
    pub no_turn_about: bool,
    /// Partial plans the best planner's first search keeps (its beam's width; 8 as elsewhere).
    #[arg(long, default_value_t = BeamOptions::default().width as u16, value_parser = clap::value_parser!(u16).range(1..=512))]
    pub beam_width: u16,
    /// Partial plans the best planner's second search keeps, whose plan is taken where it scores better (0, or
    /// the same as --beam-width: no second search; 40 as elsewhere).
    #[arg(long, default_value_t = BeamOptions::default().wider as u16, value_parser = clap::value_parser!(u16).range(0..=512))]
    pub wider_beam: u16,
    /// Also draw these captures (file stems, e.g. 007_05) into resynth-STEM.png.
    #[arg(long, num_args = 1..)]
    pub plot: Vec<String>,
    /// Print `{"overall", "datasets", "captures"}` as JSON instead of the tables.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub read: ReadArgs,
}

fn stem(r: &CaptureResult) -> Option<String> {
    r.file.file_stem().map(|s| s.to_string_lossy().into_owned())
}

/// Runs `footfall resynth`: every capture under the mocap folder resynthesized leave-one-out.
pub fn run(args: ResynthArgs) -> anyhow::Result<()> {
    let user_mocap = args.mocap.is_some();
    let mocap = mocap_or_default(args.mocap)?;
    let options = ResynthOptions {
        method: args.method,
        spacing: args.control,
        load: args.read.build_options().load,
        trim_to_steps: args.trim_to_steps,
        no_start_stance: args.no_start_stance,
        standing_start: args.standing_start,
        stop_at_end: args.stop_at_end,
        either_foot: args.either_foot,
        ask_cadence: args.ask_cadence,
        smooth_s: args.smooth_s,
        beam: (args.adapt_scale != 1.0
            || args.no_turn_about
            || usize::from(args.beam_width) != BeamOptions::default().width
            || usize::from(args.wider_beam) != BeamOptions::default().wider)
            .then(|| {
                let scaled = resynth::scaled_limits(args.adapt_scale);
                let turn_about_rad = if args.no_turn_about { 0.0 } else { scaled.turn_about_rad };
                let (width, wider) = (args.beam_width.into(), args.wider_beam.into());
                BeamOptions { turn_about_rad, width, wider, ..scaled }
            }),
        ..Default::default()
    };
    let out_dir = &args.out_dir;
    let started = Instant::now();
    let (library, skipped) = load_library(&LibrarySource::captures(std::slice::from_ref(&mocap))?, &args.read)?;
    // The user's own captures say what reading them warned about; the bundled ones' known warnings stay quiet.
    if user_mocap {
        super::print_reading_warnings(&library, &skipped);
    }
    let rig = Rig::load(args.character.as_deref(), None, &mut print_note)?;
    let results = resynth::run(&library, None, &options, &rig.character, &rig.map)?;
    std::fs::create_dir_all(out_dir).map_err(|e| Error::write(out_dir, &e))?;
    let mut cases: Vec<(String, usize)> = Vec::new();
    if let Some((median, worst)) = resynth::figure_cases(&results) {
        cases.extend([("median".to_string(), median), ("worst".to_string(), worst)]);
    }
    for name in &args.plot {
        let i = results
            .iter()
            .position(|r| stem(r).as_deref() == Some(name.as_str()))
            .ok_or_else(|| Error::input(&mocap, format!("no capture named '{name}' to plot; expected a file stem")))?;
        cases.push((name.clone(), i));
    }
    let mut figures = Vec::new();
    for (label, i) in cases {
        let r = &results[i];
        let file = out_dir.join(format!("resynth-{label}.png"));
        let ranked = label == "median" || label == "worst";
        let prefix = if ranked { format!("{label}: ") } else { String::new() };
        let caption = format!(
            "{prefix}{}/{}, root error mean {:.3} m, max {:.3} m, footfalls planned {} / captured {}",
            r.dataset,
            stem(r).unwrap_or_default(),
            r.scores.root_mean_error_m,
            r.scores.root_max_error_m,
            r.planned_footfalls,
            r.captured_footfalls
        );
        resynth::plot_case(r, &caption, &file)?;
        let what = if ranked { format!("The {label} capture by root mean error") } else { label.clone() };
        figures.push((what, file));
    }
    let settings = format!(
        "{} captures, method `{}`, control points {}{}{}{}{}{}{}, stitched onto {}; {:.1} s in all.",
        results.len(),
        options.method.name(),
        options.spacing.describe(),
        match (options.no_start_stance, options.standing_start) {
            (true, _) => ", no start stance",
            (false, true) => ", starting standing in the capture's first stance",
            (false, false) if options.either_foot => {
                ", starting in the capture's first stance (under way where it begins walking, on either foot)"
            }
            (false, false) => {
                ", starting in the capture's first stance (under way where it begins walking, the first step \
                 swinging the foot the capture has in the air)"
            }
        },
        if options.stop_at_end {
            ", stopping at the end"
        } else {
            ", walking on past the end where the capture ends walking"
        },
        if options.trim_to_steps { ", trimmed to the captured steps" } else { "" },
        if options.ask_cadence { ", each asking its capture's own cadence" } else { "" },
        if options.smooth_s > 0.0 { format!(", track averaged over {} s", options.smooth_s) } else { String::new() },
        // The beam's settings apply to the best planner only (`resynth` plans the others as `fit` does).
        [
            (args.adapt_scale != 1.0).then_some(", adaptation limits scaled"),
            args.no_turn_about.then_some(", no wider turns where the path turns about"),
        ]
        .into_iter()
        .flatten()
        .map(str::to_string)
        .chain(
            (usize::from(args.beam_width) != BeamOptions::default().width)
                .then(|| format!(", beam width {}", args.beam_width)),
        )
        .chain(if args.wider_beam == 0 || args.wider_beam == args.beam_width {
            Some(", one search".to_string())
        } else {
            (usize::from(args.wider_beam) != BeamOptions::default().wider)
                .then(|| format!(", second search {} wide", args.wider_beam))
        })
        .filter(|_| options.method == Method::BEST)
        .collect::<String>(),
        file_name(&rig.character.path),
        started.elapsed().as_secs_f64()
    );
    let links: Vec<(String, String)> = figures.iter().map(|(label, f)| (label.clone(), file_name(f))).collect();
    let text = resynth::document(&results, &settings, &links);
    let doc = out_dir.join("resynth.md");
    footfall::files::write_atomically(&doc, text.as_bytes())?;
    write_summary(&results, &settings, &doc, args.json)
}

/// The JSON (stdout) and the settings line (stderr), or the table and the settings line, both on stdout.
fn write_summary(results: &[CaptureResult], settings: &str, doc: &Path, json: bool) -> anyhow::Result<()> {
    let note = format!("{settings}\nwritten to {}\n", doc.display());
    if json {
        let (datasets, overall) = resynth::summarise(results);
        let value = serde_json::json!({"overall": overall, "datasets": datasets, "captures": results});
        println!("{}", serde_json::to_string_pretty(&value)?);
        eprint!("{note}");
    } else {
        print!("{}\n{note}", resynth::table(results).0);
    }
    Ok(())
}
