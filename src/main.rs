//! The `footfall` command line: extract steps from captures, fit them to paths, walk a character along them and
//! draw both. Each command lives in `cli/`; this file parses, dispatches and turns failures into exit codes (2 for
//! bad input, 1 for anything else).

mod cli;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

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
    #[arg(long, global = true, value_name = "DIR", display_order = 900)]
    assets: Option<PathBuf>,
}

#[derive(Subcommand)]
enum Command {
    /// Read BVH captures, find foot contacts, and cut them into a library of steps.
    Extract(cli::extract::ExtractArgs),
    /// Draw every step's pelvis path relative to its support foot (the report's Figures 1-2).
    PlotSteps(cli::plot_steps::PlotStepsArgs),
    /// Chain library steps along a path (the report's section 3.1) and score the result.
    Fit(cli::fit::FitArgs),
    /// Draw the walk headless with the GPU renderer: a PNG frame, a sequence or a GIF.
    #[cfg(feature = "render")]
    Render(cli::render::RenderArgs),
    /// Stitch the plan onto a glTF character, measure it, and export it (GLB, BVH) or draw it (GIF).
    #[cfg_attr(
        not(feature = "render"),
        command(about = "Stitch the plan onto a glTF character, measure it, and export it (GLB, BVH)")
    )]
    Walk(cli::walk::WalkArgs),
    /// Open the interactive viewer: draw a path on the ground and watch the character walk it.
    #[cfg(feature = "render")]
    View(cli::view::ViewArgs),
    /// Compare the planners: every data set × built-in path × method, planned, stitched and scored, as one table
    /// with figures of the spiral.
    Evaluate(cli::evaluate::EvaluateArgs),
    /// Leave-one-out resynthesis: each capture's own pelvis track planned with the rest of the library, stitched
    /// and compared with the capture (root, footprints, heading, motion quality), as tables and figures.
    Resynth(cli::resynth::ResynthArgs),
    /// The report's experiment: every bundled data set on the report's paths (line, spiral, long), as a table and
    /// figures.
    Experiment(cli::experiment::ExperimentArgs),
}

fn run(cli: Cli) -> anyhow::Result<()> {
    // The core names the folder; which flag gave it is the command line's to say.
    footfall::assets::configure(cli.assets.as_deref().map(|dir| (dir, "--assets")))?;
    match cli.command {
        Command::Extract(args) => cli::extract::run(args),
        Command::PlotSteps(args) => cli::plot_steps::run(args),
        Command::Fit(args) => cli::fit::run(args),
        #[cfg(feature = "render")]
        Command::Render(args) => cli::render::run(args),
        Command::Walk(args) => cli::walk::run(args),
        #[cfg(feature = "render")]
        Command::View(args) => cli::view::run(args),
        Command::Evaluate(args) => cli::evaluate::run(args),
        Command::Resynth(args) => cli::resynth::run(args),
        Command::Experiment(args) => cli::experiment::run(args),
    }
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
            // One line: the library errors already name file, line and problem; the command line adds which of its
            // flags would help.
            let message = format!("{e:#}{}", cli::hints::hint(&e).unwrap_or_default()).replace('\n', " ");
            eprintln!("error: {message}");
            ExitCode::from(if cli::is_bad_input(&e) { 2 } else { 1 })
        }
    }
}
