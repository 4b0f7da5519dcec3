//! The stance tools, goal and start: one kind for either end of the walk, with the stance's geometry.

use glam::Vec2;

use super::grab::{End, Grab};
use super::kind::{ToolKind, near};
use crate::app::state::{AppState, end_point, stance_slot};
use crate::motion::ground::{dir_of, rotate, yaw_of};
use crate::planning::footprint::{FootOutline, signed_distance_to_convex};
use crate::planning::path::Stance;
use crate::scene::build::STANCE_ARROW_M;

/// Width of a stance the stance tool places, centre to centre, m (the door course's).
pub const DEFAULT_STANCE_WIDTH_M: f32 = 0.2;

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

/// The stance at this end: a click places it (that end's control point goes with it), a drag turns it, a press on
/// its feet moves it.
pub(super) struct Stances(pub(super) End);

impl ToolKind for Stances {
    fn name(&self) -> &'static str {
        match self.0 {
            End::Goal => "stance",
            End::Start => "start",
        }
    }

    fn about(&self) -> &'static str {
        match self.0 {
            End::Goal => "click: put the goal stance there (the walk ends in it); drag: turn it",
            End::Start => "click: put the start stance there (the walk starts standing in it); drag: turn it",
        }
    }

    fn end(&self) -> Option<End> {
        Some(self.0)
    }

    fn press(&self, state: &mut AppState, p: Vec2, radius_m: f32, now: f64) -> Option<Grab> {
        let end = self.0;
        state.selected = None;
        if near(state.stance(end).as_ref().map(stance_handle), p, radius_m) {
            state.record(now);
            state.item = Some(end.item());
            return Some(Grab::StanceTurn(end));
        }
        if let Some(s) = state.stance(end).filter(|_| state.on_stance(end, p, radius_m)) {
            state.record(now);
            state.item = Some(end.item());
            return Some(Grab::Stance(end, stance_centre(&s) - p));
        }
        // A new stance faces along travel at its end; one moved elsewhere keeps its facing.
        let at = match end {
            End::Start => (!state.edited.is_empty()).then_some(0),
            End::Goal => state.edited.len().checked_sub(1),
        };
        let yaw = state.stance(end).map_or_else(|| at.map_or(0.0, |i| state.travel_yaw(i)), |s| s.facing_rad);
        state.set_stance(end, p, yaw, state.stance_width_m(end), now);
        Some(Grab::StanceTurn(end))
    }

    fn remove_at(&self, state: &mut AppState, p: Vec2, radius_m: f32, now: f64) -> bool {
        let on = state.on_stance(self.0, p, radius_m);
        if on {
            state.delete_item(self.0.item(), now);
        }
        on
    }
}

/// Moves the stance at `end`, held `offset` from its centre, to the pointer at `p`, with its end's control point
/// ([`Grab::Stance`]); false where there is no stance there.
pub(super) fn carry(state: &mut AppState, end: End, offset: Vec2, p: Vec2) -> bool {
    let Some(s) = stance_slot(&mut state.asks, end) else { return false };
    let by = p + offset - stance_centre(s);
    s.left += by;
    s.right += by;
    if let Some(point) = end_point(&mut state.edited, end) {
        *point += by;
    }
    true
}

/// Turns the stance at `end` about its centre to face the pointer at `p` ([`Grab::StanceTurn`]); false where there
/// is no stance there.
pub(super) fn turn(state: &mut AppState, end: End, p: Vec2) -> bool {
    let slot = stance_slot(&mut state.asks, end);
    let Some(s) = *slot else { return false };
    let centre = stance_centre(&s);
    // Too near the centre, the direction means nothing: the stance stays as it was.
    if p.distance(centre) > 0.1 {
        *slot = Some(stance_at(centre, yaw_of(p - centre), s.left.distance(s.right)));
    }
    true
}

impl AppState {
    /// True when `p` is on the ghost feet of the stance at `end` or between them.
    pub(in crate::app::state) fn on_stance(&self, end: End, p: Vec2, radius_m: f32) -> bool {
        self.stance(end).is_some_and(|s| {
            let on_foot = |ankle| signed_distance_to_convex(&FootOutline::of(ankle, s.facing_rad).corners, p) <= 0.0;
            on_foot(s.left) || on_foot(s.right) || stance_centre(&s).distance(p) <= radius_m.max(0.15)
        })
    }
}

#[cfg(test)]
#[path = "stances_tests.rs"]
mod tests;
