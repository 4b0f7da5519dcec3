//! The greedy fit on a hand-made library whose right answer can be worked out on paper.
//!
//! Every step lasts 0.6 s (6 frames at 10 fps). The "good" steps carry the root 0.1 m per frame along the support
//! foot's +X from 0.3 m behind it, 0.1 m to the side, and land the swing foot 0.6 m ahead and 0.2 m across: chained,
//! they walk a straight line at exactly 1 m/s with the root on it. The distractors are slower or veer off, so on a
//! 1 m/s line through (0, 0) the fit must take good steps only, every one unrotated, with footprints at x = 0.3,
//! 0.9, 1.5, … alternating 0.1 m either side of the line.

use glam::{Quat, Vec2, Vec3};

use footfall::motion::feet::Side;
use footfall::motion::ground::GroundFrame;
use footfall::motion::library::Library;
use footfall::motion::steps::{Footprint, Step};
use footfall::planning::metrics::measure;
use footfall::planning::path::Path;
use footfall::planning::{Method, PlanError, fit};

/// A step with the support foot at the origin, moving the root at `speed_mps` and drifting it `veer` m a frame across.
fn step(swing: Side, speed_mps: f32, veer: f32) -> Step {
    let dt = 0.1;
    // Seen from the support foot, the body is on the side the swing foot is: −z is the character's left.
    let side = if swing == Side::Left { -1.0 } else { 1.0 };
    let root: Vec<Vec2> =
        (0..6).map(|k| Vec2::new(-0.3 + speed_mps * dt * k as f32, 0.1 * side + veer * k as f32)).collect();
    Step {
        source: 0,
        swing,
        first_frame: 0,
        touchdown_frame: 4,
        end_frame: 6,
        frame_time_s: dt,
        starts_from_rest: false,
        ends_at_rest: false,
        capture_from_step: GroundFrame { origin: Vec2::ZERO, yaw: 0.0 },
        floor_height_m: 0.0,
        swing_start: Footprint { position: Vec2::new(-0.6, 0.2 * side), yaw: 0.0 },
        swing_end: Footprint { position: Vec2::new(6.0 * speed_mps * dt, 0.2 * side), yaw: 0.0 },
        root_height_m: vec![0.9; 6],
        root_heading: vec![0.0; 6],
        root,
        pose_rotations: vec![Quat::IDENTITY; 0],
        pose_translations: vec![Vec3::ZERO; 0],
        mirrored: false,
        gait: footfall::motion::steps::Gait::Walk,
    }
}

fn library() -> Library {
    let steps = vec![
        step(Side::Left, 1.0, 0.0),   // 0: good, right foot planted
        step(Side::Left, 0.5, 0.0),   // 1: too slow
        step(Side::Right, 0.5, 0.0),  // 2: too slow
        step(Side::Right, 1.0, 0.0),  // 3: good, left foot planted
        step(Side::Right, 1.0, 0.05), // 4: veers off
        step(Side::Left, 1.0, -0.05), // 5: veers off
    ];
    Library { sources: Vec::new(), steps }
}

fn line() -> Path {
    let points: Vec<Vec2> = (0..=3).map(|i| Vec2::new(i as f32, 0.0)).collect();
    Path::one_second_apart("line3", &points).expect("a valid path")
}

#[test]
fn greedy_takes_the_steps_worked_out_by_hand() {
    let library = library();
    let plan = fit(&library, &line(), Method::GREEDY).expect("fits");
    let chosen: Vec<usize> = plan.steps.iter().map(|s| s.library_step).collect();
    assert_eq!(chosen, vec![0, 3, 0, 3, 0], "five 0.6 s steps cover the 3 s line");
    for (k, s) in plan.steps.iter().enumerate() {
        assert!((s.start_s - 0.6 * k as f32).abs() < 1e-4);
        assert!(s.world_from_step.yaw.abs() < 1e-4, "step {k} rotated by {}", s.world_from_step.yaw);
        assert!(s.cost.path_m < 1e-4 && s.cost.final_m < 1e-4, "step {k} costs {:?}", s.cost);
        assert!((s.cost.total - (-0.06)).abs() < 1e-4);
    }
    let feet = plan.footprints();
    assert_eq!(feet.len(), 6);
    for (k, f) in feet.iter().enumerate() {
        let side = if k % 2 == 0 { Side::Right } else { Side::Left };
        let expected = Vec2::new(0.3 + 0.6 * k as f32, if side == Side::Right { 0.1 } else { -0.1 });
        assert_eq!(f.side, side, "footprint {k}");
        assert!(f.position.distance(expected) < 1e-4, "footprint {k} at {:?}, expected {expected:?}", f.position);
    }
    let m = measure(&plan, &line(), 0.0);
    assert!(m.mean_path_error_m < 1e-3 && m.max_path_error_m < 1e-3, "{m:?}");
    assert!(m.mean_heading_error_deg < 0.01);
    assert!((m.coverage - 1.0).abs() < 1e-4);
}

#[test]
fn a_slower_path_makes_greedy_take_slow_steps() {
    let library = library();
    let points: Vec<Vec2> = (0..=3).map(|i| Vec2::new(0.5 * i as f32, 0.0)).collect();
    let path = Path::one_second_apart("slow", &points).expect("valid");
    let plan = fit(&library, &path, Method::GREEDY).expect("fits");
    assert!(
        plan.steps.iter().all(|s| [1, 2].contains(&s.library_step)),
        "{:?}",
        plan.steps.iter().map(|s| s.library_step).collect::<Vec<_>>()
    );
}

#[test]
fn libraries_that_cannot_walk_are_refused() {
    let empty = Library::default();
    assert_eq!(fit(&empty, &line(), Method::GREEDY).err(), Some(PlanError::EmptyLibrary));
    let mut one_side = library();
    one_side.steps.retain(|s| s.swing == Side::Right);
    let err = fit(&one_side, &line(), Method::GREEDY).expect_err("one side only");
    assert_eq!(err, PlanError::OneSideOnly { have: Side::Right, found: 3 });
}

#[test]
fn plans_round_trip_through_json() {
    let plan = fit(&library(), &line(), Method::GREEDY).expect("fits");
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join("plan.json");
    plan.save(&file).expect("saves");
    let again = footfall::planning::plan::Plan::load(&file).expect("loads");
    assert_eq!(again, plan);
}
