//! A drawn path: control points on the ground, each with a time, joined by a smooth curve sampled by time.
//!
//! The shape is a centripetal Catmull-Rom spline: it passes through every point, is C1, and unlike the uniform
//! variant never forms cusps or loops between points that are unevenly spaced, as hand-drawn points are. Timing is
//! separate from shape: distance along the curve against time is a monotone cubic through (time, distance) at the
//! control points, so the walker is exactly at each point at its time, moves at the speed its spacing sets, never
//! backs up, and has continuous velocity (unit tangent and speed are both continuous).

mod constraints;
mod file;
mod sampled;
pub mod spline;

pub use constraints::{CADENCE_RANGE_HZ, Constraints, MIN_STANCE_WIDTH_M, Region, Stance, Stone};
pub use file::{
    BUILTIN_NAMES, COURSE_NAMES, FileCircle, FilePoint, FileRegion, FileSide, FileStance, FileStone, FileXZ,
    PACE_NAMES, PathFile, WALKING_NAMES, all_builtin_names,
};
pub use sampled::{PAST_END_S, SampledPath};

use glam::Vec2;
use serde::{Deserialize, Serialize};

use crate::motion::ground::{wrap_angle, yaw_of};
use spline::{Segment, hermite, monotone_slopes};

/// The fastest a path may move between two control points, m/s: four times a sprinter's top speed (12.4 m/s), so
/// only a slip of the keyboard or the mouse is refused.
pub const MAX_SPEED_MPS: f32 = 50.0;

/// Farthest a control point may be from the origin, m: a day's walk, and far inside f32's exact range.
pub const MAX_REACH_M: f32 = 100_000.0;
/// Longest a path may last, s: planners tabulate it at 240 Hz (3 hours is 2.6 M samples, 41 MB).
pub const MAX_DURATION_S: f32 = 3.0 * 3600.0;

/// Samples per segment in the arc-length table; chord error at 64 is far below a millimetre for walking paths.
const ARC_SAMPLES: usize = 64;

/// A point the path passes through, at a time.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControlPoint {
    /// Ground position `(x, z)`, m.
    pub position: Vec2,
    /// When the walker should be here, s.
    pub time_s: f32,
}

/// What the path says at one time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathSample {
    /// Where the walker should be, `(x, z)`, m.
    pub position: Vec2,
    /// Unit direction of travel (the last non-zero one where the walker is still).
    pub tangent: Vec2,
    /// Speed along the curve, m/s.
    pub speed_mps: f32,
    /// Distance along the curve from its start, m.
    pub arc_length_m: f32,
}

