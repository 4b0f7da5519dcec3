//! Resynthesis results per data set and overall, as Markdown and JSON.

use std::fmt::Write as _;

use serde::Serialize;

use super::{CaptureResult, Phase, PhaseErrors, Scores};

/// Scores of a group of captures: the mean of each score over the captures where it was measured, except the
/// root's max error (the largest) and the step count difference (the mean absolute difference).
#[derive(Clone, Debug, Serialize)]
pub struct Group {
    /// Data set name, or "all".
    pub name: String,
    /// Captures in it.
    pub captures: usize,
    /// The group's scores.
    #[serde(flatten)]
    pub scores: Scores,
}

fn mean(values: impl Iterator<Item = f32>) -> f32 {
    let (sum, n) = values.filter(|v| v.is_finite()).fold((0.0f64, 0usize), |(s, n), v| (s + f64::from(v), n + 1));
    if n > 0 { (sum / n as f64) as f32 } else { f32::NAN }
}

fn group(name: &str, rows: &[&CaptureResult]) -> Group {
    let m = |f: fn(&Scores) -> f32| mean(rows.iter().map(|r| f(&r.scores)));
    let scores = Scores {
        root_mean_error_m: m(|s| s.root_mean_error_m),
        root_max_error_m: rows
            .iter()
            .map(|r| r.scores.root_max_error_m)
            .filter(|v| v.is_finite())
            .fold(f32::NAN, f32::max),
        footprint_error_m: m(|s| s.footprint_error_m),
        footprint_yaw_error_deg: m(|s| s.footprint_yaw_error_deg),
        footprint_time_error_s: m(|s| s.footprint_time_error_s),
        unpaired_footprints: m(|s| s.unpaired_footprints),
        step_count_difference: m(|s| s.step_count_difference.abs()),
        heading_error_deg: m(|s| s.heading_error_deg),
        stride_heading_error_deg: m(|s| s.stride_heading_error_deg),
        foot_slide_ratio: m(|s| s.foot_slide_ratio),
        accel_p99_ratio: m(|s| s.accel_p99_ratio),
        accel_p99_worst_joint_ratio: m(|s| s.accel_p99_worst_joint_ratio),
        seam_velocity_jump_ratio: m(|s| s.seam_velocity_jump_ratio),
        cadence_error_pct: m(|s| s.cadence_error_pct.abs()),
        contact_time_error_s: m(|s| s.contact_time_error_s.abs()),
        flight_time_error_s: m(|s| s.flight_time_error_s.abs()),
    };
    Group { name: name.into(), captures: rows.len(), scores }
}

/// One group per data set, in order of first appearance, and then "all".
pub fn summarise(results: &[CaptureResult]) -> (Vec<Group>, Group) {
    let mut names: Vec<&str> = Vec::new();
    for r in results {
        if !names.contains(&r.dataset.as_str()) {
            names.push(&r.dataset);
        }
    }
    let datasets =
        names.iter().map(|&n| group(n, &results.iter().filter(|r| r.dataset == n).collect::<Vec<_>>())).collect();
    (datasets, group("all", &results.iter().collect::<Vec<_>>()))
}

/// The median and the worst capture by root mean error, as indices into `results` (None when nothing was measured).
pub fn figure_cases(results: &[CaptureResult]) -> Option<(usize, usize)> {
    let mut order: Vec<usize> =
        (0..results.len()).filter(|&i| results[i].scores.root_mean_error_m.is_finite()).collect();
    order.sort_by(|&a, &b| results[a].scores.root_mean_error_m.total_cmp(&results[b].scores.root_mean_error_m));
    Some((*order.get(order.len() / 2)?, *order.last()?))
}

fn cell(v: f32, digits: usize) -> String {
    if v.is_finite() { format!("{v:.digits$}") } else { "–".into() }
}

