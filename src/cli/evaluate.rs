//! `footfall evaluate`: the planners compared on every data set and walking path, planned, stitched and scored.

use std::path::PathBuf;

use clap::Args;
use footfall::Error;
use footfall::planning::Method;
use footfall::planning::path::{Path, PathFile, WALKING_NAMES};
use footfall::session::Rig;
use footfall::studies::evaluation;

use super::{ReadArgs, dataset_libraries, mocap_or_default, print_note};

/// Options of `footfall evaluate`.
#[derive(Args)]
pub struct EvaluateArgs {
    /// Folder whose subfolders are the data sets.
    #[arg(long)]
    pub mocap: Option<PathBuf>,
    /// Where the table (table.md) and figures go.
    #[arg(long, default_value = "docs/evaluation")]
    pub out_dir: PathBuf,
    /// Planners to compare.
    #[arg(long, num_args = 1.., default_values = ["greedy", "beam", "best"], value_parser = super::methods())]
    pub methods: Vec<Method>,
    /// The character the walks are stitched onto; default: the bundled CesiumMan.
    #[arg(long)]
    pub character: Option<PathBuf>,
    #[command(flatten)]
    pub read: ReadArgs,
}

/// Runs `footfall evaluate`.
pub fn run(args: EvaluateArgs) -> anyhow::Result<()> {
    let users_own = args.mocap.is_some();
    let mocap = mocap_or_default(args.mocap)?;
    let libraries = dataset_libraries(&mocap, &args.read, users_own)?;
    // The walking paths only: the courses for where the feet go are measured by their own tests, and this keeps
    // the table comparable with earlier ones.
    let paths: Vec<Path> = WALKING_NAMES.iter().filter_map(|n| PathFile::builtin(n)).collect();
    let rig = Rig::load(args.character.as_deref(), None, &mut print_note)?;
    let out_dir = &args.out_dir;
    std::fs::create_dir_all(out_dir).map_err(|e| Error::write(out_dir, &e))?;
    let rows =
        evaluation::run(&libraries, &paths, &args.methods, &rig.character, &rig.map, Some(out_dir), &mut print_note)?;
    let table = evaluation::table(&rows);
    footfall::files::write_atomically(&out_dir.join("table.md"), table.as_bytes())?;
    print!("{table}");
    println!("{} rows written to {}", rows.len(), out_dir.join("table.md").display());
    Ok(())
}
