//! Scores of a synthesized walk against the capture it imitates.

use glam::Vec3;
use serde::Serialize;

use super::GroundTruth;
use crate::motion::ground::wrap_angle;
use crate::planning::path::Path;
use crate::planning::plan::{Plan, RootSample, WorldFootprint, root_at};
use crate::walk::character::Character;
use crate::walk::metrics::measure_walk;
use crate::walk::{Walk, node_track};

/// Leaving a footprint unpaired costs as much as pairing it this far off, m: about a stride, so footprints are paired
/// even where the plan steps half a stride out of phase with the capture (subject 07's steps are 0.9 m long), and
/// only a surplus step, or one more than two strides off, is left unpaired.
const GAP_M: f32 = 1.0;

/// A joint whose 99th-percentile acceleration in the capture is below this barely moves, m/s²; its ratio would only
/// measure noise, so it is left out.
const MIN_ACCEL_MPS2: f32 = 0.5;

/// One capture's scores (or a group's, see [`super::summarise`]). A score that could not be measured is NaN, `null`
/// in JSON and "–" in tables, never 0.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Scores {
    /// Mean ground distance of the planned root to the capture's pelvis at the same time, m.
    pub root_mean_error_m: f32,
    /// Largest such distance, m (for a group: the largest of its captures').
    pub root_max_error_m: f32,
    /// Mean distance of the planned footprints to the capture's, paired in order and by side, m.
    pub footprint_error_m: f32,
    /// Mean heel-to-toe yaw difference of those pairs, degrees.
    pub footprint_yaw_error_deg: f32,
    /// Mean difference of their touchdown times, s.
    pub footprint_time_error_s: f32,
    /// Footprints of either walk left without a partner.
    pub unpaired_footprints: f32,
    /// Feet landing while the capture runs, planned minus captured ([`footfalls`]; for a group: the mean of its
    /// captures' absolute differences).
    pub step_count_difference: f32,
    /// Mean difference of the planned body heading to the capture's (both from the hips), degrees.
    pub heading_error_deg: f32,
    /// The same with both headings averaged over a stride (±0.5 s), so the sway within each stride does not count:
    /// how far the body's direction is off, degrees.
    pub stride_heading_error_deg: f32,
    /// Height-weighted foot slide of the stitched walk over the capture's own stitched through the same pipeline.
    pub foot_slide_ratio: f32,
    /// Per character joint, the 99th percentile of acceleration over frames; the median over joints of that over
    /// the capture's own.
    pub accel_p99_ratio: f32,
    /// The same, for the joint where the ratio is largest.
    pub accel_p99_worst_joint_ratio: f32,
    /// Largest change of the hips' velocity between frames at a seam, over the capture's own at its seams.
    pub seam_velocity_jump_ratio: f32,
    /// Contacts per second of the stitched walk against the capture's own stitched ([`Cadence`]), % off (for a
    /// group: the mean of its captures' absolute differences).
    pub cadence_error_pct: f32,
    /// Mean time a foot is down per contact, stitched walk minus the capture's own, s (a group: mean absolute).
    pub contact_time_error_s: f32,
    /// Time with neither foot down per contact (a run's flight; about 0 walking), stitched walk minus the capture's
    /// own, s (a group: mean absolute).
    pub flight_time_error_s: f32,
}

