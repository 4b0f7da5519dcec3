//! The planner's cost beyond the report's: every term in its own unit, with its weight documented and exposed.

use serde::{Deserialize, Serialize};

/// Weights of the beam planner's cost. A step placed at time `t` for `D` seconds costs
/// `D·(path·E_path + heading·E_heading) + final·E_final + seam terms + adaptation terms − duration·D`,
/// and a plan costs the sum over its steps, so the path and heading terms are integrals over the walk (a mean error
/// held twice as long costs twice as much) while seams and changes are paid once per step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CostWeights {
    /// Per metre of mean ground distance of the root to the path at the same time, per second (the report's E_path).
    pub path: f32,
    /// Per metre between the step's last root and the path at that time (the report's E_final).
    pub final_m: f32,
    /// Per radian of mean angle between body heading and path tangent, per second.
    pub heading: f32,
    /// Per metre the root jumps between the previous step's last frame and this one's first.
    pub seam_root_m: f32,
    /// Per m/s the root's ground velocity changes across the seam.
    pub seam_velocity: f32,
    /// Per metre between where the trailing (swing) foot starts and where it stood as the previous support foot.
    pub seam_foot_m: f32,
    /// Per radian the support foot turns in place at the seam, away from how it landed (foot yaw continuity).
    pub foot_yaw: f32,
    /// Per unit of |ln time_scale|: time warping.
    pub time_warp: f32,
    /// Per unit of |stride_scale − 1|.
    pub stride: f32,
    /// Per radian of bend.
    pub bend: f32,
    /// Reward per second of step: the report's −E_time/10, favouring long steps (fewer seams).
    pub duration: f32,
}

impl Default for CostWeights {
    /// Metres are the common currency: a 1 m seam jump and an end 1 m off cost the same, and following the path is
    /// worth three times as much per second (a step of about 0.7 s then trades 2 cm of path error against 4 cm of
    /// seam or end error; at 1 the search preferred steps that sway 3 cm further but need less time warping). Heading
    /// at 0.3 per radian makes 30° off the tangent cost about as much as 15 cm off the path. Root velocity at 0.3
    /// per m/s: a stop-start of 1 m/s at a seam is worth 30 cm. The trailing foot at 0.5 and foot yaw at 0.5 per rad
    /// (12° ≈ 5 cm) keep steps from sliding or spinning feet where a neighbour fits nearly as well. Adaptations are
    /// cheap enough to be used whenever they help by centimetres: the full ±20% stride costs 10 cm, full ±25% time
    /// 11 cm, a full 15° bend 8 cm. Duration at 0.1 per second is the report's weight.
    fn default() -> Self {
        Self {
            path: 3.0,
            final_m: 1.0,
            heading: 0.3,
            seam_root_m: 1.0,
            seam_velocity: 0.3,
            seam_foot_m: 0.5,
            foot_yaw: 0.5,
            time_warp: 0.5,
            stride: 0.5,
            bend: 0.3,
            duration: 0.1,
        }
    }
}
