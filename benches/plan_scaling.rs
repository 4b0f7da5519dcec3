//! How planning time grows with the library and the path: `cargo bench --bench plan_scaling`.
//!
//! Methods greedy, beam and best × libraries (the bundled 403 steps; 1.6k and 3.2k steps of a large capture
//! database, read from `FOOTFALL_LARGE_LIBRARY` (a folder of BVH files or an `.fflib`), skipped with a message where
//! it is unset; the bundled library replicated with small perturbations to 10k and 30k steps) × paths (`line` 10 s,
//! `long` 60 s, a 10-minute wander). `best` plans over the library and its mirror image, as it always does; sizes
//! are counted before mirroring. Each configuration also runs with the step tree off (`shortlist 0`, every step
//! placed for every partial plan, as before the tree) where one plan takes under about ten seconds.
//!
//! Besides criterion's report, each configuration's quality (mean and max path error of its plan) and the memory of
//! the library and the planner's tables go to `target/plan_scaling.tsv`, which `scripts/plan_scaling_table.py` turns
//! into the table in docs/planning-scaling.md with the fitted slopes.

use std::io::Write;
use std::path::{Path as FsPath, PathBuf};
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use footfall::motion::library::{BuildOptions, Library};
use footfall::planning::metrics::measure;
use footfall::planning::path::{Path, PathFile};
use footfall::planning::{BeamFit, BeamOptions, GreedyFit, Method, Planner, prepare_library};
use glam::Vec2;

/// A 10-minute walk at 1.3 m/s whose heading wanders on two slow waves, with turns of up to about 60°.
fn ten_minutes() -> Path {
    let (mut at, mut points) = (Vec2::ZERO, vec![Vec2::ZERO]);
    for t in 1..=600 {
        let t = t as f32;
        let heading = 0.9 * (t / 23.0).sin() + 0.6 * (t / 9.0).sin();
        at += 1.3 * Vec2::new(heading.cos(), heading.sin());
        points.push(at);
    }
    Path::one_second_apart("ten-minutes", &points).expect("a valid path")
}

/// `library`'s steps repeated to `size`, every copy after the first scaled in space and time by up to 3 %, as
/// another walker's steps would be. The copies carry no poses: planning reads none.
fn replicated(library: &Library, size: usize) -> Library {
    let mut out = library.clone();
    let mut k = 0usize;
    while out.steps.len() < size {
        let mut step = library.steps[k % library.steps.len()].clone();
        let copy = (k / library.steps.len() + 1) as f32;
        let (space, time) =
            (1.0 + 0.03 * (copy * 0.618).fract() * 2.0 - 0.03, 1.0 + 0.03 * (copy * 0.414).fract() * 2.0 - 0.03);
        step.root.iter_mut().for_each(|r| *r *= space);
        step.swing_start.position *= space;
        step.swing_end.position *= space;
        step.frame_time_s *= time;
        step.pose_rotations.clear();
        step.pose_translations.clear();
        out.steps.push(step);
        k += 1;
    }
    out
}

/// A library of the benchmark: captured, or the bundled one copied to a size.
enum Source {
    Captured(Library),
    /// The bundled library copied to this many captured steps (mirrored after, for the methods that mirror).
    Copies(usize),
}

/// The libraries that exist here, with their names, and the bundled library.
fn libraries() -> (Library, Vec<(String, Source)>) {
    let bundled = FsPath::new(env!("CARGO_MANIFEST_DIR")).join("assets/mocap");
    let (bundled, _) = Library::build(&[bundled], &BuildOptions::default(), &|_| {}).expect("the bundled captures");
    let mut out = vec![(format!("bundled {}", bundled.steps.len()), Source::Captured(bundled.clone()))];
    match std::env::var_os("FOOTFALL_LARGE_LIBRARY").map(PathBuf::from) {
        Some(large) => {
            let large = if Library::is_library_file(&large) {
                Library::load(&large).expect("FOOTFALL_LARGE_LIBRARY reads")
            } else {
                Library::build(&[large], &BuildOptions::default(), &|_| {}).expect("FOOTFALL_LARGE_LIBRARY builds").0
            };
            // Half the database: the steps of its first half of files.
            let mut half = large.clone();
            let files = large.sources.len();
            half.steps.retain(|s| s.source < files / 2);
            out.push((format!("large half {}", half.steps.len()), Source::Captured(half)));
            out.push((format!("large {}", large.steps.len()), Source::Captured(large)));
        }
        None => eprintln!(
            "plan_scaling: FOOTFALL_LARGE_LIBRARY is unset, so the 1.6k and 3.2k rows are left out (point it at \
             ../shared/data/mocap/bandai-2-large or an .fflib extracted from it)"
        ),
    }
    for size in [10_000, 30_000] {
        out.push((format!("replicated {size}"), Source::Copies(size)));
    }
    (bundled, out)
}

