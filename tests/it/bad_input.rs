//! A corpus of malformed BVH files (tests/bvh_bad): each gives its own error, naming its line, and the CLI exits 2
//! with that error on one line of stderr.

use std::path::PathBuf;
use std::process::Command;

use footfall::motion::feet::FeetError;
use footfall::motion::take::{LoadOptions, Take};

use crate::common::{assert_line, only_stderr_line};

struct Case {
    path: PathBuf,
    line: usize,
    message: String,
}

fn corpus() -> Vec<Case> {
    let dir = crate::common::root().join("tests/bvh_bad");
    let manifest = std::fs::read_to_string(dir.join("EXPECTED.tsv")).unwrap();
    let cases: Vec<Case> = manifest
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let mut parts = l.split('\t');
            let (file, line, message) = (parts.next().unwrap(), parts.next().unwrap(), parts.next().unwrap());
            Case { path: dir.join(file), line: line.parse().unwrap(), message: message.into() }
        })
        .collect();
    // Every file in the folder is listed, so a new bad file cannot go untested.
    let files = std::fs::read_dir(&dir)
        .unwrap()
        .filter(|e| e.as_ref().unwrap().path().extension().is_some_and(|x| x == "bvh"))
        .count();
    assert_eq!(files, cases.len(), "tests/bvh_bad has files missing from EXPECTED.tsv");
    cases
}

#[test]
fn each_malformed_file_gets_its_own_error() {
    let mut messages = Vec::new();
    for case in corpus() {
        let err = Take::load(&case.path, &LoadOptions::default()).expect_err(&case.path.display().to_string());
        let text = err.to_string();
        assert!(text.contains(&case.message), "{}: got '{text}', expected '{}'", case.path.display(), case.message);
        assert!(err.is_bad_input());
        if case.line > 0 {
            let at = format!("{}:{}:", case.path.display(), case.line);
            assert!(text.starts_with(&at), "{}: got '{text}', expected it to start with '{at}'", case.path.display());
        }
        messages.push(text);
    }
    messages.sort();
    messages.dedup();
    assert_eq!(messages.len(), corpus().len(), "two files gave the same error");
}

#[test]
fn the_cli_exits_2_with_one_line() {
    for case in corpus() {
        let out = Command::new(env!("CARGO_BIN_EXE_footfall")).arg("extract").arg(&case.path).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{}", case.path.display());
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(stderr.trim_end().lines().count(), 1, "{}: {stderr}", case.path.display());
        assert!(stderr.starts_with("error: ") && stderr.contains(&case.message), "{}: {stderr}", case.path.display());
        assert!(out.stdout.is_empty());
    }
}

