//! The corpus of broken characters (tests/gltf_bad/EXPECTED.tsv; most made from CesiumMan by
//! scripts/make_bad_characters.py, one change each): each is refused with one line naming the file and the mesh,
//! accessor, joint or node with its first bad element, exit code 2; weights that do not sum to 1 load with one
//! warning, renormalised.

use std::path::PathBuf;
use std::process::Command;

use footfall::walk::character::Character;

struct Case {
    file: String,
    exit: i32,
    text: String,
}

fn dir() -> PathBuf {
    crate::common::root().join("tests/gltf_bad")
}

/// The manifest's cases; every file in the folder is one.
fn cases() -> Vec<Case> {
    let manifest = std::fs::read_to_string(dir().join("EXPECTED.tsv")).expect("manifest");
    let cases: Vec<Case> = manifest
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|line| {
            let [file, exit, text] = line.splitn(3, '\t').collect::<Vec<_>>()[..] else {
                panic!("file<TAB>exit<TAB>text: {line}")
            };
            Case { file: file.into(), exit: exit.parse().expect("an exit code"), text: text.into() }
        })
        .collect();
    let files = std::fs::read_dir(dir()).expect("tests/gltf_bad").filter_map(|e| e.ok()).map(|e| e.path());
    for file in files.filter(|p| p.is_file() && p.file_name().is_some_and(|n| n != "EXPECTED.tsv")) {
        let name = file.file_name().and_then(|n| n.to_str()).expect("a name");
        assert!(cases.iter().any(|c| c.file == name), "{name} is missing from tests/gltf_bad/EXPECTED.tsv");
    }
    cases
}

#[test]
fn the_base_of_the_one_change_files_loads_cleanly() {
    let c = Character::load(&dir().join("cesium/CesiumMan.gltf")).expect("loads");
    assert!(c.warnings.is_empty(), "{:?}", c.warnings);
    assert_eq!((c.joints.len(), c.meshes.len(), c.meshes[0].positions.len()), (19, 1, 3273));
}

#[test]
fn each_broken_character_is_refused_or_repaired_as_its_manifest_says() {
    for case in cases() {
        let loaded = Character::load(&dir().join(&case.file));
        match (case.exit, loaded) {
            (2, Err(e)) => {
                let e = e.to_string();
                assert!(
                    e.contains(&case.file) && e.contains(&case.text),
                    "{}: expected '{}', got {e}",
                    case.file,
                    case.text
                );
                assert!(!e.contains('\n'), "{}: one line: {e}", case.file);
            }
            (0, Ok(c)) => {
                let matching = c.warnings.iter().filter(|w| w.to_string().contains(&case.text)).count();
                assert_eq!(matching, 1, "{}: one warning '{}' in {:?}", case.file, case.text, c.warnings);
            }
            (exit, loaded) => panic!("{}: expected exit {exit}, loaded {:?}", case.file, loaded.map(|c| c.warnings)),
        }
    }
    let file = dir().join("missing_buffer.gltf");
    let err = Character::load(&file).expect_err("missing");
    assert_eq!(
        (&err.path, err.message.as_str()),
        (&file, "cannot read glTF: No such file or directory (os error 2) (missing: missing.bin)")
    );
}

#[test]
fn weights_off_by_a_little_are_renormalised_to_the_base_s() {
    let base = Character::load(&dir().join("cesium/CesiumMan.gltf")).expect("loads");
    let scaled = Character::load(&dir().join("weights_sum_0_7.gltf")).expect("loads");
    let (a, b) = (&base.meshes[0].weights, &scaled.meshes[0].weights);
    let most = a.iter().flatten().zip(b.iter().flatten()).map(|(x, y)| (x - y).abs()).fold(0.0, f32::max);
    assert!(most < 1e-6, "weights 0.7 times the base's, renormalised, are the base's: {most} apart");
}

#[test]
fn the_cli_exits_with_the_manifest_s_code_and_one_line() {
    // `walk --print-bone-map` on a one-capture library: the character is loaded after a quick plan.
    let capture = "assets/mocap/bandai/dataset-2_walk-turn-right_normal_001.bvh";
    for case in cases() {
        let character = format!("tests/gltf_bad/{}", case.file);
        let out = Command::new(env!("CARGO_BIN_EXE_footfall"))
            .args(["walk", "--library", capture, "--method", "greedy", "--path", "line", "--print-bone-map"])
            .args(["--character", &character])
            .current_dir(crate::common::root())
            .output()
            .expect("runs");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(case.exit), "{}: {err}", case.file);
        let lead = if case.exit == 0 { "warning: " } else { "error: " };
        assert!(err.starts_with(lead) && err.contains(&case.text), "{}: expected '{}' in {err}", case.file, case.text);
        assert_eq!(err.lines().count(), 1, "{}: one line: {err}", case.file);
    }
}
