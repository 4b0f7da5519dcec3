//! Cutting takes into steps: a bundled dash cut contact to contact, and synthetic walks backwards, sideways and over
//! the toes.

use super::*;
use crate::motion::clip::Clip;
use crate::motion::contact::{ContactParams, foot_contacts};
use crate::motion::kinematics::Poses;

const DT: f32 = 1.0 / 30.0;
const SWING_S: f32 = 0.4;
const STEP_S: f32 = 0.6;

/// A body facing +X that stands 1 s, swings its feet in turn (left first) onto `landings` (ground points), and
/// stands 1 s more. Swings last 0.4 s with 0.2 s of double support between. The pelvis follows the feet's
/// midpoint averaged over one step, so it moves steadily while walking and is still while standing. With
/// `push_off`, each foot rolls up onto its toes for the 0.2 s before it lifts, its ankle rising and swinging round
/// the planted toe to 150° (a bouncy push-off). Every joint is a root, so the poses are the local transforms.
fn walk(landings: &[Vec2], push_off: bool) -> Take {
    let n = ((2.0 + STEP_S * landings.len() as f32) / DT).ceil() as usize;
    let mut planted = [Vec2::new(0.0, -0.1), Vec2::new(0.0, 0.1)];
    // Per foot: (lift-off time, from, to).
    let mut swings: [Vec<(f32, Vec2, Vec2)>; 2] = [Vec::new(), Vec::new()];
    for (k, &to) in landings.iter().enumerate() {
        let side = k % 2;
        swings[side].push((1.0 + STEP_S * k as f32, planted[side], to));
        planted[side] = to;
    }
    let foot_at = |side: usize, t: f32| {
        let mut at = (if side == 0 { Vec2::new(0.0, -0.1) } else { Vec2::new(0.0, 0.1) }, 0.0);
        for &(lift, from, to) in &swings[side] {
            let u = ((t - lift) / SWING_S).clamp(0.0, 1.0);
            if t >= lift {
                let along = u - (u * std::f32::consts::TAU).sin() / std::f32::consts::TAU;
                at = (from.lerp(to, along), 0.1 * (u * std::f32::consts::PI).sin());
            }
        }
        at
    };
    let rolled = |side: usize, t: f32| {
        let lift = swings[side].iter().map(|s| s.0).find(|&lift| (lift - 0.2..lift).contains(&t))?;
        push_off.then_some((t - (lift - 0.2)) / 0.2)
    };
    let feet: Vec<[(Vec2, f32); 2]> = (0..n).map(|f| [0, 1].map(|s| foot_at(s, f as f32 * DT))).collect();
    let mid: Vec<Vec2> = feet.iter().map(|[l, r]| (l.0 + r.0) / 2.0).collect();
    let width = (STEP_S / DT).round() as usize;
    let smooth = |axis: fn(Vec2) -> f32| moving_average(&mid.iter().map(|&p| axis(p)).collect::<Vec<_>>(), width);
    let (px, pz) = (smooth(|p| p.x), smooth(|p| p.y));
    // Hips, then per side: hip, ankle, toe.
    let names = ["Hips", "LeftUpLeg", "LeftFoot", "LeftToe", "RightUpLeg", "RightFoot", "RightToe"];
    let mut positions = Vec::with_capacity(n * names.len());
    for f in 0..n {
        let pelvis = Vec3::new(px[f], 0.9, pz[f]);
        positions.push(pelvis);
        for (side, across) in [(0, -0.1), (1, 0.1)] {
            let (at, lift) = feet[f][side];
            let mut ankle = Vec3::new(at.x, 0.08 + lift, at.y);
            let toe = ankle + Vec3::new(0.15, -0.06, 0.0);
            if let Some(u) = rolled(side, f as f32 * DT) {
                let (s, c) = (150f32.to_radians() * u).sin_cos();
                ankle = toe + Vec3::new(-0.15 * c, 0.06 + 0.07 * u, 0.15 * s);
            }
            positions.extend([pelvis + Vec3::new(0.0, 0.0, across), ankle, toe]);
        }
    }
    let j = names.len();
    let skeleton = Skeleton {
        names: names.iter().map(|s| s.to_string()).collect(),
        parents: vec![None; j],
        rest_translations: positions[..j].to_vec(),
        end_sites: vec![None; j],
    };
    let track = |joint: usize| (0..n).map(|f| positions[f * j + joint]).collect::<Vec<_>>();
    let contacts = [(2, 3), (5, 6)]
        .map(|(ankle, toe)| foot_contacts(&track(ankle), Some(&track(toe)), DT, &ContactParams::default()));
    let rotations = vec![Quat::IDENTITY; n * j];
    let clip =
        Clip { skeleton, frame_time_s: DT, local_translations: positions.clone(), local_rotations: rotations.clone() };
    super::closed_form::synthetic_take(
        clip,
        Poses { joint_count: j, positions, rotations },
        contacts,
        vec![Span { start: 0, end: n }],
    )
}