/// Why a set of control points is not a path.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PathError {
    /// Fewer than two points.
    #[error("a path needs at least 2 control points, found {0}")]
    TooFewPoints(usize),
    /// A coordinate or time is NaN or infinite.
    #[error("control point {index} has a non-finite value (x {x}, z {z}, time {time_s} s); expected finite numbers")]
    NotFinite {
        /// Index of the point.
        index: usize,
        /// Its x.
        x: f32,
        /// Its z.
        z: f32,
        /// Its time.
        time_s: f32,
    },
    /// Times must strictly increase.
    #[error(
        "control point {index} is at {time_s} s, not after the previous one at {previous_s} s; times must increase"
    )]
    TimeNotIncreasing {
        /// Index of the point.
        index: usize,
        /// Its time.
        time_s: f32,
        /// The previous point's time.
        previous_s: f32,
    },
    /// A point too far away or a time too large for a walk (found by fuzzing: huge values overflowed the arc length).
    #[error(
        "control point {index} at ({x}, {z}) and {time_s} s is out of range: a walking path stays within {} km of \
         the origin and {} hours from the start",
        MAX_REACH_M / 1000.0,
        MAX_DURATION_S / 3600.0
    )]
    OutOfRange {
        /// Index of the point.
        index: usize,
        /// Its x.
        x: f32,
        /// Its z.
        z: f32,
        /// Its time.
        time_s: f32,
    },
    /// Two consecutive points further apart than anyone moves in the time between them (3 m in a microsecond planned
    /// as a walk of NaN root jumps and a coverage of 440,000).
    #[error(
        "control points {} and {index} are {distance_m} m apart in {gap_s} s ({:.0} m/s); a path moves at most {} m/s \
         (space their times further apart)",
        index - 1,
        distance_m / gap_s,
        MAX_SPEED_MPS
    )]
    TooFast {
        /// Index of the second point.
        index: usize,
        /// How far it is from the one before, m.
        distance_m: f32,
        /// How long after it, s.
        gap_s: f32,
    },
    /// Two consecutive points at the same place.
    #[error(
        "control points {} and {index} are both at ({x}, {z}); consecutive points must differ (to walk slower, \
         space their times further apart)",
        index - 1
    )]
    RepeatedPoint {
        /// Index of the second point.
        index: usize,
        /// Its x.
        x: f32,
        /// Its z.
        z: f32,
    },
    /// A facing that is NaN or infinite.
    #[error("control point {index} has a non-finite facing; expected degrees as a finite number")]
    FacingNotFinite {
        /// Index of the point.
        index: usize,
    },
    /// More facings than control points (only possible from code, not from a file).
    #[error("{facings} facings given for {points} control points; expected at most one per point")]
    TooManyFacings {
        /// Facings given.
        facings: usize,
        /// Control points.
        points: usize,
    },
    /// A stance on a point other than the first or the last.
    #[error(
        "control point {index} has a stance, but only the first control point (where the walk starts) or the last \
         ({last}, where it ends) may"
    )]
    StanceNotAtAnEnd {
        /// Index of the point.
        index: usize,
        /// Index of the last point.
        last: usize,
    },
    /// A cadence outside [`CADENCE_RANGE_HZ`].
    #[error(
        "cadence_spm {steps_per_minute} is not a cadence people walk or run at: expected 30 to 300 steps a minute \
         (a walk about 100-120, a run 150-200)"
    )]
    BadCadence {
        /// What was asked, steps per minute.
        steps_per_minute: f32,
    },
    /// A stance that cannot be stood in.
    #[error("the stance on the {point} control point cannot be used: {reason}")]
    BadStance {
        /// "first" or "last".
        point: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// A keep-out region that is not a region.
    #[error("keep_out region {index} is not a usable region: {reason}")]
    BadRegion {
        /// Index in `keep_out`.
        index: usize,
        /// What is wrong.
        reason: String,
    },
    /// A stone that cannot be stepped on.
    #[error("stone {index} is not a usable stone: {reason}")]
    BadStone {
        /// Index in `stones`.
        index: usize,
        /// What is wrong.
        reason: String,
    },
}

/// A timed path on the ground.
#[derive(Clone, Debug)]
pub struct Path {
    name: String,
    points: Vec<ControlPoint>,
    segments: Vec<Segment>,
    /// Per segment, the cumulative chord length at `ARC_SAMPLES + 1` evenly spaced parameters.
    arc_tables: Vec<Vec<f32>>,
    /// Distance along the curve at each control point.
    arc_at_point: Vec<f32>,
    /// Slopes of distance against time at each control point (m/s).
    speed_at_point: Vec<f32>,
    /// What it asks beyond the curve.
    constraints: Constraints,
    /// When the walk should reach each stone: the time of the path point nearest it, s.
    stone_times_s: Vec<f32>,
}

/// Rate at which the path is searched for the point nearest a stone, Hz (1-2 cm apart at walking speeds).
const STONE_SEARCH_HZ: f32 = 100.0;

