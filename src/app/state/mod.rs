//! The viewer's state and its edits, with no window: path editing with undo, what the path asks (facings, a start
//! and a goal stance, keep-out ground, stones) with the tools that draw it, picking, playback and refit scheduling,
//! all unit tested.

use glam::Vec2;

use crate::motion::feet::Side;
use crate::motion::ground::{dir_of, rotate, yaw_of};
use crate::planning::footprint::{FootOutline, signed_distance_to_convex};
use crate::planning::path::{Constraints, ControlPoint, MIN_STANCE_WIDTH_M, Path, PathError, Region, Stance, Stone};
use crate::planning::plan::Plan;
use crate::scene::build::{FACING_ARROW_M, Layers, STANCE_ARROW_M, STONE_MARK_M};

pub use tools::{
    DEFAULT_RADIUS_M, DEFAULT_SQUARE_M, DEFAULT_STANCE_WIDTH_M, End, FACING_HANDLE_M, Grab, Item, MIN_RADIUS_M,
    MIN_SIDE_M, Tool, rectangle, stance_at, stance_centre, stance_handle,
};

/// How control points are timed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Timing {
    /// A fixed time between consecutive points, s (the report's one second).
    Spacing(f32),
    /// One speed for the whole path, m/s: times follow the distance between points.
    Speed(f32),
    /// Each point's own time after the one before it (the state keeps these gaps beside its points).
    PerPoint,
}

/// Where `constraints` keep the stance at `end`.
fn stance_slot(constraints: &mut Constraints, end: End) -> &mut Option<Stance> {
    match end {
        End::Start => &mut constraints.start,
        End::Goal => &mut constraints.stance,
    }
}

/// The control point the stance at `end` stands on.
fn end_point(points: &mut [Vec2], end: End) -> Option<&mut Vec2> {
    match end {
        End::Start => points.first_mut(),
        End::Goal => points.last_mut(),
    }
}

/// What one undo step restores.
#[derive(Clone, Debug, PartialEq)]
struct Snapshot {
    points: Vec<Vec2>,
    gaps_s: Vec<f32>,
    timing: Timing,
    constraints: Constraints,
}

/// Edits that repeat every frame while a value is dragged; a run of the same one within a second is one undo step.
#[derive(Clone, Copy, Debug, PartialEq)]
enum EditKey {
    Timing,
    Gap(usize),
    Facing(usize),
    StanceWidth(End),
    StanceFacing(End),
    Radius(usize),
}

/// The shortest time between two control points, s.
pub const MIN_GAP_S: f32 = 0.05;