/// Scores `plan` against `truth`; the motion ratios need the synthesized and the capture's own stitched walks.
pub fn score(
    truth: &GroundTruth,
    plan: &Plan,
    walks: Option<(&Walk, &Walk)>,
    character: &Character,
    path: &Path,
) -> Scores {
    let track: Vec<RootSample> = plan.root_track().collect();
    let (mut sum_err, mut max_err, mut sum_heading) = (0.0f64, 0.0f32, 0.0f64);
    for (f, (&p, &h)) in truth.root.iter().zip(&truth.heading).enumerate() {
        let Some(s) = root_at(&track, f as f32 * truth.frame_time_s) else { continue };
        let e = s.position.distance(p);
        sum_err += f64::from(e);
        max_err = max_err.max(e);
        sum_heading += f64::from(wrap_angle(s.heading - h).abs());
    }
    let n = if track.is_empty() { 0 } else { truth.root.len() };
    let mean = |sum: f64| if n > 0 { (sum / n as f64) as f32 } else { f32::NAN };
    // Footprints the capture has time for: a walk that goes on past its end lands its last step after it.
    let planned: Vec<WorldFootprint> = plan.footprints().into_iter().filter(|f| f.time_s <= truth.last_s()).collect();
    let captured = &truth.footprints;
    let pairs = align_footprints(&planned, captured);
    let footfalls = footfalls(plan, truth);
    // A foot already down on the capture's first frame (time 0) has no touchdown in it, and its direction there
    // may be its toes rolling off: only its place counts.
    let over_pairs = |f: &dyn Fn(&WorldFootprint, &WorldFootprint) -> f32, placed_only: bool| {
        let values: Vec<f32> = pairs
            .iter()
            .filter(|&&(_, j)| placed_only || captured[j].time_s > 0.0)
            .map(|&(i, j)| f(&planned[i], &captured[j]))
            .collect();
        if values.is_empty() { f32::NAN } else { values.iter().sum::<f32>() / values.len() as f32 }
    };
    let mut scores = Scores {
        root_mean_error_m: mean(sum_err),
        root_max_error_m: if n > 0 { max_err } else { f32::NAN },
        footprint_error_m: over_pairs(&|a, b| a.position.distance(b.position), true),
        footprint_yaw_error_deg: over_pairs(&|a, b| wrap_angle(a.yaw - b.yaw).abs().to_degrees(), false),
        footprint_time_error_s: over_pairs(&|a, b| (a.time_s - b.time_s).abs(), false),
        unpaired_footprints: (planned.len() + captured.len() - 2 * pairs.len()) as f32,
        step_count_difference: footfalls.0 as f32 - footfalls.1 as f32,
        heading_error_deg: mean(sum_heading).to_degrees(),
        stride_heading_error_deg: stride_heading_error_deg(truth, &track),
        foot_slide_ratio: f32::NAN,
        accel_p99_ratio: f32::NAN,
        accel_p99_worst_joint_ratio: f32::NAN,
        seam_velocity_jump_ratio: f32::NAN,
        cadence_error_pct: f32::NAN,
        contact_time_error_s: f32::NAN,
        flight_time_error_s: f32::NAN,
    };
    if let Some((synth, own)) = walks {
        let slide = |w: &Walk| measure_walk(w, character, path).foot_slide_mm_per_frame;
        scores.foot_slide_ratio = ratio(slide(synth), slide(own));
        let (median, worst) = accel_ratios(&accel_p99(synth, character), &accel_p99(own, character));
        scores.accel_p99_ratio = median;
        scores.accel_p99_worst_joint_ratio = worst;
        scores.seam_velocity_jump_ratio =
            ratio(seam_velocity_jump(synth, character), seam_velocity_jump(own, character));
        let (a, b) = (Cadence::of(synth), Cadence::of(own));
        scores.cadence_error_pct = 100.0 * (ratio(a.contacts_per_s, b.contacts_per_s) - 1.0);
        scores.contact_time_error_s = a.contact_s - b.contact_s;
        scores.flight_time_error_s = a.flight_s - b.flight_s;
    }
    scores
}

/// How a stitched walk's feet take turns, from where they are planted ([`Walk::planted`]): both walks of a
/// resynthesis go through the same stitching, so a capture's own contacts are found as the synthesized walk's are.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cadence {
    /// Contacts of either foot per second of the walk.
    pub contacts_per_s: f32,
    /// Mean length of a contact, s.
    pub contact_s: f32,
    /// Time with neither foot planted over the number of contacts, s: a run's flight per step, 0 for a walk.
    pub flight_s: f32,
}

impl Cadence {
    /// The cadence of `walk`; NaN where no foot is ever planted or the walk has no frames.
    pub fn of(walk: &Walk) -> Self {
        let frames = walk.poses.len();
        let spans = walk.planted.iter().flatten();
        let contacts = spans.clone().count();
        let down_frames: usize = spans.map(|s| s.len()).sum();
        let planted = |k: usize| walk.planted.iter().flatten().any(|s| (s.start..s.end).contains(&k));
        let airborne = (0..frames).filter(|&k| !planted(k)).count();
        let per_contact = |frames: usize| {
            if contacts > 0 { frames as f32 / walk.fps / contacts as f32 } else { f32::NAN }
        };
        let duration_s = frames as f32 / walk.fps;
        Self {
            contacts_per_s: if contacts > 0 && duration_s > 0.0 { contacts as f32 / duration_s } else { f32::NAN },
            contact_s: per_contact(down_frames),
            flight_s: per_contact(airborne),
        }
    }
}

/// Feet landing while the capture runs, planned and captured: the steps both took in its time, counted alike
/// whether the cutter kept them whole or the file's start or end cut them (a foot already down on the first frame
/// did not land in it).
pub fn footfalls(plan: &Plan, truth: &GroundTruth) -> (usize, usize) {
    let within = |t: f32| t > 0.0 && t <= truth.last_s();
    let planned = plan.steps.iter().filter(|s| within(s.landing.time_s)).count();
    (planned, truth.footprints.iter().filter(|f| within(f.time_s)).count())
}

