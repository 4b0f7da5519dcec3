//! Large and odd inputs, measured: a BVH of about 200 MB built from a bundled capture, 2 000 files in one library,
//! a 10-minute path, and a library of 10 000 steps (the bundled steps, mirrored and repeated). Prints time and peak memory of each.
//!
//! `cargo run --release --example large_inputs [-- MEGABYTES]`

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use footfall::motion::bvh::Bvh;
use footfall::motion::library::{BuildOptions, Library};
use footfall::motion::mirror::with_mirrored;
use footfall::planning::metrics::measure;
use footfall::planning::path::Path;
use footfall::planning::{Method, fit};
use glam::Vec2;

/// Peak resident memory of this process so far, MiB (Linux's VmHWM).
fn peak_mib() -> f64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    let kib = status
        .lines()
        .find(|l| l.starts_with("VmHWM:"))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|v| v.parse::<f64>().ok())
        .unwrap_or(0.0);
    kib / 1024.0
}

/// Writes `source`'s hierarchy with its frames repeated until the file reaches `bytes`; returns the frame count.
fn grow_bvh(source: &str, bytes: usize, out: &std::path::Path) -> anyhow::Result<usize> {
    let motion = source.find("MOTION").ok_or_else(|| anyhow::anyhow!("no MOTION"))?;
    let frames_text: Vec<&str> = source[motion..].lines().skip(3).filter(|l| !l.trim().is_empty()).collect();
    let per_frame = frames_text.iter().map(|l| l.len() + 1).sum::<usize>() / frames_text.len().max(1);
    let count = bytes / per_frame.max(1);
    let mut file = std::io::BufWriter::new(std::fs::File::create(out)?);
    write!(file, "{}MOTION\nFrames: {count}\nFrame Time: 0.008333\n", &source[..motion])?;
    for k in 0..count {
        writeln!(file, "{}", frames_text[k % frames_text.len()])?;
    }
    file.flush()?;
    Ok(count)
}

fn main() -> anyhow::Result<()> {
    let megabytes: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(200);
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir()?;
    let source = std::fs::read_to_string(root.join("assets/mocap/cmu-07/007_01.bvh"))?;
    println!("baseline peak memory {:.0} MiB", peak_mib());
    for mb in [megabytes / 4, megabytes / 2, megabytes] {
        let file = dir.path().join(format!("big-{mb}.bvh"));
        let frames = grow_bvh(&source, mb << 20, &file)?;
        let size = std::fs::metadata(&file)?.len() as f64 / (1 << 20) as f64;
        let before = peak_mib();
        let started = Instant::now();
        let bvh = Bvh::from_path(&file)?;
        let seconds = started.elapsed().as_secs_f64();
        let numbers_mib = (bvh.values.len() * 4) as f64 / (1 << 20) as f64;
        println!(
            "BVH {size:.0} MiB ({frames} frames): parsed in {seconds:.2} s ({:.0} MiB/s); numbers {numbers_mib:.0} MiB; \
             peak memory {:.0} MiB (was {before:.0})",
            size / seconds,
            peak_mib()
        );
        drop(bvh);
        std::fs::remove_file(&file)?;
    }

    // Thousands of files in one build: one Bandai take copied 2 000 times.
    let many = dir.path().join("many");
    std::fs::create_dir_all(&many)?;
    let take = root.join("assets/mocap/bandai/dataset-2_walk-turn-right_normal_001.bvh");
    for k in 0..2000 {
        std::fs::copy(&take, many.join(format!("take-{k:04}.bvh")))?;
    }
    let started = Instant::now();
    let (lib, _) = Library::build(std::slice::from_ref(&many), &BuildOptions::default(), &|_| {})?;
    println!(
        "library of 2000 files ({:.0} MiB): {} steps in {:.2} s; peak memory {:.0} MiB",
        2000.0 * std::fs::metadata(&take)?.len() as f64 / (1 << 20) as f64,
        lib.steps.len(),
        started.elapsed().as_secs_f64(),
        peak_mib()
    );
    drop(lib);
    std::fs::remove_dir_all(&many)?;

    let (captured, _) = Library::build(&[root.join("assets/mocap")], &BuildOptions::default(), &|_| {})?;
    let (mirrored, _) = with_mirrored(&captured);
    let mut big = mirrored.clone();
    while big.steps.len() < 10_000 {
        big.steps.extend(mirrored.steps.iter().take(10_000 - big.steps.len()).cloned());
    }
    // A 10-minute walk: a loop of gentle and sharp turns at 0.8–1.2 m/s, a point a second.
    let mut points = vec![Vec2::ZERO];
    let mut heading = 0.0f32;
    for k in 1..=600 {
        heading += 0.35 * (k as f32 * 0.07).sin();
        let speed = 1.0 + 0.2 * (k as f32 * 0.05).cos();
        let last = points[points.len() - 1];
        points.push(last + speed * Vec2::new(heading.cos(), -heading.sin()));
    }
    let path = Path::one_second_apart("ten minutes", &points)?;
    for (name, library) in [("whole library, mirrored", &mirrored), ("10 000 steps", &big)] {
        for method in [Method::GREEDY, Method::BEST] {
            let started = Instant::now();
            let plan = fit(library, &path, method)?;
            let ms = started.elapsed().as_secs_f64() * 1e3;
            let m = measure(&plan, &path, ms);
            println!(
                "{} on the 10-minute path with {name} ({} steps): {ms:.0} ms, {} steps, mean error {:.3} m; \
                 peak memory {:.0} MiB",
                method.name(),
                library.steps.len(),
                m.steps,
                m.mean_path_error_m,
                peak_mib()
            );
        }
    }
    Ok(())
}
