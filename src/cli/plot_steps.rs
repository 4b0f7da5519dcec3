//! `footfall plot-steps`: every step's pelvis path relative to its support foot, as one figure.

use std::path::PathBuf;

use clap::Args;
use footfall::session::LibrarySource;

use super::{ReadArgs, load_library};

/// Options of `footfall plot-steps`.
#[derive(Args)]
pub struct PlotStepsArgs {
    /// A saved library, or BVH files or folders; default: the bundled assets/mocap.
    pub inputs: Vec<PathBuf>,
    /// PNG to write.
    #[arg(long)]
    pub out: PathBuf,
    /// Figure title (default: the data sets' names).
    #[arg(long)]
    pub title: Option<String>,
    #[command(flatten)]
    pub read: ReadArgs,
}

/// Runs `footfall plot-steps`.
pub fn run(args: PlotStepsArgs) -> anyhow::Result<()> {
    super::check_outputs(&[("--out", Some(&args.out))])?;
    super::check_format("--out", Some(&args.out), "PNG", "png")?;
    let (library, _) = load_library(&LibrarySource::of(&args.inputs)?, &args.read)?;
    footfall::plot::plot_steps(&library, args.title.as_deref(), &args.out)?;
    println!("{} steps drawn to {}", library.steps.len(), args.out.display());
    Ok(())
}
