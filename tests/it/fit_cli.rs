//! `footfall fit` end to end: bad paths and libraries exit 2 with one clear line; good runs print the metrics.

use std::path::PathBuf;
use std::process::{Command, Output};

use crate::common::{only_stderr_line, root};

fn footfall(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_footfall")).args(args).current_dir(root()).output().expect("runs")
}

fn stderr_of(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn each_degenerate_path_gets_its_own_error_and_exit_code_2() {
    let dir = root().join("tests/paths_bad");
    let manifest = std::fs::read_to_string(dir.join("EXPECTED.tsv")).expect("manifest");
    let mut seen = 0;
    // One small data set keeps this quick; the path is read before the library anyway.
    for line in manifest.lines().filter(|l| !l.starts_with('#') && !l.trim().is_empty()) {
        let (file, expected) = line.split_once('\t').expect("file<TAB>text");
        let path: PathBuf = dir.join(file);
        let out = footfall(&["fit", "--library", "assets/mocap/cmu-03", "--path", path.to_str().expect("utf-8")]);
        let err = stderr_of(&out);
        assert_eq!(out.status.code(), Some(2), "{file}: {err}");
        assert_eq!(err.lines().count(), 1, "{file}: one line expected, got {err}");
        assert!(err.contains(file) && err.contains(expected), "{file}: expected '{expected}', got {err}");
        seen += 1;
    }
    let files = std::fs::read_dir(&dir)
        .expect("dir")
        .filter(|e| e.as_ref().is_ok_and(|e| e.path().extension().is_some_and(|x| x == "json")))
        .count();
    assert_eq!(seen, files, "every file in tests/paths_bad is listed in EXPECTED.tsv");
}

#[test]
fn unknown_path_names_and_libraries_without_steps_exit_2() {
    let out = footfall(&["fit", "--library", "assets/mocap/cmu-03", "--path", "circle"]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        only_stderr_line(&out),
        "error: circle: no such path file, and not a built-in path (built-ins: line, spiral, long, zigzag, stopgo, \
         uturn, door, curb, puddles, stones, sidestep, backup, jog, run, walk-run-walk, sprint)"
    );
    let out = footfall(&["fit", "--library", "tests/bvh_good_tiny.bvh", "--path", "line"]);
    assert_eq!(out.status.code(), Some(2));
    // The planner says the library is empty; the command line adds the flag that decides what a step is.
    crate::common::assert_line(
        &stderr_of(&out),
        "error: the step library is empty: no captures gave any steps (check the files and --contact-speed)",
    );
    let out = footfall(&["fit", "--path", "line", "--method", "magic"]);
    assert_eq!(out.status.code(), Some(2), "usage errors exit 2");
    // A mistyped data set is named back as the folder meant.
    let out = footfall(&["fit", "--library", "assets/mocap/cmu-3"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr_of(&out));
    assert_eq!(
        only_stderr_line(&out),
        "error: assets/mocap/cmu-3: cannot read: No such file or directory (os error 2); did you mean \
         assets/mocap/cmu-03?"
    );
    // An image under another format's name.
    let out = footfall(&["fit", "--library", "assets/mocap/cmu-03", "--plot", "fit.jpg"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr_of(&out));
    assert_eq!(only_stderr_line(&out), "error: fit.jpg: --plot writes PNG: give a file ending in .png");
}

#[test]
fn fit_walks_the_line_by_default_like_render_and_walk() {
    let out = footfall(&["fit", "--library", "assets/mocap/cmu-03"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr_of(&out));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        stdout.lines().next(),
        Some("best on line (10.0 s, 10.0 m) with 10 library steps: 15 steps"),
        "{stdout}"
    );
}

#[test]
fn json_report_has_the_documented_keys_and_outputs_are_written() {
    let dir = tempfile::tempdir().expect("temp dir");
    let plan = dir.path().join("plan.json");
    let figure = dir.path().join("fit.png");
    let out = footfall(&[
        "fit",
        "--library",
        "assets/mocap/bandai",
        "--path",
        "line",
        "--json",
        "--out",
        plan.to_str().expect("utf-8"),
        "--plot",
        figure.to_str().expect("utf-8"),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr_of(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    for key in [
        "method",
        "steps",
        "mean_path_error_m",
        "max_path_error_m",
        "final_error_m",
        "mean_heading_error_deg",
        "coverage",
        "runtime_ms",
    ] {
        assert!(v.get(key).is_some(), "missing {key} in {v}");
    }
    assert_eq!(v["method"], "best", "the default planner");
    assert!(v["steps"].as_u64().is_some_and(|n| n > 10));
    let plan = footfall::planning::plan::Plan::load(&plan).expect("plan written");
    assert_eq!(plan.steps.len() as u64, v["steps"].as_u64().unwrap_or(0));
    let png = image::open(&figure).expect("figure written");
    assert_eq!((png.width(), png.height()), (820, 720));
}

/// `evaluate` and `experiment` read the user's `--mocap` one data set at a time; what reading it warned about is
/// said once, as `fit` and `walk` say it (they said nothing: a capture read in the wrong unit or with frames dropped
/// went into the tables unremarked). Subject 07's third file drops a frame where its pelvis jumps.
#[test]
fn evaluate_and_experiment_say_what_reading_the_user_s_captures_warned_about() {
    let dir = tempfile::tempdir().expect("temp dir");
    let dataset = dir.path().join("mine/walks");
    std::fs::create_dir_all(&dataset).expect("folder");
    std::fs::copy(root().join("assets/mocap/cmu-07/007_03.bvh"), dataset.join("007_03.bvh")).expect("copies");
    let mocap = dir.path().join("mine");
    let out_dir = dir.path().join("out");
    for command in ["evaluate", "experiment"] {
        let out = footfall(&[
            command,
            "--mocap",
            mocap.to_str().expect("utf-8"),
            "--out-dir",
            out_dir.to_str().expect("utf-8"),
        ]);
        let err = stderr_of(&out);
        assert_eq!(out.status.code(), Some(0), "{command}: {err}");
        let warning = format!(
            "warning: {}: dropped 1 frame(s) where the pelvis jumps (first: frame 0)",
            dataset.join("007_03.bvh").display()
        );
        let warned = err.lines().filter(|l| *l == warning).count();
        assert_eq!(warned, 1, "{command}: the warning once, got:\n{err}");
    }
}

#[test]
fn a_plan_of_one_step_reports_no_seam_rather_than_nan() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("one.json");
    std::fs::write(&path, r#"{"control_points": [{"x": 0, "z": 0, "time_s": 0}, {"x": 0.4, "z": 0, "time_s": 0.6}]}"#)
        .expect("written");
    let out = footfall(&["fit", "--path", path.to_str().expect("utf-8")]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", stderr_of(&out));
    assert!(stdout.lines().next().is_some_and(|l| l.ends_with(": 1 step")), "{stdout}");
    crate::common::assert_line(&stdout, "  root jump between steps: none, one step");
    assert!(!stdout.contains("NaN"), "{stdout}");
}
