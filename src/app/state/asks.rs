//! What the path asks, edited: facings at control points, the start and goal stances and how the walk begins and
//! ends, keep-out regions and stones.

use glam::Vec2;

use super::{
    AppState, DEFAULT_STANCE_WIDTH_M, EditKey, End, FACING_HANDLE_M, Item, MIN_RADIUS_M, end_point, stance_at,
    stance_centre, stance_slot,
};
use crate::motion::feet::Side;
use crate::motion::ground::{dir_of, yaw_of};
use crate::planning::path::{MIN_STANCE_WIDTH_M, Region, Stance, Stone};

impl AppState {
    /// The world yaw of travel at point `i`: along the chord through its neighbours.
    pub fn travel_yaw(&self, i: usize) -> f32 {
        let points = self.points();
        let n = points.len();
        if n < 2 || i >= n {
            return 0.0;
        }
        yaw_of(points[(i + 1).min(n - 1)] - points[i.saturating_sub(1)])
    }

    /// The facing shown at point `i`: the one asked, else along travel.
    pub fn shown_facing(&self, i: usize) -> f32 {
        self.edited.facing(i).unwrap_or_else(|| self.travel_yaw(i))
    }

    /// Where the facing handle of point `i` is: the tip of its arrow.
    pub fn facing_handle(&self, i: usize) -> Option<Vec2> {
        self.edited.position(i).map(|p| p + dir_of(self.shown_facing(i)) * FACING_HANDLE_M)
    }

    /// Asks point `i` to face world yaw `yaw_rad` (`None`: along travel); a run of changes is one undo step.
    pub fn set_facing(&mut self, i: usize, yaw_rad: Option<f32>, now: f64) {
        if i >= self.edited.len() || yaw_rad.is_some_and(|y| !y.is_finite()) {
            return;
        }
        self.record_coalesced(EditKey::Facing(i), now);
        self.edited.set_facing(i, yaw_rad);
    }

    /// The stance at `end`, if one is asked.
    pub fn stance(&self, end: End) -> Option<Stance> {
        match end {
            End::Start => self.asks.start,
            End::Goal => self.asks.stance,
        }
    }

