//! The report's experiment (section 3.2): every data set fitted to every built-in path, as one table and one figure
//! per pair.

use std::fmt::Write as _;
use std::path::{Path as FsPath, PathBuf};

use crate::Error;
use crate::motion::library::Library;
use crate::planning::Method;
use crate::planning::metrics::PlanMetrics;
use crate::planning::path::Path;
use crate::session::{Note, Planned, Session};

/// One data set fitted to one path.
#[derive(Clone, Debug)]
pub struct Row {
    /// Data set name.
    pub dataset: String,
    /// Steps in its library.
    pub library_steps: usize,
    /// Path name.
    pub path: String,
    /// The plan's scores.
    pub metrics: PlanMetrics,
    /// Its figure, if one was drawn.
    pub figure: Option<PathBuf>,
}

/// Runs every `(name, library)` against every path; draws `{dataset}-{path}.png` into `figures` when given. The
/// libraries are planned as they are (the report's greedy fit uses no mirror image).
pub fn run(
    libraries: &[(String, Library)],
    paths: &[Path],
    method: Method,
    figures: Option<&FsPath>,
    notes: &mut dyn FnMut(Note),
) -> Result<Vec<Row>, Error> {
    let mut rows = Vec::new();
    for (dataset, library) in libraries {
        for path in paths {
            let Planned { plan, metrics } = Session::new(library, path, method).plan(notes)?;
            let figure = match figures {
                Some(dir) => {
                    let file = dir.join(format!("{dataset}-{}.png", path.name()));
                    let caption = format!(
                        "{dataset} ({} steps) on {}: {} steps, mean error {:.2} m",
                        library.steps.len(),
                        path.name(),
                        metrics.steps,
                        metrics.mean_path_error_m
                    );
                    crate::plot::plot_fit(path, &plan, &caption, &file)?;
                    Some(file)
                }
                None => None,
            };
            rows.push(Row {
                dataset: dataset.clone(),
                library_steps: library.steps.len(),
                path: path.name().into(),
                metrics,
                figure,
            });
        }
    }
    Ok(rows)
}

/// The rows as a Markdown table.
pub fn table(rows: &[Row]) -> String {
    let mut out = String::from(
        "| data set | library steps | path | steps | mean error (m) | max error (m) | final error (m) | heading \
         error (deg) | seam jump mean / max (m) | coverage | reached | runtime (ms) |\n\
         |---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for r in rows {
        let m = &r.metrics;
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {:.3} | {:.3} | {:.3} | {:.1} | {:.2} / {:.2} | {:.2} | {:.0}% | {:.2} |",
            r.dataset,
            r.library_steps,
            r.path,
            m.steps,
            m.mean_path_error_m,
            m.max_path_error_m,
            m.final_error_m,
            m.mean_heading_error_deg,
            m.mean_seam_jump_m,
            m.max_seam_jump_m,
            m.coverage,
            100.0 * m.reached_fraction,
            m.runtime_ms
        );
    }
    out
}
