//! What the beam planner precomputes per library step, so scoring a candidate is arithmetic on a few numbers.

use glam::Vec2;

use crate::motion::ground::yaw_of;
use crate::motion::steps::Step;

/// Rate at which a candidate's frames are compared with the path during search, Hz. The metrics use every frame;
/// a root moves about 4 cm between these samples, far less than the errors the search tells apart.
const SEARCH_SAMPLE_HZ: f32 = 30.0;

/// A root still moving slower than this at a step's end counts as resting for the planner's cost, m/s: the motion
/// layer's own threshold for [`Step::ends_at_rest`] (`StepParams::rest_speed_mps`).
pub const REST_SPEED_MPS: f32 = 0.2;

/// Mean root ground speed over the step's last 0.1 s (at least one frame), m/s.
pub fn end_speed_mps(step: &Step) -> f32 {
    let n = step.root.len();
    if n < 2 {
        return 0.0;
    }
    let dt = step.frame_time_s.max(1e-4);
    let frames = ((0.1 / dt).round() as usize).clamp(1, n - 1);
    step.root[n - 1].distance(step.root[n - 1 - frames]) / (frames as f32 * dt)
}

/// One step's summary, in its own frame (support foot at the origin facing +X).
#[derive(Clone, Debug)]
pub struct StepFeatures {
    /// First root.
    pub root_start: Vec2,
    /// Last root.
    pub root_end: Vec2,
    /// Direction of the last root from the support foot, rad.
    pub root_end_yaw: f32,
    /// Distance of the last root from the support foot, m.
    pub root_end_m: f32,
    /// Direction from the first root to the last, rad.
    pub travel_yaw: f32,
    /// Root ground velocity at the start and at the end, m/s.
    pub velocity_start: Vec2,
    /// See `velocity_start`.
    pub velocity_end: Vec2,
    /// Body heading at the end, rad.
    pub heading_end: f32,
    /// Captured duration, s.
    pub duration_s: f32,
    /// Time of the last root after the step's start, s (a frame less than the duration).
    pub last_root_s: f32,
    /// Mean root speed, first to last root, m/s.
    pub speed_mps: f32,
    /// Frames compared with the path during search, with their easing weights.
    pub samples: Vec<(usize, f32)>,
    /// Root ground speed over the last 0.1 s, m/s.
    pub end_speed_mps: f32,
    /// True when the step comes to a standstill ([`Step::ends_at_rest`], marked by the motion layer).
    pub ends_at_rest: bool,
    /// Direction of travel from the support foot to the landing, against the body's mean heading, rad: 0 walking
    /// forwards, ±π/2 sideways, π backwards.
    pub travel_off_heading: f32,
}

impl StepFeatures {
    /// Summarises `step`.
    pub fn of(step: &Step) -> Self {
        let n = step.root.len();
        let dt = step.frame_time_s.max(1e-4);
        let (first, last) =
            (step.root.first().copied().unwrap_or_default(), step.root.last().copied().unwrap_or_default());
        let velocity = |a: usize, b: usize| (step.root[b] - step.root[a]) / ((b - a).max(1) as f32 * dt);
        let (velocity_start, velocity_end) =
            if n >= 2 { (velocity(0, 1.min(n - 1)), velocity(n - 2, n - 1)) } else { (Vec2::ZERO, Vec2::ZERO) };
        let every = ((1.0 / (SEARCH_SAMPLE_HZ * dt)).round() as usize).max(1);
        let mut samples: Vec<(usize, f32)> =
            (0..n).step_by(every).map(|k| (k, super::Adaptation::weight(step, k as f32))).collect();
        if n > 0 && samples.last().is_none_or(|s| s.0 != n - 1) {
            samples.push((n - 1, 1.0));
        }
        let duration_s = step.duration_s();
        Self {
            root_start: first,
            root_end: last,
            root_end_yaw: yaw_of(last),
            root_end_m: last.length(),
            travel_yaw: yaw_of(last - first),
            velocity_start,
            velocity_end,
            heading_end: step.root_heading.last().copied().unwrap_or(0.0),
            duration_s,
            last_root_s: n.saturating_sub(1) as f32 * dt,
            speed_mps: first.distance(last) / duration_s.max(1e-3),
            samples,
            end_speed_mps: end_speed_mps(step),
            ends_at_rest: step.ends_at_rest,
            travel_off_heading: travel_off_heading(step),
        }
    }
}

/// Which way `step` travels relative to where the body faces, rad (see [`StepFeatures::travel_off_heading`]); 0 for
/// a step whose root moves under 5 cm.
pub fn travel_off_heading(step: &Step) -> f32 {
    let (Some(&a), Some(&b)) = (step.root.first(), step.root.last()) else { return 0.0 };
    if a.distance(b) < 0.05 {
        return 0.0;
    }
    track_off_heading(&step.root, &step.root_heading)
}

/// Which way a ground track travels against its heading (per frame, rad), rad: frame by frame, weighted by distance,
/// so a body that turns while it walks forwards has its velocity along its heading at every moment though its chord
/// is not along its mean heading.
pub fn track_off_heading(root: &[Vec2], heading: &[f32]) -> f32 {
    let (mut along, mut across) = (0.0, 0.0);
    for (pair, &heading) in root.windows(2).zip(heading.iter().skip(1)) {
        let moved = pair[1] - pair[0];
        let off = yaw_of(moved) - heading;
        along += moved.length() * off.cos();
        across += moved.length() * off.sin();
    }
    f32::atan2(across, along)
}
