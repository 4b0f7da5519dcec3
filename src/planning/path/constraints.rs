//! What a path may ask beyond where the body goes: which way it faces, the stance it ends in, ground no foot may
//! touch, and stepping stones the feet must land on in order. Angles here are radians (files hold degrees).

use glam::Vec2;

use super::PathError;
use crate::motion::feet::Side;
use crate::motion::ground::wrap_angle;

/// Stance feet closer than this, centre to centre, would overlap, m (two feet side by side are 13 cm wide).
pub const MIN_STANCE_WIDTH_M: f32 = 0.1;

/// Under way, where one foot may be swinging past the other, ankles closer than this are one point given twice, m.
pub const MIN_PASSING_WIDTH_M: f32 = 0.02;

/// A stance whose left foot is further than this to the body's right of its right foot is refused, m: feet can cross
/// by a little mid-stride, not by more.
pub const CROSSED_FEET_M: f32 = 0.05;

/// Farther than this from the first control point, a start stance is not where the walk starts, m; and from the last,
/// a goal stance is not where it ends (the planner walked to one 5 m away in the path's last step and called it met).
pub const MAX_START_OFFSET_M: f32 = 1.0;

/// Where the feet stand when the walk ends, and which way the body faces.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stance {
    /// Left ankle on the ground, `(x, z)`, m.
    pub left: Vec2,
    /// Right ankle on the ground, `(x, z)`, m.
    pub right: Vec2,
    /// World yaw of the body and both feet, rad.
    pub facing_rad: f32,
}

impl Stance {
    /// Where `side`'s ankle stands.
    pub fn foot(&self, side: Side) -> Vec2 {
        match side {
            Side::Left => self.left,
            Side::Right => self.right,
        }
    }
}

/// Ground no foot may touch: a puddle, a table leg, the sweep of a door.
#[derive(Clone, Debug, PartialEq)]
pub enum Region {
    /// A disc.
    Circle {
        /// Centre `(x, z)`, m.
        centre: Vec2,
        /// Radius, m.
        radius_m: f32,
    },
    /// A convex polygon, its corners `(x, z)` in order around it (either way round), m.
    Polygon(Vec<Vec2>),
}

impl Region {
    /// A short description for messages: "circle at (1.00, 0.20), radius 0.25 m".
    pub fn describe(&self) -> String {
        match self {
            Region::Circle { centre, radius_m } => {
                format!("circle at ({:.2}, {:.2}), radius {radius_m:.2} m", centre.x, centre.y)
            }
            Region::Polygon(points) => {
                let c = points.iter().copied().sum::<Vec2>() / points.len().max(1) as f32;
                format!("{}-sided polygon around ({:.2}, {:.2})", points.len(), c.x, c.y)
            }
        }
    }

    /// Signed distance from `p` to the region, m: positive outside, negative inside.
    pub fn signed_distance(&self, p: Vec2) -> f32 {
        match self {
            Region::Circle { centre, radius_m } => p.distance(*centre) - radius_m,
            Region::Polygon(points) => crate::planning::convex::signed_distance_to_convex(points, p),
        }
    }

    /// Why it is not a region, if it is not one.
    fn check(&self) -> Result<(), String> {
        match self {
            Region::Circle { centre, radius_m } => {
                if !(centre.is_finite() && radius_m.is_finite()) {
                    return Err("its centre and radius must be finite numbers".into());
                }
                if *radius_m <= 0.0 {
                    return Err(format!("its radius is {radius_m} m; expected more than 0"));
                }
                Ok(())
            }
            Region::Polygon(points) => check_convex(points),
        }
    }
}

/// Checks that `points` are a convex polygon with some area: every turn the same way, no corner repeated.
fn check_convex(points: &[Vec2]) -> Result<(), String> {
    if points.len() < 3 {
        return Err(format!("a polygon needs at least 3 points, found {}", points.len()));
    }
    if let Some(i) = points.iter().position(|p| !p.is_finite()) {
        return Err(format!("point {i} is not a finite number"));
    }
    let n = points.len();
    let mut turn_sign = 0.0f32;
    let mut twice_area = 0.0f32;
    for i in 0..n {
        let (a, b, c) = (points[i], points[(i + 1) % n], points[(i + 2) % n]);
        if a.distance(b) < 1e-4 {
            return Err(format!("points {i} and {} are the same", (i + 1) % n));
        }
        let turn = (b - a).perp_dot(c - b);
        // Collinear corners are allowed (a rectangle with a midpoint on a side is still convex).
        if turn.abs() > 1e-9 {
            if turn_sign != 0.0 && turn.signum() != turn_sign {
                return Err(format!("it is not convex: it turns the other way at point {}", (i + 1) % n));
            }
            turn_sign = turn.signum();
        }
        twice_area += a.perp_dot(b);
    }
    if twice_area.abs() < 1e-6 {
        return Err("it has no area: its points lie on one line".into());
    }
    // Every turn the same way can still wind round twice (a pentagram); convex polygons wind once.
    let mut winding = 0.0f32;
    for i in 0..n {
        let (a, b, c) = (points[i], points[(i + 1) % n], points[(i + 2) % n]);
        winding += wrap_angle(crate::motion::ground::yaw_of(c - b) - crate::motion::ground::yaw_of(b - a));
    }
    if winding.abs() > 1.5 * std::f32::consts::TAU {
        return Err("it is not convex: its edges wind round more than once".into());
    }
    Ok(())
}

