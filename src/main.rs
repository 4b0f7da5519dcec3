//! The `footfall` command line: extract steps from captures, fit them to paths, and draw both.

#[cfg(feature = "render")]
mod render_cmd;

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use clap::{Args, Parser, Subcommand};
use footfall::core::Error;
use footfall::core::contact::ContactParams;
use footfall::core::feet::FeetOverride;
use footfall::core::fit::{Method, prepare_library};
use footfall::core::library::{BuildOptions, Library, list_datasets};
use footfall::core::path::PathFile;
use footfall::core::report::ExtractReport;
use footfall::core::take::LoadOptions;
use footfall::core::units::{Units, UpAxis};

#[derive(Parser)]
#[command(
    name = "footfall",
    version,
    about = "Make a character walk a drawn path with real human steps from motion capture"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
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
    /// Stitch the plan onto a glTF character, measure it, and export it (GLB) or draw it (GIF).
    #[cfg(feature = "render")]
    Walk {
        /// A saved library, or BVH files or folders; default: the bundled assets/mocap.
        #[arg(long, num_args = 1..)]
        library: Vec<PathBuf>,
        /// A built-in path (line, spiral, long) or a path JSON file.
        #[arg(long, default_value = "line")]
        path: String,
        /// Planner.
        #[arg(long, default_value = "best")]
        method: Method,
        /// A rigged glTF/GLB character; default: the bundled CesiumMan.
        #[arg(long)]
        character: Option<PathBuf>,
        /// A JSON bone map for the character (default: `<character>.bonemap.json` beside it, else found by name).
        #[arg(long)]
        bone_map: Option<PathBuf>,
        /// Write the walk as a GLB: the character with one animation.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Draw the whole walk as an animated GIF.
        #[arg(long)]
        gif: Option<PathBuf>,
        /// Write the walk as BVH on the captures' own skeleton (the library must hold one skeleton).
        #[arg(long)]
        bvh: Option<PathBuf>,
        /// Stitch without foot locking.
        #[arg(long)]
        no_lock: bool,
        /// Print the metrics as JSON.
        #[arg(long)]
        json: bool,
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

fn default_mocap() -> PathBuf {
    let here = PathBuf::from("assets/mocap");
    if here.is_dir() { here } else { Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/mocap") }
}

/// Builds a library with a progress bar on a terminal.
fn build_library(paths: &[PathBuf], read: &ReadArgs) -> Result<(Library, Vec<String>), Error> {
    let paths = if paths.is_empty() { vec![default_mocap()] } else { paths.to_vec() };
    let files = footfall::core::library::collect_bvh_files(&paths)?;
    let bar = if std::io::stderr().is_terminal() {
        indicatif::ProgressBar::new(files.len() as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} {msg}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let result = Library::build(&files, &read.build_options(), &|p: &Path| {
        bar.set_message(p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default());
        bar.inc(1);
    });
    bar.finish_and_clear();
    result
}

/// A saved library if `inputs` is one library file, else a library built from the captures.
fn library_from_inputs(inputs: &[PathBuf], read: &ReadArgs) -> Result<Library, Error> {
    match inputs {
        [one] if Library::is_library_file(one) => Library::load(one),
        _ => Ok(build_library(inputs, read)?.0),
    }
}

/// The data sets under `mocap`: each subfolder holding BVH files, by name, plus everything together as "all".
fn dataset_libraries(mocap: &Path, read: &ReadArgs) -> Result<Vec<(String, Library)>, Error> {
    let mut out = Vec::new();
    for (name, folder) in list_datasets(mocap)? {
        out.push((name, build_library(&[folder], read)?.0));
    }
    out.push(("all".to_string(), build_library(&[mocap.to_path_buf()], read)?.0));
    Ok(out)
}

fn run(cli: Cli) -> anyhow::Result<()> {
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
            let (plan, metrics) = footfall::experiment::fit_and_measure(&library, &path, method)?;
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
        Command::Walk { library, path, method, character, bone_map, out, gif, bvh, no_lock, json, read } => {
            let args =
                render_cmd::WalkArgs { library, path, method, character, bone_map, out, gif, bvh, no_lock, json };
            render_cmd::walk(args, |inputs| library_from_inputs(inputs, &read))?
        }
        #[cfg(feature = "render")]
        Command::View { library, path, character, bone_map, empty, script, read } => {
            // Read first: a typo in the script is an error before any loading or a window.
            let script = footfall::app::script::parse(script.as_deref().unwrap_or_default())?;
            let path = PathFile::resolve(&path)?;
            // Mirrored steps are appended, so the library serves every planner the viewer offers.
            let (built, notes) = prepare_library(library_from_inputs(&library, &read)?, Method::Best);
            notes.iter().for_each(|n| eprintln!("note: {n}"));
            let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets");
            let setup =
                footfall::app::sources::LibrarySetup::discover(&assets.join("mocap"), &library, read.build_options());
            let character_file = character.unwrap_or_else(|| assets.join("characters/CesiumMan.glb"));
            let loaded = footfall::core::character::Character::load(&character_file).map_err(Error::from)?;
            let map = footfall::core::retarget::character_map(&loaded, bone_map.as_deref())?;
            let shown = if empty { &[][..] } else { path.points() };
            let points = shown.iter().map(|p| p.position).collect();
            let times_s = shown.iter().map(|p| p.time_s - path.start_s()).collect();
            let inputs = footfall::app::viewer::ViewerInputs {
                library: std::sync::Arc::new(built),
                setup,
                character: std::sync::Arc::new(loaded),
                character_file,
                map,
                bundled_characters: footfall::app::sources::bundled_characters(&assets.join("characters")),
                points,
                times_s,
                script,
            };
            footfall::app::window::run(inputs)?;
        }
        Command::Evaluate { mocap, out_dir, methods, character, read } => {
            let mocap = mocap.unwrap_or_else(default_mocap);
            let libraries = dataset_libraries(&mocap, &read)?;
            let paths: Vec<footfall::core::path::Path> =
                footfall::core::path::BUILTIN_NAMES.iter().filter_map(|n| PathFile::builtin(n)).collect();
            let character = footfall::core::character::Character::load(
                &character.unwrap_or_else(|| default_mocap().join("../characters/CesiumMan.glb")),
            )?;
            let map = footfall::core::retarget::character_map(&character, None)?;
            std::fs::create_dir_all(&out_dir).map_err(|e| Error::write(&out_dir, &e))?;
            let rows = footfall::evaluation::run(&libraries, &paths, &methods, &character, &map, Some(&out_dir))?;
            let table = footfall::evaluation::table(&rows);
            footfall::core::library::write_atomically(&out_dir.join("table.md"), table.as_bytes())?;
            print!("{table}");
            println!("{} rows written to {}", rows.len(), out_dir.join("table.md").display());
        }
        Command::Experiment { mocap, out_dir, method, read } => {
            let mocap = mocap.unwrap_or_else(default_mocap);
            let libraries = dataset_libraries(&mocap, &read)?;
            let paths: Vec<footfall::core::path::Path> =
                ["line", "spiral", "long"].iter().filter_map(|n| PathFile::builtin(n)).collect();
            std::fs::create_dir_all(&out_dir).map_err(|e| Error::write(&out_dir, &e))?;
            let rows = footfall::experiment::run(&libraries, &paths, method, Some(&out_dir))?;
            let table = footfall::experiment::table(&rows);
            footfall::core::library::write_atomically(&out_dir.join("table.md"), table.as_bytes())?;
            print!("{table}");
            println!("table and {} figures written to {}", rows.len(), out_dir.display());
        }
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
