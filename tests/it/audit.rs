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
    rust_files(&crate::common::root().join("src"), &mut files);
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
    let src = crate::common::root().join("src");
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

/// A source file's module path under `src` (`walk/retarget/mod.rs` → `["walk", "retarget"]`; lib.rs and main.rs are
/// the crates' roots, one tree here since the binary's modules are all under cli/).
fn module_of(rel: &Path) -> Vec<String> {
    let mut parts: Vec<String> = rel.iter().map(|p| p.to_string_lossy().into_owned()).collect();
    let last = parts.pop().unwrap_or_default();
    let stem = last.strip_suffix(".rs").unwrap_or(&last);
    if !matches!(stem, "mod" | "lib" | "main") {
        parts.push(stem.to_string());
    }
    parts
}

/// The program's code of a file: comments dropped (doc links name modules without using them) and everything from
/// the first `#[cfg(test)]` on left out (test modules come last, and their `super::*` is no dependency).
fn program_code(text: &str) -> String {
    let program = text.split("#[cfg(test)]").next().unwrap_or_default();
    program.lines().map(|l| l.split("//").next().unwrap_or_default()).collect::<Vec<_>>().join("\n")
}

/// Every path a `use` item's tree names, in full (`a::{b, c::{d, e}}` → `a::b`, `a::c::d`, `a::c::e`), with
/// whether the item is a re-export (`pub use`).
fn use_paths(code: &str) -> Vec<(bool, String)> {
    fn expand(prefix: &str, tree: &str, out: &mut Vec<String>) {
        let tree = tree.trim();
        let Some(open) = tree.find('{') else {
            let path = tree.split(" as ").next().unwrap_or_default().trim();
            if !path.is_empty() {
                out.push(format!("{prefix}{path}"));
            }
            return;
        };
        let head = &tree[..open];
        let inner = &tree[open + 1..tree.rfind('}').unwrap_or(tree.len())];
        let (mut depth, mut start) = (0, 0);
        let mut parts = Vec::new();
        for (i, c) in inner.char_indices() {
            match c {
                '{' => depth += 1,
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    parts.push(&inner[start..i]);
                    start = i + 1;
                }
                _ => {}
            }
        }
        parts.push(&inner[start..]);
        for part in parts {
            expand(&format!("{prefix}{head}"), part, out);
        }
    }
    let mut out = Vec::new();
    for item in code.split(';') {
        let item = item.trim();
        let Some(at) =
            item.rfind("use ").filter(|&at| item[..at].trim().is_empty() || item[..at].trim().starts_with("pub"))
        else {
            continue;
        };
        let public = item[..at].trim().starts_with("pub");
        let mut paths = Vec::new();
        expand("", &item[at + 4..], &mut paths);
        out.extend(paths.into_iter().map(|p| (public, p.replace([' ', '\n'], ""))));
    }
    out
}

/// Every `crate::…`, `footfall::…` or `super::…` path written in code outside `use` items.
fn inline_paths(code: &str) -> Vec<String> {
    let mut out = Vec::new();
    for item in code.split(';') {
        let body =
            if item.trim_start().starts_with("use ") || item.trim_start().starts_with("pub use ") { "" } else { item };
        for root in ["crate::", "footfall::", "super::"] {
            for (at, _) in body.match_indices(root) {
                if body[..at].chars().next_back().is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':') {
                    continue;
                }
                let path: String =
                    body[at..].chars().take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':').collect();
                out.push(path.trim_end_matches(':').to_string());
            }
        }
    }
    out
}

