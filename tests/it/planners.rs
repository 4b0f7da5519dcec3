//! The beam planner against the report's greedy fit on the bundled captures: the targets of the planning issue, and
//! the invariants every plan keeps.

use std::path::PathBuf;
use std::sync::OnceLock;

use footfall::motion::ground::wrap_angle;
use footfall::motion::library::{BuildOptions, Library};
use footfall::planning::metrics::measure;
use footfall::planning::path::PathFile;
use footfall::planning::path::{ControlPoint, Path};
use footfall::planning::{AdaptLimits, BeamFit, BeamOptions, Method, fit, prepare_library};
use glam::Vec2;

fn library(dataset: &str) -> Library {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/mocap").join(dataset);
    Library::build(&[dir], &BuildOptions::default(), &|_| {}).expect("bundled data builds").0
}

fn mean_error(dataset: &str, path: &str, method: Method) -> f32 {
    let (lib, notes) = prepare_library(library(dataset), method);
    assert!(notes.is_empty(), "{notes:?}");
    let path = PathFile::builtin(path).expect("built-in");
    measure(&fit(&lib, &path, method).expect("fits"), &path, 0.0).mean_path_error_m
}

#[test]
fn best_halves_greedys_error_on_the_spiral_with_bandai_turns() {
    // Measured: greedy 1.730 m, best 0.268 m.
    let greedy = mean_error("bandai", "spiral", Method::GREEDY);
    let best = mean_error("bandai", "spiral", Method::BEST);
    assert!(best <= 0.5 * greedy, "best {best} m against greedy {greedy} m");
}

#[test]
fn best_keeps_subject_07_on_the_line_within_5_cm() {
    // Measured: 0.041 m (greedy drifts off by metres: 6.4 m).
    let best = mean_error("cmu-07", "line", Method::BEST);
    assert!(best <= 0.05, "best {best} m");
}

fn all() -> &'static Library {
    static LIB: OnceLock<Library> = OnceLock::new();
    LIB.get_or_init(|| prepare_library(library(""), Method::BEST).0)
}

#[test]
fn adapted_plans_chain_feet_time_and_stay_within_their_limits() {
    let limits = AdaptLimits::default();
    for name in ["spiral", "long", "zigzag", "stopgo"] {
        let path = PathFile::builtin(name).expect("built-in");
        let plan = fit(all(), &path, Method::BEST).expect("fits");
        let m = measure(&plan, &path, 0.0);
        assert!(m.mean_path_error_m < 0.1, "{name}: mean error {}", m.mean_path_error_m);
        assert!(m.coverage > 0.95, "{name}: coverage {}", m.coverage);
        for pair in plan.steps.windows(2) {
            let (a, b) = (&pair[0], &pair[1]);
            assert_eq!(b.swing, a.swing.other(), "{name}: feet alternate");
            assert!(b.support.position.distance(a.landing.position) < 1e-4, "{name}: support on the landing");
            assert!((b.start_s - a.end_s()).abs() < 1e-4, "{name}: time runs on without gaps");
            // The support foot may pivot at a seam, but no further than the planner allows (15°).
            let pivot = wrap_angle(b.support.yaw - a.landing.yaw).abs();
            assert!(pivot <= 15f32.to_radians() + 1e-4, "{name}: pivot {} deg", pivot.to_degrees());
        }
        for s in &plan.steps {
            assert_eq!(limits.clamp(s.adapt), s.adapt, "{name}: adaptation within limits");
        }
        assert!(plan.steps.iter().any(|s| !s.adapt.is_identity()), "{name}: steps are adapted");
        assert!(plan.steps.iter().any(|s| all().steps[s.library_step].mirrored), "{name}: mirrored steps are used");
    }
}

/// The built-in `uturn` (out 3.3 m at 1.2 m/s, round a loop 0.4 m across and back: a user doubling back on a path),
/// or its mirror image (`side` -1), whose loop curls the other way.
fn there_and_back(side: f32) -> Path {
    let uturn = PathFile::builtin("uturn").expect("built-in");
    let points =
        uturn.points().iter().map(|p| ControlPoint { position: p.position * Vec2::new(1.0, side), ..*p }).collect();
    Path::new("there and back", points).expect("valid")
}

#[test]
fn a_path_that_doubles_back_is_walked_round_its_loop() {
    // Subject 07's steps walk straight: none turns more than a few degrees. Measured: the root at most 0.27 m off
    // the path, heading 9.4°, turning about as the captured turn-about does (90° of bend and pivot a step); with the
    // 15° allowed along a curve the walk overshoots the loop and comes back late, 2.63 m off at worst and 25° of
    // heading. With the whole library: 0.10 m against 0.61 m.
    let (lib, _) = prepare_library(library("cmu-07"), Method::BEST);
    for side in [1.0, -1.0] {
        let path = there_and_back(side);
        let turning = measure(&BeamFit::new(&lib, BeamOptions::default()).fit(&path, "best"), &path, 0.0);
        let along_a_curve = BeamOptions { turn_about_rad: 0.0, ..BeamOptions::default() };
        let curving = measure(&BeamFit::new(&lib, along_a_curve).fit(&path, "best"), &path, 0.0);
        assert!(turning.max_path_error_m < 0.35, "side {side}: max {} m", turning.max_path_error_m);
        assert!(turning.mean_heading_error_deg < 12.0, "side {side}: heading {} deg", turning.mean_heading_error_deg);
        assert!(
            curving.max_path_error_m > 3.0 * turning.max_path_error_m,
            "side {side}: {} m without the wider turn, {} m with it",
            curving.max_path_error_m,
            turning.max_path_error_m
        );
    }
}

#[test]
fn every_method_leaves_the_captured_indices_alone() {
    let (mirrored, _) = prepare_library(library("cmu-07"), Method::BEST);
    let captured = library("cmu-07");
    assert_eq!(mirrored.steps.len(), 2 * captured.steps.len());
    assert_eq!(&mirrored.steps[..captured.steps.len()], &captured.steps[..], "mirrored steps come after");
    let path = PathFile::builtin("line").expect("built-in");
    // Greedy plans on the prepared library are still valid for stitching: they index captured steps alike.
    let a = fit(&captured, &path, Method::GREEDY).expect("fits");
    assert!(a.steps.iter().all(|s| s.library_step < captured.steps.len()));
}