impl Path {
    /// A path through `points`, checked: at least two, finite, times increasing, no point repeated.
    pub fn new(name: impl Into<String>, points: Vec<ControlPoint>) -> Result<Self, PathError> {
        if points.len() < 2 {
            return Err(PathError::TooFewPoints(points.len()));
        }
        for (index, p) in points.iter().enumerate() {
            let (x, z, time_s) = (p.position.x, p.position.y, p.time_s);
            if !(x.is_finite() && z.is_finite() && time_s.is_finite()) {
                return Err(PathError::NotFinite { index, x, z, time_s });
            }
            if x.abs() > MAX_REACH_M || z.abs() > MAX_REACH_M || (time_s - points[0].time_s).abs() > MAX_DURATION_S {
                return Err(PathError::OutOfRange { index, x, z, time_s });
            }
            if index > 0 {
                let previous = points[index - 1];
                if time_s <= previous.time_s {
                    return Err(PathError::TimeNotIncreasing { index, time_s, previous_s: previous.time_s });
                }
                if p.position.distance(previous.position) < 1e-4 {
                    return Err(PathError::RepeatedPoint { index, x, z });
                }
                let (distance_m, gap_s) = (p.position.distance(previous.position), time_s - previous.time_s);
                if distance_m > MAX_SPEED_MPS * gap_s {
                    return Err(PathError::TooFast { index, distance_m, gap_s });
                }
            }
        }
        let n = points.len();
        let at = |i: isize| -> Vec2 {
            // Phantom ends mirror the first and last chords, so the curve starts and ends heading along them.
            if i < 0 {
                2.0 * points[0].position - points[1].position
            } else if i as usize >= n {
                2.0 * points[n - 1].position - points[n - 2].position
            } else {
                points[i as usize].position
            }
        };
        let segments: Vec<Segment> =
            (0..n as isize - 1).map(|i| Segment::new(at(i - 1), at(i), at(i + 1), at(i + 2))).collect();
        let mut arc_tables = Vec::with_capacity(segments.len());
        let mut arc_at_point = vec![0.0f32];
        for s in &segments {
            let mut table = Vec::with_capacity(ARC_SAMPLES + 1);
            let mut total = 0.0f32;
            let mut last = s.point(0.0);
            table.push(0.0);
            for j in 1..=ARC_SAMPLES {
                let p = s.point(j as f32 / ARC_SAMPLES as f32);
                total += p.distance(last);
                last = p;
                table.push(total);
            }
            arc_at_point.push(arc_at_point.last().copied().unwrap_or(0.0) + total);
            arc_tables.push(table);
        }
        let times: Vec<f32> = points.iter().map(|p| p.time_s).collect();
        let speed_at_point = monotone_slopes(&times, &arc_at_point);
        Ok(Self {
            name: name.into(),
            points,
            segments,
            arc_tables,
            arc_at_point,
            speed_at_point,
            constraints: Constraints::default(),
            stone_times_s: Vec::new(),
        })
    }

    /// The same path asking `constraints` of the walk, checked: finite numbers, convex regions, a stance that can
    /// be stood in.
    pub fn with_constraints(mut self, constraints: Constraints) -> Result<Self, PathError> {
        constraints.check(self.points.len())?;
        let ends = [(&constraints.start, "first", "starts"), (&constraints.stance, "last", "ends")];
        for ((stance, point, verb), at) in ends.into_iter().zip([self.points.first(), self.points.last()]) {
            let (Some(s), Some(at)) = (stance, at) else { continue };
            let off = (0.5 * (s.left + s.right)).distance(at.position);
            if off > constraints::MAX_START_OFFSET_M {
                return Err(PathError::BadStance {
                    point,
                    reason: format!(
                        "its feet are {off:.2} m from the {point} control point; the walk {verb} there, so they \
                         stand beside it (within {} m)",
                        constraints::MAX_START_OFFSET_M
                    ),
                });
            }
        }
        // Stones are reached in order, so each is looked for only after the one before: a path that passes the
        // same place twice puts a later stone on the later pass.
        let mut from_s = self.start_s();
        let mut stone_times_s = Vec::with_capacity(constraints.stones.len());
        let samples = (self.duration_s() * STONE_SEARCH_HZ).ceil() as usize;
        for stone in &constraints.stones {
            let mut best = (f32::INFINITY, from_s);
            for i in 0..=samples {
                let t = self.start_s() + i as f32 / STONE_SEARCH_HZ;
                if t < from_s {
                    continue;
                }
                let d = self.at(t).position.distance_squared(stone.position);
                if d < best.0 {
                    best = (d, t.min(self.end_s()));
                }
            }
            from_s = best.1;
            stone_times_s.push(best.1);
        }
        self.constraints = constraints;
        self.stone_times_s = stone_times_s;
        Ok(self)
    }

