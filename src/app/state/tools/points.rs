//! The points tool: control points, and the facing handle of the selected one.

use glam::Vec2;

use super::grab::Grab;
use super::kind::{ToolKind, near};
use crate::app::state::{AppState, nearest_within};
use crate::motion::ground::yaw_of;
use crate::scene::build::FACING_ARROW_M;

/// The facing handle at the selected point is the tip of its arrow, this far along it, m.
pub const FACING_HANDLE_M: f32 = FACING_ARROW_M;

/// Control points: a press picks one up, or the selected one's facing handle.
pub(super) struct Points;

impl ToolKind for Points {
    fn name(&self) -> &'static str {
        "points"
    }

    fn about(&self) -> &'static str {
        "click: add a control point; drag the arrow at the selected point: the way it faces"
    }

    /// `None` where it finds nothing: the window then orbits on a drag or adds a point on a click.
    fn press(&self, state: &mut AppState, p: Vec2, radius_m: f32, now: f64) -> Option<Grab> {
        if let Some(i) = state.selected.filter(|&i| near(state.facing_handle(i), p, radius_m)) {
            state.record(now);
            return Some(Grab::Facing(i));
        }
        let i = state.pick_point(p, radius_m)?;
        state.begin_drag(i, now);
        Some(Grab::Point(i))
    }

    /// The selected point's facing handle clears its facing before any point goes.
    fn remove_at(&self, state: &mut AppState, p: Vec2, radius_m: f32, now: f64) -> bool {
        let on_handle = |i: usize| state.facing(i).is_some() && near(state.facing_handle(i), p, radius_m);
        if let Some(i) = state.selected.filter(|&i| on_handle(i)) {
            state.set_facing(i, None, now);
            return true;
        }
        let Some(i) = state.pick_point(p, radius_m) else { return false };
        state.delete_point(i, now);
        true
    }
}

/// Turns point `i` to face the pointer at `p` ([`Grab::Facing`]); false where there is no such point.
pub(super) fn turn(state: &mut AppState, i: usize, p: Vec2) -> bool {
    let Some(at) = state.point(i) else { return false };
    // Too near the point, the direction means nothing: the facing stays as it was.
    if p.distance(at) > 0.05 {
        state.edited.set_facing(i, Some(yaw_of(p - at)));
    }
    true
}

impl AppState {
    /// The point within `radius_m` of `p`, nearest first.
    pub fn pick_point(&self, p: Vec2, radius_m: f32) -> Option<usize> {
        nearest_within(self.edited.positions().map(|q| q.distance(p)), radius_m)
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

#[cfg(test)]
mod tests {
    use crate::app::state::tests::{close, v};
    use crate::app::state::{AppState, FACING_HANDLE_M, Grab};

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
        let yaw = s.constraints().facing_at_point(1).expect("asked");
        assert!((yaw - std::f32::consts::FRAC_PI_2).abs() < 1e-5, "−Z is 90°: {yaw}");
        // Points inserted before it and deleted keep each facing on its own point.
        s.insert_point(v(0.5, 0.1), 2.0);
        assert_eq!(s.constraints().facing_rad.len(), 4);
        assert_eq!(s.constraints().facing_at_point(2), Some(yaw));
        s.delete_point(0, 3.0);
        assert_eq!(s.constraints().facing_at_point(1), Some(yaw));
        assert_eq!(s.path().expect("valid").constraints().facing_at_point(1), Some(yaw));
        // A right click on the handle clears it.
        s.select_point(1);
        let handle = s.facing_handle(1).expect("handle");
        assert!(s.remove_at(handle, 0.1, 4.0));
        assert_eq!(s.constraints().facing_at_point(1), None);
        assert_eq!(s.points().len(), 3, "the point stays");
        assert!(s.path().expect("valid").constraints().is_empty(), "no facing left: none asked");
        // Undo: the clear, the deletion, the insertion, the drag.
        for _ in 0..3 {
            assert!(s.undo(5.0));
        }
        assert_eq!(s.constraints().facing_rad, vec![None, Some(yaw), None]);
        assert!(s.undo(5.0));
        assert_eq!(s.constraints().facing_rad, vec![None, None, None]);
    }
}
