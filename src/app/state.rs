//! The viewer's state and its edits, with no window: path editing with undo, picking, playback and refit
//! scheduling, all unit tested.

use glam::Vec2;

use crate::planning::plan::Plan;

use crate::planning::path::{ControlPoint, Path, PathError};
use crate::scene::build::Layers;

/// How control points are timed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Timing {
    /// A fixed time between consecutive points, s (the report's one second).
    Spacing(f32),
    /// One speed for the whole path, m/s: times follow the distance between points.
    Speed(f32),
    /// Each point's own time after the one before it ([`AppState::gaps_s`]).
    PerPoint,
}

/// What one undo step restores.
#[derive(Clone, Debug, PartialEq)]
struct Snapshot {
    points: Vec<Vec2>,
    gaps_s: Vec<f32>,
    timing: Timing,
}

/// Edits that repeat every frame while a value is dragged; a run of the same one within a second is one undo step.
#[derive(Clone, Copy, Debug, PartialEq)]
enum EditKey {
    Timing,
    Gap(usize),
}

/// The shortest time between two control points, s.
pub const MIN_GAP_S: f32 = 0.05;

/// Everything the viewer edits and shows, apart from GPU and computed results.
#[derive(Clone, Debug)]
pub struct AppState {
    /// Control points on the ground.
    pub points: Vec<Vec2>,
    /// Their timing.
    pub timing: Timing,
    /// Time from the point before to each point, s (the first is 0), used by [`Timing::PerPoint`] and kept in step
    /// with every edit so switching to it keeps the walk's timing.
    pub gaps_s: Vec<f32>,
    /// Index of the selected point.
    pub selected: Option<usize>,
    /// Playback time, s.
    pub time_s: f32,
    /// Playing.
    pub playing: bool,
    /// Playback rate (1 = real time).
    pub playback_speed: f32,
    /// Start again at the end.
    pub looping: bool,
    /// What is drawn.
    pub layers: Layers,
    /// When the path last changed without a refit since (app clock, s).
    pub dirty_since: Option<f64>,
    /// When the first edit not yet refitted was made (a drag's start), s.
    pub dirty_first: Option<f64>,
    undo: Vec<Snapshot>,
    redo: Vec<Snapshot>,
    last_key: Option<(EditKey, f64)>,
}

/// Time after the last edit before a refit starts, s: a drag refits when the hand pauses, not on every pixel.
pub const REFIT_DEBOUNCE_S: f64 = 0.15;
/// While a drag goes on, a refit starts this long after the first unrefitted edit, s, so the walk follows the hand
/// live (the window starts one only when the previous one is done, so they never pile up).
pub const LIVE_REFIT_S: f64 = 0.25;

impl AppState {
    /// A state with `points`, one second apart.
    pub fn new(points: Vec<Vec2>) -> Self {
        let gaps_s = (0..points.len()).map(|i| if i == 0 { 0.0 } else { 1.0 }).collect();
        Self {
            points,
            timing: Timing::Spacing(1.0),
            gaps_s,
            selected: None,
            time_s: 0.0,
            playing: false,
            playback_speed: 1.0,
            looping: true,
            layers: Layers::default(),
            dirty_since: Some(0.0),
            dirty_first: Some(0.0),
            undo: Vec::new(),
            redo: Vec::new(),
            last_key: None,
        }
    }

    /// A state with `points` at `times_s` (from a path file), with no undo history.
    pub fn timed(points: Vec<Vec2>, times_s: &[f32]) -> Self {
        let mut state = Self::new(Vec::new());
        state.replace_path(points, times_s, 0.0);
        state.undo.clear();
        state
    }

    /// Time from point `i - 1` to point `i` under the current timing, s (0 for the first point).
    pub fn gap_s(&self, i: usize) -> f32 {
        if i == 0 || i >= self.points.len() {
            return 0.0;
        }
        let gap = match self.timing {
            Timing::Spacing(s) => s,
            Timing::Speed(v) => self.points[i].distance(self.points[i - 1]) / v.max(MIN_GAP_S),
            Timing::PerPoint => self.gaps_s.get(i).copied().unwrap_or(1.0),
        };
        gap.max(MIN_GAP_S)
    }

    /// Every point's time, s, the first at 0.
    pub fn times_s(&self) -> Vec<f32> {
        let mut t = 0.0;
        (0..self.points.len())
            .map(|i| {
                t += self.gap_s(i);
                t
            })
            .collect()
    }

    /// The path the points make, or why they make none.
    pub fn path(&self) -> Result<Path, PathError> {
        let points = self.points.iter().zip(self.times_s()).map(|(&p, t)| ControlPoint { position: p, time_s: t });
        Path::new("drawn", points.collect())
    }