fn row(out: &mut String, name: &str, captures: &str, s: &Scores) {
    let _ = writeln!(
        out,
        "| {name} | {captures} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
        cell(s.root_mean_error_m, 3),
        cell(s.root_max_error_m, 3),
        cell(s.footprint_error_m, 3),
        cell(s.footprint_yaw_error_deg, 1),
        cell(s.footprint_time_error_s, 2),
        cell(s.step_count_difference, 1),
        cell(s.heading_error_deg, 1),
        cell(s.stride_heading_error_deg, 1),
        cell(s.foot_slide_ratio, 2),
        cell(s.accel_p99_ratio, 2),
        cell(s.accel_p99_worst_joint_ratio, 2),
        cell(s.seam_velocity_jump_ratio, 2),
        cell(s.cadence_error_pct, 1),
        cell(s.contact_time_error_s, 3),
        cell(s.flight_time_error_s, 3),
    );
}

const HEADER: &str = "| root mean (m) | root max (m) | footprint (m) | footprint yaw (deg) | footprint time (s) | \
                      steps Δ | heading (deg) | stride heading (deg) | foot slide ratio | accel p99 ratio | worst \
                      joint accel ratio | seam velocity jump ratio | cadence Δ (%) | contact Δ (s) | flight Δ (s) |\n";
const RULE: &str = "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";

/// The per-data-set table (with "all" last) and the per-capture table.
pub fn table(results: &[CaptureResult]) -> (String, String) {
    let (datasets, all) = summarise(results);
    let mut summary = format!("| data set | captures {HEADER}{RULE}");
    for g in &datasets {
        row(&mut summary, &g.name, &g.captures.to_string(), &g.scores);
    }
    row(&mut summary, "**all**", &all.captures.to_string(), &all.scores);
    let mut captures = format!("| capture | footfalls captured / planned {HEADER}{RULE}");
    for r in results {
        let name = r.file.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        let name = format!("{}/{name}", r.dataset);
        row(&mut captures, &name, &format!("{} / {}", r.captured_footfalls, r.planned_footfalls), &r.scores);
    }
    (summary, captures)
}

/// The whole of `resynth.md`: how the figures were made, the tables, and the figures (`figures`: label and file
/// name beside the document).
pub fn document(results: &[CaptureResult], settings: &str, figures: &[(String, String)]) -> String {
    let (summary, captures) = table(results);
    let mut out = String::from(
        "# Leave-one-out resynthesis\n\n\
         Made by `footfall resynth` (do not edit by hand). Each bundled capture's pelvis ground track, with its \
         timing, is the path, starting in the stance the capture is in on its first frame (under way, its first step \
         joined part-way, where the capture begins mid-walk) and, where the capture ends mid-walk, walking on past its \
         end; it is planned with the library *minus that capture and \
         its mirror image*, stitched onto the character, and compared with the capture at the same times:\n\n\
         - **root mean / max**: ground distance of the planned root to the captured pelvis, every capture frame of its \
         longest continuous piece (a plan that stops early stands where it stopped); for a data set the mean of the \
         means and the largest maximum.\n\
         - **footprint, yaw, time**: planned footprints paired in order with the capture's own, one per contact of \
         either foot (those the file's start or end cut included: a foot down on its first frame, one that lands \
         before its last), same side, by an edit distance where an unpaired footprint costs 1 m, about a stride, so \
         one extra or missed step shifts the pairing once; mean over the pairs. Planned footprints after the \
         capture's end are left out.\n\
         - **steps Δ**: feet landing while the capture runs, planned minus captured (per data set: the mean \
         absolute difference); a step the file's start or end cuts counts where its foot lands in that time, on \
         both sides.\n\
         - **heading**: the planned body heading (the steps' own, from the hips) against the capture's from its hips; \
         **stride heading**: the same with both averaged over ±0.5 s, about a stride, so the hips' sway with each \
         step, which the plan need not match in phase, does not count.\n\
         - **motion ratios**, synthesized over the capture's own: the capture is stitched too, from its own steps in \
         their captured places, onto the same character with the same blending and foot locking, so both sides go \
         through the same pipeline. Foot slide: the height-weighted measure of `walk_metrics`. Accel p99: per \
         character joint the 99th percentile of its acceleration over frames, the median over joints of the ratio \
         (joints under 0.5 m/s² in the capture left out); worst joint: the largest of those ratios. Seam velocity \
         jump: the largest frame-to-frame change of the hips' velocity at a seam.\n\
         - **cadence, contact, flight**, the stitched walk against the capture's own stitched, from where each \
         plants its feet: contacts of either foot per second (% off), the mean time a foot is down per contact, and \
         the time with neither foot down per contact (a run's flight; about 0 in a walk), synthesized minus the \
         capture's own (per data set: the mean absolute difference).\n\n\
         A score that could not be measured is \"–\" (`null` in `--json`), never 0.\n\n",
    );
    let _ = writeln!(
        out,
        "{settings} Causes of the gap measured one by one: [resynth-causes.md](resynth-causes.md).\n\n\
         ## Per data set\n\n{summary}"
    );
    for (label, file) in figures {
        let _ = writeln!(out, "**{label}**\n\n![{label}]({file})\n");
    }
    let _ = writeln!(out, "## Where the error is\n\n{}", phase_table(results));
    let _ = writeln!(out, "## Per capture\n\n{captures}");
    for r in results.iter().filter(|r| !r.notes.is_empty()) {
        let _ = writeln!(out, "- {}: {}", r.file.display(), r.notes.join("; "));
    }
    out
}

