//! The tree's bound and search against placing every step, on the bundled Bandai captures.

use std::path::PathBuf;

use glam::Vec2;

use super::super::{Asks, BeamFit, BeamOptions, Seam};
use crate::motion::library::{BuildOptions, Library};
use crate::planning::path::{PathFile, SampledPath};
use crate::planning::{Method, PATH_TABLE_HZ, prepare_library};

pub(in crate::planning::beam) type Outcome = Result<(), Box<dyn std::error::Error>>;

fn bandai() -> Result<Library, Box<dyn std::error::Error>> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/mocap/bandai");
    let (library, _) = Library::build(&[dir], &BuildOptions::default(), &|_| {})?;
    Ok(prepare_library(library, Method::BEST).0)
}

/// Seams along `spiral` as a walk at its speed would leave them: standing on a foot on the path, facing along
/// it, the previous root 0.1 m behind and moving at the path's speed, the trailing foot 0.35 m behind.
fn seams(path: &SampledPath) -> Vec<(f32, Seam)> {
    (1..12)
        .map(|k| {
            let t = 0.8 * k as f32;
            let (origin, yaw) = (path.position(t), path.facing(t));
            let back = crate::motion::ground::dir_of(yaw);
            let velocity = (path.position(t + 0.05) - path.position(t)) / 0.05;
            let side = Vec2::new(-back.y, back.x) * if k % 2 == 0 { 0.1 } else { -0.1 };
            let seam = Seam {
                origin,
                yaw,
                previous: Some((origin - 0.1 * back + side, velocity, origin - 0.35 * back + 2.0 * side)),
                next_target: 0,
                on_target: false,
                owed_s: f32::INFINITY,
                phase: 0,
                standing: false,
                turn_about: None,
            };
            (t, seam)
        })
        .collect()
}

/// Calls `check` with a planner over the Bandai captures (mirrored) at each of [`seams`] along `spiral`.
pub(in crate::planning::beam) fn on_the_spiral(
    mut check: impl FnMut(&BeamFit, &SampledPath, &Asks, f32, Seam),
) -> Outcome {
    let library = bandai()?;
    // A shortlist of one, so that the trees are built over this library's pools, which the default places whole.
    let fit = BeamFit::new(&library, BeamOptions { shortlist: 1, ..BeamOptions::default() });
    let path = PathFile::builtin("spiral").ok_or("no built-in spiral")?;
    let table = path.sampled(PATH_TABLE_HZ);
    let asks = Asks { targets: Vec::new(), keep_out: Vec::new(), end_s: path.end_s(), cadence_hz: None };
    for (t, seam) in seams(&table) {
        check(&fit, &table, &asks, t, seam);
    }
    Ok(())
}

#[test]
fn the_bound_of_a_node_is_never_above_an_estimate_of_its_steps() -> Outcome {
    let (mut checked, mut above_least) = (0, 0);
    on_the_spiral(|fit, table, asks, t, seam| {
        let bound = fit.seam_bound(&seam, t, table, asks);
        for tree in fit.t.trees.iter().flatten().filter(|t| !t.order.is_empty()) {
            let estimates: Vec<f32> =
                tree.order.iter().map(|&i| fit.place(i as usize, seam, t, table, asks).estimate).collect();
            let least = estimates.iter().copied().fold(f32::INFINITY, f32::min);
            for node in &tree.nodes {
                let lower = bound.lower(&node.bounds);
                let best =
                    estimates[node.first as usize..node.last as usize].iter().copied().fold(f32::INFINITY, f32::min);
                assert!(lower <= best + 1e-4, "at {t} s a node's bound {lower} is above its best estimate {best}");
                checked += 1;
                above_least += usize::from(lower > least);
            }
        }
    })?;
    // A bound of minus infinity would pass the check above: it must also rule some nodes out.
    eprintln!("{above_least} of {checked} nodes ruled out");
    assert!(checked > 500 && above_least * 10 > checked, "{above_least} of {checked} nodes ruled out");
    Ok(())
}

#[test]
fn a_budget_of_the_whole_pool_keeps_exactly_the_best_and_a_small_one_most_of_them() -> Outcome {
    let keep = 8;
    let (mut kept, mut of, mut most_placed) = (0, 0, 0);
    on_the_spiral(|fit, table, asks, t, seam| {
        let bound = fit.seam_bound(&seam, t, table, asks);
        for tree in fit.t.trees.iter().flatten().filter(|t| !t.order.is_empty()) {
            let place = |i: usize| fit.place(i, seam, t, table, asks);
            let mut exact: Vec<(f32, usize)> =
                tree.order.iter().map(|&i| (place(i as usize).estimate, i as usize)).collect();
            exact.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut whole: Vec<usize> =
                tree.best(keep, tree.order.len(), &bound, place).iter().map(|p| p.step).collect();
            let mut best: Vec<usize> = exact[..keep].iter().map(|e| e.1).collect();
            whole.sort_unstable();
            best.sort_unstable();
            assert_eq!(whole, best, "at {t} s");
            let mut placed = 0;
            let small = tree.best(keep, 4 * keep, &bound, |i| {
                placed += 1;
                place(i)
            });
            assert_eq!(small.len(), keep);
            most_placed = most_placed.max(placed);
            kept += small.iter().filter(|p| best.contains(&p.step)).count();
            of += keep;
        }
    })?;
    eprintln!("kept {kept} of the best {of}, at most {most_placed} placed");
    // The budget holds to within a leaf and the two representatives of a node, out of about 220 steps a side.
    assert!(most_placed <= 4 * keep + super::LEAF_STEPS + 2, "placed {most_placed}");
    // Measured: 130 of the best 176 kept from at most 33 places in about 220 (by the representatives alone, 103).
    assert!(kept * 10 >= of * 6, "kept {kept} of the best {of}");
    Ok(())
}
