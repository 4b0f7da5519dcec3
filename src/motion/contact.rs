//! Foot contacts: when each foot is on the ground, from joint speed and height.
//!
//! The report's rule (section 3.1): a foot whose speed, averaged over a few frames, is under a threshold is on the
//! ground, and a short fast blip between two slow spans is noise, so the spans merge. Added here: a height gate
//! against the local floor, and ankle and toe read together so a heel-off with the toe still planted stays contact.
//!
//! At a run the speed threshold scales with the body's: a running foot is down for about 0.2 s, a few frames, and
//! the speed averaged over them takes in the fast approach and departure, so a fixed walking threshold misses
//! footfalls as the pace rises (issue 31). Below [`ContactParams::pace_from_mps`] the threshold is the walking one,
//! so walks read exactly as before.

use glam::Vec3;
use serde::{Deserialize, Serialize};

/// A half-open range of frames `[start, end)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Span {
    /// First frame.
    pub start: usize,
    /// One past the last frame.
    pub end: usize,
}

impl Span {
    /// Number of frames.
    pub fn len(&self) -> usize {
        self.end - self.start
    }

    /// True for an empty span.
    pub fn is_empty(&self) -> bool {
        self.end <= self.start
    }

    /// True if `frame` lies inside.
    pub fn contains(&self, frame: usize) -> bool {
        (self.start..self.end).contains(&frame)
    }
}

/// Contact detection parameters, in physical units so one set works at any frame rate and scale.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContactParams {
    /// A joint slower than this (after averaging) may be on the ground, m/s.
    pub speed_threshold_mps: f32,
    /// Width of the centred moving average of speed, s.
    pub speed_window_s: f32,
    /// Fast gaps shorter than this between two contacts are noise and get merged, s.
    pub merge_gap_s: f32,
    /// Contacts shorter than this are dropped, s.
    pub min_contact_s: f32,
    /// A slow joint higher than this above its local floor is not on the ground, m.
    pub height_tolerance_m: f32,
    /// The body's ground speed (the pelvis's, averaged over [`Self::pace_window_s`]) above which the speed threshold
    /// grows in proportion to it, m/s: the threshold is `speed_threshold_mps × max(1, body / pace_from_mps)`.
    pub pace_from_mps: f32,
    /// Width of the centred moving average of the body's ground speed that sets the pace, s.
    pub pace_window_s: f32,
}

impl Default for ContactParams {
    /// Defaults checked on every bundled skeleton and rate (30, 60 and 120 fps): a walking foot's swing averages well
    /// over 1 m/s and a planted one under 0.1 m/s, so 0.35 m/s separates them with margin for mocap jitter; 0.1 s
    /// of averaging is 3 frames at 30 fps; gaps under 0.1 s are shorter than any real swing (about 0.35–0.45 s).
    ///
    /// Pace: no bundled walk's pelvis passes 2.4 m/s averaged over half a second (a stride; CMU 07's brisk 007_12
    /// reaches 2.37 m/s), so from 2.5 m/s the walks keep the 0.35 m/s threshold and their contacts exactly; at a
    /// 3.5 m/s run it is 0.49 m/s, at a 4.5 m/s dash 0.63 m/s, against a running foot's swing at about twice the
    /// body's speed. Against an independent height-and-speed reference (`scripts/contacts_reference.py`) on all 298
    /// clips of the Bandai running set, every one of its 2,353 contacts is found and none added, as with the fixed
    /// threshold (2,349 found), but each contact ends a frame later, nearer the reference (docs/running.md).
    fn default() -> Self {
        Self {
            speed_threshold_mps: 0.35,
            speed_window_s: 0.1,
            merge_gap_s: 0.1,
            min_contact_s: 0.05,
            height_tolerance_m: 0.05,
            pace_from_mps: 2.5,
            pace_window_s: 0.5,
        }
    }
}

