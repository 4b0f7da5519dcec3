//! The report's experiment (section 3.2): every data set fitted to every built-in path, as one table and one figure
//! per pair.

use std::fmt::Write as _;
use std::path::{Path as FsPath, PathBuf};
use std::time::Instant;

use crate::Error;
use crate::motion::library::Library;
use crate::planning::metrics::{PlanMetrics, lag_warnings, measure};
use crate::planning::path::Path;
use crate::planning::{Method, fit};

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

/// Says on stderr, before planning, when planning will take more than a second.
pub fn warn_if_slow(library: &Library, path: &Path, method: Method) {
    let expected_s = crate::planning::estimated_runtime_s(library, path, method);
    if expected_s > 1.0 {
        eprintln!(
            "note: planning {:.0} s of path with {} steps ({}) takes about {expected_s:.0} s",
            path.duration_s(),
            library.steps.len(),
            method.name()
        );
    }
}

/// Fits `library` to `path` with `method`, timing the planner, with lag warnings filled in.
pub fn fit_and_measure(
    library: &Library,
    path: &Path,
    method: Method,
) -> Result<(crate::planning::plan::Plan, PlanMetrics), Error> {
    warn_if_slow(library, path, method);
    let start = Instant::now();
    let plan = fit(library, path, method)?;
    let runtime_ms = start.elapsed().as_secs_f64() * 1e3;
    let mut metrics = measure(&plan, path, runtime_ms);
    metrics.warnings = lag_warnings(&plan, path, library);
    Ok((plan, metrics))
}

/// Runs every `(name, library)` against every path; draws `{dataset}-{path}.png` into `figures` when given.
pub fn run(
    libraries: &[(String, Library)],
    paths: &[Path],
    method: Method,
    figures: Option<&FsPath>,
) -> Result<Vec<Row>, Error> {
    let mut rows = Vec::new();
    for (dataset, library) in libraries {
        for path in paths {
            let (plan, metrics) = fit_and_measure(library, path, method)?;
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