/// The file-level graph of `src`: for each file, the files whose items it names, a name re-exported by a module
/// (`pub use child::Item` in a mod.rs) followed to the file that defines it. Module declarations and re-exports are
/// not uses, nor is test code.
fn file_graph(src: &Path) -> std::collections::BTreeMap<String, std::collections::BTreeSet<String>> {
    use std::collections::{BTreeMap, BTreeSet};
    let mut files = Vec::new();
    rust_files(src, &mut files);
    // Test files a module includes from its test part (`#[cfg(test)] #[path = "steps_tests.rs"] mod tests;`).
    let mut test_files = BTreeSet::new();
    for file in &files {
        let text = std::fs::read_to_string(file).expect("UTF-8");
        let tests = text.split_once("#[cfg(test)]").map_or("", |(_, t)| t);
        for (at, _) in tests.match_indices("#[path = \"") {
            let name = tests[at + 10..].split('"').next().unwrap_or_default();
            test_files.insert(file.with_file_name(name));
        }
    }
    let mut by_module: BTreeMap<Vec<String>, String> = BTreeMap::new();
    let mut codes = BTreeMap::new();
    for file in files.iter().filter(|f| !test_files.contains(*f)) {
        let rel = file.strip_prefix(src).expect("under src");
        let name = rel.display().to_string();
        if name != "main.rs" {
            by_module.insert(module_of(rel), name.clone());
        }
        codes.insert(name, (module_of(rel), program_code(&std::fs::read_to_string(file).expect("UTF-8"))));
    }
    // A path written in module `here` → absolute segments; empty for another crate's (glam, std, …).
    let absolute = |here: &[String], path: &str| -> Vec<String> {
        let mut segs: Vec<String> = path.split("::").filter(|s| !s.is_empty()).map(str::to_string).collect();
        let mut base: Vec<String> = here.to_vec();
        match segs.first().map(String::as_str) {
            Some("crate" | "footfall") => {
                segs.remove(0);
                base.clear();
            }
            Some("super" | "self") => {
                while let Some(first) = segs.first().cloned() {
                    match first.as_str() {
                        "super" => {
                            base.pop();
                        }
                        "self" => {}
                        _ => break,
                    }
                    segs.remove(0);
                }
            }
            Some(first) => {
                // A bare path in a `use` names a child module of this one, or another crate.
                let mut child = here.to_vec();
                child.push(first.to_string());
                if !by_module.contains_key(&child) {
                    return Vec::new();
                }
            }
            None => return Vec::new(),
        }
        base.extend(segs);
        base
    };
    // Re-exports: (module, name) → the absolute path it stands for.
    let mut reexports: BTreeMap<(Vec<String>, String), Vec<String>> = BTreeMap::new();
    for (here, code) in codes.values() {
        for (public, path) in use_paths(code) {
            let abs = absolute(here, &path);
            if public && !abs.is_empty() {
                let name = path.rsplit("::").next().unwrap_or_default().to_string();
                reexports.insert((here.clone(), name), abs);
            }
        }
    }
    // The file defining what `abs` names: its longest module prefix, through re-exports.
    let defining = |abs: &[String]| -> Option<String> {
        let mut abs = abs.to_vec();
        for _ in 0..8 {
            let at = (0..=abs.len()).rev().find(|&n| by_module.contains_key(&abs[..n]))?;
            let module = abs[..at].to_vec();
            match abs.get(at).and_then(|name| reexports.get(&(module.clone(), name.clone()))) {
                Some(target) if target.as_slice() != abs.as_slice() => {
                    let mut next = target.clone();
                    next.extend_from_slice(&abs[at + 1..]);
                    abs = next;
                }
                _ => return by_module.get(&module).cloned(),
            }
        }
        None
    };
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (name, (here, code)) in &codes {
        let paths = use_paths(code).into_iter().filter(|(public, _)| !public).map(|(_, p)| p);
        let edges = graph.entry(name.clone()).or_default();
        for path in paths.chain(inline_paths(code)) {
            let abs = absolute(here, &path);
            if abs.is_empty() {
                continue;
            }
            if let Some(file) = defining(&abs).filter(|f| f != name) {
                edges.insert(file);
            }
        }
    }
    graph
}