    /// What the path asks beyond its curve.
    pub fn constraints(&self) -> &Constraints {
        &self.constraints
    }

    /// When the walk should reach each stone (the time of the path point nearest it), s.
    pub fn stone_times_s(&self) -> &[f32] {
        &self.stone_times_s
    }

    /// The facing asked at control point `i`: its own, or for the last point the stance's.
    fn point_facing(&self, i: usize) -> Option<f32> {
        let own = self.constraints.facing_at_point(i);
        if i + 1 == self.points.len() { own.or(self.constraints.stance.map(|s| s.facing_rad)) } else { own }
    }

    /// The world yaw the path asks the body to face at `t_s`, rad, or `None` where it asks to face along travel.
    ///
    /// Between two points that ask a facing it turns on the shortest arc, evenly in time. Between one that asks
    /// and one that does not, it turns on the shortest arc between the asked facing and the direction of travel,
    /// so the body comes round over the segment instead of at an instant no walker could turn in. Between two
    /// that do not, it asks nothing.
    pub fn requested_facing(&self, t_s: f32) -> Option<f32> {
        if !self.constraints.asks_facing() {
            return None;
        }
        let t = t_s.clamp(self.start_s(), self.end_s());
        let i = self.points.partition_point(|p| p.time_s <= t).saturating_sub(1).min(self.segments.len() - 1);
        let (a, b) = (self.points[i], self.points[i + 1]);
        let s = ((t - a.time_s) / (b.time_s - a.time_s)).clamp(0.0, 1.0);
        let turn = |from: f32, to: f32, s: f32| wrap_angle(from + wrap_angle(to - from) * s);
        match (self.point_facing(i), self.point_facing(i + 1)) {
            (Some(f0), Some(f1)) => Some(turn(f0, f1, s)),
            (Some(f0), None) => Some(turn(f0, yaw_of(self.at(t).tangent), s)),
            (None, Some(f1)) => Some(turn(yaw_of(self.at(t).tangent), f1, s)),
            (None, None) => None,
        }
    }

    /// The world yaw the body should face at `t_s`: the facing asked, else along the tangent, rad.
    pub fn facing(&self, t_s: f32) -> f32 {
        self.requested_facing(t_s).unwrap_or_else(|| yaw_of(self.at(t_s).tangent))
    }

    /// Control points one second apart from `t = 0`, the report's convention.
    pub fn one_second_apart(name: impl Into<String>, positions: &[Vec2]) -> Result<Self, PathError> {
        let points =
            positions.iter().enumerate().map(|(i, &position)| ControlPoint { position, time_s: i as f32 }).collect();
        Self::new(name, points)
    }

    /// The path's name (a built-in's name or the file's stem).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The control points.
    pub fn points(&self) -> &[ControlPoint] {
        &self.points
    }

    /// Time of the first control point, s.
    pub fn start_s(&self) -> f32 {
        self.points[0].time_s
    }

    /// Time of the last control point, s.
    pub fn end_s(&self) -> f32 {
        self.points[self.points.len() - 1].time_s
    }

    /// From first to last control point, s.
    pub fn duration_s(&self) -> f32 {
        self.end_s() - self.start_s()
    }

    /// Length of the curve, m.
    pub fn length_m(&self) -> f32 {
        self.arc_at_point[self.arc_at_point.len() - 1]
    }

