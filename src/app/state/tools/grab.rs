//! What the tools select and pick up: the stance ends, the selectable things and the grabs a press makes.

use glam::Vec2;

/// Which end of the walk a stance stands at: the same tool, grabs and panel edit either.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum End {
    /// On the first control point ([`Constraints::start`](crate::planning::path::Constraints::start)): the walk
    /// starts standing in it.
    Start,
    /// On the last control point ([`Constraints::stance`](crate::planning::path::Constraints::stance)): the walk
    /// ends standing in it.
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
