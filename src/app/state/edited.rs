//! The path being edited: control points that carry their time and facing, so an edit that adds, inserts or
//! removes one moves all three together and nothing has to be re-aligned afterwards.

use glam::Vec2;

use crate::planning::path::ControlPoint;

/// How control points are timed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Timing {
    /// A fixed time between consecutive points, s (the report's one second).
    Spacing(f32),
    /// One speed for the whole path, m/s: times follow the distance between points.
    Speed(f32),
    /// Each point's own time after the one before it.
    PerPoint,
}

/// The shortest time between two control points, s.
pub const MIN_GAP_S: f32 = 0.05;

/// One control point as it is edited.
#[derive(Clone, Copy, Debug, PartialEq)]
struct EditedPoint {
    /// Ground position `(x, z)`, m.
    position: Vec2,
    /// Time from the point before, s (0 for the first). Only [`Timing::PerPoint`] reads it, but every edit keeps
    /// it, so switching to per-point timing keeps the walk's timing.
    gap_s: f32,
    /// The world yaw the body should face here, rad; `None`: along travel.
    facing_rad: Option<f32>,
}

impl EditedPoint {
    fn at(position: Vec2, gap_s: f32) -> Self {
        Self { position, gap_s, facing_rad: None }
    }
}

/// The control points of the path being edited, with their timing.
#[derive(Clone, Debug, PartialEq)]
pub struct EditedPath {
    points: Vec<EditedPoint>,
    timing: Timing,
}

impl EditedPath {
    /// `positions` one second apart, facing along travel.
    pub fn new(positions: Vec<Vec2>) -> Self {
        let points = positions.into_iter().enumerate().map(|(i, p)| EditedPoint::at(p, if i == 0 { 0.0 } else { 1.0 }));
        Self { points: points.collect(), timing: Timing::Spacing(1.0) }
    }

    /// `positions` at `times_s` (a point without a time is a second after the one before): equal gaps become
    /// [`Timing::Spacing`], others [`Timing::PerPoint`].
    pub fn timed(positions: Vec<Vec2>, times_s: &[f32]) -> Self {
        let gap_s = |i: usize| match i.checked_sub(1) {
            None => 0.0,
            Some(before) => times_s.get(i).zip(times_s.get(before)).map_or(1.0, |(b, a)| b - a),
        };
        let points: Vec<EditedPoint> =
            positions.into_iter().enumerate().map(|(i, p)| EditedPoint::at(p, gap_s(i))).collect();
        let first = points.get(1).map_or(1.0, |p| p.gap_s);
        let uniform = points.iter().skip(1).all(|p| (p.gap_s - first).abs() < 1e-4);
        Self { points, timing: if uniform { Timing::Spacing(first) } else { Timing::PerPoint } }
    }

    /// Asks each point to face its entry of `facings_rad` (missing entries: along travel; extra ones are for no
    /// point and go).
    pub fn set_facings(&mut self, facings_rad: &[Option<f32>]) {
        for (i, p) in self.points.iter_mut().enumerate() {
            p.facing_rad = facings_rad.get(i).copied().flatten();
        }
    }

    pub fn len(&self) -> usize {
        self.points.len()
    }

    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Where point `i` is.
    pub fn position(&self, i: usize) -> Option<Vec2> {
        self.points.get(i).map(|p| p.position)
    }

    /// Point `i`'s position, to move it: its time and facing stay with it.
    pub fn position_mut(&mut self, i: usize) -> Option<&mut Vec2> {
        self.points.get_mut(i).map(|p| &mut p.position)
    }

    /// Where the last point is: the walk ends there.
    pub fn last(&self) -> Option<Vec2> {
        self.points.last().map(|p| p.position)
    }

    /// The last point's position, to move it.
    pub fn last_mut(&mut self) -> Option<&mut Vec2> {
        self.points.last_mut().map(|p| &mut p.position)
    }