    /// The path at time `t`: standing still before its start and after its end, or, where it ends under way
    /// ([`Constraints::ends_under_way`]), going on straight from its end at the speed it ends with.
    pub fn at(&self, t_s: f32) -> PathSample {
        if self.constraints.ends_under_way && t_s > self.end_s() {
            let end = self.at(self.end_s());
            let past_m = end.speed_mps * (t_s - self.end_s());
            return PathSample {
                position: end.position + end.tangent * past_m,
                arc_length_m: end.arc_length_m + past_m,
                ..end
            };
        }
        let t = t_s.clamp(self.start_s(), self.end_s());
        let i = self.points.partition_point(|p| p.time_s <= t).saturating_sub(1).min(self.segments.len() - 1);
        let (a, b) = (self.points[i], self.points[i + 1]);
        let (s0, s1) = (self.arc_at_point[i], self.arc_at_point[i + 1]);
        let (arc, speed) = hermite(a.time_s, b.time_s, s0, s1, self.speed_at_point[i], self.speed_at_point[i + 1], t);
        let arc = arc.clamp(s0, s1);
        let u = self.parameter_at(i, arc - s0);
        let segment = &self.segments[i];
        let position = segment.point(u);
        let du = 1e-3;
        let ahead = segment.point((u + du).min(1.0));
        let behind = segment.point((u - du).max(0.0));
        let tangent = (ahead - behind).normalize_or(b.position - a.position).normalize_or(Vec2::X);
        let moving = t_s >= self.start_s() && t_s <= self.end_s();
        PathSample { position, tangent, speed_mps: if moving { speed.max(0.0) } else { 0.0 }, arc_length_m: arc }
    }

    /// The segment parameter at distance `d` into segment `i`.
    fn parameter_at(&self, i: usize, d: f32) -> f32 {
        let table = &self.arc_tables[i];
        let j = table.partition_point(|&s| s <= d).clamp(1, ARC_SAMPLES);
        let (lo, hi) = (table[j - 1], table[j]);
        let f = if hi > lo { ((d - lo) / (hi - lo)).clamp(0.0, 1.0) } else { 0.0 };
        ((j - 1) as f32 + f) / ARC_SAMPLES as f32
    }

