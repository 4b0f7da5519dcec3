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

#[test]
fn no_unwrap_or_expect_outside_tests() {
    let mut files = Vec::new();
    rust_files(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"), &mut files);
    assert!(files.len() > 50, "found {} source files", files.len());
    let mut found = Vec::new();
    for file in &files {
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
