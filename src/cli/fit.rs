//! `footfall fit`: plan a path with library steps and score the plan.

use std::fmt;
use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use footfall::motion::steps::Gait;
use footfall::planning::Method;
use footfall::planning::gait::{gait_changes, gait_counts};
use footfall::planning::metrics::PlanMetrics;
use footfall::planning::path::Path;
use footfall::session::{Planned, Session, prepare};

use super::{LibraryArgs, ReadArgs, path_help, print_note, resolve_path};

/// Options of `footfall fit`.
#[derive(Args)]
pub struct FitArgs {
    #[command(flatten)]
    pub library: LibraryArgs,
    #[arg(long, default_value = "line", help = path_help())]
    pub path: String,
    /// Planner.
    #[arg(long, default_value = "best", value_parser = super::methods())]
    pub method: Method,
    /// Save the plan as JSON.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Draw the plan over the path as PNG (the report's Figures 3-5).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Print the metrics as JSON instead of text.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub read: ReadArgs,
}

/// A plan's scores as `fit` prints them: four lines, and a fifth for a path that asks where the feet go.
pub struct PlanReport<'a> {
    /// The scores.
    pub metrics: &'a PlanMetrics,
    /// The path planned.
    pub path: &'a Path,
    /// Steps the planner chose from.
    pub library_steps: usize,
}

impl fmt::Display for PlanReport<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (m, path) = (self.metrics, self.path);
        writeln!(
            f,
            "{} on {} ({:.1} s, {:.1} m) with {} library steps: {} step{}",
            m.method,
            path.name(),
            path.duration_s(),
            path.length_m(),
            self.library_steps,
            m.steps,
            if m.steps == 1 { "" } else { "s" }
        )?;
        writeln!(
            f,
            "  path error mean {:.3} m, max {:.3} m; final error {:.3} m; heading error {:.1} deg",
            m.mean_path_error_m, m.max_path_error_m, m.final_error_m, m.mean_heading_error_deg
        )?;
        if m.mean_seam_jump_m.is_finite() {
            writeln!(f, "  root jump between steps mean {:.3} m, max {:.3} m", m.mean_seam_jump_m, m.max_seam_jump_m)?;
        } else {
            // One step has no seam: NaN said nothing (the JSON says null).
            writeln!(f, "  root jump between steps: none, one step")?;
        }
        writeln!(
            f,
            "  coverage {:.2}, reached {:.0}% of the path; planned in {:.2} ms",
            m.coverage,
            100.0 * m.reached_fraction,
            m.runtime_ms
        )?;
        let mut asked = Vec::new();
        if let Some(n) = m.keep_out_violations {
            asked.push(format!("{n} footprints on keep-out ground"));
        }
        if let Some(e) = m.max_stone_error_m {
            asked.push(format!("stones missed by up to {e:.3} m"));
        }
        if let Some(e) = m.start_stance_error_m {
            asked.push(format!("start stance off by {e:.3} m"));
        }
        if let Some(e) = m.final_stance_error_m {
            asked.push(format!("final stance off by {e:.3} m"));
        }
        if let Some(e) = m.final_facing_error_deg {
            asked.push(format!("final facing off by {e:.1} deg"));
        }
        if let Some(e) = m.mean_facing_error_deg {
            asked.push(format!("facing error mean {e:.1} deg"));
        }
        if asked.is_empty() { Ok(()) } else { writeln!(f, "  {}", asked.join("; ")) }
    }
}

/// Runs `footfall fit`.
pub fn run(args: FitArgs) -> anyhow::Result<()> {
    super::check_outputs(&[("--out", args.out.as_deref()), ("--plot", args.plot.as_deref())])?;
    super::check_format("--plot", args.plot.as_deref(), "PNG", "png")?;
    // The path first: a typo in it is reported before any capture is read.
    let path = resolve_path(&args.path)?;
    let library = prepare(args.library.load_for(&args.read, &path)?, args.method, &mut print_note);
    let Planned { plan, metrics } = Session::new(&library, &path, args.method).plan(&mut print_note)?;
    if let Some(out) = &args.out {
        plan.save(out)?;
    }
    if let Some(plot) = &args.plot {
        let caption = format!(
            "{} on {}: {} steps, mean error {:.2} m",
            args.method.name(),
            path.name(),
            metrics.steps,
            metrics.mean_path_error_m
        );
        footfall::plot::plot_fit(&path, &plan, &caption, plot)?;
    }
    // Where the library runs as well as walks, how the plan mixes the two (issue 31); a walking library's report is
    // as before.
    let runs = library.steps.iter().any(|s| s.gait == Gait::Run);
    let gaits = runs.then(|| {
        let [walk, run] = gait_counts(&plan, &library);
        (walk, run, gait_changes(&plan, &library))
    });
    if args.json {
        let mut json = serde_json::to_string_pretty(&metrics).context("encoding the metrics")?;
        // Appended after the metrics' own keys, which keep their order and number formatting.
        if let Some((walk, run, changes)) = gaits
            && json.ends_with('}')
        {
            json.pop();
            let json_end = json.trim_end().len();
            json.truncate(json_end);
            json.push_str(&format!(
                ",\n  \"walk_steps\": {walk},\n  \"run_steps\": {run},\n  \"gait_changes\": {changes}\n}}"
            ));
        }
        println!("{json}");
    } else {
        print!("{}", PlanReport { metrics: &metrics, path: &path, library_steps: library.steps.len() });
        if let Some((walk, run, changes)) = gaits {
            println!("gaits: {walk} walking and {run} running steps, {changes} change(s) of gait");
        }
        for w in &metrics.warnings {
            eprintln!("warning: {w}");
        }
        for (what, file) in [("plan", &args.out), ("figure", &args.plot)] {
            if let Some(file) = file {
                println!("{what} written to {}", file.display());
            }
        }
    }
    Ok(())
}