#[test]
fn feet_not_found_lists_candidates() {
    let path = crate::common::root().join("tests/bvh_bad/no_feet.bvh");
    let e = Take::load(&path, &LoadOptions::default()).unwrap_err();
    let candidates = "Hips, LeftUpLeg, LeftLeg, LeftPaw, RightUpLeg, RightLeg, RightPaw";
    assert!(
        matches!(&e, footfall::motion::Error::Feet { path: p, problem: FeetError::NotFound { side: "left", candidates: c } }
            if p == &path && c == candidates),
        "{e}"
    );
    // The library says what is missing; the command line adds the flag that names the joint.
    let out = Command::new(env!("CARGO_BIN_EXE_footfall")).arg("extract").arg(&path).output().unwrap();
    assert_eq!(
        only_stderr_line(&out),
        format!(
            "error: {}: no left foot joint found (expected a name like LeftFoot, LeftAnkle, L_Foot, Foot_L or foot.L); \
             candidates: {candidates}; name it with --left-foot",
            path.display()
        )
    );
    // Passed over with --skip-bad, the file's warning gets the same hint.
    let out = Command::new(env!("CARGO_BIN_EXE_footfall"))
        .args(["fit", "--skip-bad", "--library"])
        .arg(&path)
        .arg(crate::common::mocap("cmu-03"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert_line(
        &String::from_utf8_lossy(&out.stderr),
        &format!(
            "warning: skipped {}: no left foot joint found (expected a name like LeftFoot, LeftAnkle, L_Foot, Foot_L \
             or foot.L); candidates: {candidates}; name it with --left-foot",
            path.display()
        ),
    );
    // Naming the joints makes the same file load.
    let out = Command::new(env!("CARGO_BIN_EXE_footfall"))
        .args(["extract", "--left-foot", "LeftPaw", "--right-foot", "RightPaw", "--json"])
        .arg(&path)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn usage_errors_and_missing_files_exit_2() {
    let bin = env!("CARGO_BIN_EXE_footfall");
    let out = Command::new(bin).args(["extract", "--units", "furlong"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let out = Command::new(bin).args(["extract", "no/such/file.bvh"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(only_stderr_line(&out), "error: no/such/file.bvh: cannot read: No such file or directory (os error 2)");
    let out = Command::new(bin).arg("frobnicate").output().unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn a_failed_save_leaves_no_file_behind() {
    let dir = tempfile::tempdir().unwrap();
    let good = crate::common::root().join("tests/bvh_good_tiny.bvh");
    // The output's folder cannot be made (a file stands in its place): exit 1 (not the input's fault), and nothing
    // else is written anywhere.
    std::fs::write(dir.path().join("blocker"), b"").unwrap();
    let target = dir.path().join("blocker/lib.fflib");
    let out = Command::new(env!("CARGO_BIN_EXE_footfall"))
        .arg("extract")
        .arg(&good)
        .arg("--out")
        .arg(&target)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    // A bad input never replaces an existing output.
    let existing = dir.path().join("lib.fflib");
    std::fs::write(&existing, b"keep me").unwrap();
    let bad = crate::common::root().join("tests/bvh_bad/truncated.bvh");
    let out = Command::new(env!("CARGO_BIN_EXE_footfall"))
        .arg("extract")
        .arg(&bad)
        .arg("--out")
        .arg(&existing)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(std::fs::read(&existing).unwrap(), b"keep me");
}

#[test]
fn streamed_and_whole_file_reads_agree_on_every_file() {
    // `Bvh::from_path` streams the frames; `parse_bytes` parses the text at once. Same clip, or the same error.
    let root = crate::common::root();
    let mut files: Vec<std::path::PathBuf> = std::fs::read_dir(root.join("tests/bvh_bad"))
        .expect("corpus")
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "bvh"))
        .collect();
    files.push(root.join("assets/mocap/cmu-131/131_01.bvh"));
    files.push(root.join("assets/mocap/bandai/dataset-2_walk-turn-right_normal_001.bvh"));
    assert!(files.len() > 20);
    for file in files {
        let bytes = std::fs::read(&file).expect("readable");
        let whole = footfall::motion::bvh::Bvh::parse_bytes(&bytes, &file);
        let streamed = footfall::motion::bvh::Bvh::from_path(&file);
        assert_eq!(streamed, whole, "{}", file.display());
    }
}

/// What a user's odd inputs get: a file given twice (or also inside a folder given) counts once, a capture too
/// short to give steps says so and saves no library, and resynthesis of a single capture says why it cannot run.
#[test]
fn odd_inputs_say_what_they_are() {
    let bin = env!("CARGO_BIN_EXE_footfall");
    let root = crate::common::root();
    let walk = root.join("assets/mocap/bandai/dataset-2_walk_normal_001.bvh");
    let json = |args: &[&std::ffi::OsStr]| {
        let out = Command::new(bin).arg("extract").arg("--json").args(args).output().unwrap();
        assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap()
    };
    let once = json(&[walk.as_os_str()]);
    let twice = json(&[walk.as_os_str(), walk.as_os_str(), walk.parent().unwrap().as_os_str()]);
    assert_eq!(once["files"].as_array().unwrap().len(), 1);
    assert_eq!(twice["files"].as_array().unwrap().len(), 24, "the folder's 24 files, the one named twice among them");

    // Its first third of a second: one piece of motion, too short for any step.
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(&walk).unwrap();
    let (head, frames) = text.split_once("Frame Time:").unwrap();
    let (time_line, rows) = frames.split_once('\n').unwrap();
    let short: String = rows.lines().take(10).map(|l| format!("{l}\n")).collect();
    let head = head.replace(head.lines().find(|l| l.starts_with("Frames:")).unwrap(), "Frames: 10");
    let file = dir.path().join("short.bvh");
    std::fs::write(&file, format!("{head}Frame Time:{time_line}\n{short}")).unwrap();
    let report = json(&[file.as_os_str()]);
    assert_eq!(
        report["files"][0]["warnings"],
        serde_json::json!([
            "the file is 0.33 s long, shorter than the 0.5 s a piece of motion needs: no steps come from it"
        ])
    );
    // Standing still for two seconds: read, and said to give no steps because no foot lifts.
    let still: String = std::iter::repeat_n(format!("{}\n", rows.lines().next().unwrap()), 60).collect();
    let head_still = head.replace("Frames: 10", "Frames: 60");
    let file_still = dir.path().join("still.bvh");
    std::fs::write(&file_still, format!("{head_still}Frame Time:{time_line}\n{still}")).unwrap();
    // The library says no foot lifts; the command line adds the flag that sets how slow is still, in the JSON too.
    assert_eq!(
        json(&[file_still.as_os_str()])["files"][0]["warnings"],
        serde_json::json!(["no steps: neither foot lifts off (both stay slower than --contact-speed throughout)"])
    );
    let lib = dir.path().join("lib.fflib");
    let out = Command::new(bin).arg("extract").arg(&file).arg(&file_still).arg("--out").arg(&lib).output().unwrap();
    assert_eq!(out.status.code(), Some(2), "{}", String::from_utf8_lossy(&out.stderr));
    assert_line(
        &String::from_utf8_lossy(&out.stdout),
        "    warning: no steps: neither foot lifts off (both stay slower than --contact-speed throughout)",
    );
    assert_line(
        &String::from_utf8_lossy(&out.stderr),
        &format!(
            "error: {}: not saved: no capture gave any steps (each file's warnings above say why; check \
             --contact-speed)",
            lib.display()
        ),
    );
    assert!(!lib.exists());

    // Planning with one's own captures shows what reading them warned about, as extract does.
    let out =
        Command::new(bin).args(["fit", "--path", "line", "--units", "mm", "--library"]).arg(&walk).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    let in_mm = |file: &std::path::Path| {
        format!(
            "warning: {}: with the given unit mm the legs are 0.09 m long, where a person's are about 0.95 m; in cm \
             they are 0.87 m: is the unit right? (pass --units cm)",
            file.display()
        )
    };
    assert_line(&stderr, &in_mm(&walk));

    let one = dir.path().join("one");
    std::fs::create_dir(&one).unwrap();
    std::fs::copy(&walk, one.join("walk.bvh")).unwrap();
    let resynth = |extra: &[&str]| {
        let out = Command::new(bin)
            .arg("resynth")
            .args(extra)
            .arg("--mocap")
            .arg(&one)
            .arg("--out-dir")
            .arg(dir.path().join("rs"))
            .output()
            .unwrap();
        (out.status.code(), String::from_utf8_lossy(&out.stderr).into_owned())
    };
    let (code, stderr) = resynth(&[]);
    assert_eq!(code, Some(2), "{stderr}");
    assert_line(
        &stderr,
        &format!(
            "error: {}: left out, no steps remain to plan it with: each capture is planned with the others' steps, so \
             resynthesis needs at least two captures that give steps",
            one.join("walk.bvh").display()
        ),
    );
    // And resynthesis of one's own folder says what reading it warned about.
    let (_, stderr) = resynth(&["--units", "mm"]);
    assert_line(&stderr, &in_mm(&one.join("walk.bvh")));
}

/// What reading a capture warns about is the library's to say, and the flag that would change it the command line's:
/// each warning that has one carries it where the command line prints it (stderr, extract's table and its JSON).
#[test]
fn capture_warnings_name_the_flag_that_helps() {
    use footfall::motion::Warning;
    use footfall::motion::units::UpAxis;
    let bin = env!("CARGO_BIN_EXE_footfall");
    let dir = tempfile::tempdir().unwrap();
    // The tiny capture tipped forward about X: a quarter turn lays its legs along -Z, half that leaves them between.
    let tiny = std::fs::read_to_string(crate::common::root().join("tests/bvh_good_tiny.bvh")).unwrap();
    let tipped = |name: &str, degrees: f32| {
        let (head, motion) = tiny.split_once("MOTION\n").unwrap();
        let rows: String = motion
            .lines()
            .map(|l| {
                let mut values: Vec<String> = l.split_whitespace().map(String::from).collect();
                // The root's channels are X, Y, Z position then Z, X, Y rotation, and its Z rotation is 0.
                if values.len() == 24 {
                    values[4] = degrees.to_string();
                    format!("{}\n", values.join(" "))
                } else {
                    format!("{l}\n")
                }
            })
            .collect();
        let file = dir.path().join(name);
        std::fs::write(&file, format!("{head}MOTION\n{rows}")).unwrap();
        file
    };
    let (z_up, unclear) = (tipped("z_up.bvh", 90.0), tipped("unclear.bvh", 45.0));
    let y_up = tipped("y_up.bvh", 0.0);

    // The library's warnings, typed: what the lines below word.
    let warnings =
        |file: &std::path::Path, up| Take::load(file, &LoadOptions { up, ..LoadOptions::default() }).unwrap().warnings;
    assert!(warnings(&z_up, None).contains(&Warning::ReadAsZUp));
    assert!(warnings(&unclear, None).iter().any(|w| matches!(w, Warning::UpUnclear { .. })));
    assert!(warnings(&y_up, Some(UpAxis::Z)).iter().any(|w| matches!(w, Warning::LegsNotDown { up: UpAxis::Z, .. })));

    let z_up_words = "read as Z up: its legs point along -Z (--up y reads it as Y up)";
    let unclear_words = "read as Y up, though its legs point along (0.00, -0.63, -0.63) from the pelvis, not clearly \
                         down Y or Z: pass --up y or --up z to say which";
    let given_words = "read with Z up, as given, the legs point along (0.00, 0.00, 0.89) from the pelvis, not down: is \
                       the up axis right? (leave out --up to infer it from the legs)";
    let extract = |args: &[&std::ffi::OsStr]| {
        let out = Command::new(bin).arg("extract").args(args).output().unwrap();
        assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    let table = extract(&[z_up.as_os_str(), unclear.as_os_str()]);
    assert_line(&table, &format!("    warning: {z_up_words}"));
    assert_line(&table, &format!("    warning: {unclear_words}"));
    let report: serde_json::Value =
        serde_json::from_str(&extract(&["--json".as_ref(), "--up".as_ref(), "z".as_ref(), y_up.as_os_str()])).unwrap();
    let said: Vec<&str> =
        report["files"][0]["warnings"].as_array().unwrap().iter().map(|w| w.as_str().unwrap()).collect();
    assert!(said.contains(&given_words), "{said:?}");

    // Planning with one's own captures prints the same words on stderr.
    let out = Command::new(bin)
        .args(["fit", "--path", "line", "--library"])
        .arg(crate::common::mocap("cmu-03"))
        .arg(&z_up)
        .arg(&unclear)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert_line(&stderr, &format!("warning: {}: {z_up_words}", z_up.display()));
    assert_line(&stderr, &format!("warning: {}: {unclear_words}", unclear.display()));
}

#[test]
fn a_saved_library_beside_other_inputs_or_a_file_named_as_one_says_so() {
    // Both were read as BVH captures and failed on their first line ("not a text file", "expected HIERARCHY").
    let bin = env!("CARGO_BIN_EXE_footfall");
    let dir = tempfile::tempdir().unwrap();
    let lib = dir.path().join("walks.fflib");
    let capture = crate::common::mocap("bandai").join("dataset-2_walk_normal_001.bvh");
    let out = Command::new(bin).arg("extract").arg(&capture).arg("--out").arg(&lib).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let fit = |inputs: &[&std::path::Path]| {
        let out = Command::new(bin).args(["fit", "--path", "line", "--library"]).args(inputs).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{}", String::from_utf8_lossy(&out.stdout));
        crate::common::only_stderr_line(&out)
    };
    assert_eq!(
        fit(&[&lib, &capture]),
        format!(
            "error: {}: a saved library is given alone, here with 1 other input(s); to plan from it and other \
             captures, extract their captures into one library (`footfall extract DIR... --out mixed.fflib`)",
            lib.display()
        )
    );
    let fake = dir.path().join("fake.fflib");
    std::fs::write(&fake, "hello\n").unwrap();
    assert_eq!(
        fit(&[&fake]),
        format!(
            "error: {}: not a footfall library (expected a file written by `footfall extract --out`)",
            fake.display()
        )
    );
}