/// Half a stride, s: headings averaged over twice this leave out the sway of the hips with each step.
const STRIDE_HALF_S: f32 = 0.5;

/// Mean difference of the planned and captured headings, each averaged (as unit vectors) over ±[`STRIDE_HALF_S`].
fn stride_heading_error_deg(truth: &GroundTruth, track: &[RootSample]) -> f32 {
    let dt = truth.frame_time_s;
    let half = (STRIDE_HALF_S / dt).round() as usize;
    let planned: Vec<f32> =
        (0..truth.root.len()).filter_map(|k| root_at(track, k as f32 * dt).map(|s| s.heading)).collect();
    if planned.len() != truth.heading.len() || planned.is_empty() {
        return f32::NAN;
    }
    let average = |h: &[f32], k: usize| {
        let (a, b) = (k.saturating_sub(half), (k + half).min(h.len() - 1));
        crate::motion::ground::yaw_of(h[a..=b].iter().map(|&y| crate::motion::ground::dir_of(y)).sum())
    };
    let n = planned.len();
    let sum: f32 = (0..n).map(|k| wrap_angle(average(&planned, k) - average(&truth.heading, k)).abs()).sum();
    (sum / n as f32).to_degrees()
}

/// `a / b`, NaN where either is unmeasured or `b` is not positive.
fn ratio(a: f32, b: f32) -> f32 {
    if a.is_finite() && b.is_finite() && b > 0.0 { a / b } else { f32::NAN }
}

/// Pairs `(planned, captured)` of same-side footprints keeping both orders, chosen to minimise the summed distance
/// plus about a stride (1 m) per footprint left unpaired (an edit distance: a step taken or skipped shifts the
/// pairing once instead of misplacing every footprint after it).
pub fn align_footprints(planned: &[WorldFootprint], captured: &[WorldFootprint]) -> Vec<(usize, usize)> {
    let (n, m) = (planned.len(), captured.len());
    let at = |i: usize, j: usize| i * (m + 1) + j;
    let mut cost = vec![0.0f32; (n + 1) * (m + 1)];
    for i in 0..=n {
        for j in 0..=m {
            cost[at(i, j)] = match (i, j) {
                (0, _) | (_, 0) => (i + j) as f32 * GAP_M,
                _ => {
                    let (a, b) = (&planned[i - 1], &captured[j - 1]);
                    let pair = if a.side == b.side {
                        cost[at(i - 1, j - 1)] + a.position.distance(b.position)
                    } else {
                        f32::INFINITY
                    };
                    pair.min(cost[at(i - 1, j)] + GAP_M).min(cost[at(i, j - 1)] + GAP_M)
                }
            };
        }
    }
    let mut pairs = Vec::new();
    let (mut i, mut j) = (n, m);
    while i > 0 && j > 0 {
        let (a, b) = (&planned[i - 1], &captured[j - 1]);
        let here = cost[at(i, j)];
        if a.side == b.side && (here - cost[at(i - 1, j - 1)] - a.position.distance(b.position)).abs() < 1e-4 {
            pairs.push((i - 1, j - 1));
            i -= 1;
            j -= 1;
        } else if (here - cost[at(i - 1, j)] - GAP_M).abs() < 1e-4 {
            i -= 1;
        } else {
            j -= 1;
        }
    }
    pairs.reverse();
    pairs
}

/// Per character joint, the 99th percentile over frames of its acceleration (second differences), m/s².
fn accel_p99(walk: &Walk, character: &Character) -> Vec<f32> {
    let worlds: Vec<Vec<glam::Mat4>> =
        walk.poses.iter().map(|p| character.world_from_nodes(p, walk.world_from_model)).collect();
    let fps2 = walk.fps * walk.fps;
    character
        .joints
        .iter()
        .map(|&j| {
            let p = |k: usize| worlds[k][j].w_axis.truncate();
            let mut a: Vec<f32> = (1..worlds.len().saturating_sub(1))
                .map(|k| (p(k + 1) - 2.0 * p(k) + p(k - 1)).length() * fps2)
                .collect();
            percentile(&mut a, 0.99)
        })
        .collect()
}

fn percentile(values: &mut [f32], q: f32) -> f32 {
    if values.is_empty() {
        return f32::NAN;
    }
    values.sort_by(f32::total_cmp);
    values[((values.len() - 1) as f32 * q).round() as usize]
}

