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

/// What a left click on the ground makes, and which things it picks up.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Tool {
    /// Control points, and the facing handle of the selected one.
    #[default]
    Points,
    /// The goal stance: a click places it (the last control point goes with it), a drag turns it.
    Stance,
    /// The start stance, as the goal's tool does on the first control point.
    Start,
    /// Keep-out discs: a click places one at its centre, a drag sets its radius.
    Circle,
    /// Keep-out rectangles: a drag from one corner to the other, a click a square half a metre wide.
    Rectangle,
    /// Stepping stones, in order: a click places the next one.
    Stone,
}

impl Tool {
    /// Every tool, in the panel's order.
    pub const ALL: [Tool; 6] = [Tool::Points, Tool::Stance, Tool::Circle, Tool::Rectangle, Tool::Stone, Tool::Start];

    /// Its name in the panel and in `--script`'s `tool NAME`.
    pub fn name(self) -> &'static str {
        match self {
            Tool::Points => "points",
            Tool::Stance => "stance",
            Tool::Start => "start",
            Tool::Circle => "circle",
            Tool::Rectangle => "rectangle",
            Tool::Stone => "stone",
        }
    }

    /// The tool called `name`.
    pub fn from_name(name: &str) -> Option<Tool> {
        Tool::ALL.into_iter().find(|t| t.name() == name)
    }

    /// What it does, for the panel.
    pub fn about(self) -> &'static str {
        match self {
            Tool::Points => "click: add a control point; drag the arrow at the selected point: the way it faces",
            Tool::Stance => "click: put the goal stance there (the walk ends in it); drag: turn it",
            Tool::Start => "click: put the start stance there (the walk starts standing in it); drag: turn it",
            Tool::Circle => "keep-out disc: click its centre, drag its radius",
            Tool::Rectangle => "keep-out rectangle: drag corner to corner",
            Tool::Stone => "click: the next stepping stone",
        }
    }

    /// The stance it places, for the two stance tools.
    pub fn end(self) -> Option<End> {
        match self {
            Tool::Stance => Some(End::Goal),
            Tool::Start => Some(End::Start),
            Tool::Points | Tool::Circle | Tool::Rectangle | Tool::Stone => None,
        }
    }
}

/// Which end of the walk a stance stands at: the same tool, grabs and panel edit either.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum End {
    /// On the first control point ([`Constraints::start`]): the walk starts standing in it.
    Start,
    /// On the last control point ([`Constraints::stance`]): the walk ends standing in it.
    Goal,
}

impl End {
    /// Both, in the panel's order.
    pub const BOTH: [End; 2] = [End::Start, End::Goal];

    /// In the panel's words.
    pub fn name(self) -> &'static str {
        match self {
            End::Start => "start stance",
            End::Goal => "stance",
        }
    }

    /// What is selected while it is.
    pub fn item(self) -> Item {
        match self {
            End::Start => Item::Start,
            End::Goal => Item::Stance,
        }
    }

    /// The tool that places and edits it.
    pub fn tool(self) -> Tool {
        match self {
            End::Start => Tool::Start,
            End::Goal => Tool::Stance,
        }
    }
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

/// A thing the path asks that can be selected, dragged and deleted.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Item {
    /// A keep-out region, by index.
    Region(usize),
    /// A stone, by index.
    Stone(usize),
    /// The goal stance.
    Stance,
    /// The start stance.
    Start,
}

impl Item {
    /// The stance it is, if it is one.
    pub fn end(self) -> Option<End> {
        match self {
            Item::Stance => Some(End::Goal),
            Item::Start => Some(End::Start),
            Item::Region(_) | Item::Stone(_) => None,
        }
    }
}

/// What a press picked up, that the pointer now moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Grab {
    /// A control point.
    Point(usize),
    /// The facing handle of a control point.
    Facing(usize),
    /// A stance, held this far from its centre.
    Stance(End, Vec2),
    /// A stance's facing arrow.
    StanceTurn(End),
    /// A region, held at this ground point.
    Region(usize, Vec2),
    /// A disc's rim.
    Radius(usize),
    /// A rectangle's moving corner, the other staying at this point.
    Corner(usize, Vec2),
    /// A stone, held this far from its centre.
    Stone(usize, Vec2),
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

/// Radius of a disc a click makes, m.
pub const DEFAULT_RADIUS_M: f32 = 0.25;
/// Smallest disc radius a drag makes, m: a drag that ends nearer the centre keeps the radius it had.
pub const MIN_RADIUS_M: f32 = 0.05;
/// Side of the square a click with the rectangle tool makes, m.
pub const DEFAULT_SQUARE_M: f32 = 0.5;
/// Smallest side a dragged rectangle has, m.
pub const MIN_SIDE_M: f32 = 0.05;
/// Width of a stance the stance tool places, centre to centre, m (the door course's).
pub const DEFAULT_STANCE_WIDTH_M: f32 = 0.2;
/// The facing handle at the selected point is the tip of its arrow, this far along it, m.
pub const FACING_HANDLE_M: f32 = FACING_ARROW_M;

/// A stance centred at `centre` facing `yaw_rad`, its feet `width_m` apart.
pub fn stance_at(centre: Vec2, yaw_rad: f32, width_m: f32) -> Stance {
    // The left foot is on the body's left: −Z when facing +X.
    let half = rotate(Vec2::new(0.0, -0.5 * width_m), yaw_rad);
    Stance { left: centre + half, right: centre - half, facing_rad: yaw_rad }
}

/// Halfway between a stance's feet.
pub fn stance_centre(s: &Stance) -> Vec2 {
    0.5 * (s.left + s.right)
}

/// The tip of a stance's facing arrow, its turning handle.
pub fn stance_handle(s: &Stance) -> Vec2 {
    stance_centre(s) + dir_of(s.facing_rad) * STANCE_ARROW_M
}

