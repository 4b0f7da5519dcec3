//! Property tests (proptest) of invariants every input must keep: the curve passes through its control points; a
//! plan's feet alternate, each step starts where the previous one landed and time only moves forward; retargeting a
//! skeleton onto itself is the identity; a library saved and loaded is the same library.

use std::path::Path as FsPath;
use std::sync::OnceLock;

use footfall::motion::library::Library;
use footfall::planning::path::{Constraints, ControlPoint, Path};
use footfall::planning::{Method, fit, prepare_library};
use footfall::walk::character::Character;
use footfall::walk::retarget::{BoneMap, Joints, Retargeter, Role};
use glam::Vec2;
use proptest::prelude::*;

/// Bandai (both sets) and subject 131 with their mirror images: two skeletons, walks forwards, backwards and
/// diagonally, turns, starts and stops.
fn library() -> &'static Library {
    static LIB: OnceLock<Library> = OnceLock::new();
    LIB.get_or_init(|| {
        let sets = ["bandai", "bandai-1", "cmu-131"].map(crate::common::mocap);
        let lib = crate::common::build(&sets);
        prepare_library(lib, Method::BEST).0
    })
}

/// Control points a hand might draw: 2–7 points, each 0.3–2 m on from the last in any direction, 0.5–2 s apart.
fn drawn_points() -> impl Strategy<Value = Vec<ControlPoint>> {
    prop::collection::vec((0.3f32..2.0, -3.2f32..3.2, 0.5f32..2.0), 1..7).prop_map(|legs| {
        let mut points = vec![ControlPoint { position: Vec2::ZERO, time_s: 0.0 }];
        for (length, angle, dt) in legs {
            let last = points[points.len() - 1];
            points.push(ControlPoint {
                position: last.position + length * Vec2::new(angle.cos(), angle.sin()),
                time_s: last.time_s + dt,
            });
        }
        points
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn the_curve_passes_through_its_control_points_at_their_times(points in drawn_points()) {
        let path = Path::new("drawn", points.clone()).expect("valid points");
        let mut arc = 0.0;
        for p in &points {
            let at = path.at(p.time_s);
            prop_assert!(at.position.distance(p.position) < 1e-3, "{:?} at {} s", at.position, p.time_s);
            prop_assert!(at.arc_length_m >= arc - 1e-4, "arc length goes back");
            arc = at.arc_length_m;
        }
    }
}

proptest! {
    // Each case plans twice; 12 cases keep the debug build's run short.
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    #[test]
    fn a_path_that_ends_under_way_is_walked_through_its_end(points in drawn_points()) {
        let walks_on = Constraints { ends_under_way: true, ..Constraints::default() };
        let path = Path::new("drawn", points).expect("valid points").with_constraints(walks_on).expect("valid");
        let plan = fit(library(), &path, Method::BEST).expect("fits");
        let last = plan.steps.last().expect("steps");
        // It never stops short: its last step ends at or after the end, and is then no more than one step past it.
        prop_assert!(last.end_s() >= path.end_s() - 1e-4, "ends at {} s, the path at {} s", last.end_s(), path.end_s());
        prop_assert!(last.start_s < path.end_s() + 1e-4, "a step begun after the end: {} s", last.start_s);
        for pair in plan.steps.windows(2) {
            prop_assert_eq!(pair[1].swing, pair[0].swing.other());
            prop_assert!(pair[1].support.position.distance(pair[0].landing.position) < 1e-4);
        }
        let m = footfall::planning::metrics::measure(&plan, &path, 0.0);
        prop_assert!(m.mean_path_error_m.is_finite() && m.final_error_m.is_finite(), "{:?}", m);
    }

    #[test]
    fn plans_alternate_feet_chain_footprints_and_run_forward(points in drawn_points()) {
        let path = Path::new("drawn", points).expect("valid points");
        for method in [Method::GREEDY, Method::BEST] {
            let plan = fit(library(), &path, method).expect("fits");
            prop_assert!(!plan.steps.is_empty());
            prop_assert!((plan.steps[0].start_s - path.start_s()).abs() < 1e-4);
            for pair in plan.steps.windows(2) {
                let (a, b) = (&pair[0], &pair[1]);
                prop_assert_eq!(b.swing, a.swing.other(), "{}: feet alternate", method.name());
                prop_assert!(b.support.position.distance(a.landing.position) < 1e-4, "{}: support on landing", method.name());
                prop_assert!((b.start_s - a.end_s()).abs() < 1e-4 && b.end_s() > b.start_s, "{}: time", method.name());
                prop_assert!(a.landing.time_s >= a.start_s && a.landing.time_s <= a.end_s(), "{}: landing at {} s in a step of {}..{} s, step {:?}", method.name(), a.landing.time_s, a.start_s, a.end_s(), (a.first_frame, a.end_frame, &a.source_file));
            }
        }
    }

    #[test]
    fn a_skeleton_retargeted_onto_itself_is_the_identity(step in 0usize..10_000, phase in 0.0f32..1.0) {
        let lib = library();
        let step = &lib.steps[step % lib.steps.len()];
        let source = &lib.sources[step.source];
        let skeleton = &source.skeleton;
        let character = Character::from_skeleton(skeleton, "skeleton");
        let map = BoneMap::find(&Joints { names: &skeleton.names, parents: &skeleton.parents });
        let retargeter = Retargeter::new(skeleton, &map, &character, &map, 0.0).expect("retargets");
        let frame = ((step.frame_count() - 1) as f32 * phase) as usize;
        let positions = step.joint_positions(skeleton, &source.translating_joints, frame);
        let hips = positions[map.get(Role::Hips).expect("hips")];
        let world = character.world_from_nodes(&retargeter.pose(&character, &positions, hips), retargeter.world_from_model);
        for role in Role::ALL {
            if let Some(j) = map.get(role) {
                let e = world[j].w_axis.truncate().distance(positions[j]);
                prop_assert!(e < 1e-3, "{:?} ({}) {} mm off, mirrored {}", role, skeleton.names[j], e * 1e3, step.mirrored);
            }
        }
    }

    #[test]
    fn a_saved_library_loads_back_exactly(picks in prop::collection::vec(0usize..10_000, 1..12), nudge in -1.0f32..1.0) {
        let lib = library();
        let mut steps: Vec<_> = picks.iter().map(|&i| lib.steps[i % lib.steps.len()].clone()).collect();
        // Arbitrary values round-trip too, not just what extraction happens to produce.
        steps[0].floor_height_m = nudge;
        steps[0].root[0].x += nudge;
        let small = Library { sources: lib.sources.clone(), steps };
        let back = Library::from_bytes(&small.to_bytes(), FsPath::new("memory")).expect("loads");
        prop_assert_eq!(back, small);
    }
}