    fn snapshot(&self) -> Snapshot {
        Snapshot { points: self.points.clone(), gaps_s: self.gaps_s.clone(), timing: self.timing }
    }

    fn restore(&mut self, s: Snapshot) -> Snapshot {
        let current = self.snapshot();
        (self.points, self.gaps_s, self.timing) = (s.points, s.gaps_s, s.timing);
        current
    }

    fn record(&mut self, now: f64) {
        self.undo.push(self.snapshot());
        self.redo.clear();
        self.last_key = None;
        self.mark_dirty(now);
    }

    /// Records an edit that a dragged value repeats every frame: one undo step per run of the same edit.
    fn record_coalesced(&mut self, key: EditKey, now: f64) {
        let same = self.last_key.is_some_and(|(k, t)| k == key && now - t < 1.0);
        if !same {
            self.record(now);
        }
        self.last_key = Some((key, now));
        self.mark_dirty(now);
    }

    /// Sets how points are timed (one undo step per run of changes); switching to per-point times keeps the
    /// current ones.
    pub fn set_timing(&mut self, timing: Timing, now: f64) {
        if timing == self.timing {
            return;
        }
        self.record_coalesced(EditKey::Timing, now);
        if timing == Timing::PerPoint {
            self.gaps_s = (0..self.points.len()).map(|i| self.gap_s(i)).collect();
            if let Some(first) = self.gaps_s.first_mut() {
                *first = 0.0;
            }
        }
        self.timing = timing;
    }

    /// Sets the time from point `i - 1` to point `i`, s, switching to per-point timing.
    pub fn set_gap(&mut self, i: usize, gap_s: f32, now: f64) {
        if i == 0 || i >= self.points.len() || !gap_s.is_finite() {
            return;
        }
        self.record_coalesced(EditKey::Gap(i), now);
        if self.timing != Timing::PerPoint {
            self.gaps_s = (0..self.points.len()).map(|k| self.gap_s(k)).collect();
            self.timing = Timing::PerPoint;
        }
        self.gaps_s.resize(self.points.len(), 1.0);
        self.gaps_s[i] = gap_s.max(MIN_GAP_S);
    }

    /// Adds a point at the end; under per-point timing it is as far in time from the last point as that one is from
    /// the one before.
    pub fn add_point(&mut self, p: Vec2, now: f64) {
        self.record(now);
        let n = self.points.len();
        let gap = match (n, self.timing) {
            (0, _) => 0.0,
            (_, Timing::Spacing(s)) => s,
            (1, _) => 1.0,
            _ => self.gaps_s.get(n - 1).copied().unwrap_or(1.0),
        };
        self.points.push(p);
        self.gaps_s.resize(self.points.len() - 1, 1.0);
        self.gaps_s.push(gap);
        self.selected = Some(self.points.len() - 1);
    }

    /// Replaces every point (a built-in or loaded path) with its times, as one undo step: equal gaps become
    /// [`Timing::Spacing`], others [`Timing::PerPoint`].
    pub fn replace_path(&mut self, points: Vec<Vec2>, times_s: &[f32], now: f64) {
        self.record(now);
        self.gaps_s = (0..points.len())
            .map(|i| if i == 0 { 0.0 } else { times_s.get(i).zip(times_s.get(i - 1)).map_or(1.0, |(b, a)| b - a) })
            .collect();
        let first = self.gaps_s.get(1).copied().unwrap_or(1.0);
        let uniform = self.gaps_s.iter().skip(1).all(|g| (g - first).abs() < 1e-4);
        self.timing = if uniform { Timing::Spacing(first) } else { Timing::PerPoint };
        self.points = points;
        self.selected = None;
    }

    /// Inserts a point into the segment nearest to it; the segment's time is split evenly, so later points keep
    /// their times.
    pub fn insert_point(&mut self, p: Vec2, now: f64) {
        let Some(after) = self.nearest_segment(p) else { return self.add_point(p, now) };
        self.record(now);
        self.gaps_s.resize(self.points.len(), 1.0);
        let half = self.gaps_s[after + 1] / 2.0;
        self.gaps_s[after + 1] = half;
        self.gaps_s.insert(after + 1, half);
        self.points.insert(after + 1, p);
        self.selected = Some(after + 1);
    }

    /// Starts dragging point `i` (one undo step for the whole drag).
    pub fn begin_drag(&mut self, i: usize, now: f64) {
        if i < self.points.len() {
            self.record(now);
            self.selected = Some(i);
        }
    }

    /// Moves point `i` during a drag.
    pub fn drag_to(&mut self, i: usize, p: Vec2, now: f64) {
        if let Some(q) = self.points.get_mut(i) {
            *q = p;
            self.mark_dirty(now);
        }
    }