/// Checks that every step faces +X (support foot and hips) whichever way it goes, and that only the first step
/// starts from rest and only the last ends at rest; returns the steps.
fn cut_facing_x(landings: &[Vec2], push_off: bool) -> Vec<Step> {
    let x = extract_steps(&walk(landings, push_off), 0, &StepParams::default());
    assert_eq!(x.steps.len(), landings.len(), "one step per swing: {x:?}");
    for (k, s) in x.steps.iter().enumerate() {
        assert_eq!(s.swing, if k % 2 == 0 { Side::Left } else { Side::Right });
        // Within 1.7° (the first frames of a push-off still look flat, and the frame is the support foot's).
        let yaws = (s.swing_start.yaw, s.swing_end.yaw);
        assert!(yaws.0.abs() < 0.03 && yaws.1.abs() < 0.03, "step {k}: feet turned {yaws:?} rad");
        assert!(s.root_heading.iter().all(|h| h.abs() < 0.03), "step {k}: the body faces +X throughout");
        assert_eq!(
            (s.starts_from_rest, s.ends_at_rest),
            (k == 0, k + 1 == landings.len()),
            "step {k} of {}: frames {}..{}",
            landings.len(),
            s.first_frame,
            s.end_frame
        );
    }
    x.steps
}

#[test]
fn a_run_is_cut_contact_to_contact_with_its_flights_kept() {
    // Bandai's dash_musical (assets/running): 3.7 m/s, contacts of 3-4 frames between flights of 4-5.
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("assets/running/bandai-run/dataset-1_dash_musical_001.bvh");
    let take = Take::load(&file, &crate::motion::take::LoadOptions::default()).expect("bundled dash loads");
    let x = extract_steps(&take, 0, &StepParams::default());
    assert_eq!((x.steps.len(), x.no_support), (6, 0), "{:?}", take.contacts);
    for (k, s) in x.steps.iter().enumerate() {
        assert_eq!(s.gait, Gait::Run, "step {k}");
        // From the support foot's touchdown to the swing foot's: the support contact, then a flight.
        let support = take.contacts[s.support().index()].iter().find(|c| c.start == s.first_frame);
        let support = support.unwrap_or_else(|| panic!("step {k} starts at frame {}", s.first_frame));
        assert!(support.end < s.touchdown_frame && s.touchdown_frame == s.end_frame, "step {k}: {s:?}");
        assert!((3.0..4.5).contains(&s.speed_mps()), "step {k}: {} m/s", s.speed_mps());
        assert!((0.8..1.6).contains(&s.length_m()), "step {k}: {} m", s.length_m());
    }
    for pair in x.steps.windows(2) {
        assert_eq!(pair[0].end_frame, pair[1].first_frame, "running steps tile time");
        assert_ne!(pair[0].swing, pair[1].swing);
    }
}

#[test]
fn a_backward_walk_lands_each_foot_behind_the_other() {
    let landings: Vec<Vec2> =
        (1..=6).map(|k| Vec2::new(-0.6 * k as f32, if k % 2 == 1 { -0.1 } else { 0.1 })).collect();
    for s in cut_facing_x(&landings, false) {
        let across = if s.swing == Side::Left { -0.2 } else { 0.2 };
        assert!(s.swing_end.position.distance(Vec2::new(-0.6, across)) < 0.02, "{:?}", s.swing_end);
        let (first, last) = (s.root[0], s.root[s.root.len() - 1]);
        assert!(last.x < first.x - 0.1, "the pelvis goes back: {first} → {last}");
    }
}

#[test]
fn a_push_off_over_the_toes_leaves_the_footprints_facing_the_flat_foot() {
    // Found on Bandai's "happy" sideways walks, whose steps' frames the push-off turned 23° off the planted foot.
    let landings: Vec<Vec2> = (1..=6).map(|k| Vec2::new(0.6 * k as f32, if k % 2 == 1 { -0.1 } else { 0.1 })).collect();
    for s in cut_facing_x(&landings, true) {
        assert!(s.swing_end.position.x > 0.55, "{:?}", s.swing_end);
    }
}

#[test]
fn a_sideways_walk_lands_the_leading_foot_to_the_side() {
    // Side steps to the left (−Z) facing +X: the left foot steps 0.5 m out, the right closes to 0.2 m from it.
    let (mut left, mut landings) = (-0.1, Vec::new());
    for k in 0..6 {
        if k % 2 == 0 {
            left -= 0.5;
            landings.push(Vec2::new(0.0, left));
        } else {
            landings.push(Vec2::new(0.0, left + 0.2));
        }
    }
    for s in cut_facing_x(&landings, false) {
        let across = if s.swing == Side::Left { -0.7 } else { 0.2 };
        assert!(s.swing_end.position.distance(Vec2::new(0.0, across)) < 0.02, "{:?}", s.swing_end);
        let (first, last) = (s.root[0], s.root[s.root.len() - 1]);
        assert!(last.y < first.y - 0.1 && (last.x - first.x).abs() < 0.02, "the pelvis goes left: {first} → {last}");
    }
}
