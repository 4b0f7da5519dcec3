//! `footfall extract`: captures → a library of steps, reported file by file and data set by data set.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use footfall::motion::report::ExtractReport;
use footfall::session::LibrarySource;

use super::{ReadArgs, load_library};

/// Options of `footfall extract`.
#[derive(Args)]
pub struct ExtractArgs {
    /// BVH files or folders (searched recursively); default: the bundled assets/mocap.
    pub paths: Vec<PathBuf>,
    /// Save the library here (binary, versioned; conventionally *.fflib).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the report as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub read: ReadArgs,
}

/// Runs `footfall extract`.
pub fn run(args: ExtractArgs) -> anyhow::Result<()> {
    super::check_outputs(&[("--out", args.out.as_deref())])?;
    let (library, skipped) = load_library(&LibrarySource::captures(&args.paths)?, &args.read)?;
    // A script reading the JSON can show its user what the table and stderr show: the flag that helps included.
    let report = ExtractReport::new(&library, skipped, &super::hints::warning_hint);
    if let Some(out) = &args.out {
        // Saved, a library without steps would only fail later, in whatever plans with it.
        if library.steps.is_empty() {
            if args.json {
                println!("{}", serde_json::to_string_pretty(&report).context("encoding the report")?);
            } else {
                print!("{}", report.to_text());
            }
            anyhow::bail!(super::Usage::EmptyLibrary(out.clone()));
        }
        library.save(out)?;
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report).context("encoding the report")?);
    } else {
        print!("{}", report.to_text());
        if let Some(out) = &args.out {
            println!("library saved to {}", out.display());
        }
    }
    Ok(())
}