/// The median and the largest per-joint ratio of `synth` over `own`, over joints that move in the capture.
fn accel_ratios(synth: &[f32], own: &[f32]) -> (f32, f32) {
    let mut r: Vec<f32> = synth
        .iter()
        .zip(own)
        .filter(|&(_, &o)| o >= MIN_ACCEL_MPS2)
        .map(|(&s, &o)| ratio(s, o))
        .filter(|r| r.is_finite())
        .collect();
    let worst = r.iter().copied().fold(f32::NAN, f32::max);
    (percentile(&mut r, 0.5), worst)
}

/// Largest change of the hips' velocity from one frame to the next at a seam (the seam frame and its neighbours),
/// m/s; NaN for a walk without seams.
fn seam_velocity_jump(walk: &Walk, character: &Character) -> f32 {
    let l = walk.legs[0][0];
    let hips: Vec<Vec3> = node_track(walk, character, character.nodes[l].parent.unwrap_or(l));
    let jump = |k: usize| -> Option<f32> {
        let (a, b, c) = (hips.get(k.checked_sub(1)?)?, hips.get(k)?, hips.get(k + 1)?);
        Some((*c - 2.0 * *b + *a).length() * walk.fps)
    };
    walk.seams.iter().flat_map(|&k| [k.saturating_sub(1), k, k + 1]).filter_map(jump).fold(f32::NAN, f32::max)
}

/// What a capture's pelvis is doing at a frame, for splitting the errors by cause.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// Before its first step or after its last: standing, starting or stopping.
    Standing,
    /// Its body turning faster than [`TURNING_DEG_PER_S`].
    Turning,
    /// Walking slower than [`SLOW_FRACTION`] of its median walking speed (slowing into a turn, or out of one).
    Slow,
    /// Walking on at its own pace.
    Steady,
}

impl Phase {
    /// Every phase, in report order.
    pub const ALL: [Phase; 4] = [Phase::Standing, Phase::Turning, Phase::Slow, Phase::Steady];

    /// Its name in reports.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Standing => "standing, starting, stopping",
            Phase::Turning => "turning",
            Phase::Slow => "slow",
            Phase::Steady => "steady walking",
        }
    }
}

/// A body heading turning faster than this is a turn, deg/s: a 90° corner taken over two steps turns at about 80.
pub const TURNING_DEG_PER_S: f32 = 30.0;
/// Below this fraction of the capture's median walking speed it is slow.
pub const SLOW_FRACTION: f32 = 0.7;
/// Rates are central differences over this half-window, s: half a step, so the sway within a step does not count.
const RATE_HALF_WINDOW_S: f32 = 0.25;

/// Integrals over time of the root and heading errors over a capture's frames of one [`Phase`] (by time, not
/// frames, so a 120 fps capture weighs as much as a 30 fps one of the same length).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct PhaseErrors {
    /// Time in the phase, s.
    pub duration_s: f64,
    /// Integral over it of the root's ground error, m·s.
    pub root_error_m_s: f64,
    /// Integral over it of the heading error, degree·s.
    pub heading_error_deg_s: f64,
}

impl PhaseErrors {
    /// Adds `other`'s frames.
    pub fn add(&mut self, other: &PhaseErrors) {
        self.duration_s += other.duration_s;
        self.root_error_m_s += other.root_error_m_s;
        self.heading_error_deg_s += other.heading_error_deg_s;
    }

    /// Mean root error, m; NaN without frames.
    pub fn root_mean_m(&self) -> f32 {
        if self.duration_s > 0.0 { (self.root_error_m_s / self.duration_s) as f32 } else { f32::NAN }
    }

    /// Mean heading error, degrees; NaN without frames.
    pub fn heading_mean_deg(&self) -> f32 {
        if self.duration_s > 0.0 { (self.heading_error_deg_s / self.duration_s) as f32 } else { f32::NAN }
    }
}

