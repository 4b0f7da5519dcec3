//! What happens where a walk changes gait (issue 31): `walk-run-walk` (or another path) planned with the walking and
//! running captures, stitched onto CesiumMan, and measured within ±0.3 s of each walk → run and run → walk change
//! against the steady stretches of each gait away from them: the hips' peak acceleration (over a tenth of a second),
//! their largest change of velocity from one frame to the next (what a pop is), how far planted feet move, and at
//! each change the seam's root jump in the plan (last frame of one step to the first of the next), which the
//! stitcher's blend spreads out.
//!
//! `cargo run --release --example gait_changes -- [PATH]` (default: `walk-run-walk`).

use std::path::Path;

use anyhow::Context;
use footfall::motion::library::{BuildOptions, Library};
use footfall::planning::path::PathFile;
use footfall::planning::{Method, fit, prepare_library};
use footfall::walk::character::Character;
use footfall::walk::node_track;
use footfall::walk::retarget::{Role, character_map};
use footfall::walk::stitch::{StitchOptions, stitch};
use glam::Vec3;

/// How far either side of a change counts as at it, s.
const NEAR_S: f32 = 0.3;

fn main() -> anyhow::Result<()> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let name = std::env::args().nth(1).unwrap_or_else(|| "walk-run-walk".into());
    let inputs = [root.join("assets/mocap"), root.join("assets/running")];
    let (library, _) = Library::build(&inputs, &BuildOptions::default(), &|_| {})?;
    let (library, _) = prepare_library(library, Method::BEST);
    let path = PathFile::builtin(&name).with_context(|| format!("no built-in path {name}"))?;
    let plan = fit(&library, &path, Method::BEST)?;
    let character = Character::load(&root.join("assets/characters/CesiumMan.glb"))?;
    let map = character_map(&character, None)?;
    let walk = stitch(&library, &plan, &character, &map, &StitchOptions::default())?;
    let hips = map.get(Role::Hips).context("CesiumMan has hips")?;
    let dt = 1.0 / walk.fps;
    let track = node_track(&walk, &character, hips);
    // Second differences over a tenth of a second: frame-to-frame ones at 60 fps are the blend's and the
    // resampling's steps, not the body's.
    let h = ((0.1 / dt).round() as usize).max(1);
    let accel: Vec<f32> = (h..track.len().saturating_sub(h))
        .map(|k| ((track[k + h] - 2.0 * track[k] + track[k - h]) / (h as f32 * dt).powi(2)).length())
        .collect();
    let accel_at = |k: usize| if k >= h { accel.get(k - h).copied() } else { None };
    let frame_of = |t: f32| ((t - walk.start_s) / dt).round().max(0.0) as usize;
    let changes: Vec<(usize, f32)> = (1..plan.steps.len())
        .filter(|&i| plan.steps[i].gait != plan.steps[i - 1].gait)
        .map(|i| (i, plan.steps[i].start_s))
        .collect();
    let near_change = |k: usize| changes.iter().any(|&(_, t)| frame_of(t).abs_diff(k) as f32 * dt <= NEAR_S);
    let gait_at = |k: usize| {
        let t = walk.start_s + k as f32 * dt;
        plan.steps.iter().rev().find(|s| s.start_s <= t).map(|s| s.gait)
    };
    // Planted feet: ankle motion over the ground per planted frame, after locking.
    let ankles = [0, 1].map(|s| node_track(&walk, &character, walk.legs[s][2]));
    let skate = |k: usize| -> Option<f32> {
        let moved: Vec<f32> = (0..2)
            .filter(|&s| k > 0 && walk.planted[s].iter().any(|p| p.start < k && k < p.end))
            .map(|s| {
                let d = ankles[s][k] - ankles[s][k - 1];
                Vec3::new(d.x, 0.0, d.z).length() * 1e3
            })
            .collect();
        (!moved.is_empty()).then(|| moved.iter().sum::<f32>() / moved.len() as f32)
    };
    let peak = |frames: &mut dyn Iterator<Item = usize>| frames.filter_map(accel_at).fold(0.0f32, f32::max);
    let p99 = |frames: &mut dyn Iterator<Item = usize>| {
        let mut v: Vec<f32> = frames.filter_map(accel_at).collect();
        v.sort_by(f32::total_cmp);
        v.get((v.len() as f32 * 0.99) as usize).copied().unwrap_or(f32::NAN)
    };
    let mean_skate = |frames: &mut dyn Iterator<Item = usize>| {
        let v: Vec<f32> = frames.filter_map(skate).collect();
        if v.is_empty() { f32::NAN } else { v.iter().sum::<f32>() / v.len() as f32 }
    };
    let frames = walk.poses.len();
    let velocity_jump = |k: usize| -> Option<f32> {
        (k >= 2 && k < frames).then(|| ((track[k] - 2.0 * track[k - 1] + track[k - 2]) / dt).length())
    };
    let jump = |frames: &mut dyn Iterator<Item = usize>| frames.filter_map(velocity_jump).fold(0.0f32, f32::max);
    println!(
        "{name}: {} steps, {} gait changes, {} frames at {} fps",
        plan.steps.len(),
        changes.len(),
        frames,
        walk.fps
    );
    println!(
        "| stretch | hips accel peak (m/s²) | p99 | largest velocity change in a frame (m/s) | planted feet move (mm/frame) | plan root jump (m) |"
    );
    println!("|---|---:|---:|---:|---:|---:|");
    for gait in [footfall::motion::steps::Gait::Walk, footfall::motion::steps::Gait::Run] {
        let steady = || (0..frames).filter(move |&k| !near_change(k) && gait_at(k) == Some(gait));
        println!(
            "| steady {} | {:.1} | {:.1} | {:.3} | {:.3} | |",
            gait.name(),
            peak(&mut steady()),
            p99(&mut steady()),
            jump(&mut steady()),
            mean_skate(&mut steady())
        );
    }
    // Each running step's flight, as its capture has it: from the support toe's lift-off (2 cm above where it
    // stood at the step's first frame) to the step's end, where the other foot lands. Over it a parabola is fitted to
    // the stitched hips' height and, as the reference, to the capture's own pelvis over the same frames of its file:
    // a body in the air falls at g whatever its legs do, so the two should agree. (The stitched walk's planted spans
    // end when the ankle starts to rise, at heel-off, so frames with neither of them count the push-off as flight:
    // fitted over those, the hips "fell" at 4.7 m/s² on walk-run-walk, a measure of the window, not of the walk.)
    // The capture's own fall is also fitted on its own clock: a step warped in time falls at g over the square of
    // its warp on the plan's clock, which is what the stitched walk would show if it kept the capture's heights.
    let mut falls: Vec<(f32, f32, f32)> = Vec::new();
    for s in &plan.steps {
        let step = &library.steps[s.library_step];
        if step.gait != footfall::motion::steps::Gait::Run {
            continue;
        }
        let source = &library.sources[step.source];
        let foot = source.feet.foot(step.support());
        let toe = foot.toe.unwrap_or(foot.ankle);
        let at = |k: usize| step.joint_positions(&source.skeleton, &source.translating_joints, k);
        // A step joined part-way starts that many of its frames in.
        let skipped = s.first_frame.saturating_sub(step.first_frame);
        let stood = at(0)[toe].y;
        let Some(lift) = (skipped..step.frame_count()).find(|&k| at(k)[toe].y > stood + 0.02) else { continue };
        let (a, b) = (frame_of(s.start_s + (lift - skipped) as f32 * s.frame_time_s), frame_of(s.end_s()).min(frames));
        let captured: Vec<Vec3> = (lift..step.frame_count()).map(|k| at(k)[source.feet.pelvis]).collect();
        if b >= a + 4 && captured.len() >= 3 {
            falls.push((
                fall_mps2(&track[a..b], dt),
                fall_mps2(&captured, s.frame_time_s),
                fall_mps2(&captured, step.frame_time_s),
            ));
        }
    }
    if !falls.is_empty() {
        let median = |mut v: Vec<f32>| {
            v.sort_by(f32::total_cmp);
            (v[v.len() / 2], v[0], v[v.len() - 1])
        };
        let (stitched, captured) =
            (median(falls.iter().map(|f| f.0).collect()), median(falls.iter().map(|f| f.1).collect()));
        let ratio = median(falls.iter().map(|f| f.0 / f.1).collect());
        let (own, own_ratio) =
            (median(falls.iter().map(|f| f.2).collect()), median(falls.iter().map(|f| f.0 / f.2).collect()));
        println!(
            "{} flights (the captures' own, toe-off to landing): the stitched hips fall at {:.1} m/s² (median; {:.1} \
             to {:.1}), the captures' own pelvis over the same frames at {:.1} ({:.1} to {:.1}); stitched / captured \
             {:.2} (median; {:.2} to {:.2})",
            falls.len(),
            stitched.0,
            stitched.1,
            stitched.2,
            captured.0,
            captured.1,
            captured.2,
            ratio.0,
            ratio.1,
            ratio.2
        );
        println!(
            "on the captures' own clock (unwarped) their pelvis falls at {:.1} m/s² (median; {:.1} to {:.1}); stitched / \
             that {:.2} (median; {:.2} to {:.2})",
            own.0, own.1, own.2, own_ratio.0, own_ratio.1, own_ratio.2
        );
    }
    for &(i, t) in &changes {
        let c = frame_of(t);
        let span = (NEAR_S / dt) as usize;
        let around = || c.saturating_sub(span)..(c + span).min(frames);
        let (before, after) = (&plan.steps[i - 1], &plan.steps[i]);
        let plan_jump = match (before.root.last(), after.root.first()) {
            (Some(a), Some(b)) => a.distance(*b),
            _ => f32::NAN,
        };
        println!(
            "| {} → {} at {t:.2} s | {:.1} | {:.1} | {:.3} | {:.3} | {plan_jump:.3} |",
            before.gait.name(),
            after.gait.name(),
            peak(&mut around()),
            p99(&mut around()),
            jump(&mut around()),
            mean_skate(&mut around()),
        );
    }
    Ok(())
}

