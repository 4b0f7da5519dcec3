//! The greedy fit on the bundled captures: invariants every plan keeps, and bounds from the experiment's figures.

use footfall::motion::library::Library;
use footfall::planning::metrics::measure;
use footfall::planning::path::PathFile;
use footfall::planning::{Method, fit};

fn library(dataset: &str) -> Library {
    crate::common::captured(dataset).clone()
}

fn all() -> &'static Library {
    crate::common::captured("")
}

#[test]
fn plans_chain_feet_and_time_on_every_builtin_path() {
    for name in ["line", "spiral", "long"] {
        let path = PathFile::builtin(name).expect("built-in");
        let plan = fit(all(), &path, Method::GREEDY).expect("fits");
        assert!(!plan.steps.is_empty());
        for pair in plan.steps.windows(2) {
            let (a, b) = (&pair[0], &pair[1]);
            assert_eq!(b.swing, a.swing.other(), "{name}: feet alternate");
            assert!(b.support.position.distance(a.landing.position) < 1e-5, "{name}: support stands on the landing");
            assert!((b.start_s - a.end_s()).abs() < 1e-4, "{name}: time runs on without gaps");
        }
        let m = measure(&plan, &path, 0.0);
        let longest = all().steps.iter().map(|s| s.duration_s()).fold(0.0, f32::max);
        assert!(
            m.coverage >= 1.0 && m.coverage <= 1.0 + longest / path.duration_s(),
            "{name}: coverage {}",
            m.coverage
        );
    }
}

#[test]
fn fast_walks_follow_the_line_and_short_steps_fall_behind() {
    let line = PathFile::builtin("line").expect("built-in");
    // The experiment table: 0.046 m for the whole library, 0.044 m for bandai; a fit that loses the line is off
    // by metres, so 0.1 m separates them.
    for (name, lib) in [("all", all().clone()), ("bandai", library("bandai"))] {
        let m = measure(&fit(&lib, &line, Method::GREEDY).expect("fits"), &line, 0.0);
        assert!(m.mean_path_error_m < 0.1, "{name}: mean error {} m", m.mean_path_error_m);
        assert!(m.reached_fraction > 0.95, "{name}: reached {}", m.reached_fraction);
        assert!(m.mean_heading_error_deg < 20.0, "{name}: heading error {}", m.mean_heading_error_deg);
    }
    // Subject 131's steps average 0.37 m in 0.57 s (0.65 m/s): on the 1 m/s line it reaches about half way (47%).
    let m = measure(&fit(&library("cmu-131"), &line, Method::GREEDY).expect("fits"), &line, 0.0);
    assert!(m.reached_fraction < 0.7, "cmu-131 reached {}", m.reached_fraction);
    assert!(m.final_error_m > 2.0, "cmu-131 final error {}", m.final_error_m);
}

/// How far a walk got is measured along the path it walked, not by where it ends: a walk out and back ends at the
/// path's start, and a loop passes its start again, yet both reached their ends. One that falls behind on the way
/// out has not.
#[test]
fn a_walk_that_ends_where_it_began_reached_the_end() {
    let path_of = |name: &str, xs: &[f32]| {
        let points: Vec<glam::Vec2> = xs.iter().map(|&x| glam::Vec2::new(x, 0.0)).collect();
        footfall::planning::path::Path::one_second_apart(name, &points).expect("a valid path")
    };
    // Out 3 m and back exactly onto the start, and out, back and out again.
    for path in [
        path_of("out and back", &[0.0, 1.0, 2.0, 3.0, 2.0, 1.0, 0.0]),
        path_of("loop", &[0.0, 1.5, 3.0, 1.5, 0.0, 1.5, 3.0]),
    ] {
        let plan = fit(all(), &path, Method::BEST).expect("fits");
        let m = measure(&plan, &path, 0.0);
        assert!(m.mean_path_error_m < 0.1, "{}: follows it ({} m)", path.name(), m.mean_path_error_m);
        assert!(m.reached_fraction > 0.95, "{}: reached {}", path.name(), m.reached_fraction);
    }
    // Subject 131's short steps on a path twice as fast as a walk: it turns back with the clock long before the far
    // end (20% of the way).
    let fast = path_of("fast out and back", &[0.0, 2.0, 4.0, 6.0, 4.0, 2.0, 0.0]);
    let m = measure(&fit(&library("cmu-131"), &fast, Method::GREEDY).expect("fits"), &fast, 0.0);
    assert!(m.reached_fraction < 0.5, "cmu-131 reached {}", m.reached_fraction);
}
