//! The keep-out tools, circle and rectangle: one kind for ground the walk keeps off, with the regions' geometry.

use glam::Vec2;

use super::grab::{Grab, Item};
use super::kind::{ToolKind, near};
use crate::app::state::{AppState, nearest_within};
use crate::planning::path::Region;

/// Radius of a disc a click makes, m.
pub const DEFAULT_RADIUS_M: f32 = 0.25;
/// Smallest disc radius a drag makes, m: a drag that ends nearer the centre keeps the radius it had.
pub const MIN_RADIUS_M: f32 = 0.05;
/// Side of the square a click with the rectangle tool makes, m.
pub const DEFAULT_SQUARE_M: f32 = 0.5;
/// Smallest side a dragged rectangle has, m.
pub const MIN_SIDE_M: f32 = 0.05;

/// An axis-aligned rectangle with opposite corners `a` and `b`, at least [`MIN_SIDE_M`] each way.
pub fn rectangle(a: Vec2, b: Vec2) -> Region {
    let side = |d: f32| if d.abs() < MIN_SIDE_M { MIN_SIDE_M.copysign(d) } else { d };
    let b = a + Vec2::new(side(b.x - a.x), side(b.y - a.y));
    Region::Polygon(vec![a, Vec2::new(b.x, a.y), b, Vec2::new(a.x, b.y)])
}

/// The shape a keep-out tool makes; either picks up, moves and removes both.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Shape {
    /// A click places its centre, the drag that follows sets its radius.
    Disc,
    /// A drag from one corner to the other, a click a square [`DEFAULT_SQUARE_M`] wide.
    Rectangle,
}

/// Keep-out regions: a press inside one (or near its edge) moves it, on the selected disc's rim sets its radius,
/// elsewhere makes a new one of its shape.
pub(super) struct KeepOut(pub(super) Shape);

impl ToolKind for KeepOut {
    fn name(&self) -> &'static str {
        match self.0 {
            Shape::Disc => "circle",
            Shape::Rectangle => "rectangle",
        }
    }

    fn about(&self) -> &'static str {
        match self.0 {
            Shape::Disc => "keep-out disc: click its centre, drag its radius",
            Shape::Rectangle => "keep-out rectangle: drag corner to corner",
        }
    }

    fn press(&self, state: &mut AppState, p: Vec2, radius_m: f32, now: f64) -> Option<Grab> {
        state.selected = None;
        let rim = |i: usize| match state.asks.keep_out.get(i) {
            Some(Region::Circle { centre, radius_m: r }) => Some(*centre + Vec2::new(*r, 0.0)),
            _ => None,
        };
        if let Some(Item::Region(i)) = state.item
            && near(rim(i), p, radius_m)
        {
            state.record(now);
            return Some(Grab::Radius(i));
        }
        if let Some(i) = state.pick_region(p, 0.5 * radius_m) {
            state.record(now);
            state.item = Some(Item::Region(i));
            return Some(Grab::Region(i, p));
        }
        match self.0 {
            Shape::Disc => {
                state.add_region(Region::Circle { centre: p, radius_m: DEFAULT_RADIUS_M }, now);
                Some(Grab::Radius(state.asks.keep_out.len() - 1))
            }
            Shape::Rectangle => {
                let half = Vec2::splat(0.5 * DEFAULT_SQUARE_M);
                state.add_region(rectangle(p - half, p + half), now);
                Some(Grab::Corner(state.asks.keep_out.len() - 1, p))
            }
        }
    }

    fn remove_at(&self, state: &mut AppState, p: Vec2, radius_m: f32, now: f64) -> bool {
        let Some(i) = state.pick_region(p, 0.5 * radius_m) else { return false };
        state.delete_item(Item::Region(i), now);
        true
    }
}

/// Moves region `i`, held at `held`, with the pointer to `p` ([`Grab::Region`]); false where there is no such
/// region.
pub(super) fn carry(state: &mut AppState, i: usize, held: &mut Vec2, p: Vec2) -> bool {
    let Some(region) = state.asks.keep_out.get_mut(i) else { return false };
    let by = p - *held;
    match region {
        Region::Circle { centre, .. } => *centre += by,
        Region::Polygon(points) => points.iter_mut().for_each(|q| *q += by),
    }
    *held = p;
    true
}

/// Sets disc `i`'s radius to reach the pointer at `p` ([`Grab::Radius`]), never under [`MIN_RADIUS_M`].
pub(super) fn stretch(state: &mut AppState, i: usize, p: Vec2) {
    if let Some(Region::Circle { centre, radius_m }) = state.asks.keep_out.get_mut(i)
        && centre.distance(p) >= MIN_RADIUS_M
    {
        *radius_m = centre.distance(p);
    }
}

/// Makes rectangle `i` span from `corner` to the pointer at `p` ([`Grab::Corner`]), never under [`MIN_SIDE_M`] a
/// side.
pub(super) fn span(state: &mut AppState, i: usize, corner: Vec2, p: Vec2) {
    let d = p - corner;
    if d.x.abs() >= MIN_SIDE_M
        && d.y.abs() >= MIN_SIDE_M
        && let Some(r) = state.asks.keep_out.get_mut(i)
    {
        *r = rectangle(corner, p);
    }
}

impl AppState {
    /// The region at `p`: inside it or within `radius_m` of its edge, the one `p` is deepest in first.
    pub fn pick_region(&self, p: Vec2, radius_m: f32) -> Option<usize> {
        nearest_within(self.asks.keep_out.iter().map(|r| r.signed_distance(p)), radius_m)
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec2;

    use crate::app::state::tests::{close, v};
    use crate::app::state::{AppState, DEFAULT_RADIUS_M, Grab, Item, Tool};
    use crate::planning::path::Region;

    #[test]
    fn keep_out_discs_and_rectangles_are_drawn_dragged_and_deleted() {
        let mut s = AppState::new(vec![v(0.0, 0.0), v(4.0, 0.0)]);
        s.set_tool(Tool::Circle);
        // Press at the centre, drag out the radius.
        let mut grab = s.press(v(1.0, 1.0), 0.1, 1.0).expect("a new disc");
        let disc = |s: &AppState, i: usize, centre: Vec2, radius: f32| match s.asks.keep_out[i] {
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
        let Region::Polygon(corners) = &s.asks.keep_out[2] else { panic!("a polygon") };
        assert_eq!(corners, &vec![v(2.0, 2.0), v(1.0, 2.0), v(1.0, 2.5), v(2.0, 2.5)]);
        assert!(s.path().is_ok(), "a convex region");
        // A right click inside one removes it; Delete removes the selected one.
        assert!(s.remove_at(v(1.5, 2.2), 0.1, 6.0));
        assert_eq!(s.asks.keep_out.len(), 2);
        s.select_item(Item::Region(1));
        assert_eq!(s.tool, Tool::Circle, "a disc is edited with the circle tool");
        s.delete_selected(7.0);
        assert_eq!(s.asks.keep_out.len(), 1);
        assert!(s.undo(8.0) && s.undo(8.0));
        assert_eq!(s.asks.keep_out.len(), 3);
        assert!(s.redo(9.0));
        assert_eq!(s.asks.keep_out.len(), 2);
        // The points tool clicks through regions: a press inside one picks nothing up.
        s.set_tool(Tool::Points);
        assert_eq!(s.press(v(1.0, 0.0), 0.1, 10.0), None);
    }
}