/// An axis-aligned rectangle with opposite corners `a` and `b`, at least [`MIN_SIDE_M`] each way.
pub fn rectangle(a: Vec2, b: Vec2) -> Region {
    let side = |d: f32| if d.abs() < MIN_SIDE_M { MIN_SIDE_M.copysign(d) } else { d };
    let b = a + Vec2::new(side(b.x - a.x), side(b.y - a.y));
    Region::Polygon(vec![a, Vec2::new(b.x, a.y), b, Vec2::new(a.x, b.y)])
}

fn translate(region: &mut Region, by: Vec2) {
    match region {
        Region::Circle { centre, .. } => *centre += by,
        Region::Polygon(points) => points.iter_mut().for_each(|p| *p += by),
    }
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
    /// What the path asks besides its points; `facing_rad` has one entry per point, kept in step with every edit.
    pub constraints: Constraints,
    /// What a click on the ground makes.
    pub tool: Tool,
    /// The selected region, stone or stance (a selected point is [`AppState::selected`]).
    pub item: Option<Item>,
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

    /// Chooses what a click on the ground makes; the selected region, stone or stance is let go.
    pub fn set_tool(&mut self, tool: Tool) {
        if tool != self.tool {
            self.tool = tool;
            self.item = None;
        }
    }

    /// Selects a region, stone or stance, with the tool that edits it.
    pub fn select_item(&mut self, item: Item) {
        let tool = match item {
            Item::Region(i) => match self.constraints.keep_out.get(i) {
                Some(Region::Circle { .. }) => Tool::Circle,
                Some(Region::Polygon(_)) => Tool::Rectangle,
                None => return,
            },
            Item::Stone(i) if i < self.constraints.stones.len() => Tool::Stone,
            Item::Stone(_) => return,
            Item::Stance | Item::Start => match item.end().filter(|&end| self.stance(end).is_some()) {
                Some(end) => end.tool(),
                None => return,
            },
        };
        self.set_tool(tool);
        self.item = Some(item);
        self.selected = None;
    }

    /// Selects control point `i`, with the points tool (which shows its facing handle).
    pub fn select_point(&mut self, i: usize) {
        if i < self.points.len() {
            self.set_tool(Tool::Points);
            self.selected = Some(i);
        }
    }

    /// The world yaw of travel at point `i`: along the chord through its neighbours.
    pub fn travel_yaw(&self, i: usize) -> f32 {
        let n = self.points.len();
        if n < 2 || i >= n {
            return 0.0;
        }
        yaw_of(self.points[(i + 1).min(n - 1)] - self.points[i.saturating_sub(1)])
    }

    /// The facing shown at point `i`: the one asked, else along travel.
    pub fn shown_facing(&self, i: usize) -> f32 {
        self.constraints.facing_at_point(i).unwrap_or_else(|| self.travel_yaw(i))
    }

    /// Where the facing handle of point `i` is: the tip of its arrow.
    pub fn facing_handle(&self, i: usize) -> Option<Vec2> {
        self.points.get(i).map(|p| *p + dir_of(self.shown_facing(i)) * FACING_HANDLE_M)
    }

    /// Asks point `i` to face world yaw `yaw_rad` (`None`: along travel); a run of changes is one undo step.
    pub fn set_facing(&mut self, i: usize, yaw_rad: Option<f32>, now: f64) {
        if i >= self.points.len() || yaw_rad.is_some_and(|y| !y.is_finite()) {
            return;
        }
        self.record_coalesced(EditKey::Facing(i), now);
        self.constraints.facing_rad.resize(self.points.len(), None);
        self.constraints.facing_rad[i] = yaw_rad;
    }

    /// The stance at `end`, if one is asked.
    pub fn stance(&self, end: End) -> Option<Stance> {
        match end {
            End::Start => self.constraints.start,
            End::Goal => self.constraints.stance,
        }
    }

    /// Puts the stance at `end` at `centre` facing `yaw_rad`, its feet `width_m` apart (at least
    /// [`MIN_STANCE_WIDTH_M`]); that end's control point moves to its centre, since the walk starts or ends there.
    pub fn set_stance(&mut self, end: End, centre: Vec2, yaw_rad: f32, width_m: f32, now: f64) {
        if !(centre.is_finite() && yaw_rad.is_finite() && width_m.is_finite()) {
            return;
        }
        self.record(now);
        *stance_slot(&mut self.constraints, end) = Some(stance_at(centre, yaw_rad, width_m.max(MIN_STANCE_WIDTH_M)));
        match end {
            // A file's hand-over under way stays; without it no foot can be in the air.
            End::Start if !self.constraints.under_way => self.constraints.swinging = None,
            End::Start => {}
            // A walk that stands in a stance at its end does not walk on past it.
            End::Goal => self.constraints.ends_under_way = false,
        }
        if let Some(point) = end_point(&mut self.points, end) {
            *point = centre;
        }
        self.item = Some(end.item());
        self.selected = None;
    }

    /// The width of the stance at `end`, centre to centre, m (a new stance's where there is none).
    pub fn stance_width_m(&self, end: End) -> f32 {
        self.stance(end).map_or(DEFAULT_STANCE_WIDTH_M, |s| s.left.distance(s.right))
    }

    /// Sets the width of the stance at `end` about its centre, m (at least [`MIN_STANCE_WIDTH_M`]).
    pub fn set_stance_width(&mut self, end: End, width_m: f32, now: f64) {
        let Some(s) = self.stance(end).filter(|_| width_m.is_finite()) else { return };
        self.record_coalesced(EditKey::StanceWidth(end), now);
        let width_m = width_m.max(MIN_STANCE_WIDTH_M);
        *stance_slot(&mut self.constraints, end) = Some(stance_at(stance_centre(&s), s.facing_rad, width_m));
    }

    /// Turns the stance at `end` about its centre to face world yaw `yaw_rad`.
    pub fn set_stance_facing(&mut self, end: End, yaw_rad: f32, now: f64) {
        let Some(s) = self.stance(end).filter(|_| yaw_rad.is_finite()) else { return };
        self.record_coalesced(EditKey::StanceFacing(end), now);
        *stance_slot(&mut self.constraints, end) =
            Some(stance_at(stance_centre(&s), yaw_rad, s.left.distance(s.right)));
    }

    /// Says whether the walk is handed over mid-stride at its start stance ([`Constraints::under_way`]); taken
    /// back, no foot is in the air there any more.
    pub fn set_under_way(&mut self, under_way: bool, now: f64) {
        if self.constraints.start.is_none() || self.constraints.under_way == under_way {
            return;
        }
        self.record(now);
        self.constraints.under_way = under_way;
        if !under_way {
            self.constraints.swinging = None;
        }
    }

    /// Names the foot in the air at a start stance under way, or none ([`Constraints::swinging`]).
    pub fn set_swinging(&mut self, swinging: Option<Side>, now: f64) {
        let under_way = self.constraints.start.is_some() && self.constraints.under_way;
        if (swinging.is_some() && !under_way) || self.constraints.swinging == swinging {
            return;
        }
        self.record(now);
        self.constraints.swinging = swinging;
    }

    /// Says whether the walk goes on past the last point ([`Constraints::ends_under_way`]); a walk that ends in a
    /// goal stance stops there, so it is refused while there is one.
    pub fn set_ends_under_way(&mut self, walks_on: bool, now: f64) {
        if (walks_on && self.constraints.stance.is_some()) || self.constraints.ends_under_way == walks_on {
            return;
        }
        self.record(now);
        self.constraints.ends_under_way = walks_on;
    }

    /// Adds a keep-out region and selects it.
    pub fn add_region(&mut self, region: Region, now: f64) {
        self.record(now);
        self.constraints.keep_out.push(region);
        self.item = Some(Item::Region(self.constraints.keep_out.len() - 1));
        self.selected = None;
    }

    /// Sets disc `i`'s radius, m (at least [`MIN_RADIUS_M`]); a run of changes is one undo step.
    pub fn set_radius(&mut self, i: usize, radius_m: f32, now: f64) {
        if !matches!(self.constraints.keep_out.get(i), Some(Region::Circle { .. })) || !radius_m.is_finite() {
            return;
        }
        self.record_coalesced(EditKey::Radius(i), now);
        if let Some(Region::Circle { radius_m: r, .. }) = self.constraints.keep_out.get_mut(i) {
            *r = radius_m.max(MIN_RADIUS_M);
        }
    }

    /// Adds the next stone and selects it.
    pub fn add_stone(&mut self, position: Vec2, side: Option<Side>, now: f64) {
        self.record(now);
        self.constraints.stones.push(Stone { position, side, facing_rad: None });
        self.item = Some(Item::Stone(self.constraints.stones.len() - 1));
        self.selected = None;
    }

    /// Sets which foot must land on stone `i` (`None`: either).
    pub fn set_stone_side(&mut self, i: usize, side: Option<Side>, now: f64) {
        if self.constraints.stones.get(i).is_some_and(|s| s.side != side) {
            self.record(now);
            self.constraints.stones[i].side = side;
        }
    }

    /// Deletes a region, a stone or a stance.
    pub fn delete_item(&mut self, item: Item, now: f64) {
        let c = &self.constraints;
        let exists = match item {
            Item::Region(i) => i < c.keep_out.len(),
            Item::Stone(i) => i < c.stones.len(),
            Item::Stance => c.stance.is_some(),
            Item::Start => c.start.is_some(),
        };
        if !exists {
            return;
        }
        self.record(now);
        match item {
            Item::Region(i) => {
                self.constraints.keep_out.remove(i);
            }
            Item::Stone(i) => {
                self.constraints.stones.remove(i);
            }
            Item::Stance => self.constraints.stance = None,
            Item::Start => {
                self.constraints.start = None;
                // Only a start stance under way has a foot in the air.
                self.constraints.swinging = None;
            }
        }
        self.item = None;
    }

    /// Deletes what is selected: a region, stone or stance, else a control point (`Delete`).
    pub fn delete_selected(&mut self, now: f64) {
        match (self.item, self.selected) {
            (Some(item), _) => self.delete_item(item, now),
            (None, Some(i)) => self.delete_point(i, now),
            (None, None) => {}
        }
    }

    /// The region at `p`: inside it or within `radius_m` of its edge, the one `p` is deepest in first.
    pub fn pick_region(&self, p: Vec2, radius_m: f32) -> Option<usize> {
        self.constraints
            .keep_out
            .iter()
            .enumerate()
            .map(|(i, r)| (i, r.signed_distance(p)))
            .filter(|&(_, d)| d <= radius_m)
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, _)| i)
    }

    /// The stone at `p` (on its disc, or within `radius_m` of its centre), nearest first.
    pub fn pick_stone(&self, p: Vec2, radius_m: f32) -> Option<usize> {
        self.constraints
            .stones
            .iter()
            .enumerate()
            .map(|(i, s)| (i, s.position.distance(p)))
            .filter(|&(_, d)| d <= radius_m.max(STONE_MARK_M))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, _)| i)
    }

    /// True when `p` is on the ghost feet of the stance at `end` or between them.
    fn on_stance(&self, end: End, p: Vec2, radius_m: f32) -> bool {
        self.stance(end).is_some_and(|s| {
            let on_foot = |ankle| signed_distance_to_convex(&FootOutline::of(ankle, s.facing_rad).corners, p) <= 0.0;
            on_foot(s.left) || on_foot(s.right) || stance_centre(&s).distance(p) <= radius_m.max(0.15)
        })
    }

    /// A left press on the ground at `p` with the current tool: picks up what is within `radius_m` (the tool's
    /// kind of thing, its handle first) or makes a new one there. `None` where the points tool finds nothing: the
    /// window then orbits on a drag or adds a point on a click. Each grab is one undo step.
    pub fn press(&mut self, p: Vec2, radius_m: f32, now: f64) -> Option<Grab> {
        let near = |q: Option<Vec2>| q.is_some_and(|q| q.distance(p) <= radius_m);
        match self.tool {
            Tool::Points => {
                if let Some(i) = self.selected.filter(|&i| near(self.facing_handle(i))) {
                    self.record(now);
                    return Some(Grab::Facing(i));
                }
                let i = self.pick_point(p, radius_m)?;
                self.begin_drag(i, now);
                Some(Grab::Point(i))
            }
            Tool::Stance | Tool::Start => {
                let end = if self.tool == Tool::Start { End::Start } else { End::Goal };
                self.selected = None;
                if near(self.stance(end).as_ref().map(stance_handle)) {
                    self.record(now);
                    self.item = Some(end.item());
                    return Some(Grab::StanceTurn(end));
                }
                if let Some(s) = self.stance(end).filter(|_| self.on_stance(end, p, radius_m)) {
                    self.record(now);
                    self.item = Some(end.item());
                    return Some(Grab::Stance(end, stance_centre(&s) - p));
                }
                // A new stance faces along travel at its end; one moved elsewhere keeps its facing.
                let at = match end {
                    End::Start => (!self.points.is_empty()).then_some(0),
                    End::Goal => self.points.len().checked_sub(1),
                };
                let yaw = self.stance(end).map_or_else(|| at.map_or(0.0, |i| self.travel_yaw(i)), |s| s.facing_rad);
                self.set_stance(end, p, yaw, self.stance_width_m(end), now);
                Some(Grab::StanceTurn(end))
            }
            Tool::Circle | Tool::Rectangle => {
                self.selected = None;
                let rim = |i: usize| match self.constraints.keep_out.get(i) {
                    Some(Region::Circle { centre, radius_m: r }) => Some(*centre + Vec2::new(*r, 0.0)),
                    _ => None,
                };
                if let Some(Item::Region(i)) = self.item
                    && near(rim(i))
                {
                    self.record(now);
                    return Some(Grab::Radius(i));
                }
                if let Some(i) = self.pick_region(p, 0.5 * radius_m) {
                    self.record(now);
                    self.item = Some(Item::Region(i));
                    return Some(Grab::Region(i, p));
                }
                if self.tool == Tool::Circle {
                    self.add_region(Region::Circle { centre: p, radius_m: DEFAULT_RADIUS_M }, now);
                    Some(Grab::Radius(self.constraints.keep_out.len() - 1))
                } else {
                    let half = Vec2::splat(0.5 * DEFAULT_SQUARE_M);
                    self.add_region(rectangle(p - half, p + half), now);
                    Some(Grab::Corner(self.constraints.keep_out.len() - 1, p))
                }
            }
            Tool::Stone => {
                self.selected = None;
                if let Some(i) = self.pick_stone(p, radius_m) {
                    self.record(now);
                    self.item = Some(Item::Stone(i));
                    return Some(Grab::Stone(i, self.constraints.stones[i].position - p));
                }
                self.add_stone(p, None, now);
                Some(Grab::Stone(self.constraints.stones.len() - 1, Vec2::ZERO))
            }
        }
    }

    /// Moves what `grab` holds to follow the pointer, now over ground point `p`.
    pub fn drag(&mut self, grab: &mut Grab, p: Vec2, now: f64) {
        let c = &mut self.constraints;
        match grab {
            Grab::Point(i) => return self.drag_to(*i, p, now),
            Grab::Facing(i) => {
                let Some(&at) = self.points.get(*i) else { return };
                // Too near the point, the direction means nothing: the facing stays as it was.
                if p.distance(at) > 0.05 {
                    c.facing_rad.resize(self.points.len(), None);
                    c.facing_rad[*i] = Some(yaw_of(p - at));
                }
            }
            Grab::Stance(end, offset) => {
                let Some(s) = stance_slot(c, *end) else { return };
                let by = p + *offset - stance_centre(s);
                s.left += by;
                s.right += by;
                if let Some(point) = end_point(&mut self.points, *end) {
                    *point += by;
                }
            }
            Grab::StanceTurn(end) => {
                let slot = stance_slot(c, *end);
                let Some(s) = *slot else { return };
                let centre = stance_centre(&s);
                if p.distance(centre) > 0.1 {
                    *slot = Some(stance_at(centre, yaw_of(p - centre), s.left.distance(s.right)));
                }
            }
            Grab::Region(i, held) => {
                let Some(r) = c.keep_out.get_mut(*i) else { return };
                translate(r, p - *held);
                *held = p;
            }
            Grab::Radius(i) => {
                if let Some(Region::Circle { centre, radius_m }) = c.keep_out.get_mut(*i)
                    && centre.distance(p) >= MIN_RADIUS_M
                {
                    *radius_m = centre.distance(p);
                }
            }
            Grab::Corner(i, corner) => {
                let d = p - *corner;
                if d.x.abs() >= MIN_SIDE_M
                    && d.y.abs() >= MIN_SIDE_M
                    && let Some(r) = c.keep_out.get_mut(*i)
                {
                    *r = rectangle(*corner, p);
                }
            }
            Grab::Stone(i, offset) => {
                let Some(s) = c.stones.get_mut(*i) else { return };
                s.position = p + *offset;
            }
        }
        self.mark_dirty(now);
    }

    /// A right click at `p` with the current tool removes what it finds within `radius_m`; with the points tool,
    /// the selected point's facing handle clears its facing first. True when something went.
    pub fn remove_at(&mut self, p: Vec2, radius_m: f32, now: f64) -> bool {
        let found = match self.tool {
            Tool::Points => {
                if let Some(i) = self.selected.filter(|&i| {
                    self.constraints.facing_at_point(i).is_some()
                        && self.facing_handle(i).is_some_and(|h| h.distance(p) <= radius_m)
                }) {
                    self.set_facing(i, None, now);
                    return true;
                }
                let Some(i) = self.pick_point(p, radius_m) else { return false };
                self.delete_point(i, now);
                return true;
            }
            Tool::Stance => self.on_stance(End::Goal, p, radius_m).then_some(Item::Stance),
            Tool::Start => self.on_stance(End::Start, p, radius_m).then_some(Item::Start),
            Tool::Circle | Tool::Rectangle => self.pick_region(p, 0.5 * radius_m).map(Item::Region),
            Tool::Stone => self.pick_stone(p, radius_m).map(Item::Stone),
        };
        found.inspect(|&item| self.delete_item(item, now)).is_some()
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

    fn close(a: Vec2, b: Vec2) -> bool {
        a.distance(b) < 1e-4
    }

    #[test]
    fn facings_follow_their_points_through_edits_and_undo() {
        let mut s = AppState::new(vec![v(0.0, 0.0), v(1.0, 0.0), v(2.0, 0.0)]);
        s.select_point(1);
        // The handle starts along travel; dragging it sets the facing towards the pointer.
        let handle = s.facing_handle(1).expect("handle");
        assert!(close(handle, v(1.0 + FACING_HANDLE_M, 0.0)), "{handle}");
        let mut grab = s.press(handle, 0.1, 1.0).expect("grabs the handle");
        assert_eq!(grab, Grab::Facing(1));
        s.drag(&mut grab, v(1.0, -1.0), 1.1);
        let yaw = s.constraints.facing_at_point(1).expect("asked");
        assert!((yaw - std::f32::consts::FRAC_PI_2).abs() < 1e-5, "−Z is 90°: {yaw}");
        // Points inserted before it and deleted keep each facing on its own point.
        s.insert_point(v(0.5, 0.1), 2.0);
        assert_eq!(s.constraints.facing_rad.len(), 4);
        assert_eq!(s.constraints.facing_at_point(2), Some(yaw));
        s.delete_point(0, 3.0);
        assert_eq!(s.constraints.facing_at_point(1), Some(yaw));
        assert_eq!(s.path().expect("valid").constraints().facing_at_point(1), Some(yaw));
        // A right click on the handle clears it.
        s.select_point(1);
        let handle = s.facing_handle(1).expect("handle");
        assert!(s.remove_at(handle, 0.1, 4.0));
        assert_eq!(s.constraints.facing_at_point(1), None);
        assert_eq!(s.points.len(), 3, "the point stays");
        assert!(s.path().expect("valid").constraints().is_empty(), "no facing left: none asked");
        // Undo: the clear, the deletion, the insertion, the drag.
        for _ in 0..3 {
            assert!(s.undo(5.0));
        }
        assert_eq!(s.constraints.facing_rad, vec![None, Some(yaw), None]);
        assert!(s.undo(5.0));
        assert_eq!(s.constraints.facing_rad, vec![None, None, None]);
    }

    #[test]
    fn the_stance_is_placed_turned_moved_and_ends_the_walk() {
        let mut s = AppState::new(vec![v(0.0, 0.0), v(1.0, 0.0), v(2.0, 0.0)]);
        // A path opened from a file that walks on past its end stops there once a stance is placed.
        s.constraints.ends_under_way = true;
        s.set_tool(Tool::Stance);
        let mut grab = s.press(v(3.0, 1.0), 0.1, 1.0).expect("places it");
        assert_eq!(grab, Grab::StanceTurn(End::Goal));
        let st = s.constraints.stance.expect("placed");
        assert!(close(stance_centre(&st), v(3.0, 1.0)) && close(s.points[2], v(3.0, 1.0)), "the walk ends in it");
        assert!(!s.constraints.ends_under_way && s.path().is_ok(), "{:?}", s.path().err());
        assert!((st.left.distance(st.right) - DEFAULT_STANCE_WIDTH_M).abs() < 1e-5);
        // Facing +X the left foot is at −Z.
        assert!(st.facing_rad.abs() < 1e-5 && st.left.y < st.right.y, "{st:?}");
        // Dragged towards −Z it turns to face there: the left foot goes to −X.
        s.drag(&mut grab, v(3.0, 0.0), 1.1);
        let st = s.constraints.stance.expect("placed");
        assert!((st.facing_rad - std::f32::consts::FRAC_PI_2).abs() < 1e-5 && st.left.x < st.right.x, "{st:?}");
        // Its body drags it, the last point with it; the width is edited about its centre.
        let mut grab = s.press(v(3.0, 1.02), 0.1, 2.0).expect("on its feet");
        assert!(matches!(grab, Grab::Stance(End::Goal, _)));
        s.drag(&mut grab, v(4.0, 1.02), 2.1);
        assert!(close(s.points[2], v(4.0, 1.0)));
        s.set_stance_width(End::Goal, 0.3, 3.0);
        s.set_stance_width(End::Goal, 0.05, 3.1);
        assert!((s.stance_width_m(End::Goal) - MIN_STANCE_WIDTH_M).abs() < 1e-5, "never narrower than two feet");
        assert!(s.path().is_ok());
        // Moving the last point carries the stance; adding one past it moves the stance to the new end.
        s.begin_drag(2, 4.0);
        s.drag_to(2, v(4.0, 2.0), 4.1);
        assert!(close(stance_centre(&s.constraints.stance.expect("kept")), v(4.0, 2.0)));
        s.add_point(v(5.0, 2.0), 5.0);
        assert!(close(stance_centre(&s.constraints.stance.expect("kept")), v(5.0, 2.0)));
        // A start stance (from a file) goes with the first point the same way, and the goal stance stays.
        s.constraints.start = Some(stance_at(s.points[0], 0.0, 0.2));
        s.begin_drag(0, 5.5);
        s.drag_to(0, s.points[0] + v(0.0, 1.0), 5.6);
        assert!(close(stance_centre(&s.constraints.start.expect("kept")), s.points[0]));
        assert!(close(stance_centre(&s.constraints.stance.expect("kept")), v(5.0, 2.0)));
        // Deleted with Delete once selected; undone back, then every edit undone to no stance at all.
        s.set_tool(Tool::Stance);
        s.select_item(Item::Stance);
        s.delete_selected(6.0);
        assert!(s.constraints.stance.is_none());
        assert!(s.undo(7.0));
        assert!(s.constraints.stance.is_some());
        while s.undo(8.0) {}
        assert!(s.constraints.stance.is_none());
        assert!(close(s.points[2], v(2.0, 0.0)));
    }

    #[test]
    fn the_start_stance_is_placed_turned_moved_and_begins_the_walk() {
        let mut s = AppState::new(vec![v(0.0, 0.0), v(1.0, 0.0), v(2.0, 0.0)]);
        s.set_tool(Tool::Start);
        assert_eq!(Tool::from_name("start"), Some(Tool::Start));
        let mut grab = s.press(v(-1.0, 0.5), 0.1, 1.0).expect("places it");
        assert_eq!((grab, s.item), (Grab::StanceTurn(End::Start), Some(Item::Start)));
        let st = s.constraints.start.expect("placed");
        assert!(close(stance_centre(&st), v(-1.0, 0.5)) && close(s.points[0], v(-1.0, 0.5)), "the walk starts in it");
        assert!(s.constraints.stance.is_none() && close(s.points[2], v(2.0, 0.0)), "the goal end is left alone");
        assert!((st.left.distance(st.right) - DEFAULT_STANCE_WIDTH_M).abs() < 1e-5);
        // It faces the way the path sets off from its first point, +X, so its left foot is at −Z.
        assert!(st.facing_rad.abs() < 1e-5 && st.left.y < st.right.y, "{st:?}");
        assert!(s.path().is_ok(), "{:?}", s.path().err());
        // Dragged towards −Z it turns to face there.
        s.drag(&mut grab, v(-1.0, -0.5), 1.1);
        let st = s.constraints.start.expect("placed");
        assert!((st.facing_rad - std::f32::consts::FRAC_PI_2).abs() < 1e-5 && st.left.x < st.right.x, "{st:?}");
        // Its body drags it, the first point with it.
        let mut grab = s.press(v(-0.98, 0.5), 0.1, 2.0).expect("on its feet");
        assert!(matches!(grab, Grab::Stance(End::Start, _)));
        s.drag(&mut grab, v(-0.48, 0.0), 2.1);
        assert!(close(stance_centre(&s.constraints.start.expect("kept")), v(-0.5, 0.0)));
        assert!(close(s.points[0], v(-0.5, 0.0)));
        // The panel's width and facing, about its centre; never narrower than two feet.
        s.set_stance_width(End::Start, 0.05, 3.0);
        assert!((s.stance_width_m(End::Start) - MIN_STANCE_WIDTH_M).abs() < 1e-5);
        s.set_stance_width(End::Start, 0.3, 3.1);
        s.set_stance_facing(End::Start, 1.0, 4.0);
        let st = s.constraints.start.expect("kept");
        assert!((st.left.distance(st.right) - 0.3).abs() < 1e-5 && (st.facing_rad - 1.0).abs() < 1e-5, "{st:?}");
        assert!(close(stance_centre(&st), v(-0.5, 0.0)) && close(s.points[0], v(-0.5, 0.0)));
        assert!(s.path().is_ok(), "{:?}", s.path().err());
        // Placed again elsewhere it keeps its facing and width, and a file's hand-over under way stays as it was.
        s.constraints.under_way = true;
        s.constraints.swinging = Some(Side::Left);
        s.press(v(-1.0, -1.0), 0.1, 5.0).expect("placed again");
        let st = s.constraints.start.expect("kept");
        assert!(close(stance_centre(&st), v(-1.0, -1.0)) && close(s.points[0], v(-1.0, -1.0)));
        assert!((st.facing_rad - 1.0).abs() < 1e-5 && (s.stance_width_m(End::Start) - 0.3).abs() < 1e-5);
        assert_eq!((s.constraints.under_way, s.constraints.swinging), (true, Some(Side::Left)));
        assert!(s.path().is_ok(), "{:?}", s.path().err());
        s.constraints.under_way = false;
        s.constraints.swinging = None;
        // Beside a goal stance, each tool edits its own.
        s.set_tool(Tool::Stance);
        s.press(v(3.0, 0.0), 0.1, 6.0).expect("a goal stance");
        assert!(close(s.points[0], v(-1.0, -1.0)) && close(s.points[2], v(3.0, 0.0)));
        let path = s.path().expect("valid with both");
        assert!(path.constraints().start.is_some() && path.constraints().stance.is_some());
        // Deleted with Delete once selected, the goal kept; undone and redone; a right click removes it too.
        s.select_item(Item::Start);
        assert_eq!(s.tool, Tool::Start, "a start stance is edited with the start tool");
        s.delete_selected(7.0);
        assert!(s.constraints.start.is_none() && s.constraints.stance.is_some());
        assert!(s.undo(8.0));
        assert!(close(stance_centre(&s.constraints.start.expect("back")), v(-1.0, -1.0)));
        assert!(s.redo(8.5) && s.constraints.start.is_none());
        assert!(s.undo(9.0));
        assert!(s.remove_at(v(-1.0, -1.0), 0.1, 9.5));
        assert!(s.constraints.start.is_none());
        while s.undo(10.0) {}
        assert!(s.constraints.start.is_none() && s.constraints.stance.is_none());
        assert!(close(s.points[0], v(0.0, 0.0)));
    }

    #[test]
    fn the_planner_starts_the_walk_from_a_drawn_start_stance() {
        use crate::motion::library::{BuildOptions, Library};
        use crate::planning::metrics::measure;
        use crate::planning::{Method, fit};
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/mocap/bandai");
        let (library, _) = Library::build(&[dir], &BuildOptions::default(), &|_| {}).expect("builds");
        let mut s = AppState::new(vec![v(0.0, 0.0), v(1.0, 0.0), v(2.0, 0.0), v(3.0, 0.0)]);
        s.set_tool(Tool::Start);
        s.press(v(-0.2, 0.1), 0.1, 1.0).expect("places it");
        let path = s.path().expect("valid");
        let plan = fit(&library, &path, Method::BEST).expect("plans from it");
        let st = s.constraints.start.expect("placed");
        let first = &plan.steps[0];
        let stood_on = if first.support.side == Side::Left { st.left } else { st.right };
        assert!(first.support.position.distance(stood_on) < 1e-4, "the first step stands on one of its feet");
        // The foot it lifts starts as near its place as Bandai's few start steps allow (0.17 m here).
        let error = measure(&plan, &path, 0.0).start_stance_error_m.expect("measured against it");
        assert!(error < 0.2, "the lifted foot starts {error} m from the stance's");
    }

    #[test]
    fn the_ends_of_the_walk_are_said_to_go_on_only_where_they_can() {
        let mut s = AppState::new(vec![v(0.0, 0.0), v(1.0, 0.0), v(2.0, 0.0)]);
        // Without a start stance there is nothing to hand over, and no foot to swing.
        s.set_under_way(true, 1.0);
        s.set_swinging(Some(Side::Left), 1.1);
        assert!(!s.constraints.under_way && s.constraints.swinging.is_none());
        s.set_stance(End::Start, v(0.0, 0.0), 0.0, 0.2, 2.0);
        s.set_under_way(true, 2.1);
        s.set_swinging(Some(Side::Left), 2.2);
        assert!(s.constraints.under_way && s.constraints.swinging == Some(Side::Left));
        assert!(s.path().is_ok_and(|p| p.constraints().swinging == Some(Side::Left)));
        // Standing again, no foot is in the air; undo brings both back, one step each.
        s.set_under_way(false, 2.3);
        assert_eq!((s.constraints.under_way, s.constraints.swinging), (false, None));
        assert!(s.undo(2.4));
        assert_eq!((s.constraints.under_way, s.constraints.swinging), (true, Some(Side::Left)));
        // Walking on past the end, until a goal stance is placed; with one it cannot be asked.
        s.set_ends_under_way(true, 3.0);
        assert!(s.path().is_ok_and(|p| p.constraints().ends_under_way));
        s.set_stance(End::Goal, v(2.0, 0.0), 0.0, 0.2, 3.1);
        assert!(!s.constraints.ends_under_way);
        s.set_ends_under_way(true, 3.2);
        assert!(!s.constraints.ends_under_way && s.path().is_ok());
    }

    #[test]
    fn a_start_stance_removed_takes_its_swinging_foot_with_it() {
        // A path file handed over under way, one foot in the air: without a start stance no foot can be.
        let mut s = AppState::new(vec![v(0.0, 0.0), v(1.0, 0.0)]);
        s.set_stance(End::Start, v(0.0, 0.0), 0.0, 0.2, 1.0);
        s.constraints.under_way = true;
        s.constraints.swinging = Some(Side::Right);
        assert!(s.path().is_ok());
        s.delete_item(Item::Start, 2.0);
        assert_eq!((s.constraints.start, s.constraints.swinging), (None, None));
        assert!(s.path().is_ok(), "{:?}", s.path().err());
        // A start placed by hand where the walk is not under way is a standing one.
        s.constraints.swinging = Some(Side::Right);
        s.constraints.under_way = false;
        s.set_stance(End::Start, v(0.0, 0.0), 0.0, 0.2, 3.0);
        assert_eq!(s.constraints.swinging, None);
        assert!(s.path().is_ok(), "{:?}", s.path().err());
    }

    #[test]
    fn keep_out_discs_and_rectangles_are_drawn_dragged_and_deleted() {
        let mut s = AppState::new(vec![v(0.0, 0.0), v(4.0, 0.0)]);
        s.set_tool(Tool::Circle);
        // Press at the centre, drag out the radius.
        let mut grab = s.press(v(1.0, 1.0), 0.1, 1.0).expect("a new disc");
        let disc = |s: &AppState, i: usize, centre: Vec2, radius: f32| match s.constraints.keep_out[i] {
            Region::Circle { centre: c, radius_m } => close(c, centre) && (radius_m - radius).abs() < 1e-5,
            Region::Polygon(_) => false,
        };
        s.drag(&mut grab, v(1.0, 1.01), 1.05);
        assert!(disc(&s, 0, v(1.0, 1.0), DEFAULT_RADIUS_M), "a twitch keeps the default radius");
        s.drag(&mut grab, v(1.4, 1.3), 1.1);
        assert!(disc(&s, 0, v(1.0, 1.0), 0.5));
        // A click is a disc of the default radius; inside an existing one it picks that one up and moves it.
        s.press(v(3.0, -1.0), 0.1, 2.0);
        let mut grab = s.press(v(1.2, 1.0), 0.1, 3.0).expect("the first disc");
        assert_eq!((grab, s.item), (Grab::Region(0, v(1.2, 1.0)), Some(Item::Region(0))));
        s.drag(&mut grab, v(1.2, 0.0), 3.1);
        assert!(disc(&s, 0, v(1.0, 0.0), 0.5));
        // Its rim handle, once selected, sets the radius.
        let mut grab = s.press(v(1.5, 0.0), 0.05, 4.0).expect("the rim");
        assert_eq!(grab, Grab::Radius(0));
        s.drag(&mut grab, v(1.0, 0.3), 4.1);
        assert!(disc(&s, 0, v(1.0, 0.0), 0.3));
        // Rectangles, corner to corner, whichever way the drag goes.
        s.set_tool(Tool::Rectangle);
        let mut grab = s.press(v(2.0, 2.0), 0.1, 5.0).expect("a new rectangle");
        s.drag(&mut grab, v(1.0, 2.5), 5.1);
        let Region::Polygon(corners) = &s.constraints.keep_out[2] else { panic!("a polygon") };
        assert_eq!(corners, &vec![v(2.0, 2.0), v(1.0, 2.0), v(1.0, 2.5), v(2.0, 2.5)]);
        assert!(s.path().is_ok(), "a convex region");
        // A right click inside one removes it; Delete removes the selected one.
        assert!(s.remove_at(v(1.5, 2.2), 0.1, 6.0));
        assert_eq!(s.constraints.keep_out.len(), 2);
        s.select_item(Item::Region(1));
        assert_eq!(s.tool, Tool::Circle, "a disc is edited with the circle tool");
        s.delete_selected(7.0);
        assert_eq!(s.constraints.keep_out.len(), 1);
        assert!(s.undo(8.0) && s.undo(8.0));
        assert_eq!(s.constraints.keep_out.len(), 3);
        assert!(s.redo(9.0));
        assert_eq!(s.constraints.keep_out.len(), 2);
        // The points tool clicks through regions: a press inside one picks nothing up.
        s.set_tool(Tool::Points);
        assert_eq!(s.press(v(1.0, 0.0), 0.1, 10.0), None);
    }

    #[test]
    fn stones_are_placed_in_order_moved_sided_and_deleted() {
        let mut s = AppState::new(vec![v(0.0, 0.0), v(4.0, 0.0)]);
        s.set_tool(Tool::Stone);
        for (k, x) in [1.0, 1.7, 2.4].into_iter().enumerate() {
            let mut grab = s.press(v(x, 0.1), 0.05, k as f64).expect("a stone");
            s.drag(&mut grab, v(x, 0.1 * (-1.0f32).powi(k as i32)), k as f64 + 0.1);
        }
        let at: Vec<Vec2> = s.constraints.stones.iter().map(|st| st.position).collect();
        assert_eq!(at, vec![v(1.0, 0.1), v(1.7, -0.1), v(2.4, 0.1)]);
        // Pressed on, a stone moves; it keeps its place in the order.
        let mut grab = s.press(v(1.75, -0.1), 0.05, 5.0).expect("stone 1");
        assert_eq!(s.item, Some(Item::Stone(1)));
        s.drag(&mut grab, v(1.75, -0.2), 5.1);
        assert!(close(s.constraints.stones[1].position, v(1.7, -0.2)));
        s.set_stone_side(1, Some(Side::Right), 6.0);
        assert_eq!(s.constraints.stones[1].side, Some(Side::Right));
        assert_eq!(s.path().expect("valid").stone_times_s().len(), 3);
        assert!(s.remove_at(v(1.0, 0.1), 0.05, 7.0));
        assert_eq!(s.constraints.stones.len(), 2);
        assert!(s.undo(8.0) && s.undo(8.0));
        assert_eq!(s.constraints.stones[1].side, None);
        assert_eq!(s.constraints.stones.len(), 3);
    }

    #[test]
    fn what_a_path_asks_round_trips_through_its_json_file() {
        use crate::planning::path::PathFile;
        let mut s = AppState::new(vec![v(0.0, 0.0), v(1.0, 0.0), v(2.0, 0.5), v(3.0, 0.5)]);
        s.set_facing(1, Some(0.3), 1.0);
        s.set_stance(End::Goal, v(3.2, 0.5), -0.2, 0.25, 2.0);
        s.add_region(Region::Circle { centre: v(1.5, 0.6), radius_m: 0.2 }, 3.0);
        s.add_region(rectangle(v(2.0, -1.0), v(2.3, -0.5)), 4.0);
        s.add_stone(v(1.2, 0.1), Some(Side::Left), 5.0);
        s.add_stone(v(1.8, 0.3), None, 6.0);
        let dir = tempfile::tempdir().expect("temp dir");
        let file = dir.path().join("asks.json");
        PathFile::save(&s.path().expect("valid"), &file).expect("saved");
        let text = std::fs::read_to_string(&file).expect("read");
        assert!(text.contains("facing_deg") && text.contains("keep_out") && text.contains("stance"), "{text}");
        let loaded = PathFile::load(&file).expect("loads");
        let mut t = AppState::new(Vec::new());
        t.load_path(&loaded, 7.0);
        assert_eq!(t.points, s.points);
        assert_eq!(t.times_s(), s.times_s());
        let (a, b) = (&t.constraints, &s.constraints);
        assert_eq!((a.keep_out.len(), a.stones.len()), (2, 2));
        assert!(a.facing_rad.iter().zip(&b.facing_rad).all(|(x, y)| match (x, y) {
            (Some(x), Some(y)) => (x - y).abs() < 1e-5,
            (x, y) => x == y,
        }));
        let (sa, sb) = (a.stance.expect("stance"), b.stance.expect("stance"));
        assert!(close(sa.left, sb.left) && close(sa.right, sb.right) && (sa.facing_rad - sb.facing_rad).abs() < 1e-5);
        assert_eq!(a.stones[0].side, Some(Side::Left));
        assert_eq!(a.keep_out[1], b.keep_out[1]);
        // Loading is one undo step, back to the empty state.
        assert!(t.undo(8.0));
        assert!(t.constraints.is_empty() && t.points.is_empty());
        // A path with none writes no constraint fields at all, as before they existed.
        let plain = AppState::new(vec![v(0.0, 0.0), v(1.0, 0.0)]).path().expect("valid");
        PathFile::save(&plain, &file).expect("saved");
        let text = std::fs::read_to_string(&file).expect("read");
        assert!(!text.contains("facing") && !text.contains("keep_out") && !text.contains("stones"), "{text}");
    }

    #[test]
    fn a_built_in_course_loads_into_the_state_with_what_it_asks() {
        for name in crate::planning::path::COURSE_NAMES {
            let path = crate::planning::path::PathFile::builtin(name).expect(name);
            let mut s = AppState::new(Vec::new());
            s.load_path(&path, 1.0);
            assert_eq!(s.constraints.facing_rad.len(), s.points.len(), "{name}");
            assert!(!s.constraints.is_empty(), "{name} asks something");
            let again = s.path().expect(name);
            assert_eq!(again.constraints(), path.constraints(), "{name}");
        }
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