/// What a library's steps hold in memory, bytes.
fn library_bytes(library: &Library) -> usize {
    library
        .steps
        .iter()
        .map(|s| {
            std::mem::size_of_val(s)
                + s.root.len() * 8
                + s.root_height_m.len() * 4
                + s.root_heading.len() * 4
                + s.pose_rotations.len() * 16
                + s.pose_translations.len() * 12
        })
        .sum()
}

fn planner<'a>(library: &'a Library, method: Method, shortlist: Option<usize>) -> Box<dyn Planner + 'a> {
    let adapted = if method == Method::BEST { BeamOptions::default() } else { BeamOptions::unadapted() };
    match (method == Method::GREEDY, shortlist) {
        (true, _) => Box::new(GreedyFit::new(library)),
        (false, Some(shortlist)) => Box::new(BeamFit::new(library, BeamOptions { shortlist, ..adapted })),
        (false, None) => Box::new(BeamFit::new(library, adapted)),
    }
}

fn bench_scaling(c: &mut Criterion) {
    let paths = [PathFile::builtin("line").expect("line"), PathFile::builtin("long").expect("long"), ten_minutes()];
    let out = FsPath::new(env!("CARGO_MANIFEST_DIR")).join("target/plan_scaling.tsv");
    // Appended to, so that a run filtered to some rows adds to the others (the table takes each row's last line).
    let fresh = !out.exists();
    let mut tsv = std::fs::OpenOptions::new().create(true).append(true).open(&out).expect("target/plan_scaling.tsv");
    if fresh {
        writeln!(
            tsv,
            "id\tmethod\tvariant\tlibrary_steps\tplanned_steps\tpath\tpath_s\tmean_m\tmax_m\tlibrary_mb\ttables_mb"
        )
        .expect("write");
    }
    let mut group = c.benchmark_group("plan_scaling");
    group.sample_size(10).warm_up_time(Duration::from_millis(300)).measurement_time(Duration::from_secs(2));
    // Criterion's filter, as a plain substring: rows it leaves out are not planned for their quality either.
    let filter = std::env::args().skip(1).find(|a| !a.starts_with('-'));
    let (bundled, sources) = libraries();
    for (name, source) in sources {
        for method in Method::all().iter().copied() {
            // Copies are made of the library as planned (mirrored for `best`): mirroring needs the poses, which
            // the copies leave out.
            let (library, captured_steps) = match &source {
                Source::Captured(captured) => (prepare_library(captured.clone(), method).0, captured.steps.len()),
                Source::Copies(size) => {
                    let planned = prepare_library(bundled.clone(), method).0;
                    let factor = planned.steps.len() / bundled.steps.len();
                    (replicated(&planned, size * factor), *size)
                }
            };
            for path in &paths {
                let variants: &[(&str, Option<usize>)] = if method == Method::GREEDY {
                    &[("", None)]
                } else if captured_steps as f32 * path.duration_s() <= 250_000.0 {
                    &[("", None), ("every step", Some(0))]
                } else {
                    &[("", None)]
                };
                for &(variant, shortlist) in variants {
                    let id = format!(
                        "{} {name}{} on {} ({:.0} s)",
                        method.name(),
                        if variant.is_empty() { String::new() } else { format!(", {variant}") },
                        path.name(),
                        path.duration_s()
                    );
                    if filter.as_ref().is_some_and(|f| !id.contains(f.as_str())) {
                        continue;
                    }
                    let plan = planner(&library, method, shortlist).plan(path).expect("a plan");
                    let metrics = measure(&plan, path, 0.0);
                    let tables = BeamFit::new(&library, BeamOptions::default()).table_bytes();
                    writeln!(
                        tsv,
                        "{id}\t{}\t{}\t{}\t{}\t{}\t{:.0}\t{:.4}\t{:.4}\t{:.1}\t{:.2}",
                        method.name(),
                        if variant.is_empty() && method != Method::GREEDY { "tree" } else { "every step" },
                        captured_steps,
                        library.steps.len(),
                        path.name(),
                        path.duration_s(),
                        metrics.mean_path_error_m,
                        metrics.max_path_error_m,
                        library_bytes(&library) as f64 / 1e6,
                        if method == Method::GREEDY { 0.0 } else { tables as f64 / 1e6 },
                    )
                    .expect("write");
                    // Built for every plan, as `footfall fit` and the viewer's refits do.
                    group.bench_function(&id, |b| {
                        b.iter(|| planner(&library, method, shortlist).plan(path).map(|p| p.steps.len()))
                    });
                }
            }
        }
    }
    group.finish();
    eprintln!("plan_scaling: quality and memory in {}", out.display());
}

criterion_group!(benches, bench_scaling);
criterion_main!(benches);