    /// Every point's position, in order.
    pub fn positions(&self) -> impl ExactSizeIterator<Item = Vec2> + '_ {
        self.points.iter().map(|p| p.position)
    }

    /// The facing asked at point `i`, rad.
    pub fn facing(&self, i: usize) -> Option<f32> {
        self.points.get(i).and_then(|p| p.facing_rad)
    }

    /// Asks point `i` to face world yaw `yaw_rad` (`None`: along travel).
    pub fn set_facing(&mut self, i: usize, yaw_rad: Option<f32>) {
        if let Some(p) = self.points.get_mut(i) {
            p.facing_rad = yaw_rad;
        }
    }

    /// One facing per point, as [`crate::planning::path::Constraints::facing_rad`] has them.
    pub fn facings(&self) -> Vec<Option<f32>> {
        self.points.iter().map(|p| p.facing_rad).collect()
    }

    pub fn timing(&self) -> Timing {
        self.timing
    }

    /// Sets how points are timed; switching to per-point times keeps the current ones.
    pub fn set_timing(&mut self, timing: Timing) {
        if timing == Timing::PerPoint && self.timing != Timing::PerPoint {
            self.freeze_gaps();
        }
        self.timing = timing;
    }

    /// Stores every point's gap under the current timing, so per-point timing starts from the walk as it is.
    fn freeze_gaps(&mut self) {
        for i in 0..self.points.len() {
            self.points[i].gap_s = self.gap_s(i);
        }
    }

    /// Sets the time from point `i - 1` to point `i`, s (at least [`MIN_GAP_S`]), switching to per-point timing.
    pub fn set_gap(&mut self, i: usize, gap_s: f32) {
        if i == 0 || i >= self.points.len() || !gap_s.is_finite() {
            return;
        }
        self.set_timing(Timing::PerPoint);
        self.points[i].gap_s = gap_s.max(MIN_GAP_S);
    }

    /// Time from point `i - 1` to point `i` under the current timing, s (0 for the first point).
    pub fn gap_s(&self, i: usize) -> f32 {
        if i == 0 || i >= self.points.len() {
            return 0.0;
        }
        let gap = match self.timing {
            Timing::Spacing(s) => s,
            Timing::Speed(v) => self.points[i].position.distance(self.points[i - 1].position) / v.max(MIN_GAP_S),
            Timing::PerPoint => self.points[i].gap_s,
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

    /// The points at their times, for [`crate::planning::path::Path::new`].
    pub fn control_points(&self) -> Vec<ControlPoint> {
        self.positions().zip(self.times_s()).map(|(position, time_s)| ControlPoint { position, time_s }).collect()
    }

    /// Adds a point at the end; under per-point timing it is as far in time from the last point as that one is from
    /// the one before.
    pub fn push(&mut self, p: Vec2) {
        let gap = match (self.points.last(), self.timing) {
            (None, _) => 0.0,
            (Some(_), Timing::Spacing(s)) => s,
            (Some(_), _) if self.points.len() == 1 => 1.0,
            (Some(last), _) => last.gap_s,
        };
        self.points.push(EditedPoint::at(p, gap));
    }

    /// Inserts a point before point `i` (between `i - 1` and `i`), splitting that segment's time evenly so later
    /// points keep their times. Out of that range it does nothing.
    pub fn insert(&mut self, i: usize, p: Vec2) {
        if i == 0 || i >= self.points.len() {
            return;
        }
        let half = self.points[i].gap_s / 2.0;
        self.points[i].gap_s = half;
        self.points.insert(i, EditedPoint::at(p, half));
    }

    /// Removes point `i`, its facing with it; the next point takes over its gap, so every later point keeps its time.
    pub fn remove(&mut self, i: usize) {
        if i >= self.points.len() {
            return;
        }
        let removed = self.points.remove(i);
        if let Some(next) = self.points.get_mut(i) {
            next.gap_s = if i == 0 { 0.0 } else { next.gap_s + removed.gap_s };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f32) -> Vec2 {
        Vec2::new(x, 0.0)
    }

    /// Four points on a line, each with its own facing, per-point gaps 1, 2, 3 s.
    fn marked() -> EditedPath {
        let mut path = EditedPath::timed(vec![v(0.0), v(1.0), v(2.0), v(3.0)], &[0.0, 1.0, 3.0, 6.0]);
        path.set_facings(&[Some(0.0), Some(0.1), Some(0.2), Some(0.3)]);
        path
    }

    #[test]
    fn inserting_in_the_middle_keeps_every_other_point_s_facing_and_time() {
        let mut path = marked();
        path.insert(2, v(1.5));
        assert_eq!(path.positions().collect::<Vec<_>>(), vec![v(0.0), v(1.0), v(1.5), v(2.0), v(3.0)]);
        assert_eq!(path.facings(), vec![Some(0.0), Some(0.1), None, Some(0.2), Some(0.3)]);
        assert_eq!(path.times_s(), vec![0.0, 1.0, 2.0, 3.0, 6.0], "the split segment's time is shared");
        // Out of range there is no segment to split, and nothing moves.
        let before = path.clone();
        path.insert(0, v(-1.0));
        path.insert(5, v(9.0));
        assert_eq!(path, before);
    }

    #[test]
    fn deleting_a_point_drops_exactly_its_facing_and_gap() {
        let mut path = marked();
        path.remove(1);
        assert_eq!(path.facings(), vec![Some(0.0), Some(0.2), Some(0.3)]);
        assert_eq!(path.times_s(), vec![0.0, 3.0, 6.0], "later points keep their times");
        // The first goes: the next starts the walk, at 0, and the rest keep their gaps.
        path.remove(0);
        assert_eq!((path.facings(), path.times_s()), (vec![Some(0.2), Some(0.3)], vec![0.0, 3.0]));
        path.remove(1);
        assert_eq!((path.facings(), path.times_s()), (vec![Some(0.2)], vec![0.0]));
        path.remove(3);
        assert_eq!(path.len(), 1, "no point 3: nothing goes");
    }

    #[test]
    fn times_stay_consistent_under_add_insert_and_delete_in_every_timing() {
        let positions = vec![v(0.0), v(2.0), v(3.0)];
        for timing in [Timing::Spacing(0.5), Timing::Speed(2.0), Timing::PerPoint] {
            let mut path = EditedPath::timed(positions.clone(), &[0.0, 1.0, 1.5]);
            path.set_timing(timing);
            path.push(v(5.0));
            path.insert(1, v(1.0));
            path.remove(3);
            let times = path.times_s();
            assert_eq!(times.len(), path.len(), "{timing:?}");
            assert_eq!(times[0], 0.0, "{timing:?}");
            for i in 1..path.len() {
                assert!((times[i] - times[i - 1] - path.gap_s(i)).abs() < 1e-5, "{timing:?}: {times:?}");
                assert!(path.gap_s(i) >= MIN_GAP_S, "{timing:?}");
            }
            let expected = match timing {
                Timing::Spacing(_) => vec![0.0, 0.5, 1.0, 1.5],
                // 1, 1 and 3 m at 2 m/s.
                Timing::Speed(_) => vec![0.0, 0.5, 1.0, 2.5],
                // The insertion halves the first 1 s; the new point repeats the last gap, 0.5 s, and the deleted
                // point's 0.5 s passes to it.
                Timing::PerPoint => vec![0.0, 0.5, 1.0, 2.0],
            };
            assert_eq!(times, expected, "{timing:?}");
            assert_eq!(path.control_points().iter().map(|c| c.time_s).collect::<Vec<_>>(), expected);
        }
    }

    #[test]
    fn switching_to_per_point_timing_keeps_the_times() {
        let mut path = EditedPath::new(vec![v(0.0), v(1.0), v(4.0)]);
        path.set_timing(Timing::Speed(0.5));
        path.set_timing(Timing::PerPoint);
        assert_eq!(path.times_s(), vec![0.0, 2.0, 8.0]);
        let mut gapped = EditedPath::new(vec![v(0.0), v(1.0), v(4.0)]);
        gapped.set_gap(2, 0.01);
        assert_eq!((gapped.timing(), gapped.times_s()), (Timing::PerPoint, vec![0.0, 1.0, 1.0 + MIN_GAP_S]));
        gapped.set_gap(0, 5.0);
        gapped.set_gap(1, f32::NAN);
        assert_eq!(gapped.times_s(), vec![0.0, 1.0, 1.0 + MIN_GAP_S], "the first point has no gap; NaN is no time");
    }

    #[test]
    fn undo_and_redo_restore_positions_times_and_facings_together() {
        use super::super::AppState;
        let mut s = AppState::timed(vec![v(0.0), v(1.0), v(2.0), v(3.0)], &[0.0, 1.0, 3.0, 6.0]);
        s.set_facing(1, Some(0.1), 1.0);
        s.set_facing(2, Some(0.2), 2.0);
        let seen = |s: &AppState| (s.points(), s.times_s(), s.constraints().facing_rad);
        let mut states = vec![seen(&s)];
        s.insert_point(Vec2::new(1.5, 0.1), 3.0);
        states.push(seen(&s));
        s.delete_point(1, 4.0);
        states.push(seen(&s));
        s.set_gap(2, 4.0, 5.0);
        states.push(seen(&s));
        s.set_timing(Timing::Speed(1.0), 6.0);
        states.push(seen(&s));
        assert_eq!(states[2].2, vec![None, None, Some(0.2), None], "point 1 went with its facing");
        for k in (0..states.len() - 1).rev() {
            assert!(s.undo(7.0));
            assert_eq!(seen(&s), states[k], "undone to after edit {k}");
        }
        for (k, state) in states.iter().enumerate().skip(1) {
            assert!(s.redo(8.0));
            assert_eq!(&seen(&s), state, "redone to after edit {k}");
        }
    }

    #[test]
    fn a_loaded_path_keeps_its_times_and_only_its_points_facings() {
        let even = EditedPath::timed(vec![v(0.0), v(1.0), v(2.0)], &[0.0, 0.5, 1.0]);
        assert_eq!(even.timing(), Timing::Spacing(0.5));
        let mut uneven = EditedPath::timed(vec![v(0.0), v(1.0), v(2.0)], &[0.0, 0.5, 2.0]);
        assert_eq!((uneven.timing(), uneven.times_s()), (Timing::PerPoint, vec![0.0, 0.5, 2.0]));
        uneven.set_facings(&[None, Some(1.0), Some(2.0), Some(3.0)]);
        assert_eq!(uneven.facings(), vec![None, Some(1.0), Some(2.0)]);
        uneven.set_facings(&[Some(0.5)]);
        assert_eq!(uneven.facings(), vec![Some(0.5), None, None]);
    }
}
