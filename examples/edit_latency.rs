//! Edit-to-walk latency in the viewer's terms: drags of one control point of a built-in path near its start, middle
//! and end, each drag a run of small moves, replanned after each move as the viewer's refit job does (planning on
//! from the last walk's plan with the planner's tables kept from the last refit, [`Session::replan_early`] and
//! [`PlannerCache`]: the narrow search's walk shown first where enough path is left, every walk shown before it is
//! measured) and, for comparison, planned whole from nothing; then stitched onto CesiumMan.
//! `cargo run --release --example edit_latency -- [--library LIB.fflib] [--moves 8] [PATH]` (default `long`, the
//! bundled captures). Prints p50 / p95 of planning, of the final walk (planned, stitched and measured) and of the
//! first walk shown, how far the replanned walks are from the path against the whole plans', and how many moves the
//! wide search refined.

use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex};
use std::time::Instant;

use anyhow::{Context, bail};
use footfall::motion::library::{BuildOptions, Library};
use footfall::planning::path::{ControlPoint, Path, PathFile};
use footfall::planning::plan::Plan;
use footfall::planning::{Early, Method, PlannerCache, prepare_library};
use footfall::session::{Rig, Session};
use footfall::walk::Walk;
use footfall::walk::metrics::measure_walk;
use footfall::walk::stitch::{Posed, StitchOptions, stitch_reusing};
use glam::Vec2;

fn percentile(values: &[f64], p: f64) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * p).round() as usize]
}

