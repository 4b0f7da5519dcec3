//! The `footfall` command line: extract steps from captures, fit them to paths, and draw both.

#[cfg(feature = "render")]
mod render_cmd;

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use clap::{Args, Parser, Subcommand};
use footfall::Error;
use footfall::motion::contact::ContactParams;
use footfall::motion::feet::FeetOverride;
use footfall::motion::library::{BuildOptions, Library};
use footfall::motion::report::ExtractReport;
use footfall::motion::take::LoadOptions;
use footfall::motion::units::{Units, UpAxis};
use footfall::planning::path::PathFile;
use footfall::planning::{Method, prepare_library};

#[derive(Parser)]
#[command(
    name = "footfall",
    version,
    about = "Make a character walk a drawn path with real human steps from motion capture"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Folder holding the bundled captures (mocap/) and characters (characters/CesiumMan.glb); default:
    /// $FOOTFALL_ASSETS, else ./assets, else the copies built into footfall.
    #[arg(long, global = true, value_name = "DIR")]
    assets: Option<PathBuf>,
}

#[derive(Subcommand)]
enum Command {
    /// Read BVH captures, find foot contacts, and cut them into a library of steps.
    Extract {
        /// BVH files or folders (searched recursively); default: the bundled assets/mocap.
        paths: Vec<PathBuf>,
        /// Save the library here (binary, versioned; conventionally *.fflib).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Print the report as JSON instead of a table.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        read: ReadArgs,
    },
    /// Draw every step's pelvis path relative to its support foot (the report's Figures 1-2).
    PlotSteps {
        /// A saved library, or BVH files or folders; default: the bundled assets/mocap.
        inputs: Vec<PathBuf>,
        /// PNG to write.
        #[arg(long)]
        out: PathBuf,
        /// Figure title (default: the data sets' names).
        #[arg(long)]
        title: Option<String>,
        #[command(flatten)]
        read: ReadArgs,
    },
    /// Chain library steps along a path (the report's section 3.1) and score the result.
    Fit {
        /// A saved library, or BVH files or folders; default: the bundled assets/mocap.
        #[arg(long, num_args = 1..)]
        library: Vec<PathBuf>,
        /// A built-in path (line, spiral, long) or a path JSON file.
        #[arg(long)]
        path: String,
        /// Planner.
        #[arg(long, default_value = "best")]
        method: Method,
        /// Save the plan as JSON.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Draw the plan over the path as PNG (the report's Figures 3-5).
        #[arg(long)]
        plot: Option<PathBuf>,
        /// Print the metrics as JSON instead of text.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        read: ReadArgs,
    },
    /// Draw the walk headless with the GPU renderer: a PNG frame, a sequence or a GIF.
    #[cfg(feature = "render")]
    Render {
        #[command(flatten)]
        args: render_cmd::RenderArgs,
        #[command(flatten)]
        read: ReadArgs,
    },
    /// Stitch the plan onto a glTF character, measure it, and export it (GLB, BVH) or draw it (GIF).
    #[cfg(feature = "render")]
    Walk {
        #[command(flatten)]
        args: render_cmd::WalkArgs,
        #[command(flatten)]
        read: ReadArgs,
    },
    /// Open the interactive viewer: draw a path on the ground and watch the character walk it.
    #[cfg(feature = "render")]
    View {
        /// A saved library, or BVH files or folders; default: the bundled assets/mocap.
        #[arg(long, num_args = 1..)]
        library: Vec<PathBuf>,
        /// The path to start from: a built-in (line, spiral, long) or a path JSON file.
        #[arg(long, default_value = "line")]
        path: String,
        /// A rigged glTF/GLB character; default: the bundled CesiumMan.
        #[arg(long)]
        character: Option<PathBuf>,
        /// A JSON bone map for the character.
        #[arg(long)]
        bone_map: Option<PathBuf>,
        /// Start with no control points (click on the ground to add them).
        #[arg(long)]
        empty: bool,
        /// Actions run one per frame, `;`-separated: `add X,Z`, `play`, `pause`, `time T`, `frame`,
        /// `wait N`, `hover FOOTPRINT`, `numbers`, `only SECTION` (open one panel section), `screenshot FILE`,
        /// `quit` (for tests and scripted screenshots).
        #[arg(long)]
        script: Option<String>,
        #[command(flatten)]
        read: ReadArgs,
    },
    /// Compare the planners: every data set × built-in path × method, planned, stitched and scored, as one table
    /// with figures of the spiral.
    Evaluate {
        /// Folder whose subfolders are the data sets.
        #[arg(long)]
        mocap: Option<PathBuf>,
        /// Where the table (table.md) and figures go.
        #[arg(long, default_value = "docs/evaluation")]
        out_dir: PathBuf,
        /// Planners to compare.
        #[arg(long, num_args = 1.., default_values = ["greedy", "beam", "best"])]
        methods: Vec<Method>,
        /// The character the walks are stitched onto; default: the bundled CesiumMan.
        #[arg(long)]
        character: Option<PathBuf>,
        #[command(flatten)]
        read: ReadArgs,
    },
    /// Leave-one-out resynthesis: each capture's own pelvis track planned with the rest of the library, stitched
    /// and compared with the capture (root, footprints, heading, motion quality), as tables and figures.
    Resynth {
        /// Folder of the captures (every BVH file under it, recursively).
        #[arg(long)]
        mocap: Option<PathBuf>,
        /// Where the tables (resynth.md) and figures go.
        #[arg(long, default_value = "docs/evaluation")]
        out_dir: PathBuf,
        /// Planner.
        #[arg(long, default_value = "best")]
        method: Method,
        /// Control points on the capture's pelvis track: every so many seconds, or `footfalls`.
        #[arg(long, default_value = "0.5")]
        control: footfall::studies::resynth::ControlSpacing,
        /// The character the walks are stitched onto; default: the bundled CesiumMan.
        #[arg(long)]
        character: Option<PathBuf>,
        /// Walk each capture only from its first step to its last, without the standing start and end.
        #[arg(long)]
        trim_to_steps: bool,
        /// Average the pelvis track over this many seconds before placing control points (0: as captured).
        #[arg(long, default_value_t = 0.0)]
        smooth_s: f32,
        /// Scale the best planner's adaptation limits and pivot by this (1: as elsewhere; 0: steps as captured).
        #[arg(long, default_value_t = 1.0)]
        adapt_scale: f32,
        /// Also draw these captures (file stems, e.g. 007_05) into resynth-STEM.png.
        #[arg(long, num_args = 1..)]
        plot: Vec<String>,
        /// Print `{"overall", "datasets", "captures"}` as JSON instead of the tables.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        read: ReadArgs,
    },
    /// The report's experiment: every bundled data set on every built-in path, as a table and figures.
    Experiment {
        /// Folder whose subfolders are the data sets.
        #[arg(long)]
        mocap: Option<PathBuf>,
        /// Where the table (table.md) and figures go.
        #[arg(long, default_value = "docs/experiment")]
        out_dir: PathBuf,
        /// Planner.
        #[arg(long, default_value = "greedy")]
        method: Method,
        #[command(flatten)]
        read: ReadArgs,
    },
}

