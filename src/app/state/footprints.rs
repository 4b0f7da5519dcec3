//! The plan's footprints under the pointer, and what the panel says of one.

use glam::Vec2;

use super::{AppState, nearest_within};
use crate::planning::plan::Plan;

impl AppState {
    /// The step whose landing footprint (or, for index 0, the first support footprint) is nearest to `p` within
    /// `radius_m`, as an index into [`Plan::footprints`].
    pub fn pick_footprint(plan: &Plan, p: Vec2, radius_m: f32) -> Option<usize> {
        nearest_within(plan.footprints().iter().map(|f| f.position.distance(p)), radius_m)
    }

    /// What a footprint's step was made from and cost, in lines for the panel: index `k` of [`Plan::footprints`].
    pub fn footprint_info(plan: &Plan, k: usize) -> Vec<String> {
        let prints = plan.footprints();
        let Some(print) = prints.get(k) else { return Vec::new() };
        // Footprint 0 is the first step's support foot; footprint k ≥ 1 is step k − 1's landing.
        let Some(step) = plan.steps.get(k.saturating_sub(1)) else { return Vec::new() };
        let file = step.source_file.file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        let a = step.adapt;
        vec![
            format!("footprint {k}: {} foot at {:.2} s", print.side.name(), print.time_s),
            format!("step {} from {file}, frames {}..{}", k.saturating_sub(1), step.first_frame, step.end_frame),
            format!(
                "E_path {:.3} m, E_final {:.3} m, E_time {:.2} s, total {:.3}",
                step.cost.path_m, step.cost.final_m, step.cost.time_s, step.cost.total
            ),
            format!(
                "adapted: time ×{:.2}, stride ×{:.2}, bend {:+.0}°",
                a.time_scale,
                a.stride_scale,
                a.bend_rad.to_degrees()
            ),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn footprints_are_picked_near_the_cursor_and_described() {
        use crate::motion::library::{BuildOptions, Library};
        use crate::planning::{Method, fit};
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/mocap/bandai");
        let (library, _) = Library::build(&[dir], &BuildOptions::default(), &|_| {}).expect("builds");
        let path = crate::planning::path::PathFile::builtin("line").expect("line");
        let plan = fit(&library, &path, Method::BEST).expect("fits");
        let prints = plan.footprints();
        let third = prints[3].position;
        assert_eq!(AppState::pick_footprint(&plan, third + Vec2::new(0.03, 0.0), 0.1), Some(3));
        assert_eq!(AppState::pick_footprint(&plan, Vec2::new(5.0, 3.0), 0.1), None, "far from every footprint");
        let info = AppState::footprint_info(&plan, 3);
        assert!(info[1].contains(".bvh") && info[1].contains(&format!("frames {}", plan.steps[2].first_frame)));
        assert!(info[2].starts_with("E_path"));
    }
}
