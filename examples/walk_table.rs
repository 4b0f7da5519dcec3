//! The stitching metrics for every bundled data set on every walking path, with and without foot locking, as a
//! Markdown table (the one in docs/walk.md).
//!
//! `cargo run --release --example walk_table`

use std::path::Path;
use std::time::Instant;

use footfall::motion::library::{BuildOptions, Library};
use footfall::planning::path::{PathFile, WALKING_NAMES};
use footfall::planning::{Method, fit};
use footfall::walk::character::Character;
use footfall::walk::metrics::measure_walk;
use footfall::walk::retarget::character_map;
use footfall::walk::stitch::{StitchOptions, stitch};

fn main() -> anyhow::Result<()> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let character = Character::load(&root.join("assets/characters/CesiumMan.glb"))?;
    let map = character_map(&character, None)?;
    println!(
        "| data set | path | locking | frames | skate (mm/frame) | sliding (mm/frame) | max seam jump / median | path error (m) | below floor (mm) | skin below floor (mm) | stitch (ms) |"
    );
    println!("|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|");
    for dataset in ["bandai", "cmu-03", "cmu-07", "cmu-131", ""] {
        let (library, _) =
            Library::build(&[root.join("assets/mocap").join(dataset)], &BuildOptions::default(), &|_| {})?;
        for name in WALKING_NAMES {
            let path = PathFile::builtin(name).expect("built-in");
            let plan = fit(&library, &path, Method::GREEDY)?;
            for lock in [true, false] {
                let started = Instant::now();
                let walk = stitch(
                    &library,
                    &plan,
                    &character,
                    &map,
                    &StitchOptions { lock_feet: lock, ..Default::default() },
                )?;
                let ms = started.elapsed().as_secs_f64() * 1e3;
                let m = measure_walk(&walk, &character, &path);
                println!(
                    "| {} | {name} | {} | {} | {:.2} | {:.2} | {:.2} | {:.3} | {:.1} | {:.1} | {ms:.0} |",
                    if dataset.is_empty() { "all" } else { dataset },
                    if lock { "on" } else { "off" },
                    m.frames,
                    m.foot_skate_mm_per_frame,
                    m.foot_slide_mm_per_frame,
                    m.max_seam_jump_ratio,
                    m.mean_path_error_m,
                    m.feet_below_floor_mm,
                    m.skin_below_floor_mm
                );
            }
        }
    }
    Ok(())
}