/// Everything the viewer edits and shows, apart from GPU and computed results.
#[derive(Clone, Debug)]
pub struct AppState {
    /// Control points on the ground.
    pub(super) points: Vec<Vec2>,
    /// Their timing.
    pub(super) timing: Timing,
    /// Time from the point before to each point, s (the first is 0), used by [`Timing::PerPoint`] and kept in step
    /// with every edit so switching to it keeps the walk's timing.
    pub(super) gaps_s: Vec<f32>,
    /// Index of the selected point.
    pub(super) selected: Option<usize>,
    /// What the path asks besides its points; `facing_rad` has one entry per point, kept in step with every edit.
    pub(super) constraints: Constraints,
    /// What a click on the ground makes.
    pub(super) tool: Tool,
    /// The selected region, stone or stance (a selected point is [`AppState::selected`]).
    pub(super) item: Option<Item>,
    /// Playback time, s.
    pub(super) time_s: f32,
    /// Playing.
    pub(super) playing: bool,
    /// Playback rate (1 = real time).
    pub(super) playback_speed: f32,
    /// Start again at the end.
    pub(super) looping: bool,
    /// What is drawn.
    // The viewer, built with the renderer only, is what reads it.
    #[cfg_attr(not(feature = "render"), allow(dead_code))]
    pub(super) layers: Layers,
    /// When the path last changed without a refit since (app clock, s).
    pub(super) dirty_since: Option<f64>,
    /// When the first edit not yet refitted was made (a drag's start), s.
    pub(super) dirty_first: Option<f64>,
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
        let constraints = Constraints { facing_rad: vec![None; points.len()], ..Constraints::default() };
        Self {
            points,
            timing: Timing::Spacing(1.0),
            constraints,
            gaps_s,
            selected: None,
            tool: Tool::Points,
            item: None,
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

    /// Control points on the ground.
    pub fn points(&self) -> &[Vec2] {
        &self.points
    }

    /// What the path asks besides its points.
    pub fn constraints(&self) -> &Constraints {
        &self.constraints
    }

    /// The selected region, stone or stance.
    pub fn item(&self) -> Option<Item> {
        self.item
    }

    /// Playback time, s.
    pub fn time_s(&self) -> f32 {
        self.time_s
    }

    /// Moves playback to `time_s` (the viewer keeps it within the walk).
    pub fn seek(&mut self, time_s: f32) {
        self.time_s = time_s;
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

    /// The same state asking `constraints` (from a path file), with no undo step.
    pub fn with_constraints(mut self, constraints: Constraints) -> Self {
        self.constraints = constraints;
        self.constraints.facing_rad.resize(self.points.len(), None);
        self
    }

    /// The path the points make with what it asks, or why they make none.
    pub fn path(&self) -> Result<Path, PathError> {
        let points = self.points.iter().zip(self.times_s()).map(|(&p, t)| ControlPoint { position: p, time_s: t });
        let mut constraints = self.constraints.clone();
        // No facing anywhere is the file's "none asked", so a path drawn without them saves as it always did.
        if constraints.facing_rad.iter().all(Option::is_none) {
            constraints.facing_rad.clear();
        }
        constraints.facing_rad.truncate(self.points.len());
        Path::new("drawn", points.collect())?.with_constraints(constraints)
    }

    fn snapshot(&self) -> Snapshot {
        Snapshot {
            points: self.points.clone(),
            gaps_s: self.gaps_s.clone(),
            timing: self.timing,
            constraints: self.constraints.clone(),
        }
    }

    fn restore(&mut self, s: Snapshot) -> Snapshot {
        let current = self.snapshot();
        (self.points, self.gaps_s, self.timing, self.constraints) = (s.points, s.gaps_s, s.timing, s.constraints);
        self.item = None;
        current
    }

    /// The first and the last point, for [`Self::carry_stances`].
    fn ends(&self) -> (Option<Vec2>, Option<Vec2>) {
        (self.points.first().copied(), self.points.last().copied())
    }

    /// Moves the stances with the end points when an edit moved those from `before` (first, last): the goal stance
    /// is where the walk ends and the start stance where it begins, so each stays where it was relative to its end.
    fn carry_stances(&mut self, before: (Option<Vec2>, Option<Vec2>)) {
        let (first, last) = self.ends();
        for (was, now, stance) in
            [(before.0, first, &mut self.constraints.start), (before.1, last, &mut self.constraints.stance)]
        {
            if let (Some(was), Some(now), Some(s)) = (was, now, stance) {
                s.left += now - was;
                s.right += now - was;
            }
        }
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
        let before = self.ends();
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
        self.constraints.facing_rad.resize(self.points.len(), None);
        self.selected = Some(self.points.len() - 1);
        self.item = None;
        self.carry_stances(before);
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
        self.constraints = Constraints { facing_rad: vec![None; points.len()], ..Constraints::default() };
        self.points = points;
        self.selected = None;
        self.item = None;
    }

    /// Replaces the points with `path`'s, its times (from 0) and everything it asks, as one undo step.
    pub fn load_path(&mut self, path: &Path, now: f64) {
        let start = path.start_s();
        let times: Vec<f32> = path.points().iter().map(|p| p.time_s - start).collect();
        self.replace_path(path.points().iter().map(|p| p.position).collect(), &times, now);
        self.constraints = path.constraints().clone();
        self.constraints.facing_rad.resize(self.points.len(), None);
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
        self.constraints.facing_rad.resize(self.points.len() - 1, None);
        self.constraints.facing_rad.insert(after + 1, None);
        self.selected = Some(after + 1);
        self.item = None;
    }

    /// Starts dragging point `i` (one undo step for the whole drag).
    pub fn begin_drag(&mut self, i: usize, now: f64) {
        if i < self.points.len() {
            self.record(now);
            self.selected = Some(i);
            self.item = None;
        }
    }

    /// Moves point `i` during a drag (the first and the last carry their stances with them).
    pub fn drag_to(&mut self, i: usize, p: Vec2, now: f64) {
        let before = self.ends();
        if let Some(q) = self.points.get_mut(i) {
            *q = p;
            self.carry_stances(before);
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
            let before = self.ends();
            self.points.remove(i);
            self.constraints.facing_rad.resize(self.points.len() + 1, None);
            self.constraints.facing_rad.remove(i);
            self.selected = None;
            self.carry_stances(before);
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

mod asks;
mod tools;

#[cfg(test)]
mod tests;