/// A place a foot must land, in order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stone {
    /// Where the ankle should land, `(x, z)`, m.
    pub position: Vec2,
    /// Which foot, if it matters.
    pub side: Option<Side>,
    /// Heel-to-toe world yaw, if it matters, rad.
    pub facing_rad: Option<f32>,
}

/// Everything a path asks beyond its curve; the default asks nothing.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Constraints {
    /// Per control point, the world yaw the body should face there, rad; `None` (or a missing entry) means along
    /// the direction of travel.
    pub facing_rad: Vec<Option<f32>>,
    /// Where the feet stand at the end (the last control point's).
    pub stance: Option<Stance>,
    /// Where the feet stand when the walk begins (the first control point's): the first step starts from it, off
    /// either foot, where no start is given it starts wherever the path's first point fits it best.
    pub start: Option<Stance>,
    /// With a start stance: the walk is already under way there (handed over mid-stride, as a capture that begins
    /// walking is), so the first step may be joined part-way through and does not wait for the path to leave.
    pub under_way: bool,
    /// Under way: the foot in the air on the first frame, or the next to lift where both are down; the first step
    /// swings it. Where it is not said, either may: two feet on the ground do not show which is about to move.
    pub swinging: Option<Side>,
    /// The walk goes on past the path's last point (a take cut from a longer walk, as most captures end): the path
    /// carries on from there at its end velocity, the last step may run past the end, and the walk is measured only
    /// up to it. No goal stance goes with it: a walk that stands ends standing.
    pub ends_under_way: bool,
    /// Ground no foot may touch.
    pub keep_out: Vec<Region>,
    /// Places the feet must land, in order.
    pub stones: Vec<Stone>,
    /// How often the feet land, steps (of either foot) per second: the beam planners warp each step's time to its
    /// inverse, within the warp's limits, and pay [`crate::planning::CostWeights::cadence`] where those keep a step
    /// from it. A path sets where the pelvis goes, not how often
    /// the feet land, and at one pace people's cadence differs by style (a dash's steps 0.28–0.31 s, an easy run's
    /// 0.37–0.47 s); `None`: whatever fits the path best.
    pub cadence_hz: Option<f32>,
}

/// The cadences a path may ask, steps per second: 30 to 300 steps a minute, from a slow shuffle to a sprint.
pub const CADENCE_RANGE_HZ: std::ops::RangeInclusive<f32> = 0.5..=5.0;

impl Constraints {
    /// True when it asks nothing.
    pub fn is_empty(&self) -> bool {
        self.facing_rad.iter().all(Option::is_none)
            && self.stance.is_none()
            && self.start.is_none()
            && !self.ends_under_way
            && self.keep_out.is_empty()
            && self.stones.is_empty()
            && self.cadence_hz.is_none()
    }

    /// The facing asked at control point `i`, if any.
    pub fn facing_at_point(&self, i: usize) -> Option<f32> {
        self.facing_rad.get(i).copied().flatten()
    }

    /// True when any facing is asked anywhere (a stance asks one at the end).
    pub fn asks_facing(&self) -> bool {
        self.facing_rad.iter().any(Option::is_some) || self.stance.is_some()
    }