/// Runs of `true` in a mask.
pub fn spans_of(mask: &[bool]) -> Vec<Span> {
    let mut spans = Vec::new();
    let mut start = None;
    for (i, &m) in mask.iter().enumerate() {
        match (m, start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                spans.push(Span { start: s, end: i });
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        spans.push(Span { start: s, end: mask.len() });
    }
    spans
}

/// Speed of a track in m/s: central differences, one-sided at the ends.
pub fn speeds(track: &[Vec3], dt: f32) -> Vec<f32> {
    let n = track.len();
    (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
            if a == b { 0.0 } else { track[a].distance(track[b]) / ((b - a) as f32 * dt) }
        })
        .collect()
}

/// Centred moving average over `width` frames (shrinking at the ends).
pub fn moving_average(values: &[f32], width: usize) -> Vec<f32> {
    let half = width / 2;
    let mut prefix = Vec::with_capacity(values.len() + 1);
    prefix.push(0.0f64);
    for &v in values {
        prefix.push(prefix.last().copied().unwrap_or(0.0) + v as f64);
    }
    (0..values.len())
        .map(|i| {
            let (a, b) = (i.saturating_sub(half), (i + half + 1).min(values.len()));
            ((prefix[b] - prefix[a]) / (b - a) as f64) as f32
        })
        .collect()
}

/// Fills gaps shorter than `max_gap` frames that lie between two true runs.
pub fn merge_gaps(mask: &mut [bool], max_gap: usize) {
    let spans = spans_of(mask);
    for pair in spans.windows(2) {
        if pair[1].start - pair[0].end < max_gap {
            mask[pair[0].end..pair[1].start].fill(true);
        }
    }
}

/// Clears true runs shorter than `min_len` frames.
pub fn drop_short(mask: &mut [bool], min_len: usize) {
    for s in spans_of(mask) {
        if s.len() < min_len {
            mask[s.start..s.end].fill(false);
        }
    }
}

fn frames(seconds: f32, dt: f32) -> usize {
    (seconds / dt).round().max(0.0) as usize
}

/// Frames where one joint is on the ground.
pub fn joint_contact_mask(track: &[Vec3], dt: f32, params: &ContactParams) -> Vec<bool> {
    joint_contact_mask_paced(track, &[], dt, params)
}

/// The speed threshold per frame for a body moving at `body` m/s (averaged; empty: walking pace throughout).
fn thresholds(body: &[f32], frames: usize, params: &ContactParams) -> Vec<f32> {
    (0..frames)
        .map(|f| {
            let pace = body.get(f).map_or(1.0, |&v| (v / params.pace_from_mps.max(1e-3)).max(1.0));
            params.speed_threshold_mps * pace
        })
        .collect()
}

/// Frames where one joint is on the ground, its speed threshold scaled by the body's pace at each frame (`body`:
/// the pelvis's averaged ground speed per frame, m/s; empty for the walking threshold throughout).
pub fn joint_contact_mask_paced(track: &[Vec3], body: &[f32], dt: f32, params: &ContactParams) -> Vec<bool> {
    let width = frames(params.speed_window_s, dt).max(1);
    let speed = moving_average(&speeds(track, dt), width);
    let limit = thresholds(body, speed.len(), params);
    let mut mask: Vec<bool> = speed.iter().zip(&limit).map(|(&v, &l)| v < l).collect();
    merge_gaps(&mut mask, frames(params.merge_gap_s, dt));
    // Height gate against the local floor: the lowest point this joint reaches during the slow span. A box top is
    // floor for a foot resting on it; a foot slowing down as it lands, or still slow as it lifts, is not yet on it.
    for s in spans_of(&mask) {
        let floor = track[s.start..s.end].iter().map(|p| p.y).fold(f32::INFINITY, f32::min);
        for f in s.start..s.end {
            mask[f] = track[f].y <= floor + params.height_tolerance_m;
        }
    }
    mask
}

