//! The viewer's state and its edits, with no window: path editing with undo, what the path asks (facings, a start
//! and a goal stance, keep-out ground, stones) with the tools that draw it, picking, playback and refit scheduling,
//! all unit tested. Each part is its own file: the path being edited (`edited`), the tools (`tools`, one kind a
//! file), playback (`playback`); this one holds them together with undo and refits.

use glam::Vec2;

use crate::planning::path::{Constraints, Path, PathError, Stance};
use crate::scene::build::Layers;
use edited::EditedPath;

pub use edited::{MIN_GAP_S, Timing};
pub use playback::Playback;
pub use tools::{
    DEFAULT_RADIUS_M, DEFAULT_SQUARE_M, DEFAULT_STANCE_WIDTH_M, End, FACING_HANDLE_M, Grab, Item, MIN_RADIUS_M,
    MIN_SIDE_M, Tool, rectangle, stance_at, stance_centre, stance_handle,
};

/// Where `constraints` keep the stance at `end`.
fn stance_slot(constraints: &mut Constraints, end: End) -> &mut Option<Stance> {
    match end {
        End::Start => &mut constraints.start,
        End::Goal => &mut constraints.stance,
    }
}

/// The control point the stance at `end` stands on.
fn end_point(edited: &mut EditedPath, end: End) -> Option<&mut Vec2> {
    match end {
        End::Start => edited.position_mut(0),
        End::Goal => edited.last_mut(),
    }
}

/// The index of the least of `distances` that is at most `within`: what the pointer picks among things near it.
fn nearest_within(distances: impl Iterator<Item = f32>, within: f32) -> Option<usize> {
    distances.enumerate().filter(|&(_, d)| d <= within).min_by(|a, b| a.1.total_cmp(&b.1)).map(|(i, _)| i)
}

/// What one undo step restores.
#[derive(Clone, Debug, PartialEq)]
struct Snapshot {
    edited: EditedPath,
    asks: Constraints,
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
    Cadence,
}