    /// Deletes point `i`.
    pub fn delete_point(&mut self, i: usize, now: f64) {
        if i < self.points.len() {
            self.record(now);
            self.gaps_s.resize(self.points.len(), 1.0);
            // The next point takes over the removed one's gap, so every later point keeps its time.
            let removed = self.gaps_s.remove(i);
            if let Some(next) = self.gaps_s.get_mut(i) {
                *next = if i == 0 { 0.0 } else { *next + removed };
            }
            self.points.remove(i);
            self.selected = None;
        }
    }

    /// Undoes the last edit.
    pub fn undo(&mut self, now: f64) -> bool {
        let Some(previous) = self.undo.pop() else { return false };
        let current = self.restore(previous);
        self.redo.push(current);
        self.last_key = None;
        self.selected = None;
        self.mark_dirty(now);
        true
    }

    /// Redoes the last undone edit.
    pub fn redo(&mut self, now: f64) -> bool {
        let Some(next) = self.redo.pop() else { return false };
        let current = self.restore(next);
        self.undo.push(current);
        self.last_key = None;
        self.mark_dirty(now);
        true
    }

    /// The point within `radius_m` of `p`, nearest first.
    pub fn pick_point(&self, p: Vec2, radius_m: f32) -> Option<usize> {
        self.points
            .iter()
            .enumerate()
            .map(|(i, q)| (i, q.distance(p)))
            .filter(|&(_, d)| d <= radius_m)
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, _)| i)
    }

    /// The step whose landing footprint (or, for index 0, the first support footprint) is nearest to `p` within
    /// `radius_m`, as an index into [`Plan::footprints`].
    pub fn pick_footprint(plan: &Plan, p: Vec2, radius_m: f32) -> Option<usize> {
        plan.footprints()
            .iter()
            .enumerate()
            .map(|(i, f)| (i, f.position.distance(p)))
            .filter(|&(_, d)| d <= radius_m)
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, _)| i)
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

    /// The segment (index of its first point) nearest to `p`.
    pub fn nearest_segment(&self, p: Vec2) -> Option<usize> {
        (0..self.points.len().saturating_sub(1))
            .map(|i| {
                let (a, b) = (self.points[i], self.points[i + 1]);
                let t = ((p - a).dot(b - a) / (b - a).length_squared().max(1e-9)).clamp(0.0, 1.0);
                (i, p.distance(a + (b - a) * t))
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, _)| i)
    }

    /// Records an edit at `now`.
    pub fn mark_dirty(&mut self, now: f64) {
        self.dirty_since = Some(now);
        self.dirty_first.get_or_insert(now);
    }

    /// True when an edit is waiting and either the debounce has passed or a drag has gone on for a live refit.
    pub fn refit_due(&self, now: f64) -> bool {
        self.dirty_since.is_some_and(|t| now - t >= REFIT_DEBOUNCE_S)
            || self.dirty_first.is_some_and(|t| now - t >= LIVE_REFIT_S)
    }

    /// Marks the waiting edits as being refitted.
    pub fn start_refit(&mut self) {
        self.dirty_since = None;
        self.dirty_first = None;
    }

    /// Advances playback by `dt_s` of wall time over a walk of `duration_s`.
    pub fn advance(&mut self, dt_s: f32, duration_s: f32) {
        if !self.playing || duration_s <= 0.0 {
            return;
        }
        self.time_s += dt_s * self.playback_speed;
        if self.time_s > duration_s {
            if self.looping {
                self.time_s = self.time_s.rem_euclid(duration_s);
            } else {
                self.time_s = duration_s;
                self.playing = false;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f32, z: f32) -> Vec2 {
        Vec2::new(x, z)
    }

    #[test]
    fn editing_with_undo_and_redo() {
        let mut s = AppState::new(vec![v(0.0, 0.0), v(2.0, 0.0)]);
        s.add_point(v(4.0, 0.0), 1.0);
        s.insert_point(v(1.0, 0.5), 2.0);
        assert_eq!(s.points, vec![v(0.0, 0.0), v(1.0, 0.5), v(2.0, 0.0), v(4.0, 0.0)]);
        s.begin_drag(3, 3.0);
        s.drag_to(3, v(4.0, 1.0), 3.1);
        s.drag_to(3, v(4.0, 2.0), 3.2);
        s.delete_point(0, 4.0);
        assert_eq!(s.points.len(), 3);
        assert!(s.undo(5.0));
        assert!(s.undo(5.0), "the whole drag is one step");
        assert_eq!(s.points[3], v(4.0, 0.0));
        assert!(s.redo(6.0));
        assert_eq!(s.points[3], v(4.0, 2.0));
        s.add_point(v(9.0, 9.0), 7.0);
        assert!(!s.redo(7.0), "a new edit clears redo");
        s.replace_path(vec![v(0.0, 0.0), v(1.0, 1.0)], &[0.0, 1.0], 8.0);
        assert!(s.undo(8.0));
        assert_eq!(s.points.last(), Some(&v(9.0, 9.0)));
    }

    #[test]
    fn picking_and_timing() {
        let mut s = AppState::new(vec![v(0.0, 0.0), v(3.0, 0.0), v(3.0, 4.0)]);
        assert_eq!(s.pick_point(v(2.9, 0.1), 0.3), Some(1));
        assert_eq!(s.pick_point(v(1.5, 0.0), 0.3), None);
        assert_eq!(s.nearest_segment(v(3.2, 2.0)), Some(1));
        assert!((s.path().expect("valid").duration_s() - 2.0).abs() < 1e-5);
        s.timing = Timing::Speed(0.5);
        assert!((s.path().expect("valid").duration_s() - 14.0).abs() < 1e-4);
        s.points.truncate(1);
        assert!(s.path().is_err(), "one point is no path");
    }

    #[test]
    fn per_point_times_survive_edits_and_undo() {
        let mut s = AppState::new(vec![v(0.0, 0.0), v(1.0, 0.0), v(2.0, 0.0), v(3.0, 0.0)]);
        s.set_gap(2, 2.5, 1.0);
        s.set_gap(2, 3.0, 1.1);
        assert_eq!(s.timing, Timing::PerPoint);
        assert_eq!(s.times_s(), vec![0.0, 1.0, 4.0, 5.0]);
        // Inserting splits a segment's time; deleting hands a point's gap to the next: later points keep their times.
        s.insert_point(v(1.5, 0.2), 2.0);
        assert_eq!(s.times_s(), vec![0.0, 1.0, 2.5, 4.0, 5.0]);
        s.delete_point(1, 3.0);
        assert_eq!(s.times_s(), vec![0.0, 2.5, 4.0, 5.0]);
        s.delete_point(0, 4.0);
        assert_eq!(s.times_s(), vec![0.0, 1.5, 2.5]);
        assert!((s.path().expect("valid").duration_s() - 2.5).abs() < 1e-5);
        // Two deletions, the insertion, then the two gap changes as one undo step: back to even spacing.
        for _ in 0..4 {
            assert!(s.undo(5.0));
        }
        assert_eq!(s.times_s(), vec![0.0, 1.0, 2.0, 3.0]);
        assert_eq!(s.timing, Timing::Spacing(1.0));
        assert!(!s.undo(5.0));
        // Switching modes keeps the current times; loading uneven times picks per-point timing.
        s.set_timing(Timing::Speed(0.5), 6.0);
        s.set_timing(Timing::PerPoint, 8.0);
        assert_eq!(s.times_s(), vec![0.0, 2.0, 4.0, 6.0]);
        s.replace_path(vec![v(0.0, 0.0), v(1.0, 0.0), v(2.0, 0.0)], &[0.0, 0.5, 2.0], 9.0);
        assert_eq!((s.timing, s.times_s()), (Timing::PerPoint, vec![0.0, 0.5, 2.0]));
        s.add_point(v(3.0, 0.0), 10.0);
        assert_eq!(s.times_s()[3], 3.5, "a new point repeats the last gap");
        s.set_gap(1, -4.0, 11.0);
        assert_eq!(s.gap_s(1), MIN_GAP_S, "gaps stay positive");
    }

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

    #[test]
    fn refits_wait_for_the_debounce_and_playback_loops() {
        let mut s = AppState::new(vec![v(0.0, 0.0), v(1.0, 0.0)]);
        s.start_refit();
        s.drag_to(1, v(1.0, 1.0), 10.0);
        assert!(!s.refit_due(10.1));
        assert!(s.refit_due(10.2));
        // A drag that never pauses still refits, live, a quarter second after it started.
        s.start_refit();
        for k in 0..8 {
            s.drag_to(1, v(1.0, 1.0 + k as f32 * 0.01), 20.0 + k as f64 * 0.05);
            assert_eq!(s.refit_due(20.0 + k as f64 * 0.05), k >= 5, "at edit {k}");
        }
        s.playing = true;
        s.advance(1.5, 2.0);
        s.advance(1.0, 2.0);
        assert!((s.time_s - 0.5).abs() < 1e-5);
        s.looping = false;
        s.advance(5.0, 2.0);
        assert!(!s.playing && s.time_s == 2.0);
    }
}
