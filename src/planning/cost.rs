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
    /// Per radian of mean angle between body heading and the facing the path asks, per second, where it asks one
    /// (in place of `heading`).
    pub facing: f32,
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
    /// Per footprint whose outline touches a keep-out region, plus this much again per metre of overlap.
    pub keep_out: f32,
    /// Per metre a footprint comes closer than [`KEEP_OUT_CLEARANCE_M`] to a keep-out region.
    pub clearance: f32,
    /// Per metre between a stone and the footprint that lands for it.
    pub stone_m: f32,
    /// Per radian between a stone's facing and the yaw of the foot that lands on it (and, for the goal stance's
    /// second foot, between its facing and the body's heading at the end).
    pub stone_yaw: f32,
    /// Per stone passed with no footprint on it.
    pub stone_miss: f32,
    /// Per m/s the root still moves (at least [`crate::planning::REST_SPEED_MPS`]) at the end of the step that
    /// completes the goal stance, unless that step comes to a standstill ([`crate::motion::steps::Step::ends_at_rest`]).
    pub rest: f32,
    /// Per unit of |ln(duration × cadence)|, where the path asks a cadence
    /// ([`crate::planning::path::Constraints::cadence_hz`]): a step as adapted lasting other than one step's time at
    /// that cadence.
    #[serde(default = "default_cadence")]
    pub cadence: f32,
}

fn default_cadence() -> f32 {
    CostWeights::default().cadence
}

/// How close a footprint may come to a keep-out region before it starts to cost, m: a person stepping past a
/// puddle or a curb leaves a few centimetres, and the margin absorbs the few millimetres a stitched foot can drift.
pub const KEEP_OUT_CLEARANCE_M: f32 = 0.05;

impl Default for CostWeights {
    /// Metres are the common currency: a 1 m seam jump and an end 1 m off cost the same, and following the path is
    /// worth three times as much per second (a step of about 0.7 s then trades 2 cm of path error against 4 cm of
    /// seam or end error; at 1 the search preferred steps that sway 3 cm further but need less time warping). Heading
    /// at 0.3 per radian makes 30° off the tangent cost about as much as 15 cm off the path. Root velocity at 0.3
    /// per m/s: a stop-start of 1 m/s at a seam is worth 30 cm. The trailing foot at 0.5 and foot yaw at 0.5 per rad
    /// (12° ≈ 5 cm) keep steps from sliding or spinning feet where a neighbour fits nearly as well. Adaptations are
    /// cheap enough to be used whenever they help by centimetres: the full ±20% stride costs 10 cm, full ±25% time
    /// 11 cm, a full 15° bend 8 cm. Duration at 0.1 per second is the report's weight.
    ///
    /// A facing the path asks is a requirement rather than style: 1 per radian per second, so walking 30° off it
    /// for a second costs as much as 17 cm off the path, and a second walked the wrong way round (π) outweighs the
    /// seams and turns of changing from backwards to forwards.
    ///
    /// The ground constraints are worth far more than style. A footprint on keep-out ground costs 100, as much as
    /// walking a metre off the path for half a minute: the search never pays it while any step fits beside the
    /// region, yet the beam never empties, so an impossible course still gets its best attempt. Coming within 5 cm
    /// of a region costs up to 10 cm (2 per metre), enough to leave a gap where it is cheap. A stone costs 10 per
    /// metre missed (a 5 cm miss = 50 cm of seam error: adaptation is used to the full before a stone is missed by
    /// centimetres) and 3 per radian of foot yaw (and, on the goal stance, of body heading at the end): 10° as much
    /// as a 5 cm miss, which on the bundled library's few closing steps balances the stance's position against its
    /// facing (at 2 the feet land exactly but 21° turned, at 3 within 6 cm and 6°, from 8 on the stance is left
    /// unstood). Passing a stone with no foot on it costs 5, more than any detour of a step or two that reaches it. Ending the goal stance on a step that does not come to rest costs 0.3
    /// per m/s it still moves (6 cm at the least), so of steps that fit the stance about equally one that stops is
    /// taken, and of the others the slowest.
    ///
    /// A cadence the path asks sets each step's time warp, and costs 1 per unit of |ln(duration × cadence)| where
    /// the warp's limits keep a step from it: a step 10 % longer or shorter than asked costs about 10 cm. On the 25
    /// bundled running clips, each asked its own cadence (`footfall resynth --ask-cadence`): cadence 0.4 % off,
    /// footprints 0.17 m, root 0.035 m mean (9.0 %, 0.38 m and 0.041 m asked none).
    fn default() -> Self {
        Self {
            path: 3.0,
            final_m: 1.0,
            heading: 0.3,
            facing: 1.0,
            seam_root_m: 1.0,
            seam_velocity: 0.3,
            seam_foot_m: 0.5,
            foot_yaw: 0.5,
            time_warp: 0.5,
            stride: 0.5,
            bend: 0.3,
            duration: 0.1,
            keep_out: 100.0,
            clearance: 2.0,
            stone_m: 10.0,
            stone_yaw: 3.0,
            stone_miss: 5.0,
            rest: 0.3,
            cadence: 1.0,
        }
    }
}