/// How captures are read.
#[derive(Args, Clone)]
struct ReadArgs {
    /// Length unit of the files (m, cm, mm, in, cmu); inferred from the skeleton by default.
    #[arg(long)]
    units: Option<Units>,
    /// Up axis of the files.
    #[arg(long, default_value = "y")]
    up: UpAxis,
    /// Left ankle joint name, where the automatic search fails.
    #[arg(long)]
    left_foot: Option<String>,
    /// Left toe joint name.
    #[arg(long)]
    left_toe: Option<String>,
    /// Right ankle joint name.
    #[arg(long)]
    right_foot: Option<String>,
    /// Right toe joint name.
    #[arg(long)]
    right_toe: Option<String>,
    /// A foot slower than this is on the ground, m/s.
    #[arg(long, default_value_t = ContactParams::default().speed_threshold_mps)]
    contact_speed: f32,
    /// Skip unreadable files with a warning instead of stopping.
    #[arg(long)]
    skip_bad: bool,
}

impl ReadArgs {
    fn build_options(&self) -> BuildOptions {
        BuildOptions {
            load: LoadOptions {
                units: self.units,
                up: self.up,
                feet: FeetOverride {
                    left_foot: self.left_foot.clone(),
                    left_toe: self.left_toe.clone(),
                    right_foot: self.right_foot.clone(),
                    right_toe: self.right_toe.clone(),
                },
                contact: ContactParams { speed_threshold_mps: self.contact_speed, ..ContactParams::default() },
                ..LoadOptions::default()
            },
            skip_bad: self.skip_bad,
            ..BuildOptions::default()
        }
    }
}

/// The bundled data sets' folder: --assets, FOOTFALL_ASSETS, ./assets, else the captures built into the binary.
fn default_mocap() -> Result<PathBuf, Error> {
    footfall::assets::current().mocap()
}