    /// Checks every value, naming the first bad one.
    pub(super) fn check(&self, points: usize) -> Result<(), PathError> {
        if self.facing_rad.len() > points {
            return Err(PathError::TooManyFacings { facings: self.facing_rad.len(), points });
        }
        for (index, f) in self.facing_rad.iter().enumerate() {
            if let Some(f) = f
                && !f.is_finite()
            {
                return Err(PathError::FacingNotFinite { index });
            }
        }
        if let Some(hz) = self.cadence_hz
            && !CADENCE_RANGE_HZ.contains(&hz)
        {
            return Err(PathError::BadCadence { steps_per_minute: 60.0 * hz });
        }
        if self.swinging.is_some() && !(self.under_way && self.start.is_some()) {
            return Err(PathError::BadStance {
                point: "first",
                reason: "it names the foot swinging, but only a start stance under way has one in the air: add \
                         \"under_way\": true or remove \"swinging\""
                    .into(),
            });
        }
        if self.ends_under_way && self.stance.is_some() {
            return Err(PathError::BadStance {
                point: "last",
                reason: "the path has ends_under_way (the walk goes on past its end), so no stance can end it: \
                         remove the stance on the last point or ends_under_way"
                    .into(),
            });
        }
        // Mid-stride, as a walk under way is, the swing foot may pass the other's line and swing close by it: only a
        // standing stance is checked for crossed feet and for its width.
        for (s, point, standing) in [(&self.start, "first", !self.under_way), (&self.stance, "last", true)] {
            let Some(s) = s else { continue };
            let bad = |reason: String| PathError::BadStance { point, reason };
            if !(s.left.is_finite() && s.right.is_finite() && s.facing_rad.is_finite()) {
                return Err(bad("its feet and facing must be finite numbers".into()));
            }
            // The body's left, from its facing (yaw 0 faces +X, whose left is -Z).
            let leftward = Vec2::new(-s.facing_rad.sin(), -s.facing_rad.cos());
            let apart = (s.left - s.right).dot(leftward);
            if standing && apart < -CROSSED_FEET_M {
                return Err(bad(format!(
                    "its left foot is {:.2} m to the right of its right foot, for a body facing {:.0} deg; left and \
                     right swapped?",
                    -apart,
                    s.facing_rad.to_degrees()
                )));
            }
            let width = s.left.distance(s.right);
            let least = if standing { MIN_STANCE_WIDTH_M } else { MIN_PASSING_WIDTH_M };
            if width < least {
                return Err(bad(format!(
                    "its feet are {width:.3} m apart; two feet need at least {least} m between their centres{}",
                    if standing { "" } else { " (under way, one passing the other)" }
                )));
            }
        }
        for (index, r) in self.keep_out.iter().enumerate() {
            r.check().map_err(|reason| PathError::BadRegion { index, reason })?;
        }
        for (index, s) in self.stones.iter().enumerate() {
            if !(s.position.is_finite() && s.facing_rad.is_none_or(f32::is_finite)) {
                return Err(PathError::BadStone { index, reason: "its position and facing must be finite".into() });
            }
            if index > 0 && s.position.distance(self.stones[index - 1].position) < 1e-3 {
                return Err(PathError::BadStone {
                    index,
                    reason: format!("it is where stone {} is; each stone takes one footprint", index - 1),
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn polygon(points: &[(f32, f32)]) -> Region {
        Region::Polygon(points.iter().map(|&(x, z)| Vec2::new(x, z)).collect())
    }

    #[test]
    fn convex_polygons_pass_and_others_say_why() {
        assert!(polygon(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]).check().is_ok());
        assert!(polygon(&[(0.0, 0.0), (0.0, 1.0), (1.0, 1.0), (1.0, 0.0)]).check().is_ok(), "either winding");
        assert!(polygon(&[(0.0, 0.0), (0.5, 0.0), (1.0, 0.0), (1.0, 1.0)]).check().is_ok(), "a corner on a side");
        let dart = polygon(&[(0.0, 0.0), (1.0, 0.5), (0.0, 1.0), (0.3, 0.5)]).check().unwrap_err();
        assert!(dart.contains("not convex") && dart.contains("point 3"), "{dart}");
        let line = polygon(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0)]).check().unwrap_err();
        assert!(line.contains("no area"), "{line}");
        assert!(polygon(&[(0.0, 0.0), (1.0, 0.0)]).check().unwrap_err().contains("at least 3 points"));
        let star: Vec<(f32, f32)> = (0..5)
            .map(|k| {
                let a = k as f32 * 2.0 * std::f32::consts::TAU / 5.0;
                (a.cos(), a.sin())
            })
            .collect();
        assert!(polygon(&star).check().unwrap_err().contains("more than once"));
        let flat = Region::Circle { centre: Vec2::ZERO, radius_m: 0.0 }.check().unwrap_err();
        assert!(flat.contains("radius is 0 m"), "{flat}");
    }

    #[test]
    fn signed_distance_is_negative_inside() {
        let square = polygon(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]);
        assert!((square.signed_distance(Vec2::new(0.5, 0.5)) + 0.5).abs() < 1e-6);
        assert!((square.signed_distance(Vec2::new(2.0, 0.5)) - 1.0).abs() < 1e-6);
        let disc = Region::Circle { centre: Vec2::ZERO, radius_m: 0.5 };
        assert!((disc.signed_distance(Vec2::new(0.0, 0.2)) + 0.3).abs() < 1e-6);
    }
}
