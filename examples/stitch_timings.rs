//! Stitches a built-in path's plan (the bundled library, `best`) onto CesiumMan or another character and prints the
//! median stitching time with and without foot locking, the median time of measuring the walk's metrics, and hashes
//! of the bits of the walk's poses and of its metrics to compare builds (equal hashes: the same walk to the last bit):
//! `cargo run --release --example stitch_timings -- [--repeats 9] [--character FILE] [PATH]` (default: `long`).

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, bail};
use footfall::motion::library::{BuildOptions, Library};
use footfall::planning::path::PathFile;
use footfall::planning::{Method, fit, prepare_library};
use footfall::walk::character::Character;
use footfall::walk::metrics::measure_walk;
use footfall::walk::retarget::character_map;
use footfall::walk::stitch::{StitchOptions, stitch};

fn main() -> anyhow::Result<()> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut args = std::env::args().skip(1);
    let (mut repeats, mut character, mut path) =
        (9usize, root.join("assets/characters/CesiumMan.glb"), "long".to_string());
    while let Some(a) = args.next() {
        match a.as_str() {
            "--repeats" => repeats = args.next().context("--repeats N")?.parse()?,
            "--character" => character = PathBuf::from(args.next().context("--character FILE")?),
            s if s.starts_with("--") => bail!("unknown option {s}"),
            s => path = s.to_string(),
        }
    }
    let (library, _) = Library::build(&[root.join("assets/mocap")], &BuildOptions::default(), &|_| {})?;
    let (library, _) = prepare_library(library, Method::BEST);
    let path_file = PathFile::builtin(&path).with_context(|| format!("no built-in path {path}"))?;
    let plan = fit(&library, &path_file, Method::BEST)?;
    let character = Character::load(&character)?;
    let map = character_map(&character, None)?;
    for lock in [true, false] {
        let options = StitchOptions { lock_feet: lock, ..Default::default() };
        let (mut ms, mut measuring_ms) = (Vec::with_capacity(repeats), Vec::with_capacity(repeats));
        let (mut hash, mut metrics) = (0u64, String::new());
        let cpu_before = cpu_ms()?;
        for _ in 0..repeats.max(1) {
            let started = Instant::now();
            let walk = stitch(&library, &plan, &character, &map, &options)?;
            ms.push(started.elapsed().as_secs_f64() * 1e3);
            hash = bits_hash(&walk.poses);
            // The metrics the viewer shows after every refit (`Session::stitch` measures each walk it stitches).
            let started = Instant::now();
            let m = measure_walk(&walk, &character, &path_file);
            measuring_ms.push(started.elapsed().as_secs_f64() * 1e3);
            metrics = format!("{m:?}");
        }
        // CPU time over all threads per stitch and measure: what they cost whatever else the machine is running.
        let cpu = (cpu_ms()? - cpu_before) / ms.len() as f64;
        measuring_ms.sort_by(f64::total_cmp);
        let measuring = measuring_ms[measuring_ms.len() / 2];
        let first = ms[0];
        ms.sort_by(f64::total_cmp);
        println!(
            "{path} onto {}, locking {lock}: median {:.1} ms of {} (min {:.1}, max {:.1}, first {first:.1}), CPU \
             {cpu:.1} ms with measuring (median {measuring:.1} ms); poses hash {hash:016x}, metrics hash {:016x}",
            character.path.display(),
            ms[ms.len() / 2],
            ms.len(),
            ms[0],
            ms[ms.len() - 1],
            text_hash(&metrics)
        );
    }
    Ok(())
}

/// FNV-1a over the bits of every translation, rotation and scale of every frame.
fn bits_hash(poses: &[Vec<footfall::walk::character::Transform>]) -> u64 {
    let mut hash = 0xcbf2_9ce4_8422_2325u64;
    for t in poses.iter().flatten() {
        let values = t.translation.to_array().into_iter().chain(t.rotation.to_array()).chain(t.scale.to_array());
        for v in values {
            hash = (hash ^ u64::from(v.to_bits())).wrapping_mul(0x0100_0000_01b3);
        }
    }
    hash
}

/// FNV-1a over the bytes of `text` (the metrics as printed to the last digit).
fn text_hash(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}

/// This process's user and system CPU time so far, ms (Linux: /proc/self/stat, in clock ticks of 10 ms).
fn cpu_ms() -> anyhow::Result<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat")?;
    // Fields after the command name (which is in parentheses and may hold spaces): utime and stime are 14 and 15.
    let after = stat.rsplit_once(')').map(|(_, rest)| rest).context("a stat line")?;
    let fields: Vec<&str> = after.split_whitespace().collect();
    let ticks: f64 =
        fields.get(11).context("utime")?.parse::<f64>()? + fields.get(12).context("stime")?.parse::<f64>()?;
    Ok(ticks * 10.0)
}