    /// Puts the stance at `end` at `centre` facing `yaw_rad`, its feet `width_m` apart (at least
    /// [`MIN_STANCE_WIDTH_M`]); that end's control point moves to its centre, since the walk starts or ends there.
    pub fn set_stance(&mut self, end: End, centre: Vec2, yaw_rad: f32, width_m: f32, now: f64) {
        if !(centre.is_finite() && yaw_rad.is_finite() && width_m.is_finite()) {
            return;
        }
        self.record(now);
        *stance_slot(&mut self.asks, end) = Some(stance_at(centre, yaw_rad, width_m.max(MIN_STANCE_WIDTH_M)));
        match end {
            // A file's hand-over under way stays; without it no foot can be in the air.
            End::Start if !self.asks.under_way => self.asks.swinging = None,
            End::Start => {}
            // A walk that stands in a stance at its end does not walk on past it.
            End::Goal => self.asks.ends_under_way = false,
        }
        if let Some(point) = end_point(&mut self.edited, end) {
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
        *stance_slot(&mut self.asks, end) = Some(stance_at(stance_centre(&s), s.facing_rad, width_m));
    }

    /// Turns the stance at `end` about its centre to face world yaw `yaw_rad`.
    pub fn set_stance_facing(&mut self, end: End, yaw_rad: f32, now: f64) {
        let Some(s) = self.stance(end).filter(|_| yaw_rad.is_finite()) else { return };
        self.record_coalesced(EditKey::StanceFacing(end), now);
        *stance_slot(&mut self.asks, end) = Some(stance_at(stance_centre(&s), yaw_rad, s.left.distance(s.right)));
    }

    /// Says whether the walk is handed over mid-stride at its start stance ([`Constraints::under_way`]); taken
    /// back, no foot is in the air there any more.
    ///
    /// [`Constraints::under_way`]: crate::planning::path::Constraints::under_way
    pub fn set_under_way(&mut self, under_way: bool, now: f64) {
        if self.asks.start.is_none() || self.asks.under_way == under_way {
            return;
        }
        self.record(now);
        self.asks.under_way = under_way;
        if !under_way {
            self.asks.swinging = None;
        }
    }

    /// Names the foot in the air at a start stance under way, or none ([`Constraints::swinging`]).
    ///
    /// [`Constraints::swinging`]: crate::planning::path::Constraints::swinging
    pub fn set_swinging(&mut self, swinging: Option<Side>, now: f64) {
        let under_way = self.asks.start.is_some() && self.asks.under_way;
        if (swinging.is_some() && !under_way) || self.asks.swinging == swinging {
            return;
        }
        self.record(now);
        self.asks.swinging = swinging;
    }

    /// Says whether the walk goes on past the last point ([`Constraints::ends_under_way`]); a walk that ends in a
    /// goal stance stops there, so it is refused while there is one.
    ///
    /// [`Constraints::ends_under_way`]: crate::planning::path::Constraints::ends_under_way
    pub fn set_ends_under_way(&mut self, walks_on: bool, now: f64) {
        if (walks_on && self.asks.stance.is_some()) || self.asks.ends_under_way == walks_on {
            return;
        }
        self.record(now);
        self.asks.ends_under_way = walks_on;
    }

    /// Asks how often the feet land, steps per second ([`Constraints::cadence_hz`]), or nothing (one undo step per
    /// run of changes, as a slider is dragged); a cadence no one walks or runs at is refused.
    ///
    /// [`Constraints::cadence_hz`]: crate::planning::path::Constraints::cadence_hz
    pub fn set_cadence(&mut self, cadence_hz: Option<f32>, now: f64) {
        let known = cadence_hz.is_none_or(|hz| crate::planning::path::CADENCE_RANGE_HZ.contains(&hz));
        if !known || self.asks.cadence_hz == cadence_hz {
            return;
        }
        self.record_coalesced(EditKey::Cadence, now);
        self.asks.cadence_hz = cadence_hz;
    }

    /// Adds a keep-out region and selects it.
    pub fn add_region(&mut self, region: Region, now: f64) {
        self.record(now);
        self.asks.keep_out.push(region);
        self.item = Some(Item::Region(self.asks.keep_out.len() - 1));
        self.selected = None;
    }

    /// Sets disc `i`'s radius, m (at least [`MIN_RADIUS_M`]); a run of changes is one undo step.
    pub fn set_radius(&mut self, i: usize, radius_m: f32, now: f64) {
        if !matches!(self.asks.keep_out.get(i), Some(Region::Circle { .. })) || !radius_m.is_finite() {
            return;
        }
        self.record_coalesced(EditKey::Radius(i), now);
        if let Some(Region::Circle { radius_m: r, .. }) = self.asks.keep_out.get_mut(i) {
            *r = radius_m.max(MIN_RADIUS_M);
        }
    }

    /// Adds the next stone and selects it.
    pub fn add_stone(&mut self, position: Vec2, side: Option<Side>, now: f64) {
        self.record(now);
        self.asks.stones.push(Stone { position, side, facing_rad: None });
        self.item = Some(Item::Stone(self.asks.stones.len() - 1));
        self.selected = None;
    }

    /// Sets which foot must land on stone `i` (`None`: either).
    pub fn set_stone_side(&mut self, i: usize, side: Option<Side>, now: f64) {
        if self.asks.stones.get(i).is_some_and(|s| s.side != side) {
            self.record(now);
            self.asks.stones[i].side = side;
        }
    }

    /// Deletes a region, a stone or a stance.
    pub fn delete_item(&mut self, item: Item, now: f64) {
        let c = &self.asks;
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
                self.asks.keep_out.remove(i);
            }
            Item::Stone(i) => {
                self.asks.stones.remove(i);
            }
            Item::Stance => self.asks.stance = None,
            Item::Start => {
                self.asks.start = None;
                // Only a start stance under way has a foot in the air.
                self.asks.swinging = None;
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
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::state::tests::v;

    #[test]
    fn the_ends_of_the_walk_are_said_to_go_on_only_where_they_can() {
        let mut s = AppState::new(vec![v(0.0, 0.0), v(1.0, 0.0), v(2.0, 0.0)]);
        // Without a start stance there is nothing to hand over, and no foot to swing.
        s.set_under_way(true, 1.0);
        s.set_swinging(Some(Side::Left), 1.1);
        assert!(!s.asks.under_way && s.asks.swinging.is_none());
        s.set_stance(End::Start, v(0.0, 0.0), 0.0, 0.2, 2.0);
        s.set_under_way(true, 2.1);
        s.set_swinging(Some(Side::Left), 2.2);
        assert!(s.asks.under_way && s.asks.swinging == Some(Side::Left));
        assert!(s.path().is_ok_and(|p| p.constraints().swinging == Some(Side::Left)));
        // Standing again, no foot is in the air; undo brings both back, one step each.
        s.set_under_way(false, 2.3);
        assert_eq!((s.asks.under_way, s.asks.swinging), (false, None));
        assert!(s.undo(2.4));
        assert_eq!((s.asks.under_way, s.asks.swinging), (true, Some(Side::Left)));
        // Walking on past the end, until a goal stance is placed; with one it cannot be asked.
        s.set_ends_under_way(true, 3.0);
        assert!(s.path().is_ok_and(|p| p.constraints().ends_under_way));
        s.set_stance(End::Goal, v(2.0, 0.0), 0.0, 0.2, 3.1);
        assert!(!s.asks.ends_under_way);
        s.set_ends_under_way(true, 3.2);
        assert!(!s.asks.ends_under_way && s.path().is_ok());
    }

    #[test]
    fn a_cadence_is_asked_in_one_undo_step_per_drag_and_refused_out_of_range() {
        let mut s = AppState::new(vec![v(0.0, 0.0), v(3.0, 0.0)]);
        s.set_cadence(Some(2.8), 1.0);
        s.set_cadence(Some(3.0), 1.1);
        assert!(s.path().is_ok_and(|p| p.constraints().cadence_hz == Some(3.0)));
        // 900 steps a minute: no one runs at it, and the last cadence stays.
        s.set_cadence(Some(15.0), 1.2);
        assert_eq!(s.asks.cadence_hz, Some(3.0));
        // The drag was one change: one undo takes it all back.
        assert!(s.undo(5.0));
        assert_eq!(s.asks.cadence_hz, None);
        assert!(s.redo(5.1));
        s.set_cadence(None, 6.0);
        assert!(s.path().is_ok_and(|p| p.constraints().cadence_hz.is_none()));
    }

    #[test]
    fn a_start_stance_removed_takes_its_swinging_foot_with_it() {
        // A path file handed over under way, one foot in the air: without a start stance no foot can be.
        let mut s = AppState::new(vec![v(0.0, 0.0), v(1.0, 0.0)]);
        s.set_stance(End::Start, v(0.0, 0.0), 0.0, 0.2, 1.0);
        s.asks.under_way = true;
        s.asks.swinging = Some(Side::Right);
        assert!(s.path().is_ok());
        s.delete_item(Item::Start, 2.0);
        assert_eq!((s.asks.start, s.asks.swinging), (None, None));
        assert!(s.path().is_ok(), "{:?}", s.path().err());
        // A start placed by hand where the walk is not under way is a standing one.
        s.asks.swinging = Some(Side::Right);
        s.asks.under_way = false;
        s.set_stance(End::Start, v(0.0, 0.0), 0.0, 0.2, 3.0);
        assert_eq!(s.asks.swinging, None);
        assert!(s.path().is_ok(), "{:?}", s.path().err());
    }
}
