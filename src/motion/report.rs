//! Per-file, per-data-set and overall step statistics of a library, as `footfall extract` prints them.

use std::fmt;

use serde::{Serialize, Serializer};

use crate::motion::feet::Side;
use crate::motion::library::Library;
use crate::motion::steps::Step;
use crate::motion::warning::Warning;

/// Statistics of one capture file.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FileReport {
    /// The file.
    pub path: String,
    /// Its data set (folder).
    pub dataset: String,
    /// Frames in the file.
    pub frames: usize,
    /// Frames per second.
    pub fps: f32,
    /// Length of the file, s.
    pub duration_s: f32,
    /// Unit the file was read in.
    pub units: String,
    /// True if the unit was inferred from the skeleton.
    pub units_inferred: bool,
    /// Frames dropped as jumps.
    pub dropped_frames: usize,
    /// Steps with the left foot swinging.
    pub steps_left: usize,
    /// Steps with the right foot swinging.
    pub steps_right: usize,
    /// Mean distance from support foot to landing swing foot, m.
    pub mean_step_length_m: f32,
    /// Mean step duration, s.
    pub mean_step_duration_s: f32,
    /// Warnings raised while reading, as their words (the caller's hint included) in JSON.
    pub warnings: Vec<ReportedWarning>,
}

/// A warning as a report shows it: the library's words, then what the caller adds to them (a command line names the
/// flag that helps; the library knows no flags).
#[derive(Clone, Debug, PartialEq)]
pub struct ReportedWarning {
    /// What reading the file found.
    pub warning: Warning,
    /// Appended to the warning's words, its own separator first.
    pub hint: Option<String>,
}

impl fmt::Display for ReportedWarning {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "{}{}", self.warning, self.hint.as_deref().unwrap_or_default())
    }
}

impl Serialize for ReportedWarning {
    /// As its words: a script that shows a report's warnings shows what the text report and stderr say.
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

/// Totals of one data set.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DatasetReport {
    /// Folder name.
    pub name: String,
    /// Files in it.
    pub files: usize,
    /// Steps with the left foot swinging.
    pub steps_left: usize,
    /// Steps with the right foot swinging.
    pub steps_right: usize,
    /// All steps.
    pub steps: usize,
    /// Steps off a standstill ([`Step::starts_from_rest`]).
    pub start_steps: usize,
    /// Steps into a standstill ([`Step::ends_at_rest`]).
    pub stop_steps: usize,
    /// Mean step length, m.
    pub mean_step_length_m: f32,
    /// Mean step duration, s.
    pub mean_step_duration_s: f32,
}

/// The whole report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ExtractReport {
    /// One entry per file, in build order.
    pub files: Vec<FileReport>,
    /// One entry per data set, in order of first appearance.
    pub datasets: Vec<DatasetReport>,
    /// Steps with the left foot swinging.
    pub steps_left: usize,
    /// Steps with the right foot swinging.
    pub steps_right: usize,
    /// All steps.
    pub total_steps: usize,
    /// Steps off a standstill.
    pub start_steps: usize,
    /// Steps into a standstill.
    pub stop_steps: usize,
    /// Files that were skipped as unreadable, with their errors.
    pub skipped: Vec<String>,
}

fn means<'a>(steps: impl Iterator<Item = &'a Step>) -> (f32, f32, usize, usize) {
    let (mut length, mut duration, mut left, mut right) = (0.0, 0.0, 0, 0);
    for s in steps {
        length += s.length_m();
        duration += s.duration_s();
        match s.swing {
            Side::Left => left += 1,
            Side::Right => right += 1,
        }
    }
    let n = (left + right).max(1) as f32;
    (length / n, duration / n, left, right)
}

fn starts_and_stops<'a>(steps: impl Iterator<Item = &'a Step>) -> (usize, usize) {
    steps.fold((0, 0), |(a, b), s| (a + usize::from(s.starts_from_rest), b + usize::from(s.ends_at_rest)))
}

