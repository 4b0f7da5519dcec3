//! Mirrored steps on every bundled skeleton: the reflection of the captured pose, with the sides swapped.

use footfall::motion::feet::Side;
use footfall::motion::library::Library;
use footfall::motion::mirror::{SkeletonMirror, mirror_step, with_mirrored};
use footfall::walk::retarget::{BoneMap, Joints, Role};
use glam::{Vec2, Vec3};

fn library(dataset: &str) -> Library {
    crate::common::captured(dataset).clone()
}

#[test]
fn every_bundled_skeleton_mirrors_joint_for_joint() {
    // Captured skeletons are symmetric to within their calibration; measured worst mapped joint: cmu-07 1.7 mm,
    // Bandai 0.005 mm, cmu-131 30 mm (its arms differ, most at the wrists). A wrong axis or a missed partner puts
    // joints tens of centimetres off. Only mapped joints are checked: the iClone rig's face bones hang off rotated
    // local frames whose twist the rest offsets leave free, and no role uses them.
    for (dataset, tolerance_m) in [("cmu-07", 0.005), ("cmu-131", 0.04), ("bandai", 0.001), ("bandai-1", 0.001)] {
        let lib = library(dataset);
        let (with, notes) = with_mirrored(&lib);
        assert!(notes.is_empty(), "{dataset}: {notes:?}");
        assert_eq!(with.steps.len(), 2 * lib.steps.len());
        assert_eq!(with.count(Side::Left), lib.steps.len(), "{dataset}: mirroring swaps the swing sides");
        let source = &lib.sources[0];
        let mirror = SkeletonMirror::of(source).expect("mirrorable");
        let step = lib.steps_of(0).next().expect("a step");
        let m = mirror_step(step, source, &mirror);
        assert_eq!(m.swing, step.swing.other());
        assert!(m.mirrored);
        let tj = &source.translating_joints;
        let skeleton = &source.skeleton;
        let map = BoneMap::find(&Joints { names: &skeleton.names, parents: &skeleton.parents });
        let body: Vec<usize> = Role::ALL.iter().filter_map(|&r| map.get(r)).collect();
        assert!(body.len() >= 15, "{dataset}: {} roles mapped", body.len());
        let mut worst = 0.0f32;
        for f in [0, step.frame_count() / 2, step.frame_count() - 1] {
            let original = step.joint_positions(&source.skeleton, tj, f);
            let mirrored = m.joint_positions(&source.skeleton, tj, f);
            for &j in &body {
                let (p, q) = (mirrored[j], original[mirror.partner[j]]);
                let d = p.distance(Vec3::new(q.x, q.y, -q.z));
                worst = worst.max(d);
            }
        }
        assert!(worst < tolerance_m, "{dataset}: mirrored joints {worst} m from the reflected partners");
        // The ground data agrees with the pose: the mirrored root is the reflected root.
        let r = step.root[3];
        assert!((m.root[3] - Vec2::new(r.x, -r.y)).length() < 1e-6);
        assert!((m.swing_end.yaw + step.swing_end.yaw).abs() < 1e-6);
    }
}

#[test]
fn mirroring_twice_gives_the_step_back() {
    let lib = library("cmu-07");
    let source = &lib.sources[0];
    let mirror = SkeletonMirror::of(source).expect("mirrorable");
    let step = &lib.steps[0];
    let back = mirror_step(&mirror_step(step, source, &mirror), source, &mirror);
    assert_eq!(back.swing, step.swing);
    assert!(!back.mirrored);
    for (a, b) in back.pose_rotations.iter().zip(&step.pose_rotations) {
        assert!(a.dot(*b).abs() > 1.0 - 1e-5, "{a} vs {b}");
    }
    for (a, b) in back.pose_translations.iter().zip(&step.pose_translations) {
        assert!(a.distance(*b) < 1e-5);
    }
}