/// Each capture frame's [`Phase`].
pub fn phases(truth: &GroundTruth) -> Vec<Phase> {
    let n = truth.root.len();
    let dt = truth.frame_time_s;
    let half = ((RATE_HALF_WINDOW_S / dt).round() as usize).max(1);
    let window = |k: usize| (k.saturating_sub(half), (k + half).min(n - 1));
    let speed = |k: usize| {
        let (a, b) = window(k);
        truth.root[a].distance(truth.root[b]) / ((b - a).max(1) as f32 * dt)
    };
    let turn_rate = |k: usize| {
        let (a, b) = window(k);
        wrap_angle(truth.heading[b] - truth.heading[a]).abs().to_degrees() / ((b - a).max(1) as f32 * dt)
    };
    let (first_s, last_s) = match (truth.plan.steps.first(), truth.plan.steps.last()) {
        (Some(a), Some(b)) => (a.start_s, b.end_s()),
        _ => (f32::INFINITY, f32::NEG_INFINITY),
    };
    let walking = |k: usize| (first_s..=last_s).contains(&(k as f32 * dt));
    let mut speeds: Vec<f32> = (0..n).filter(|&k| walking(k)).map(speed).collect();
    speeds.sort_by(f32::total_cmp);
    let median = speeds.get(speeds.len() / 2).copied().unwrap_or(0.0);
    (0..n)
        .map(|k| {
            if !walking(k) {
                Phase::Standing
            } else if turn_rate(k) > TURNING_DEG_PER_S {
                Phase::Turning
            } else if speed(k) < SLOW_FRACTION * median {
                Phase::Slow
            } else {
                Phase::Steady
            }
        })
        .collect()
}

/// The root and heading errors of `plan` against `truth`, split by phase (in [`Phase::ALL`] order).
pub fn errors_by_phase(truth: &GroundTruth, plan: &Plan) -> [PhaseErrors; 4] {
    let track: Vec<RootSample> = plan.root_track().collect();
    let mut out = [PhaseErrors::default(); 4];
    for (k, phase) in phases(truth).into_iter().enumerate() {
        let Some(s) = root_at(&track, k as f32 * truth.frame_time_s) else { continue };
        let i = Phase::ALL.iter().position(|&p| p == phase).unwrap_or(0);
        let dt = f64::from(truth.frame_time_s);
        out[i].duration_s += dt;
        out[i].root_error_m_s += dt * f64::from(s.position.distance(truth.root[k]));
        out[i].heading_error_deg_s += dt * f64::from(wrap_angle(s.heading - truth.heading[k]).abs().to_degrees());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::feet::Side;
    use glam::Vec2;

    fn print(side: Side, x: f32) -> WorldFootprint {
        WorldFootprint { side, position: Vec2::new(x, 0.0), yaw: 0.0, time_s: x }
    }

    #[test]
    fn an_extra_step_shifts_the_pairing_once() {
        let captured: Vec<_> =
            (0..6).map(|i| print(if i % 2 == 0 { Side::Left } else { Side::Right }, i as f32 * 0.6)).collect();
        // The same walk with one short extra pair of steps at the start.
        let mut planned = vec![print(Side::Left, 0.0), print(Side::Right, 0.05)];
        planned.extend(captured.iter().copied());
        let pairs = align_footprints(&planned, &captured);
        let misplaced =
            pairs.iter().filter(|&&(i, j)| planned[i].position.distance(captured[j].position) > 1e-6).count();
        assert_eq!(misplaced, 0, "{pairs:?}");
        assert_eq!(pairs.len(), 6);
    }

    #[test]
    fn a_run_s_cadence_counts_its_contacts_and_the_flights_between() {
        use crate::motion::contact::Span;
        use crate::walk::test_rig::{legged, walk_of};
        let span = |start, end| Span { start, end };
        // A second at 60 fps: left down 12 frames, then 18 with both up, right down 12, both up 18 (a run: two
        // contacts a second, each 0.2 s, 0.3 s of flight after each).
        let walk = walk_of(&legged(), 60, |_, _| {}, [vec![span(0, 12)], vec![span(30, 42)]]);
        let c = Cadence::of(&walk);
        assert!((c.contacts_per_s - 2.0).abs() < 1e-6, "{c:?}");
        assert!((c.contact_s - 0.2).abs() < 1e-6 && (c.flight_s - 0.3).abs() < 1e-6, "{c:?}");
        // A walk's contacts overlap: no flight, however long they are.
        let walk = walk_of(&legged(), 60, |_, _| {}, [vec![span(0, 40)], vec![span(30, 60)]]);
        let c = Cadence::of(&walk);
        assert_eq!(c.flight_s, 0.0);
        assert!((c.contact_s - 35.0 / 60.0).abs() < 1e-6, "{c:?}");
        // Never planted: not measured, not 0.
        assert!(Cadence::of(&walk_of(&legged(), 60, |_, _| {}, [Vec::new(), Vec::new()])).contacts_per_s.is_nan());
    }

    #[test]
    fn sides_never_pair_across() {
        let pairs = align_footprints(&[print(Side::Left, 0.0)], &[print(Side::Right, 0.0)]);
        assert!(pairs.is_empty());
    }
}
