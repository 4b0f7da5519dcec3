//! Release benchmarks of path fitting on the bundled library: `cargo bench --bench fit`.

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use footfall::core::fit::{Method, fit};
use footfall::core::library::{BuildOptions, Library};
use footfall::core::path::PathFile;

fn bench_greedy(c: &mut Criterion) {
    let mocap = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/mocap");
    let (library, _) = Library::build(&[mocap], &BuildOptions::default(), &|_| {}).unwrap();
    let mut group = c.benchmark_group("greedy");
    for name in ["line", "spiral", "long"] {
        let path = PathFile::builtin(name).unwrap();
        group.bench_function(
            format!("{name} ({:.0} s), whole library ({} steps)", path.duration_s(), library.steps.len()),
            |b| b.iter(|| fit(&library, &path, Method::Greedy).unwrap().steps.len()),
        );
    }
    let long = PathFile::builtin("long").unwrap();
    group.bench_function("tabulate long at 240 Hz", |b| b.iter(|| long.sampled(240.0)));
    group.finish();
}

criterion_group!(benches, bench_greedy);
criterion_main!(benches);