/// The file-level cycles of `graph`: each strongly connected set of more than one file, as one cycle through it
/// (`a.rs → b.rs → a.rs`) and the whole set.
fn file_cycles(graph: &std::collections::BTreeMap<String, std::collections::BTreeSet<String>>) -> Vec<String> {
    use std::collections::BTreeSet;
    let reach = |from: &str| {
        let mut seen = BTreeSet::new();
        let mut todo = vec![from.to_string()];
        while let Some(f) = todo.pop() {
            for next in graph.get(&f).into_iter().flatten() {
                if seen.insert(next.clone()) {
                    todo.push(next.clone());
                }
            }
        }
        seen
    };
    let mut done = BTreeSet::new();
    let mut found = Vec::new();
    for file in graph.keys() {
        let from_file = reach(file);
        if done.contains(file) || !from_file.contains(file) {
            continue;
        }
        let set: BTreeSet<String> = graph
            .keys()
            .filter(|g| *g == file || (from_file.contains(*g) && reach(g).contains(file)))
            .cloned()
            .collect();
        // One cycle through the set: onwards inside it to a file not yet on the way, until back at the first.
        let mut path = vec![file.clone()];
        let mut at = file.clone();
        loop {
            let inside = graph[&at].iter().filter(|n| set.contains(*n));
            let Some(next) = inside.clone().find(|n| *n == file).or_else(|| inside.clone().find(|n| !path.contains(n)))
            else {
                break;
            };
            path.push(next.clone());
            if next == file {
                break;
            }
            at = next.clone();
        }
        found.push(format!("{} (all of: {})", path.join(" → "), set.iter().cloned().collect::<Vec<_>>().join(", ")));
        done.extend(set);
    }
    found
}

#[test]
fn no_file_level_import_cycles() {
    let graph = file_graph(&crate::common::root().join("src"));
    let cycles = file_cycles(&graph);
    assert!(cycles.is_empty(), "{} file-level import cycles:\n{}", cycles.len(), cycles.join("\n"));
}

#[test]
fn the_cycle_check_sees_a_cycle_through_a_reexport_and_names_its_files() {
    let dir = tempfile::tempdir().expect("temp dir");
    let write = |rel: &str, text: &str| {
        let path = dir.path().join(rel);
        std::fs::create_dir_all(path.parent().expect("a folder")).expect("folder");
        std::fs::write(path, text).expect("write");
    };
    write("lib.rs", "pub mod walk;\n");
    write("walk/mod.rs", "mod stitch;\nmod toes;\npub use stitch::Walk;\n// crate::walk::toes in a comment\n");
    write("walk/stitch.rs", "use crate::walk::toes::bend;\npub struct Walk;\n");
    write("walk/toes.rs", "use crate::walk::{Walk, other::X};\npub fn bend(w: &Walk) {}\n");
    write("walk/other.rs", "pub fn f() {}\n#[cfg(test)]\n#[path = \"other_tests.rs\"]\nmod t;\n");
    write("walk/other_tests.rs", "use crate::walk::toes::bend;\n");
    write("walk/inline.rs", "pub fn g() { let _ = crate::walk::stitch::Walk; super::toes::bend(); }\n");
    let graph = file_graph(dir.path());
    assert_eq!(graph["walk/toes.rs"].iter().collect::<Vec<_>>(), ["walk/other.rs", "walk/stitch.rs"], "{graph:?}");
    assert!(graph["walk/mod.rs"].is_empty(), "re-exports and declarations are no uses: {graph:?}");
    assert!(graph["walk/other.rs"].is_empty(), "test modules are left out: {graph:?}");
    assert!(!graph.contains_key("walk/other_tests.rs"), "and the test files they include: {graph:?}");
    assert_eq!(graph["walk/inline.rs"].iter().collect::<Vec<_>>(), ["walk/stitch.rs", "walk/toes.rs"], "{graph:?}");
    let cycles = file_cycles(&graph);
    assert_eq!(cycles.len(), 1, "{cycles:?}");
    assert!(cycles[0].starts_with("walk/stitch.rs → walk/toes.rs → walk/stitch.rs"), "{cycles:?}");
}