/// Per data set and overall, each phase's share of the frames and its mean root and heading errors.
pub fn phase_table(results: &[CaptureResult]) -> String {
    let mut out = String::from(
        "Every capture frame by what the capture was doing (first match): before its first step or after its last \
         (standing, starting, stopping); its body turning faster than 30°/s; walking slower than 0.7 of its median \
         walking speed; else steady walking. Rates over ±0.25 s. Cells: share of the time, mean root error (m), \
         mean heading error (deg), weighted by time.\n\n| data set |",
    );
    for p in Phase::ALL {
        let _ = write!(out, " {} |", p.name());
    }
    out.push_str("\n|---|---:|---:|---:|---:|\n");
    let (datasets, _) = summarise(results);
    let names: Vec<String> = datasets.into_iter().map(|g| g.name).chain(["all".to_string()]).collect();
    for name in names {
        let mut sums = [PhaseErrors::default(); 4];
        for r in results.iter().filter(|r| name == "all" || r.dataset == name) {
            for (s, p) in sums.iter_mut().zip(&r.by_phase) {
                s.add(p);
            }
        }
        let total: f64 = sums.iter().map(|s| s.duration_s).sum();
        let label = if name == "all" { "**all**".to_string() } else { name };
        let _ = write!(out, "| {label} |");
        for s in &sums {
            let share = if total > 0.0 { (100.0 * s.duration_s / total) as f32 } else { f32::NAN };
            let _ = write!(
                out,
                " {}% · {} · {} |",
                cell(share, 0),
                cell(s.root_mean_m(), 3),
                cell(s.heading_mean_deg(), 1)
            );
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_unmeasured_score_is_null_in_json_and_a_dash_in_tables() {
        let scores = Scores { foot_slide_ratio: f32::NAN, ..Scores::default() };
        let value = serde_json::to_value(scores).expect("serialises");
        assert!(value["foot_slide_ratio"].is_null());
        assert_eq!(value["root_mean_error_m"], 0.0);
        assert_eq!(cell(f32::NAN, 2), "–");
    }

    #[test]
    fn a_group_mean_skips_what_was_not_measured() {
        assert_eq!(mean([1.0, f32::NAN, 3.0].into_iter()), 2.0);
        assert!(mean([f32::NAN].into_iter()).is_nan());
    }
}
