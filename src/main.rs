//! The `footfall` command line: extract steps from captures and draw them.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use clap::{Args, Parser, Subcommand};
use footfall::core::Error;
use footfall::core::contact::ContactParams;
use footfall::core::feet::FeetOverride;
use footfall::core::library::{BuildOptions, Library};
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
    }
    Ok(())
}

fn main() -> ExitCode {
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
