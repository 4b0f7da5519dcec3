//! `footfall experiment`: the report's experiment, every data set on the report's three paths.

use std::path::PathBuf;

use clap::Args;
use footfall::Error;
use footfall::planning::Method;
use footfall::planning::path::{Path, PathFile};
use footfall::studies::experiment;

use super::{ReadArgs, dataset_libraries, mocap_or_default, print_note};

/// The paths of the report's experiment (the later built-ins are the evaluation's).
const PATHS: [&str; 3] = ["line", "spiral", "long"];

/// Options of `footfall experiment`.
#[derive(Args)]
pub struct ExperimentArgs {
    /// Folder whose subfolders are the data sets.
    #[arg(long)]
    pub mocap: Option<PathBuf>,
    /// Where the table (table.md) and figures go.
    #[arg(long, default_value = "docs/experiment")]
    pub out_dir: PathBuf,
    /// Planner.
    #[arg(long, default_value = "greedy", value_parser = super::methods())]
    pub method: Method,
    #[command(flatten)]
    pub read: ReadArgs,
}

/// Runs `footfall experiment`.
pub fn run(args: ExperimentArgs) -> anyhow::Result<()> {
    let users_own = args.mocap.is_some();
    let mocap = mocap_or_default(args.mocap)?;
    let libraries = dataset_libraries(&mocap, &args.read, users_own)?;
    let paths: Vec<Path> = PATHS.iter().filter_map(|n| PathFile::builtin(n)).collect();
    let out_dir = &args.out_dir;
    std::fs::create_dir_all(out_dir).map_err(|e| Error::write(out_dir, &e))?;
    let rows = experiment::run(&libraries, &paths, args.method, Some(out_dir), &mut print_note)?;
    let table = experiment::table(&rows);
    footfall::files::write_atomically(&out_dir.join("table.md"), table.as_bytes())?;
    print!("{table}");
    println!("table and {} figures written to {}", rows.len(), out_dir.display());
    Ok(())
}
