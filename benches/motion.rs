//! Release benchmarks of the motion core on the bundled captures: parsing, kinematics, extraction, library load.
//!
//! `cargo bench --bench motion`

use std::path::{Path, PathBuf};

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use footfall::motion::bvh::Bvh;
use footfall::motion::clip::clip_from_bvh;
use footfall::motion::kinematics::forward_kinematics;
use footfall::motion::library::{BuildOptions, Library, collect_bvh_files};
use footfall::motion::steps::{StepParams, extract_steps};
use footfall::motion::take::{LoadOptions, Take};
use footfall::motion::units::UpAxis;

fn mocap() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/mocap")
}

fn bench_parse(c: &mut Criterion) {
    let files = collect_bvh_files(&[mocap()]).unwrap();
    let texts: Vec<(PathBuf, Vec<u8>)> = files.iter().map(|p| (p.clone(), std::fs::read(p).unwrap())).collect();
    let bytes: u64 = texts.iter().map(|(_, t)| t.len() as u64).sum();
    let mut group = c.benchmark_group("parse");
    group.throughput(Throughput::Bytes(bytes));
    group.bench_function("all bundled BVH, one core", |b| {
        b.iter(|| texts.iter().map(|(p, t)| Bvh::parse_bytes(t, p).unwrap().values.len()).sum::<usize>())
    });
    group.finish();
}

fn bench_kinematics(c: &mut Criterion) {
    let path = mocap().join("cmu-07/007_05.bvh");
    let bvh = Bvh::from_path(&path).unwrap();
    let clip = clip_from_bvh(&bvh, 0.01, UpAxis::Y);
    let mut group = c.benchmark_group("kinematics");
    group.throughput(Throughput::Elements((clip.frame_count() * clip.skeleton.joint_count()) as u64));
    group.bench_function("007_05 (259 frames x 100 joints)", |b| b.iter(|| forward_kinematics(&clip).positions.len()));
    group.finish();
}

fn bench_extract(c: &mut Criterion) {
    let files = collect_bvh_files(&[mocap()]).unwrap();
    let texts: Vec<(PathBuf, Vec<u8>)> = files.iter().map(|p| (p.clone(), std::fs::read(p).unwrap())).collect();
    let options = LoadOptions::default();
    let mut group = c.benchmark_group("extract");
    group.sample_size(20);
    group.bench_function("all bundled data, parse + kinematics + contacts + steps, one core", |b| {
        b.iter(|| {
            texts
                .iter()
                .map(|(p, t)| {
                    extract_steps(&Take::from_bytes(t, p, &options).unwrap(), 0, &StepParams::default()).steps.len()
                })
                .sum::<usize>()
        })
    });
    group.bench_function("all bundled data, Library::build from disk, all cores", |b| {
        b.iter(|| Library::build(&[mocap()], &BuildOptions::default(), &|_| {}).unwrap().0.steps.len())
    });
    group.finish();
}

fn bench_load(c: &mut Criterion) {
    let (library, _) = Library::build(&[mocap()], &BuildOptions::default(), &|_| {}).unwrap();
    let dir = std::env::temp_dir().join(format!("footfall-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("all.fflib");
    library.save(&path).unwrap();
    let size = std::fs::metadata(&path).unwrap().len();
    let mut group = c.benchmark_group("library");
    group.throughput(Throughput::Bytes(size));
    group.bench_function(
        format!("load saved library ({} steps, {:.1} MB)", library.steps.len(), size as f64 / 1e6),
        |b| b.iter(|| Library::load(&path).unwrap().steps.len()),
    );
    group.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, bench_parse, bench_kinematics, bench_extract, bench_load);
criterion_main!(benches);