impl ExtractReport {
    /// Summarises a library; `hint` gives what to add to each warning's words, where the caller has something.
    pub fn new(library: &Library, skipped: Vec<String>, hint: &dyn Fn(&Warning) -> Option<String>) -> Self {
        let files: Vec<FileReport> = library
            .sources
            .iter()
            .enumerate()
            .map(|(i, src)| {
                let (mean_step_length_m, mean_step_duration_s, steps_left, steps_right) = means(library.steps_of(i));
                FileReport {
                    path: src.path.display().to_string(),
                    dataset: src.dataset.clone(),
                    frames: src.frames,
                    fps: src.fps,
                    duration_s: src.frames as f32 / src.fps,
                    units: src.units.name().into(),
                    units_inferred: src.units_inferred,
                    dropped_frames: src.dropped_frames,
                    steps_left,
                    steps_right,
                    mean_step_length_m,
                    mean_step_duration_s,
                    warnings: src
                        .warnings
                        .iter()
                        .map(|w| ReportedWarning { warning: w.clone(), hint: hint(w) })
                        .collect(),
                }
            })
            .collect();
        let mut names: Vec<String> = Vec::new();
        for s in &library.sources {
            if !names.contains(&s.dataset) {
                names.push(s.dataset.clone());
            }
        }
        let datasets = names
            .into_iter()
            .map(|name| {
                let in_set = |step: &&Step| library.sources[step.source].dataset == name;
                let (mean_step_length_m, mean_step_duration_s, steps_left, steps_right) =
                    means(library.steps.iter().filter(in_set));
                let (start_steps, stop_steps) = starts_and_stops(library.steps.iter().filter(in_set));
                DatasetReport {
                    files: library.sources.iter().filter(|s| s.dataset == name).count(),
                    name,
                    steps_left,
                    steps_right,
                    steps: steps_left + steps_right,
                    start_steps,
                    stop_steps,
                    mean_step_length_m,
                    mean_step_duration_s,
                }
            })
            .collect();
        let (steps_left, steps_right) = (library.count(Side::Left), library.count(Side::Right));
        let (start_steps, stop_steps) = starts_and_stops(library.steps.iter());
        Self {
            files,
            datasets,
            steps_left,
            steps_right,
            total_steps: steps_left + steps_right,
            start_steps,
            stop_steps,
            skipped,
        }
    }

    /// A plain-text table.
    pub fn to_text(&self) -> String {
        use std::fmt::Write;
        let mut out = String::new();
        let _ = writeln!(
            out,
            "{:<44} {:>6} {:>4} {:>6} {:>5} {:>4} {:>4} {:>4} {:>7} {:>7}",
            "file", "frames", "fps", "dur_s", "units", "drop", "L", "R", "len_m", "step_s"
        );
        for f in &self.files {
            let name = std::path::Path::new(&f.path).file_name().map_or(f.path.clone(), |n| n.to_string_lossy().into());
            let name = format!("{}/{}", f.dataset, name);
            let _ = writeln!(
                out,
                "{:<44} {:>6} {:>4.0} {:>6.2} {:>5} {:>4} {:>4} {:>4} {:>7.3} {:>7.3}",
                name,
                f.frames,
                f.fps,
                f.duration_s,
                f.units,
                f.dropped_frames,
                f.steps_left,
                f.steps_right,
                f.mean_step_length_m,
                f.mean_step_duration_s
            );
            for w in &f.warnings {
                let _ = writeln!(out, "    warning: {w}");
            }
        }
        let _ = writeln!(out);
        let _ = writeln!(
            out,
            "{:<12} {:>5} {:>6} {:>4} {:>4} {:>5} {:>5} {:>7} {:>7}",
            "dataset", "files", "steps", "L", "R", "start", "stop", "len_m", "step_s"
        );
        for d in &self.datasets {
            let _ = writeln!(
                out,
                "{:<12} {:>5} {:>6} {:>4} {:>4} {:>5} {:>5} {:>7.3} {:>7.3}",
                d.name,
                d.files,
                d.steps,
                d.steps_left,
                d.steps_right,
                d.start_steps,
                d.stop_steps,
                d.mean_step_length_m,
                d.mean_step_duration_s
            );
        }
        let _ = writeln!(
            out,
            "total: {} steps ({} left swing, {} right swing; {} from rest, {} to rest)",
            self.total_steps, self.steps_left, self.steps_right, self.start_steps, self.stop_steps
        );
        for s in &self.skipped {
            let _ = writeln!(out, "skipped: {s}");
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_reported_warning_carries_the_callers_hint_after_the_words() {
        #[derive(Serialize)]
        struct Report {
            warnings: Vec<ReportedWarning>,
        }
        let said = |warning, hint: Option<&str>| ReportedWarning { warning, hint: hint.map(Into::into) };
        let report = Report {
            warnings: vec![
                said(Warning::ReadAsZUp, Some(" (try this)")),
                said(Warning::DroppedFrames { count: 2, first: 7 }, None),
            ],
        };
        assert_eq!(
            serde_json::to_string(&report).expect("JSON"),
            r#"{"warnings":["read as Z up: its legs point along -Z (try this)","dropped 2 frame(s) where the pelvis jumps (first: frame 7)"]}"#
        );
    }
}