#[test]
fn clap_is_named_only_by_the_command_line() {
    let src = crate::common::root().join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let found: Vec<String> = files
        .iter()
        .filter_map(|f| f.strip_prefix(&src).ok().map(|rel| (f, rel)))
        .filter(|(_, rel)| layer_of_file(rel) != Some("cli"))
        .filter(|(f, _)| program_code(&std::fs::read_to_string(f).expect("UTF-8")).contains("clap"))
        .map(|(_, rel)| rel.display().to_string())
        .collect();
    assert!(found.is_empty(), "clap outside src/cli (the core gives FromStr and lists of names): {found:?}");
}

/// The figures README.md and ARCHITECTURE.md give that the tree itself can tell, checked against it: the layer
/// table's rows, the malformed corpus's size, the bundled captures' count and size, `walk --json`'s keys.
#[test]
fn docs_figures_are_the_trees() {
    let root = crate::common::root();
    let read = |rel: &str| std::fs::read_to_string(root.join(rel)).expect("a doc");
    let architecture = read("ARCHITECTURE.md");
    let mut rows: Vec<&str> = architecture
        .lines()
        .filter(|l| l.starts_with("| `src/"))
        .flat_map(|l| l.split(" | ").next().unwrap_or_default().split(", "))
        .filter_map(|cell| cell.trim_start_matches("| ").trim_matches('`').strip_prefix("src/"))
        .map(|name| name.trim_end_matches('/').trim_end_matches(".rs"))
        .map(|name| if name == "main" { "cli" } else { name })
        .collect();
    rows.sort_unstable();
    rows.dedup();
    let mut layers: Vec<&str> = LAYERS.iter().flat_map(|l| l.iter().copied()).collect();
    layers.sort_unstable();
    assert_eq!(rows, layers, "ARCHITECTURE.md's layer table against the audit's LAYERS");

    // The README and the pages it links to, where the figures now live.
    let mut readme = read("README.md");
    for entry in std::fs::read_dir(root.join("docs")).expect("docs/").flatten() {
        if entry.path().extension().is_some_and(|e| e == "md") {
            readme.push_str(&std::fs::read_to_string(entry.path()).expect("a doc"));
        }
    }
    let count = |dir: &Path| {
        let mut files = Vec::new();
        let mut todo = vec![dir.to_path_buf()];
        while let Some(d) = todo.pop() {
            for entry in std::fs::read_dir(&d).expect("a folder").flatten() {
                let p = entry.path();
                if p.is_dir() {
                    todo.push(p);
                } else if p.extension().is_some_and(|e| e == "bvh") {
                    files.push(std::fs::metadata(&p).expect("metadata").len());
                }
            }
        }
        (files.len(), files.iter().sum::<u64>() as f64 / 1e6)
    };
    let (bad, _) = count(&root.join("tests/bvh_bad"));
    let corpus = format!("a corpus of {bad} malformed files in `tests/bvh_bad/`");
    assert!(readme.contains(&corpus), "README.md or docs/ should say {corpus:?}");
    let (captures, mb) = count(&root.join("assets/mocap"));
    for said in [format!("the {captures} captures ({mb:.1} MB)"), format!("({captures} files, {mb:.1} MB)")] {
        assert!(readme.contains(&said), "README.md or docs/ should say {said:?} of assets/mocap");
    }

    let metrics = read("src/walk/metrics.rs");
    let fields: Vec<String> = metrics
        .split("pub struct WalkMetrics {")
        .nth(1)
        .and_then(|rest| rest.split("\n}").next())
        .unwrap_or_default()
        .lines()
        .filter_map(|l| l.trim().strip_prefix("pub ")?.split(':').next().map(|f| format!("\"{f}\"")))
        .collect();
    let keys = format!("{{{}}}", fields.join(","));
    assert!(readme.replace('\n', "").contains(&keys), "the docs' walk --json keys should be {keys}");
}