/// Contact spans of a foot: ankle or toe on the ground, gaps merged, short contacts dropped.
pub fn foot_contacts(ankle: &[Vec3], toe: Option<&[Vec3]>, dt: f32, params: &ContactParams) -> Vec<Span> {
    foot_contacts_paced(ankle, toe, &[], dt, params)
}

/// The body's pace per frame for [`foot_contacts_paced`]: the pelvis's ground speed, averaged over
/// [`ContactParams::pace_window_s`].
pub fn body_pace(pelvis: &[Vec3], dt: f32, params: &ContactParams) -> Vec<f32> {
    let ground: Vec<Vec3> = pelvis.iter().map(|p| Vec3::new(p.x, 0.0, p.z)).collect();
    moving_average(&speeds(&ground, dt), frames(params.pace_window_s, dt).max(1))
}

/// Like [`foot_contacts`], the speed threshold scaled by the body's pace (`body`, from [`body_pace`]).
pub fn foot_contacts_paced(
    ankle: &[Vec3],
    toe: Option<&[Vec3]>,
    body: &[f32],
    dt: f32,
    params: &ContactParams,
) -> Vec<Span> {
    let mut mask = joint_contact_mask_paced(ankle, body, dt, params);
    if let Some(toe) = toe {
        for (m, t) in mask.iter_mut().zip(joint_contact_mask_paced(toe, body, dt, params)) {
            *m |= t;
        }
    }
    merge_gaps(&mut mask, frames(params.merge_gap_s, dt));
    drop_short(&mut mask, frames(params.min_contact_s, dt).max(1));
    spans_of(&mask)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A foot that is planted, swings 0.7 m forward in `swing` frames, and plants again, at `fps`.
    fn walk(fps: f32, noise_blip: bool) -> Vec<Vec3> {
        let dt = 1.0 / fps;
        let n = (1.6 * fps) as usize;
        (0..n)
            .map(|i| {
                let t = i as f32 * dt;
                let (x, y) = if t < 0.5 {
                    (0.0, 0.08)
                } else if t < 0.9 {
                    let u = (t - 0.5) / 0.4;
                    (
                        0.7 * (u - (u * std::f32::consts::TAU).sin() / std::f32::consts::TAU),
                        0.08 + 0.1 * (u * std::f32::consts::PI).sin(),
                    )
                } else {
                    (0.7, 0.08)
                };
                let blip = if noise_blip && (t - 1.2).abs() < 0.02 { 0.03 } else { 0.0 };
                Vec3::new(x + blip, y, 0.0)
            })
            .collect()
    }

    #[test]
    fn finds_the_swing_at_every_rate() {
        for fps in [30.0, 60.0, 120.0] {
            let spans = foot_contacts(&walk(fps, true), None, 1.0 / fps, &ContactParams::default());
            assert_eq!(spans.len(), 2, "{fps} fps: {spans:?}");
            let liftoff = spans[0].end as f32 / fps;
            let touchdown = spans[1].start as f32 / fps;
            assert!((0.5..0.65).contains(&liftoff), "{fps}: liftoff {liftoff}");
            assert!((0.75..0.95).contains(&touchdown), "{fps}: touchdown {touchdown}");
        }
    }

    /// Bandai's dash_musical (assets/running, 3.7 m/s, 30 fps): the contacts the independent reference
    /// (`scripts/contacts_reference.py`: heel or toe within 3 cm of its floor, moving under 1 m/s) finds, per foot,
    /// those cut by the clip's ends left out.
    const DASH_REFERENCE: [&[(usize, usize)]; 2] =
        [&[(6, 13), (24, 30), (40, 46), (57, 62)], &[(15, 21), (32, 38), (48, 53)]];

    fn dash(params: ContactParams) -> crate::motion::take::Take {
        let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("assets/running/bandai-run/dataset-1_dash_musical_001.bvh");
        let options = crate::motion::take::LoadOptions { contact: params, ..Default::default() };
        crate::motion::take::Take::load(&file, &options).expect("bundled dash loads")
    }

    #[test]
    fn a_dash_s_short_contacts_are_each_found_once_at_its_pace() {
        let take = dash(ContactParams::default());
        for (side, reference) in DASH_REFERENCE.iter().enumerate() {
            for &(start, end) in reference.iter() {
                let hits: Vec<&Span> = take.contacts[side].iter().filter(|c| c.start < end && start < c.end).collect();
                assert_eq!(hits.len(), 1, "foot {side}, reference {start}..{end}: {:?}", take.contacts[side]);
                // Within a frame or two of the reference, inside it: the speed rule trims the landing and lift-off.
                let (ds, de) = (hits[0].start as i64 - start as i64, end as i64 - hits[0].end as i64);
                assert!((0..=2).contains(&ds) && (0..=3).contains(&de), "foot {side}: {hits:?} against {start}..{end}");
            }
        }
        // With the walking threshold at every pace, the right foot's footfall at frames 48-53 goes unseen.
        let fixed = dash(ContactParams { pace_from_mps: f32::INFINITY, ..ContactParams::default() });
        assert!(!fixed.contacts[1].iter().any(|c| c.start < 53 && 48 < c.end), "{:?}", fixed.contacts[1]);
    }

    #[test]
    fn the_threshold_grows_with_the_pace_only_past_its_start() {
        let params = ContactParams::default();
        let t = thresholds(&[0.0, 2.5, 3.5, 5.0], 5, &params);
        assert_eq!(t[..2], [0.35, 0.35], "a walk keeps the walking threshold exactly");
        assert!((t[2] - 0.49).abs() < 1e-6 && (t[3] - 0.7).abs() < 1e-6, "{t:?}");
        assert_eq!(t[4], 0.35, "no pace known: walking");
    }

    #[test]
    fn height_gate_splits_slow_hover_from_floor() {
        let fps = 60.0;
        // Planted, then lifted 20 cm straight up slowly (0.2 m/s), held, and lowered: slow all along.
        let track: Vec<Vec3> = (0..120)
            .map(|i| {
                let t = i as f32 / fps;
                let y = if t < 0.5 {
                    0.0
                } else if t < 1.5 {
                    (0.2 * (t - 0.5)).min(0.2)
                } else {
                    0.2
                };
                Vec3::new(0.0, y, 0.0)
            })
            .collect();
        let mask = joint_contact_mask(&track, 1.0 / fps, &ContactParams::default());
        assert!(mask[10] && !mask[110], "the raised foot is not on the ground");
    }

    #[test]
    fn merges_short_gaps_only() {
        let mut m = vec![true, true, false, true, true, false, false, false, true];
        merge_gaps(&mut m, 2);
        assert_eq!(m, vec![true, true, true, true, true, false, false, false, true]);
        drop_short(&mut m, 2);
        assert_eq!(m.last(), Some(&false));
    }

    #[test]
    fn spans_are_half_open() {
        let s = Span { start: 2, end: 5 };
        assert_eq!(s.len(), 3);
        assert!(!s.is_empty());
        assert!(Span { start: 4, end: 4 }.is_empty() && Span { start: 5, end: 4 }.is_empty());
        assert_eq!([1, 2, 4, 5].map(|f| s.contains(f)), [false, true, true, false]);
    }

    #[test]
    fn spans_of_finds_every_run_including_one_at_the_end() {
        assert_eq!(spans_of(&[]), []);
        let mask = [true, true, false, true, false, false, true];
        let spans = [Span { start: 0, end: 2 }, Span { start: 3, end: 4 }, Span { start: 6, end: 7 }];
        assert_eq!(spans_of(&mask), spans);
        assert_eq!(spans_of(&[false, false]), []);
    }

    #[test]
    fn speeds_are_central_differences_one_sided_at_the_ends() {
        // A 3-4-5 hop, a pause, a 12 m rise, half a second apart: by hand, 5/0.5, |p2 - p0|/1, |p3 - p1|/1, 12/0.5.
        let track = [Vec3::ZERO, Vec3::new(3.0, 4.0, 0.0), Vec3::new(3.0, 4.0, 0.0), Vec3::new(3.0, 4.0, 12.0)];
        assert_eq!(speeds(&track, 0.5), [10.0, 5.0, 12.0, 24.0]);
        assert_eq!(speeds(&track[..1], 0.5), [0.0], "one frame is still");
        assert_eq!(speeds(&[], 0.5), Vec::<f32>::new());
    }

    #[test]
    fn moving_average_is_centred_and_shrinks_at_the_ends() {
        let v = [1.0, 2.0, 3.0, 10.0];
        // Width 3: (1+2)/2, (1+2+3)/3, (2+3+10)/3, (3+10)/2.
        assert_eq!(moving_average(&v, 3), [1.5, 2.0, 5.0, 6.5]);
        // An even width reaches half of it on each side: frames 0..3, 0..4, 0..4, 1..4.
        assert_eq!(moving_average(&v, 4), [2.0, 4.0, 4.0, 5.0]);
        assert_eq!(moving_average(&v, 1), v);
        assert_eq!(moving_average(&v, 0), v);
    }

    #[test]
    fn a_gap_of_exactly_the_merge_length_stays_open() {
        let mask = [false, true, false, false, true, false];
        let mut merged = mask;
        merge_gaps(&mut merged, 2);
        assert_eq!(merged, mask, "a 2-frame gap is not shorter than 2");
        merge_gaps(&mut merged, 3);
        assert_eq!(merged, [false, true, true, true, true, false], "only the gap between two runs is filled");
    }

    #[test]
    fn a_run_of_exactly_the_minimum_stays() {
        let mut mask = [true, true, false, true, true, true, false, true];
        drop_short(&mut mask, 3);
        assert_eq!(mask, [false, false, false, true, true, true, false, false]);
    }

    #[test]
    fn seconds_round_to_frames() {
        assert_eq!(frames(0.1, 1.0 / 30.0), 3);
        assert_eq!(frames(0.25, 0.1), 3, "half a frame rounds up");
        assert_eq!(frames(0.24, 0.1), 2);
        assert_eq!(frames(-1.0, 0.1), 0);
    }

    /// Parameters in round numbers for tracks half a second apart: one frame of averaging, no merging.
    fn exact(threshold_mps: f32, height_tolerance_m: f32) -> ContactParams {
        ContactParams {
            speed_threshold_mps: threshold_mps,
            speed_window_s: 0.5,
            merge_gap_s: 0.0,
            min_contact_s: 0.0,
            height_tolerance_m,
            ..ContactParams::default()
        }
    }

    #[test]
    fn a_speed_equal_to_the_threshold_is_not_contact() {
        // 0.25 m per half second is 0.5 m/s at every frame, exactly (central and one-sided differences alike).
        let track = |step_m: f32| (0..6).map(|i| Vec3::new(step_m * i as f32, 0.0, 0.0)).collect::<Vec<_>>();
        assert_eq!(speeds(&track(0.25), 0.5), [0.5; 6]);
        assert_eq!(joint_contact_mask(&track(0.25), 0.5, &exact(0.5, 1.0)), [false; 6]);
        assert_eq!(joint_contact_mask(&track(0.125), 0.5, &exact(0.5, 1.0)), [true; 6]);
    }

    #[test]
    fn a_joint_exactly_the_tolerance_above_its_floor_is_on_it() {
        // Ten seconds a frame: every frame is slow, so only the height gate decides.
        let track: Vec<Vec3> = [0.0, 0.0, 0.25, 0.25, 0.5, 0.5].iter().map(|&y| Vec3::new(0.0, y, 0.0)).collect();
        let mask = joint_contact_mask(&track, 10.0, &exact(1.0, 0.25));
        assert_eq!(mask, [true, true, true, true, false, false]);
    }

    #[test]
    fn each_slow_span_has_its_own_floor() {
        // Slow on the floor, a fast hop onto a box 0.3 m up, slow on its top: both spans are contact.
        let mut track = vec![Vec3::ZERO; 4];
        track.extend([Vec3::new(5.0, 0.3, 0.0), Vec3::new(10.0, 0.3, 0.0)]);
        track.extend(vec![Vec3::new(10.0, 0.3, 0.0); 4]);
        let mask = joint_contact_mask(&track, 1.0, &exact(1.0, 0.05));
        assert_eq!(spans_of(&mask), [Span { start: 0, end: 3 }, Span { start: 6, end: 10 }]);
    }

    #[test]
    fn merging_in_the_joint_mask_counts_the_merge_gap_in_frames() {
        // One fast frame between slow ones makes three fast frames of central differences.
        let mut track = vec![Vec3::ZERO; 5];
        track.extend(vec![Vec3::X; 5]);
        let slow = |merge_gap_s: f32| {
            let params = ContactParams { merge_gap_s, ..exact(0.4, 1.0) };
            spans_of(&joint_contact_mask(&track, 1.0, &params))
        };
        assert_eq!(slow(0.0), [Span { start: 0, end: 4 }, Span { start: 6, end: 10 }]);
        assert_eq!(slow(2.0), [Span { start: 0, end: 4 }, Span { start: 6, end: 10 }], "2 frames are not under 2");
        assert_eq!(slow(3.0), [Span { start: 0, end: 10 }]);
    }

    /// A joint still from `from` to `to` (frames) and moving 1 m a frame elsewhere, one frame a second.
    fn still_between(from: usize, to: usize, n: usize) -> Vec<Vec3> {
        let mut x = 0.0;
        (0..n)
            .map(|i| {
                if !(from..to).contains(&i) {
                    x += 1.0;
                }
                Vec3::new(x, 0.0, 0.0)
            })
            .collect()
    }

    #[test]
    fn a_foot_is_down_while_its_ankle_or_its_toe_is() {
        let params = exact(0.4, 1.0);
        // The ankle still over frames 2..8, the toe over 6..14 (heel-off with the toe planted), 20 frames.
        let (ankle, toe) = (still_between(2, 8, 20), still_between(6, 14, 20));
        let alone = foot_contacts(&ankle, None, 1.0, &params);
        assert_eq!(alone, [Span { start: 2, end: 7 }], "central differences see the move at frame 7");
        assert_eq!(foot_contacts(&toe, None, 1.0, &params), [Span { start: 6, end: 13 }]);
        assert_eq!(foot_contacts(&ankle, Some(&toe), 1.0, &params), [Span { start: 2, end: 13 }]);
    }

    #[test]
    fn a_foot_s_contacts_merge_across_short_gaps_and_short_ones_drop() {
        // Ankle down over 2..5, toe down over 7..12: the union has a gap of 2 frames (5, 6) between them.
        let (ankle, toe) = (still_between(2, 6, 20), still_between(7, 13, 20));
        let contacts = |merge_gap_s: f32, min_contact_s: f32| {
            let params = ContactParams { merge_gap_s, min_contact_s, ..exact(0.4, 1.0) };
            foot_contacts(&ankle, Some(&toe), 1.0, &params)
        };
        assert_eq!(contacts(0.0, 0.0), [Span { start: 2, end: 5 }, Span { start: 7, end: 12 }]);
        assert_eq!(contacts(3.0, 0.0), [Span { start: 2, end: 12 }]);
        assert_eq!(contacts(0.0, 3.0), [Span { start: 2, end: 5 }, Span { start: 7, end: 12 }], "3 frames stay");
        assert_eq!(contacts(0.0, 4.0), [Span { start: 7, end: 12 }]);
    }
}
