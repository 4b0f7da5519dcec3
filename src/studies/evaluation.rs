//! The planners compared: every data set × every built-in path × every method, scored by the shared plan metrics
//! and, after stitching onto a character, by the walk metrics.

use std::fmt::Write as _;
use std::path::Path as FsPath;

use crate::Error;
use crate::motion::library::Library;
use crate::planning::Method;
use crate::planning::metrics::PlanMetrics;
use crate::planning::path::Path;
use crate::session::{Note, Planned, Session, prepare};
use crate::walk::character::Character;
use crate::walk::metrics::WalkMetrics;
use crate::walk::retarget::BoneMap;
use crate::walk::stitch::StitchOptions;

/// One data set, path and method.
#[derive(Clone, Debug)]
pub struct EvalRow {
    /// Data set name.
    pub dataset: String,
    /// Steps the method planned from (mirrored ones included).
    pub library_steps: usize,
    /// Path name.
    pub path: String,
    /// The plan's scores.
    pub plan: PlanMetrics,
    /// The stitched walk's scores, feet locked.
    pub walk: WalkMetrics,
}

/// Runs every method on every `(name, library)` and path; draws `spiral-{dataset}-{method}.png` into `figures`.
/// Skeletons that cannot be mirrored are left out of the notes, which would repeat them for every method that mirrors.
pub fn run(
    libraries: &[(String, Library)],
    paths: &[Path],
    methods: &[Method],
    character: &Character,
    map: &BoneMap,
    figures: Option<&FsPath>,
    notes: &mut dyn FnMut(Note),
) -> Result<Vec<EvalRow>, Error> {
    let mut rows = Vec::new();
    for (dataset, captured) in libraries {
        for &method in methods {
            let library = prepare(captured.clone(), method, &mut |_| {});
            for path in paths {
                let session = Session::new(&library, path, method);
                let (Planned { plan, metrics }, stitched) =
                    session.walk(character, map, &StitchOptions::default(), notes)?;
                if let Some(dir) = figures.filter(|_| path.name() == "spiral") {
                    let caption = format!(
                        "{dataset} on spiral, {}: {} steps, mean error {:.2} m",
                        method.name(),
                        metrics.steps,
                        metrics.mean_path_error_m
                    );
                    let file = dir.join(format!("spiral-{dataset}-{}.png", method.name()));
                    crate::plot::plot_fit(path, &plan, &caption, &file)?;
                }
                rows.push(EvalRow {
                    dataset: dataset.clone(),
                    library_steps: library.steps.len(),
                    path: path.name().into(),
                    plan: metrics,
                    walk: stitched.metrics,
                });
            }
        }
    }
    Ok(rows)
}

/// The rows as a Markdown table, grouped by path then data set.
pub fn table(rows: &[EvalRow]) -> String {
    let mut out = String::from(
        "| path | data set | method | library | steps | mean error (m) | max error (m) | final error (m) | heading \
         error (deg) | seam jump mean / max (m) | walk seam ratio | skate (mm/frame) | runtime (ms) |\n\
         |---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    let mut sorted: Vec<&EvalRow> = rows.iter().collect();
    sorted.sort_by(|a, b| (&a.path, &a.dataset).cmp(&(&b.path, &b.dataset)));
    for r in sorted {
        let (m, w) = (&r.plan, &r.walk);
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {:.3} | {:.3} | {:.3} | {:.1} | {:.3} / {:.2} | {:.2} | {:.2} | {:.1} |",
            r.path,
            r.dataset,
            m.method,
            r.library_steps,
            m.steps,
            m.mean_path_error_m,
            m.max_path_error_m,
            m.final_error_m,
            m.mean_heading_error_deg,
            m.mean_seam_jump_m,
            m.max_seam_jump_m,
            w.max_seam_jump_ratio,
            w.foot_skate_mm_per_frame,
            m.runtime_ms
        );
    }
    out
}
