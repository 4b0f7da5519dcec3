//! Release benchmarks of path fitting on the bundled library: `cargo bench --bench fit`.

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use footfall::motion::library::{BuildOptions, Library};
use footfall::motion::mirror::with_mirrored;
use footfall::planning::path::PathFile;
use footfall::planning::{Method, fit, prepare_library};
use footfall::walk::character::Character;
use footfall::walk::retarget::character_map;
use footfall::walk::stitch::{StitchOptions, stitch};

fn bench_greedy(c: &mut Criterion) {
    let mocap = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/mocap");
    let (library, _) = Library::build(&[mocap], &BuildOptions::default(), &|_| {}).unwrap();
    let mut group = c.benchmark_group("greedy");
    for name in ["line", "spiral", "long"] {
        let path = PathFile::builtin(name).unwrap();
        group.bench_function(
            format!("{name} ({:.0} s), whole library ({} steps)", path.duration_s(), library.steps.len()),
            |b| b.iter(|| fit(&library, &path, Method::GREEDY).unwrap().steps.len()),
        );
    }
    let long = PathFile::builtin("long").unwrap();
    group.bench_function("tabulate long at 240 Hz", |b| b.iter(|| long.sampled(240.0)));
    group.finish();
}

fn bench_planners(c: &mut Criterion) {
    let mocap = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/mocap");
    let (captured, _) = Library::build(&[mocap], &BuildOptions::default(), &|_| {}).unwrap();
    let mut group = c.benchmark_group("planners");
    group.sample_size(30);
    for method in [Method::BEAM, Method::BEST] {
        let (library, _) = prepare_library(captured.clone(), method);
        for name in ["line", "spiral", "long"] {
            let path = PathFile::builtin(name).unwrap();
            group.bench_function(
                format!(
                    "{} on {name} ({:.0} s), whole library ({} steps)",
                    method.name(),
                    path.duration_s(),
                    library.steps.len()
                ),
                |b| b.iter(|| fit(&library, &path, method).unwrap().steps.len()),
            );
        }
    }
    group.bench_function("mirror the whole library", |b| b.iter(|| with_mirrored(&captured).0.steps.len()));
    group.finish();
}

fn bench_stitch(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let (library, _) = Library::build(&[root.join("assets/mocap")], &BuildOptions::default(), &|_| {}).unwrap();
    let path = PathFile::builtin("long").unwrap();
    let (library, _) = prepare_library(library, Method::BEST);
    let plan = fit(&library, &path, Method::BEST).unwrap();
    let character = Character::load(&root.join("assets/characters/CesiumMan.glb")).unwrap();
    let map = character_map(&character, None).unwrap();
    let mut group = c.benchmark_group("stitch");
    group.sample_size(20);
    for lock in [true, false] {
        let options = StitchOptions { lock_feet: lock, ..Default::default() };
        group.bench_function(format!("long (60 s, 3600 frames) onto CesiumMan, locking {lock}"), |b| {
            b.iter(|| stitch(&library, &plan, &character, &map, &options).unwrap().poses.len())
        });
    }
    group.finish();
}

criterion_group!(benches, bench_greedy, bench_planners, bench_stitch);
criterion_main!(benches);
