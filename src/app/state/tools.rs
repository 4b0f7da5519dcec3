//! The tools' side of the state: choosing a tool and a selection, what a press picks up and where a drag takes it,
//! and what lies under the pointer (points, regions, stones, stances, footprints).

use super::*;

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

impl AppState {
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
            Item::Region(i) => match self.asks.keep_out.get(i) {
                Some(Region::Circle { .. }) => Tool::Circle,
                Some(Region::Polygon(_)) => Tool::Rectangle,
                None => return,
            },
            Item::Stone(i) if i < self.asks.stones.len() => Tool::Stone,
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
        if i < self.edited.len() {
            self.set_tool(Tool::Points);
            self.selected = Some(i);
        }
    }

    /// The region at `p`: inside it or within `radius_m` of its edge, the one `p` is deepest in first.
    pub fn pick_region(&self, p: Vec2, radius_m: f32) -> Option<usize> {
        self.asks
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
        self.asks
            .stones
            .iter()
            .enumerate()
            .map(|(i, s)| (i, s.position.distance(p)))
            .filter(|&(_, d)| d <= radius_m.max(STONE_MARK_M))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, _)| i)
    }

    /// True when `p` is on the ghost feet of the stance at `end` or between them.
    pub(super) fn on_stance(&self, end: End, p: Vec2, radius_m: f32) -> bool {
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
                    End::Start => (!self.edited.is_empty()).then_some(0),
                    End::Goal => self.edited.len().checked_sub(1),
                };
                let yaw = self.stance(end).map_or_else(|| at.map_or(0.0, |i| self.travel_yaw(i)), |s| s.facing_rad);
                self.set_stance(end, p, yaw, self.stance_width_m(end), now);
                Some(Grab::StanceTurn(end))
            }
            Tool::Circle | Tool::Rectangle => {
                self.selected = None;
                let rim = |i: usize| match self.asks.keep_out.get(i) {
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
                    Some(Grab::Radius(self.asks.keep_out.len() - 1))
                } else {
                    let half = Vec2::splat(0.5 * DEFAULT_SQUARE_M);
                    self.add_region(rectangle(p - half, p + half), now);
                    Some(Grab::Corner(self.asks.keep_out.len() - 1, p))
                }
            }
            Tool::Stone => {
                self.selected = None;
                if let Some(i) = self.pick_stone(p, radius_m) {
                    self.record(now);
                    self.item = Some(Item::Stone(i));
                    return Some(Grab::Stone(i, self.asks.stones[i].position - p));
                }
                self.add_stone(p, None, now);
                Some(Grab::Stone(self.asks.stones.len() - 1, Vec2::ZERO))
            }
        }
    }

    /// Moves what `grab` holds to follow the pointer, now over ground point `p`.
    pub fn drag(&mut self, grab: &mut Grab, p: Vec2, now: f64) {
        let c = &mut self.asks;
        match grab {
            Grab::Point(i) => return self.drag_to(*i, p, now),
            Grab::Facing(i) => {
                let Some(at) = self.edited.position(*i) else { return };
                // Too near the point, the direction means nothing: the facing stays as it was.
                if p.distance(at) > 0.05 {
                    self.edited.set_facing(*i, Some(yaw_of(p - at)));
                }
            }
            Grab::Stance(end, offset) => {
                let Some(s) = stance_slot(c, *end) else { return };
                let by = p + *offset - stance_centre(s);
                s.left += by;
                s.right += by;
                if let Some(point) = end_point(&mut self.edited, *end) {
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
                    self.edited.facing(i).is_some() && self.facing_handle(i).is_some_and(|h| h.distance(p) <= radius_m)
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

    /// The point within `radius_m` of `p`, nearest first.
    pub fn pick_point(&self, p: Vec2, radius_m: f32) -> Option<usize> {
        self.edited
            .positions()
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
        let points = self.points();
        points
            .windows(2)
            .enumerate()
            .map(|(i, ab)| {
                let (a, b) = (ab[0], ab[1]);
                let t = ((p - a).dot(b - a) / (b - a).length_squared().max(1e-9)).clamp(0.0, 1.0);
                (i, p.distance(a + (b - a) * t))
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, _)| i)
    }
}
