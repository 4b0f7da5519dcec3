//! The tools: which kind each is, and the state's one way into them, from choosing a tool and a selection to what
//! a press picks up and where a drag takes it.

use glam::Vec2;

use super::grab::{End, Grab, Item};
use super::keep_out::{self, KeepOut, Shape};
use super::kind::ToolKind;
use super::points::{self, Points};
use super::stances::{self, Stances};
use super::stones::{self, Stones};
use crate::app::state::AppState;
use crate::planning::path::Region;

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

    /// The one place tools are told apart: all they do is their kind's.
    fn kind(self) -> &'static dyn ToolKind {
        match self {
            Tool::Points => &Points,
            Tool::Stance => &Stances(End::Goal),
            Tool::Start => &Stances(End::Start),
            Tool::Circle => &KeepOut(Shape::Disc),
            Tool::Rectangle => &KeepOut(Shape::Rectangle),
            Tool::Stone => &Stones,
        }
    }

    /// Its name in the panel and in `--script`'s `tool NAME`.
    pub fn name(self) -> &'static str {
        self.kind().name()
    }

    /// The tool called `name`.
    pub fn from_name(name: &str) -> Option<Tool> {
        Tool::ALL.into_iter().find(|t| t.name() == name)
    }

    /// What it does, for the panel.
    pub fn about(self) -> &'static str {
        self.kind().about()
    }

    /// The stance it places, for the two stance tools.
    pub fn end(self) -> Option<End> {
        self.kind().end()
    }
}

impl End {
    /// The tool that places and edits it.
    pub fn tool(self) -> Tool {
        match self {
            End::Start => Tool::Start,
            End::Goal => Tool::Stance,
        }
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

    /// A left press on the ground at `p` with the current tool: picks up what is within `radius_m` (the tool's
    /// kind of thing, its handle first) or makes a new one there. `None` where the points tool finds nothing: the
    /// window then orbits on a drag or adds a point on a click. Each grab is one undo step.
    pub fn press(&mut self, p: Vec2, radius_m: f32, now: f64) -> Option<Grab> {
        self.tool.kind().press(self, p, radius_m, now)
    }

    /// A right click at `p` with the current tool removes what it finds within `radius_m`; with the points tool,
    /// the selected point's facing handle clears its facing first. True when something went.
    pub fn remove_at(&mut self, p: Vec2, radius_m: f32, now: f64) -> bool {
        self.tool.kind().remove_at(self, p, radius_m, now)
    }

    /// Moves what `grab` holds to follow the pointer, now over ground point `p`.
    pub fn drag(&mut self, grab: &mut Grab, p: Vec2, now: f64) {
        // Each grab belongs to the kind of tool that made it; false: what it held has gone (undone mid-drag).
        let held = match grab {
            Grab::Point(i) => return self.drag_to(*i, p, now),
            Grab::Facing(i) => points::turn(self, *i, p),
            Grab::Stance(end, offset) => stances::carry(self, *end, *offset, p),
            Grab::StanceTurn(end) => stances::turn(self, *end, p),
            Grab::Region(i, held) => keep_out::carry(self, *i, held, p),
            Grab::Radius(i) => {
                keep_out::stretch(self, *i, p);
                true
            }
            Grab::Corner(i, corner) => {
                keep_out::span(self, *i, *corner, p);
                true
            }
            Grab::Stone(i, offset) => stones::carry(self, *i, *offset, p),
        };
        if held {
            self.mark_dirty(now);
        }
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec2;

    use super::*;

    #[test]
    fn each_tool_is_known_by_its_name_and_the_stance_tools_by_their_end() {
        for tool in Tool::ALL {
            assert_eq!(Tool::from_name(tool.name()), Some(tool));
            assert!(!tool.about().is_empty(), "{tool:?}");
            if let Some(end) = tool.end() {
                assert_eq!(end.tool(), tool);
            }
        }
        let ends: Vec<_> = Tool::ALL.into_iter().filter_map(Tool::end).collect();
        assert_eq!(ends, vec![End::Goal, End::Start]);
    }

    #[test]
    fn a_right_click_removes_only_the_kind_of_thing_its_tool_makes() {
        let at = Vec2::new(1.0, 0.0);
        let mut s = AppState::new(vec![Vec2::ZERO, Vec2::new(4.0, 0.0)]);
        s.add_region(Region::Circle { centre: at, radius_m: 0.3 }, 1.0);
        s.add_stone(at, None, 2.0);
        for tool in [Tool::Points, Tool::Stance, Tool::Start] {
            s.set_tool(tool);
            assert!(!s.remove_at(at, 0.1, 3.0), "{tool:?} finds nothing of its own there");
        }
        // Either keep-out tool removes either shape.
        s.set_tool(Tool::Rectangle);
        assert!(s.remove_at(at, 0.1, 4.0));
        assert_eq!((s.asks.keep_out.len(), s.asks.stones.len()), (0, 1));
        s.set_tool(Tool::Stone);
        assert!(s.remove_at(at, 0.1, 5.0));
        assert!(s.asks.stones.is_empty() && s.points().len() == 2);
    }
}
