//! Plans built-in paths with a library and prints each plan's median planning time and quality, and optionally
//! writes the plans, to compare planners or builds: `cargo run --release --example plan_timings -- [--library
//! LIB.fflib] [--method best] [--repeats 5] [--shortlist N] [--width N] [--wider N] [--candidates N] [--copies STEPS] [--dump DIR] [PATH...]` (default: every built-in path, the bundled
//! captures).

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, bail};
use footfall::motion::library::{BuildOptions, Library};
use footfall::planning::metrics::measure;
use footfall::planning::path::{BUILTIN_NAMES, PathFile};
use footfall::planning::{BeamFit, BeamOptions, Method, fit, prepare_library};

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let mut shortlist = usize::MAX;
    let mut copies = None::<usize>;
    // Search settings other than the method's own, to compare widths: (width, wider, candidates).
    let (mut width, mut wider, mut candidates) = (None::<usize>, None::<usize>, None::<usize>);
    let (mut library_file, mut method, mut repeats, mut dump, mut paths) =
        (None::<PathBuf>, Method::BEST, 5usize, None::<PathBuf>, Vec::new());
    while let Some(a) = args.next() {
        match a.as_str() {
            "--library" => library_file = Some(args.next().context("--library FILE")?.into()),
            "--method" => method = args.next().context("--method NAME")?.parse().map_err(anyhow::Error::msg)?,
            "--repeats" => repeats = args.next().context("--repeats N")?.parse()?,
            "--shortlist" => shortlist = args.next().context("--shortlist N")?.parse()?,
            "--copies" => copies = Some(args.next().context("--copies STEPS")?.parse()?),
            "--width" => width = Some(args.next().context("--width N")?.parse()?),
            "--wider" => wider = Some(args.next().context("--wider N")?.parse()?),
            "--candidates" => candidates = Some(args.next().context("--candidates N")?.parse()?),
            "--dump" => dump = Some(args.next().context("--dump DIR")?.into()),
            s if s.starts_with("--") => bail!("unknown option {s}"),
            s => paths.push(s.to_string()),
        }
    }
    if paths.is_empty() {
        paths = BUILTIN_NAMES.iter().map(|s| s.to_string()).collect();
    }
    let captured = match library_file {
        Some(f) => Library::load(&f)?,
        None => {
            let mocap = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/mocap");
            Library::build(&[mocap], &BuildOptions::default(), &|_| {})?.0
        }
    };
    let captured_steps = captured.steps.len();
    let (mut library, _) = prepare_library(captured, method);
    if let Some(size) = copies {
        // Copied as the bench does: the library as planned, to `size` captured steps.
        let factor = library.steps.len() / captured_steps.max(1);
        let originals = library.steps.clone();
        let mut k = 0usize;
        while library.steps.len() < size * factor {
            let mut step = originals[k % originals.len()].clone();
            let copy = (k / originals.len() + 1) as f32;
            let space = 0.97 + 0.06 * (copy * 0.618).fract();
            step.root.iter_mut().for_each(|r| *r *= space);
            step.swing_start.position *= space;
            step.swing_end.position *= space;
            step.frame_time_s *= 0.97 + 0.06 * (copy * 0.414).fract();
            step.pose_rotations.clear();
            step.pose_translations.clear();
            library.steps.push(step);
            k += 1;
        }
    }
    if let Some(dir) = &dump {
        std::fs::create_dir_all(dir)?;
    }
    println!("{} with {} steps, median of {repeats}", method.name(), library.steps.len());
    {
        // What every plan pays before it searches: the planner's tables (step features, pools, trees).
        let options = searched(method, shortlist, width, wider, candidates);
        let mut times_ms: Vec<f64> = (0..repeats.max(1))
            .map(|_| {
                let started = Instant::now();
                std::hint::black_box(BeamFit::new(&library, options));
                started.elapsed().as_secs_f64() * 1e3
            })
            .collect();
        times_ms.sort_by(f64::total_cmp);
        println!("   tables: {:8.2} ms", times_ms[times_ms.len() / 2]);
    }
    for name in &paths {
        let path = PathFile::builtin(name).with_context(|| format!("no built-in path {name}"))?;
        let mut times_ms = Vec::new();
        let mut plan = None;
        for _ in 0..repeats.max(1) {
            let started = Instant::now();
            let p = if shortlist != usize::MAX || width.is_some() || wider.is_some() || candidates.is_some() {
                BeamFit::new(&library, searched(method, shortlist, width, wider, candidates)).fit(&path, method.name())
            } else {
                fit(&library, &path, method)?
            };
            times_ms.push(started.elapsed().as_secs_f64() * 1e3);
            plan = Some(p);
        }
        let plan = plan.context("no plan")?;
        times_ms.sort_by(f64::total_cmp);
        let m = measure(&plan, &path, 0.0);
        let opt = |v: Option<f32>| v.map_or("-".to_string(), |v| format!("{v:.3}"));
        println!(
            "{name:>9}: {:8.2} ms  steps {:3}  cost {:8.3}  path mean {:.4} max {:.4} final {:.3} m  heading {:.2} deg  seam {:.3} m  \
             keep-out {} stone {} stance {} facing end {} mean {}",
            times_ms[times_ms.len() / 2],
            plan.steps.len(),
            plan.steps.iter().map(|s| s.cost.total).sum::<f32>(),
            m.mean_path_error_m,
            m.max_path_error_m,
            m.final_error_m,
            m.mean_heading_error_deg,
            m.mean_seam_jump_m,
            m.keep_out_violations.map_or("-".into(), |v| v.to_string()),
            opt(m.max_stone_error_m),
            opt(m.final_stance_error_m),
            opt(m.final_facing_error_deg),
            opt(m.mean_facing_error_deg),
        );
        if let Some(dir) = &dump {
            std::fs::write(dir.join(format!("{name}.json")), serde_json::to_string_pretty(&plan)?)?;
        }
    }
    Ok(())
}

/// The beam options of `method` with any of the search settings given on the command line in place of its own.
fn searched(
    method: Method,
    shortlist: usize,
    width: Option<usize>,
    wider: Option<usize>,
    candidates: Option<usize>,
) -> BeamOptions {
    let o = if method == Method::BEST { BeamOptions::default() } else { BeamOptions::unadapted() };
    BeamOptions {
        shortlist: if shortlist == usize::MAX { o.shortlist } else { shortlist },
        width: width.unwrap_or(o.width),
        wider: wider.unwrap_or(o.wider),
        candidates: candidates.unwrap_or(o.candidates),
        ..o
    }
}