    /// Samples at a fixed rate, for planners that query the path many times.
    pub fn sampled(&self, rate_hz: f32) -> SampledPath {
        SampledPath::new(self, rate_hz)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::feet::Side;

    fn wiggly() -> Path {
        let p = [(0.0, 0.0), (1.0, 0.2), (1.6, 1.1), (1.5, 2.3), (0.4, 2.9), (-0.3, 2.0)];
        let positions: Vec<Vec2> = p.iter().map(|&(x, z)| Vec2::new(x, z)).collect();
        let times = [0.0, 1.0, 1.5, 3.0, 4.2, 5.0];
        let points = positions.iter().zip(times).map(|(&position, time_s)| ControlPoint { position, time_s }).collect();
        Path::new("wiggly", points).expect("valid")
    }

    #[test]
    fn passes_through_control_points_at_their_times() {
        let path = wiggly();
        for p in path.points() {
            let s = path.at(p.time_s);
            assert!(s.position.distance(p.position) < 1e-4, "{:?} vs {:?}", s.position, p.position);
        }
    }

    #[test]
    fn velocity_is_continuous_across_control_points() {
        let path = wiggly();
        for p in &path.points()[1..path.points().len() - 1] {
            let h = 1e-3;
            let before = path.at(p.time_s - h);
            let after = path.at(p.time_s + h);
            let v0 = before.tangent * before.speed_mps;
            let v1 = after.tangent * after.speed_mps;
            assert!(v0.distance(v1) < 0.02 * v0.length().max(0.1), "{v0:?} vs {v1:?} at {}", p.time_s);
        }
    }

    #[test]
    fn a_straight_line_has_its_length_and_speed() {
        let positions: Vec<Vec2> = (0..=10).map(|i| Vec2::new(i as f32, 0.0)).collect();
        let path = Path::one_second_apart("line", &positions).expect("valid");
        assert!((path.length_m() - 10.0).abs() < 1e-4);
        assert!((path.duration_s() - 10.0).abs() < 1e-6);
        let s = path.at(3.3);
        assert!((s.position - Vec2::new(3.3, 0.0)).length() < 1e-3);
        assert!((s.speed_mps - 1.0).abs() < 1e-3);
        assert!((s.tangent - Vec2::X).length() < 1e-4);
        assert_eq!(path.at(20.0).position, path.at(10.0).position);
    }

    #[test]
    fn a_path_that_ends_under_way_goes_on_straight_at_its_end_speed() {
        let path = wiggly();
        let end = path.at(path.end_s());
        assert!(end.speed_mps > 0.5, "the wiggly path ends walking: {end:?}");
        let on = path
            .clone()
            .with_constraints(Constraints { ends_under_way: true, ..Constraints::default() })
            .expect("valid");
        let later = on.at(path.end_s() + 2.0);
        let expected = end.position + end.tangent * end.speed_mps * 2.0;
        assert!(later.position.distance(expected) < 1e-4, "{later:?} vs {expected:?}");
        assert!((later.speed_mps - end.speed_mps).abs() < 1e-6);
        assert!((later.arc_length_m - (path.length_m() + 2.0 * end.speed_mps)).abs() < 1e-3);
        // Within its time the path is the same one; one that stops stands at its end.
        assert_eq!(on.at(3.7).position, path.at(3.7).position);
        assert_eq!(path.at(path.end_s() + 2.0).position, end.position);
        // The table the planner reads goes on too.
        let table = on.sampled(120.0);
        assert!(table.position(path.end_s() + 2.0).distance(expected) < 1e-3);
    }

    #[test]
    fn a_walk_under_way_at_an_end_has_no_stance_there_and_only_a_start_under_way_swings() {
        let stance = Stance { left: Vec2::new(-0.3, -0.1), right: Vec2::new(-0.3, 0.1), facing_rad: 0.0 };
        let end = Constraints { stance: Some(stance), ends_under_way: true, ..Constraints::default() };
        let err = wiggly().with_constraints(end).expect_err("a stance cannot end a walk that goes on");
        assert!(err.to_string().contains("has ends_under_way"), "{err}");
        let start = Stance { left: Vec2::new(0.0, -0.1), right: Vec2::new(0.0, 0.1), facing_rad: 0.0 };
        let standing = Constraints { start: Some(start), swinging: Some(Side::Left), ..Constraints::default() };
        let err = wiggly().with_constraints(standing.clone()).expect_err("standing, no foot is in the air");
        assert!(err.to_string().contains("only a start stance under way"), "{err}");
        wiggly().with_constraints(Constraints { under_way: true, ..standing }).expect("under way it may be named");
    }

    #[test]
    fn arc_length_grows_with_time() {
        let path = wiggly();
        let mut last = -1.0;
        for i in 0..=500 {
            let s = path.at(i as f32 * 0.01);
            assert!(s.arc_length_m >= last - 1e-5);
            last = s.arc_length_m;
        }
        assert!((last - path.length_m()).abs() < 1e-4);
    }

    #[test]
    fn degenerate_points_are_refused_with_their_reason() {
        let p = |x: f32, t: f32| ControlPoint { position: Vec2::new(x, 0.0), time_s: t };
        assert_eq!(Path::new("a", vec![p(0.0, 0.0)]).err(), Some(PathError::TooFewPoints(1)));
        assert!(matches!(Path::new("a", vec![p(0.0, 0.0), p(0.0, 1.0)]), Err(PathError::RepeatedPoint { .. })));
        assert!(matches!(
            Path::new("a", vec![p(0.0, 0.0), p(1.0, 0.0)]),
            Err(PathError::TimeNotIncreasing { index: 1, .. })
        ));
        assert!(matches!(Path::new("a", vec![p(0.0, 0.0), p(f32::NAN, 1.0)]), Err(PathError::NotFinite { .. })));
        // 3 m in a microsecond is refused; a sprint (12 m in a second) is not.
        assert!(matches!(Path::new("a", vec![p(0.0, 0.0), p(3.0, 1e-6)]), Err(PathError::TooFast { index: 1, .. })));
        assert!(Path::new("a", vec![p(0.0, 0.0), p(12.0, 1.0)]).is_ok());
        assert!(Path::new("a", vec![p(0.0, 0.0), p(49.0, 1.0)]).is_ok());
    }
}