/// Builds a library with a progress bar on a terminal.
fn build_library(paths: &[PathBuf], read: &ReadArgs) -> Result<(Library, Vec<String>), Error> {
    let paths = if paths.is_empty() { vec![default_mocap()?] } else { paths.to_vec() };
    let files = footfall::assets::collect_bvh_files(&paths)?;
    let bar = if std::io::stderr().is_terminal() {
        indicatif::ProgressBar::new(files.len() as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} {msg}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let result = footfall::assets::build_library(&files, &read.build_options(), &|p: &Path| {
        bar.set_message(p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default());
        bar.inc(1);
    });
    bar.finish_and_clear();
    Ok(result?)
}

/// A saved library if `inputs` is one library file, else a library built from the captures.
fn library_from_inputs(inputs: &[PathBuf], read: &ReadArgs) -> Result<Library, Error> {
    match inputs {
        [one] if Library::is_library_file(one) => Ok(Library::load(one)?),
        _ => Ok(build_library(inputs, read)?.0),
    }
}

/// The data sets under `mocap`: each subfolder holding BVH files, by name, plus everything together as "all".
fn dataset_libraries(mocap: &Path, read: &ReadArgs) -> Result<Vec<(String, Library)>, Error> {
    let mut out = Vec::new();
    for (name, folder) in footfall::assets::list_datasets(mocap)? {
        out.push((name, build_library(&[folder], read)?.0));
    }
    out.push(("all".to_string(), build_library(&[mocap.to_path_buf()], read)?.0));
    Ok(out)
}

fn run(cli: Cli) -> anyhow::Result<()> {
    footfall::assets::configure(cli.assets.as_deref())?;
    match cli.command {
        Command::Extract { paths, out, json, read } => {
            let (library, skipped) = build_library(&paths, &read)?;
            let report = ExtractReport::new(&library, skipped);
            if let Some(out) = &out {
                library.save(out)?;
            }
            if json {
                println!("{}", serde_json::to_string_pretty(&report).context("encoding the report")?);
            } else {
                print!("{}", report.to_text());
                if let Some(out) = &out {
                    println!("library saved to {}", out.display());
                }
            }
        }
        Command::PlotSteps { inputs, out, title, read } => {
            let library = library_from_inputs(&inputs, &read)?;
            footfall::plot::plot_steps(&library, title.as_deref(), &out)?;
            println!("{} steps drawn to {}", library.steps.len(), out.display());
        }
        Command::Fit { library, path, method, out, plot, json, read } => {
            let path = PathFile::resolve(&path)?;
            let (library, notes) = prepare_library(library_from_inputs(&library, &read)?, method);
            notes.iter().for_each(|n| eprintln!("note: {n}"));
            let (plan, metrics) = footfall::studies::experiment::fit_and_measure(&library, &path, method)?;
            if let Some(out) = &out {
                plan.save(out)?;
            }
            if let Some(plot) = &plot {
                let caption = format!(
                    "{} on {}: {} steps, mean error {:.2} m",
                    method.name(),
                    path.name(),
                    metrics.steps,
                    metrics.mean_path_error_m
                );
                footfall::plot::plot_fit(&path, &plan, &caption, plot)?;
            }
            if json {
                println!("{}", serde_json::to_string_pretty(&metrics).context("encoding the metrics")?);
            } else {
                println!(
                    "{} on {} ({:.1} s, {:.1} m) with {} library steps: {} steps",
                    metrics.method,
                    path.name(),
                    path.duration_s(),
                    path.length_m(),
                    library.steps.len(),
                    metrics.steps
                );
                println!(
                    "  path error mean {:.3} m, max {:.3} m; final error {:.3} m; heading error {:.1} deg",
                    metrics.mean_path_error_m,
                    metrics.max_path_error_m,
                    metrics.final_error_m,
                    metrics.mean_heading_error_deg
                );
                println!(
                    "  root jump between steps mean {:.3} m, max {:.3} m",
                    metrics.mean_seam_jump_m, metrics.max_seam_jump_m
                );
                println!(
                    "  coverage {:.2}, reached {:.0}% of the path; planned in {:.2} ms",
                    metrics.coverage,
                    100.0 * metrics.reached_fraction,
                    metrics.runtime_ms
                );
                for w in &metrics.warnings {
                    eprintln!("warning: {w}");
                }
                for (what, file) in [("plan", &out), ("figure", &plot)] {
                    if let Some(file) = file {
                        println!("{what} written to {}", file.display());
                    }
                }
            }
        }
        #[cfg(feature = "render")]
        Command::Render { args, read } => render_cmd::run(args, |inputs| library_from_inputs(inputs, &read))?,
        #[cfg(feature = "render")]
        Command::Walk { args, read } => render_cmd::walk(args, |inputs| library_from_inputs(inputs, &read))?,
        #[cfg(feature = "render")]
        Command::View { library, path, character, bone_map, empty, script, read } => {
            // Read first: a typo in the script is an error before any loading or a window.
            let script = footfall::app::script::parse(script.as_deref().unwrap_or_default())?;
            let path = PathFile::resolve(&path)?;
            // Mirrored steps are appended, so the library serves every planner the viewer offers.
            let (built, notes) = prepare_library(library_from_inputs(&library, &read)?, Method::BEST);
            notes.iter().for_each(|n| eprintln!("note: {n}"));
            let assets = footfall::assets::current();
            // The data-set panel lists the bundled sets even when --library names others; none where there are none.
            let mocap = if library.is_empty() { assets.mocap()? } else { assets.mocap().unwrap_or_default() };
            let setup = footfall::app::sources::LibrarySetup::discover(&mocap, &library, read.build_options());
            let character_file = match character {
                Some(file) => file,
                None => assets.character()?,
            };
            let loaded = footfall::assets::load_character(&character_file).map_err(Error::from)?;
            let map = footfall::walk::retarget::character_map(&loaded, bone_map.as_deref())?;
            let shown = if empty { &[][..] } else { path.points() };
            let points = shown.iter().map(|p| p.position).collect();
            let times_s = shown.iter().map(|p| p.time_s - path.start_s()).collect();
            let inputs = footfall::app::viewer::ViewerInputs {
                library: std::sync::Arc::new(built),
                setup,
                character: std::sync::Arc::new(loaded),
                character_file,
                map,
                bundled_characters: footfall::app::sources::bundled_characters(&assets.characters()),
                points,
                times_s,
                script,
            };
            footfall::app::window::run(inputs)?;
        }
        Command::Evaluate { mocap, out_dir, methods, character, read } => {
            let mocap = match mocap {
                Some(m) => m,
                None => default_mocap()?,
            };
            let libraries = dataset_libraries(&mocap, &read)?;
            let paths: Vec<footfall::planning::path::Path> =
                footfall::planning::path::BUILTIN_NAMES.iter().filter_map(|n| PathFile::builtin(n)).collect();
            let character = match character {
                Some(file) => file,
                None => footfall::assets::current().character()?,
            };
            let character = footfall::assets::load_character(&character)?;
            let map = footfall::walk::retarget::character_map(&character, None)?;
            std::fs::create_dir_all(&out_dir).map_err(|e| Error::write(&out_dir, &e))?;
            let rows =
                footfall::studies::evaluation::run(&libraries, &paths, &methods, &character, &map, Some(&out_dir))?;
            let table = footfall::studies::evaluation::table(&rows);
            footfall::files::write_atomically(&out_dir.join("table.md"), table.as_bytes())?;
            print!("{table}");
            println!("{} rows written to {}", rows.len(), out_dir.join("table.md").display());
        }
        Command::Resynth {
            mocap,
            out_dir,
            method,
            control,
            character,
            trim_to_steps,
            smooth_s,
            adapt_scale,
            plot,
            json,
            read,
        } => {
            let mocap = match mocap {
                Some(m) => m,
                None => default_mocap()?,
            };
            let options = footfall::studies::resynth::ResynthOptions {
                method,
                spacing: control,
                load: read.build_options().load,
                trim_to_steps,
                smooth_s,
                beam: (adapt_scale != 1.0).then(|| footfall::studies::resynth::scaled_limits(adapt_scale)),
                ..Default::default()
            };
            run_resynth(&mocap, &out_dir, options, character, &plot, json, &read)?;
        }
        Command::Experiment { mocap, out_dir, method, read } => {
            let mocap = match mocap {
                Some(m) => m,
                None => default_mocap()?,
            };
            let libraries = dataset_libraries(&mocap, &read)?;
            let paths: Vec<footfall::planning::path::Path> =
                ["line", "spiral", "long"].iter().filter_map(|n| PathFile::builtin(n)).collect();
            std::fs::create_dir_all(&out_dir).map_err(|e| Error::write(&out_dir, &e))?;
            let rows = footfall::studies::experiment::run(&libraries, &paths, method, Some(&out_dir))?;
            let table = footfall::studies::experiment::table(&rows);
            footfall::files::write_atomically(&out_dir.join("table.md"), table.as_bytes())?;
            print!("{table}");
            println!("table and {} figures written to {}", rows.len(), out_dir.display());
        }
    }
    Ok(())
}

/// `footfall resynth`: every capture under `mocap` resynthesized leave-one-out; tables and figures into `out_dir`.
fn run_resynth(
    mocap: &Path,
    out_dir: &Path,
    options: footfall::studies::resynth::ResynthOptions,
    character: Option<PathBuf>,
    extra_plots: &[String],
    json: bool,
    read: &ReadArgs,
) -> anyhow::Result<()> {
    use footfall::studies::resynth;
    let started = std::time::Instant::now();
    let (library, _) = build_library(&[mocap.to_path_buf()], read)?;
    let character = match character {
        Some(file) => file,
        None => footfall::assets::current().character()?,
    };
    let character = footfall::assets::load_character(&character)?;
    let map = footfall::walk::retarget::character_map(&character, None)?;
    let results = resynth::run(&library, None, &options, &character, &map)?;
    std::fs::create_dir_all(out_dir).map_err(|e| Error::write(out_dir, &e))?;
    let stem = |r: &resynth::CaptureResult| r.file.file_stem().map(|s| s.to_string_lossy().into_owned());
    let mut cases: Vec<(String, usize)> = Vec::new();
    if let Some((median, worst)) = resynth::figure_cases(&results) {
        cases.extend([("median".to_string(), median), ("worst".to_string(), worst)]);
    }
    for name in extra_plots {
        let i = results
            .iter()
            .position(|r| stem(r).as_deref() == Some(name.as_str()))
            .ok_or_else(|| Error::input(mocap, format!("no capture named '{name}' to plot; expected a file stem")))?;
        cases.push((name.clone(), i));
    }
    let mut figures = Vec::new();
    {
        for (label, i) in cases {
            let r = &results[i];
            let file = out_dir.join(format!("resynth-{label}.png"));
            let prefix = if label == "median" || label == "worst" { format!("{label}: ") } else { String::new() };
            let caption = format!(
                "{prefix}{}/{}, root error mean {:.3} m, max {:.3} m, steps planned {} / captured {}",
                r.dataset,
                r.file.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default(),
                r.scores.root_mean_error_m,
                r.scores.root_max_error_m,
                r.planned_steps,
                r.captured_steps
            );
            resynth::plot_case(r, &caption, &file)?;
            let what = if label == "median" || label == "worst" {
                format!("The {label} capture by root mean error")
            } else {
                label.clone()
            };
            figures.push((what, file));
        }
    }
    let settings = format!(
        "{} captures, method `{}`, control points {}{}{}{}, stitched onto {}; {:.1} s in all.",
        results.len(),
        options.method.name(),
        options.spacing.describe(),
        if options.trim_to_steps { ", trimmed to the captured steps" } else { "" },
        if options.smooth_s > 0.0 { format!(", track averaged over {} s", options.smooth_s) } else { String::new() },
        if options.beam.is_some() { ", adaptation limits scaled" } else { "" },
        character.path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default(),
        started.elapsed().as_secs_f64()
    );
    let links: Vec<(String, String)> = figures
        .iter()
        .map(|(label, f)| (label.clone(), f.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default()))
        .collect();
    let text = resynth::document(&results, &settings, &links);
    let doc = out_dir.join("resynth.md");
    footfall::files::write_atomically(&doc, text.as_bytes())?;
    let note = format!("{settings}\nwritten to {}\n", doc.display());
    if json {
        let (datasets, overall) = resynth::summarise(&results);
        let value = serde_json::json!({"overall": overall, "datasets": datasets, "captures": results});
        println!("{}", serde_json::to_string_pretty(&value)?);
        eprint!("{note}");
    } else {
        print!("{}\n{note}", resynth::table(&results).0);
    }
    Ok(())
}

/// Mesa's Vulkan and EGL drivers complain on stderr when `XDG_RUNTIME_DIR` is unset (as in CI and containers):
/// point it at a private folder first.
fn ensure_runtime_dir() {
    if std::env::var_os("XDG_RUNTIME_DIR").is_some() {
        return;
    }
    let dir = std::env::temp_dir().join("footfall-runtime");
    if std::fs::create_dir_all(&dir).is_ok() {
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let _ = std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700));
        }
        // SAFETY: called first thing in main, before any other thread exists to read the environment.
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", &dir) };
    }
}

fn main() -> ExitCode {
    ensure_runtime_dir();
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // One line: the library errors already name file, line and problem.
            let message = format!("{e:#}").replace('\n', " ");
            eprintln!("error: {message}");
            let bad_input = e.downcast_ref::<Error>().is_some_and(Error::is_bad_input);
            ExitCode::from(if bad_input { 2 } else { 1 })
        }
    }
}