/// Everything the viewer edits and shows, apart from GPU and computed results.
#[derive(Clone, Debug)]
pub struct AppState {
    /// Control points on the ground, with their times and facings.
    edited: EditedPath,
    /// Index of the selected point.
    pub(super) selected: Option<usize>,
    /// What the path asks besides its points: `facing_rad` stays empty, as each point carries its own facing
    /// ([`AppState::constraints`] has them all).
    pub(super) asks: Constraints,
    /// What a click on the ground makes.
    pub(super) tool: Tool,
    /// The selected region, stone or stance (a selected point is [`AppState::selected`]).
    pub(super) item: Option<Item>,
    playback: Playback,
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
        Self {
            edited: EditedPath::new(points),
            asks: Constraints::default(),
            selected: None,
            tool: Tool::Points,
            item: None,
            playback: Playback::default(),
            layers: Layers::default(),
            dirty_since: Some(0.0),
            dirty_first: Some(0.0),
            undo: Vec::new(),
            redo: Vec::new(),
            last_key: None,
        }
    }

    /// Control points on the ground.
    pub fn points(&self) -> Vec<Vec2> {
        self.edited.positions().collect()
    }

    /// Where control point `i` is.
    pub fn point(&self, i: usize) -> Option<Vec2> {
        self.edited.position(i)
    }

    pub fn point_count(&self) -> usize {
        self.edited.len()
    }

    /// What the path asks besides its points, with one facing per point.
    pub fn constraints(&self) -> Constraints {
        Constraints { facing_rad: self.edited.facings(), ..self.asks.clone() }
    }

    /// The facing asked at point `i`, rad (`None`: along travel).
    pub fn facing(&self, i: usize) -> Option<f32> {
        self.edited.facing(i)
    }

    pub fn timing(&self) -> Timing {
        self.edited.timing()
    }

    /// The selected region, stone or stance.
    pub fn item(&self) -> Option<Item> {
        self.item
    }

    /// Where playback is in the walk, and how it moves on.
    pub fn playback(&self) -> &Playback {
        &self.playback
    }

    pub fn playback_mut(&mut self) -> &mut Playback {
        &mut self.playback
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
        self.edited.gap_s(i)
    }

    /// Every point's time, s, the first at 0.
    pub fn times_s(&self) -> Vec<f32> {
        self.edited.times_s()
    }

    /// The same state asking `constraints` (from a path file), with no undo step.
    pub fn with_constraints(mut self, constraints: Constraints) -> Self {
        self.ask(constraints);
        self
    }

    /// Takes what `constraints` ask, each facing onto its point.
    fn ask(&mut self, mut constraints: Constraints) {
        self.edited.set_facings(&std::mem::take(&mut constraints.facing_rad));
        self.asks = constraints;
    }

    /// The path the points make with what it asks, or why they make none.
    pub fn path(&self) -> Result<Path, PathError> {
        let mut constraints = self.constraints();
        // No facing anywhere is the file's "none asked", so a path drawn without them saves as it always did.
        if constraints.facing_rad.iter().all(Option::is_none) {
            constraints.facing_rad.clear();
        }
        Path::new("drawn", self.edited.control_points())?.with_constraints(constraints)
    }

    fn snapshot(&self) -> Snapshot {
        Snapshot { edited: self.edited.clone(), asks: self.asks.clone() }
    }

    fn restore(&mut self, s: Snapshot) -> Snapshot {
        let current = self.snapshot();
        (self.edited, self.asks) = (s.edited, s.asks);
        self.item = None;
        current
    }

    /// The first and the last point, for [`Self::carry_stances`].
    fn ends(&self) -> (Option<Vec2>, Option<Vec2>) {
        (self.edited.position(0), self.edited.last())
    }

    /// Moves the stances with the end points when an edit moved those from `before` (first, last): the goal stance
    /// is where the walk ends and the start stance where it begins, so each stays where it was relative to its end.
    fn carry_stances(&mut self, before: (Option<Vec2>, Option<Vec2>)) {
        let (first, last) = self.ends();
        for (was, now, stance) in [(before.0, first, &mut self.asks.start), (before.1, last, &mut self.asks.stance)] {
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
        if timing == self.edited.timing() {
            return;
        }
        self.record_coalesced(EditKey::Timing, now);
        self.edited.set_timing(timing);
    }

    /// Sets the time from point `i - 1` to point `i`, s, switching to per-point timing.
    pub fn set_gap(&mut self, i: usize, gap_s: f32, now: f64) {
        if i == 0 || i >= self.edited.len() || !gap_s.is_finite() {
            return;
        }
        self.record_coalesced(EditKey::Gap(i), now);
        self.edited.set_gap(i, gap_s);
    }

    /// Adds a point at the end; under per-point timing it is as far in time from the last point as that one is from
    /// the one before.
    pub fn add_point(&mut self, p: Vec2, now: f64) {
        self.record(now);
        let before = self.ends();
        self.edited.push(p);
        self.selected = Some(self.edited.len() - 1);
        self.item = None;
        self.carry_stances(before);
    }

    /// Replaces every point (a built-in or loaded path) with its times, as one undo step: equal gaps become
    /// [`Timing::Spacing`], others [`Timing::PerPoint`].
    pub fn replace_path(&mut self, points: Vec<Vec2>, times_s: &[f32], now: f64) {
        self.record(now);
        self.edited = EditedPath::timed(points, times_s);
        self.asks = Constraints::default();
        self.selected = None;
        self.item = None;
    }

    /// Replaces the points with `path`'s, its times (from 0) and everything it asks, as one undo step.
    pub fn load_path(&mut self, path: &Path, now: f64) {
        let start = path.start_s();
        let times: Vec<f32> = path.points().iter().map(|p| p.time_s - start).collect();
        self.replace_path(path.points().iter().map(|p| p.position).collect(), &times, now);
        self.ask(path.constraints().clone());
    }

    /// Inserts a point into the segment nearest to it; the segment's time is split evenly, so later points keep
    /// their times.
    pub fn insert_point(&mut self, p: Vec2, now: f64) {
        let Some(after) = self.nearest_segment(p) else { return self.add_point(p, now) };
        self.record(now);
        self.edited.insert(after + 1, p);
        self.selected = Some(after + 1);
        self.item = None;
    }

    /// Starts dragging point `i` (one undo step for the whole drag).
    pub fn begin_drag(&mut self, i: usize, now: f64) {
        if i < self.edited.len() {
            self.record(now);
            self.selected = Some(i);
            self.item = None;
        }
    }

    /// Moves point `i` during a drag (the first and the last carry their stances with them).
    pub fn drag_to(&mut self, i: usize, p: Vec2, now: f64) {
        let before = self.ends();
        if let Some(q) = self.edited.position_mut(i) {
            *q = p;
            self.carry_stances(before);
            self.mark_dirty(now);
        }
    }

    /// Deletes point `i`.
    pub fn delete_point(&mut self, i: usize, now: f64) {
        if i < self.edited.len() {
            self.record(now);
            let before = self.ends();
            self.edited.remove(i);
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
}

mod asks;
mod edited;
mod footprints;
mod playback;
mod tools;

#[cfg(test)]
mod tests;