/// `path` with control point `i` moved by `by`.
fn moved(path: &Path, i: usize, by: Vec2) -> anyhow::Result<Path> {
    let mut points: Vec<ControlPoint> = path.points().to_vec();
    points[i].position += by;
    Ok(Path::new(path.name(), points)?.with_constraints(path.constraints().clone())?)
}

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let (mut library_file, mut moves, mut name) = (None::<PathBuf>, 8usize, "long".to_string());
    while let Some(a) = args.next() {
        match a.as_str() {
            "--library" => library_file = Some(args.next().context("--library FILE")?.into()),
            "--moves" => moves = args.next().context("--moves N")?.parse()?,
            s if s.starts_with("--") => bail!("unknown option {s}"),
            s => name = s.to_string(),
        }
    }
    let assets = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets");
    let captured = match library_file {
        Some(f) => Library::load(&f)?,
        None => Library::build(&[assets.join("mocap")], &BuildOptions::default(), &|_| {})?.0,
    };
    let method = Method::BEST;
    let library = Arc::new(prepare_library(captured, method).0);
    let planners = PlannerCache::new();
    let rig = Rig::from_file(&assets.join("characters/CesiumMan.glb"), None, &mut |_| {})?;
    let path = PathFile::builtin(&name).with_context(|| format!("no built-in path {name}"))?;
    let n = path.points().len();
    println!(
        "{name} ({} control points, {:.0} s) with {} steps, {moves} moves a drag",
        n,
        path.duration_s(),
        library.steps.len()
    );
    println!(
        "{:>7} {:>10} {:>10} {:>10} {:>10} {:>10} {:>12} {:>12} {:>12} {:>12}",
        "drag", "kept", "replan p50", "p95", "whole p50", "p95", "final p50", "p95", "first p50", "p95"
    );
    let stitch_options = StitchOptions::default();
    for (label, i) in [("start", 1), ("middle", n / 2), ("end", n - 2)] {
        let (mut replan_ms, mut whole_ms, mut with_stitch_ms) = (Vec::new(), Vec::new(), Vec::new());
        // When the first walk is there to show, as the viewer's refit shows it: the narrow search's plan stitched,
        // and the final walk only where the wide search found a better plan.
        let (mut first_ms, mut refined) = (Vec::new(), 0usize);
        let (mut kept, mut error_replan, mut error_whole) = (0usize, 0.0f32, 0.0f32);
        let mut before = path.clone();
        let mut previous =
            Session::new(&library, &before, method).replan_cached(&planners, &library, None, &mut |_| {})?.plan;
        // The last walk's poses before blending, which the viewer's refit takes for the frames of the kept steps.
        let mut posed = stitch_reusing(&library, &previous, &rig.character, &rig.map, &stitch_options, None)?.1;
        let (mut reused, mut frames) = (0usize, 0usize);
        for k in 1..=moves {
            // A drag sideways, 5 cm a move.
            let after = moved(&path, i, Vec2::new(0.0, 0.05 * k as f32))?;
            let session = Session::new(&library, &after, method);
            let started = Instant::now();
            let shown = Mutex::new(None::<(Plan, Walk, Posed, f64)>);
            let cancelled = AtomicBool::new(false);
            let first = |plan: &Plan| {
                // The viewer shows its first walk before measuring it.
                let stitched = stitch_reusing(&library, plan, &rig.character, &rig.map, &stitch_options, Some(&posed));
                if let Ok((walk, posed)) = stitched {
                    *shown.lock().unwrap_or_else(|e| e.into_inner()) =
                        Some((plan.clone(), walk, posed, started.elapsed().as_secs_f64() * 1e3));
                }
            };
            let early = Early { first: &first, cancelled: &cancelled };
            let replanned =
                session.replan_early(&planners, &library, Some((&previous, &before)), Some(&early), &mut |_| {})?;
            let planned_ms = started.elapsed().as_secs_f64() * 1e3;
            let shown = shown.into_inner().unwrap_or_else(|e| e.into_inner());
            match shown {
                Some((plan, walk, first_posed, at_ms)) if plan == replanned.plan => {
                    std::hint::black_box(measure_walk(&walk, &rig.character, &after));
                    first_ms.push(at_ms);
                    posed = first_posed;
                }
                shown => {
                    // The final walk is shown too before it is measured; it shares the kept steps with the first.
                    let (at_ms, earlier) = match shown {
                        Some((_, _, first_posed, at_ms)) => (Some(at_ms), first_posed),
                        None => (None, posed),
                    };
                    let (walk, final_posed) = stitch_reusing(
                        &library,
                        &replanned.plan,
                        &rig.character,
                        &rig.map,
                        &stitch_options,
                        Some(&earlier),
                    )?;
                    first_ms.push(at_ms.unwrap_or(started.elapsed().as_secs_f64() * 1e3));
                    std::hint::black_box(measure_walk(&walk, &rig.character, &after));
                    refined += 1;
                    posed = final_posed;
                }
            }
            reused += posed.reused();
            frames += posed.frames();
            with_stitch_ms.push(started.elapsed().as_secs_f64() * 1e3);
            replan_ms.push(planned_ms);
            let started = Instant::now();
            let whole = session.plan(&mut |_| {})?;
            whole_ms.push(started.elapsed().as_secs_f64() * 1e3);
            kept += replanned
                .plan
                .steps
                .iter()
                .zip(&previous.steps)
                .take_while(|(a, b)| a.start_s == b.start_s && a.library_step == b.library_step)
                .count();
            error_replan += replanned.metrics.mean_path_error_m;
            error_whole += whole.metrics.mean_path_error_m;
            previous = replanned.plan;
            before = after;
        }
        let m = moves as f32;
        println!(
            "{label:>7} {:>10.1} {:>10.1} {:>10.1} {:>10.1} {:>10.1} {:>12.1} {:>12.1} {:>12.1} {:>12.1}   path mean {:.4} m replanned, {:.4} m whole; refined {refined} of {moves}; frames posed again {:.0} %",
            kept as f32 / m,
            percentile(&replan_ms, 0.5),
            percentile(&replan_ms, 0.95),
            percentile(&whole_ms, 0.5),
            percentile(&whole_ms, 0.95),
            percentile(&with_stitch_ms, 0.5),
            percentile(&with_stitch_ms, 0.95),
            percentile(&first_ms, 0.5),
            percentile(&first_ms, 0.95),
            error_replan / m,
            error_whole / m,
            100.0 * (1.0 - reused as f64 / frames.max(1) as f64),
        );
    }
    Ok(())
}
