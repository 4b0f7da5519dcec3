//! The stone tool: stepping stones, in the order they are placed.

use glam::Vec2;

use super::grab::{Grab, Item};
use super::kind::ToolKind;
use crate::app::state::{AppState, nearest_within};
use crate::scene::build::STONE_MARK_M;

/// Stepping stones: a press on one moves it (it keeps its place in the order), elsewhere places the next.
pub(super) struct Stones;

impl ToolKind for Stones {
    fn name(&self) -> &'static str {
        "stone"
    }

    fn about(&self) -> &'static str {
        "click: the next stepping stone"
    }

    fn press(&self, state: &mut AppState, p: Vec2, radius_m: f32, now: f64) -> Option<Grab> {
        state.selected = None;
        if let Some(i) = state.pick_stone(p, radius_m) {
            state.record(now);
            state.item = Some(Item::Stone(i));
            return Some(Grab::Stone(i, state.asks.stones[i].position - p));
        }
        state.add_stone(p, None, now);
        Some(Grab::Stone(state.asks.stones.len() - 1, Vec2::ZERO))
    }

    fn remove_at(&self, state: &mut AppState, p: Vec2, radius_m: f32, now: f64) -> bool {
        let Some(i) = state.pick_stone(p, radius_m) else { return false };
        state.delete_item(Item::Stone(i), now);
        true
    }
}

/// Moves stone `i`, held `offset` from its centre, to the pointer at `p` ([`Grab::Stone`]); false where there is
/// no such stone.
pub(super) fn carry(state: &mut AppState, i: usize, offset: Vec2, p: Vec2) -> bool {
    let Some(s) = state.asks.stones.get_mut(i) else { return false };
    s.position = p + offset;
    true
}

impl AppState {
    /// The stone at `p` (on its disc, or within `radius_m` of its centre), nearest first.
    pub fn pick_stone(&self, p: Vec2, radius_m: f32) -> Option<usize> {
        nearest_within(self.asks.stones.iter().map(|s| s.position.distance(p)), radius_m.max(STONE_MARK_M))
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec2;

    use crate::app::state::tests::{close, v};
    use crate::app::state::{AppState, Item, Tool};
    use crate::motion::feet::Side;

    #[test]
    fn stones_are_placed_in_order_moved_sided_and_deleted() {
        let mut s = AppState::new(vec![v(0.0, 0.0), v(4.0, 0.0)]);
        s.set_tool(Tool::Stone);
        for (k, x) in [1.0, 1.7, 2.4].into_iter().enumerate() {
            let mut grab = s.press(v(x, 0.1), 0.05, k as f64).expect("a stone");
            s.drag(&mut grab, v(x, 0.1 * (-1.0f32).powi(k as i32)), k as f64 + 0.1);
        }
        let at: Vec<Vec2> = s.asks.stones.iter().map(|st| st.position).collect();
        assert_eq!(at, vec![v(1.0, 0.1), v(1.7, -0.1), v(2.4, 0.1)]);
        // Pressed on, a stone moves; it keeps its place in the order.
        let mut grab = s.press(v(1.75, -0.1), 0.05, 5.0).expect("stone 1");
        assert_eq!(s.item, Some(Item::Stone(1)));
        s.drag(&mut grab, v(1.75, -0.2), 5.1);
        assert!(close(s.asks.stones[1].position, v(1.7, -0.2)));
        s.set_stone_side(1, Some(Side::Right), 6.0);
        assert_eq!(s.asks.stones[1].side, Some(Side::Right));
        assert_eq!(s.path().expect("valid").stone_times_s().len(), 3);
        assert!(s.remove_at(v(1.0, 0.1), 0.05, 7.0));
        assert_eq!(s.asks.stones.len(), 2);
        assert!(s.undo(8.0) && s.undo(8.0));
        assert_eq!(s.asks.stones[1].side, None);
        assert_eq!(s.asks.stones.len(), 3);
    }
}