/// The downward acceleration of a parabola fitted (least squares) to the heights of `points`, `dt` apart, m/s².
fn fall_mps2(points: &[Vec3], dt: f32) -> f32 {
    // Normal equations of y = a t² + b t + c, t centred for conditioning.
    let n = points.len() as f64;
    let mid = (n - 1.0) / 2.0;
    let (mut s, mut sy) = ([0.0f64; 5], [0.0f64; 3]);
    for (k, p) in points.iter().enumerate() {
        let t = (k as f64 - mid) * f64::from(dt);
        let y = f64::from(p.y);
        for (e, v) in s.iter_mut().enumerate() {
            *v += t.powi(e as i32);
        }
        for (e, v) in sy.iter_mut().enumerate() {
            *v += y * t.powi(e as i32);
        }
    }
    // Solve [[s4 s3 s2] [s3 s2 s1] [s2 s1 s0]] [a b c] = [sy2 sy1 sy0] by Cramer's rule.
    let m = [[s[4], s[3], s[2]], [s[3], s[2], s[1]], [s[2], s[1], s[0]]];
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let mut ma = m;
    for (row, v) in ma.iter_mut().zip([sy[2], sy[1], sy[0]]) {
        row[0] = v;
    }
    (-2.0 * det(ma) / det(m)) as f32
}
