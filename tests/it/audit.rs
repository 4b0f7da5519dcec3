//! Source audit: no `unwrap` or `expect` in the program's code outside its test modules. Errors on user data are
//! returned as `Error`s naming the file and line; an invariant that really cannot fail is written so it needs neither
//! (`unwrap_or_default`, `let … else`, a match).

use std::path::{Path, PathBuf};

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("src is readable").flatten() {
        let path = entry.path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The files of the test modules `file` declares out of line (`#[cfg(test)]`, perhaps `#[path = "…"]`, `mod name;`):
/// test code from their first line.
fn test_modules(file: &Path) -> Vec<PathBuf> {
    let text = std::fs::read_to_string(file).expect("source is UTF-8");
    let lines: Vec<&str> = text.lines().map(str::trim).collect();
    // A module's own folder: beside a mod.rs, else the folder named after the file.
    let dir = match file.file_name().and_then(|n| n.to_str()) {
        Some("mod.rs" | "lib.rs" | "main.rs") => file.parent().map(Path::to_path_buf),
        _ => file.parent().map(|p| p.join(file.file_stem().unwrap_or_default())),
    };
    let Some(dir) = dir else { return Vec::new() };
    let mut out = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        if *line != "#[cfg(test)]" {
            continue;
        }
        let (path, next) = match lines.get(i + 1).and_then(|l| l.strip_prefix("#[path = \"")) {
            Some(rest) => (rest.split('"').next().map(String::from), i + 2),
            None => (None, i + 1),
        };
        let Some(name) = lines.get(next).and_then(|l| l.strip_prefix("mod ")).and_then(|l| l.strip_suffix(';')) else {
            continue;
        };
        // `#[path]` is relative to the declaring file's folder.
        out.push(match path {
            Some(p) => file.parent().unwrap_or(Path::new("")).join(p),
            None => dir.join(format!("{name}.rs")),
        });
    }
    out
}

#[test]
fn no_unwrap_or_expect_outside_tests() {
    let mut files = Vec::new();
    rust_files(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"), &mut files);
    assert!(files.len() > 50, "found {} source files", files.len());
    let test_files: Vec<PathBuf> = files.iter().flat_map(|f| test_modules(f)).collect();
    assert!(test_files.iter().any(|f| f.ends_with("app/state/tests.rs")), "test files seen: {test_files:?}");
    let mut found = Vec::new();
    for file in files.iter().filter(|f| !test_files.contains(f)) {
        let text = std::fs::read_to_string(file).expect("source is UTF-8");
        // Test modules come last in every file here; everything after the first `#[cfg(test)]` is test code.
        let program = text.split("#[cfg(test)]").next().unwrap_or_default();
        for (i, line) in program.lines().enumerate() {
            let code = line.split("//").next().unwrap_or_default();
            if code.contains(".unwrap()") || code.contains(".expect(") {
                found.push(format!("{}:{}: {}", file.display(), i + 1, line.trim()));
            }
        }
    }
    assert!(found.is_empty(), "unwrap/expect in program code:\n{}", found.join("\n"));
}

/// The crate's layers in order: a module may use its own layer and those before it, never one after it (see
/// ARCHITECTURE.md). `error` gathers the errors of motion, planning and walk; `cli` is the binary (main.rs, cli/).
const LAYERS: [&[&str]; 12] = [
    &["files"],
    &["motion"],
    &["planning"],
    &["walk"],
    &["error"],
    &["scene"],
    &["render", "plot"],
    &["assets"],
    &["session"],
    &["studies"],
    &["app"],
    &["cli"],
];

/// The layer a source file belongs to: its first folder or file name under src/.
fn layer_of_file(rel: &Path) -> Option<&'static str> {
    let first = rel.components().next()?.as_os_str().to_str()?;
    let name = first.strip_suffix(".rs").unwrap_or(first);
    let name = if name == "main" { "cli" } else { name };
    LAYERS.iter().flat_map(|l| l.iter().copied()).find(|l| *l == name)
}

fn rank(layer: &str) -> Option<usize> {
    LAYERS.iter().position(|l| l.contains(&layer))
}

/// Every `crate::X` or `footfall::X` a file's code names (comments left out), with its line.
fn named_layers(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let code = line.split("//").next().unwrap_or_default();
        for prefix in ["crate::", "footfall::"] {
            for (at, _) in code.match_indices(prefix) {
                let before = code[..at].chars().next_back();
                if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
                    continue;
                }
                let rest = &code[at + prefix.len()..];
                let ident: String = rest.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
                if !ident.is_empty() {
                    out.push((i + 1, ident));
                }
            }
        }
    }
    out
}

/// Finds every upward use in the files under `src`: a layer naming one that comes after it.
fn upward_uses(src: &Path) -> Vec<String> {
    let mut files = Vec::new();
    rust_files(src, &mut files);
    let mut found = Vec::new();
    for file in &files {
        let rel = file.strip_prefix(src).expect("under src");
        let Some(own) = layer_of_file(rel) else { continue };
        let own_rank = rank(own).expect("a layer");
        let text = std::fs::read_to_string(file).expect("source is UTF-8");
        for (line, ident) in named_layers(&text) {
            if let Some(used) = rank(&ident)
                && used > own_rank
            {
                found.push(format!("{}:{line}: {own} uses {ident}, which comes after it", rel.display()));
            }
        }
    }
    found
}

#[test]
fn no_layer_uses_a_layer_after_it() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let unplaced: Vec<String> = files
        .iter()
        .filter_map(|f| f.strip_prefix(&src).ok())
        .filter(|rel| *rel != Path::new("lib.rs") && layer_of_file(rel).is_none())
        .map(|rel| rel.display().to_string())
        .collect();
    assert!(unplaced.is_empty(), "source files in no layer (add them to LAYERS): {unplaced:?}");
    let found = upward_uses(&src);
    assert!(found.is_empty(), "upward uses between layers:\n{}", found.join("\n"));
}

#[test]
fn the_layer_check_sees_an_upward_use() {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::create_dir_all(dir.path().join("motion")).expect("folder");
    std::fs::write(
        dir.path().join("motion/bvh.rs"),
        "use crate::files::FileError; // crate::scene in a comment is fine\nuse crate::scene::camera::OrbitCamera;\n",
    )
    .expect("write");
    std::fs::write(dir.path().join("motion/ok.rs"), "fn f() { crate::motion::ground::yaw_of(v); }\n").expect("write");
    let found = upward_uses(dir.path());
    assert_eq!(found, ["motion/bvh.rs:2: motion uses scene, which comes after it"]);
}
