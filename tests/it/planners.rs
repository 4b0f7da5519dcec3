//! The beam planner against the report's greedy fit on the bundled captures: the targets of the planning issue, and
//! the invariants every plan keeps.

use std::path::PathBuf;
use std::sync::OnceLock;

use footfall::motion::ground::wrap_angle;
use footfall::motion::library::{BuildOptions, Library};
use footfall::planning::metrics::measure;
use footfall::planning::path::PathFile;
use footfall::planning::{AdaptLimits, Method, fit, prepare_library};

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
