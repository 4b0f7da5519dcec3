//! A path tabulated at a fixed rate, so a planner's millions of queries are a lookup and a lerp.

use glam::{Vec2, Vec4};

use super::Path;
use crate::motion::ground::{wrap_angle, yaw_of};

/// How far past its end a path that ends under way is tabulated, s: longer than any step's tail beyond the end
/// (the last step starts before the end; the bundled library's longest step lasts 0.97 s, 1.5 s slowed by half again
/// as twice the default adaptation limits allow). A longer tail is scored against the table's last sample, a walker
/// standing there.
pub const PAST_END_S: f32 = 2.5;

/// Positions and tangents of a path at a fixed rate, linearly interpolated between samples.
#[derive(Clone, Debug)]
pub struct SampledPath {
    start_s: f32,
    rate_hz: f32,
    positions: Vec<Vec2>,
    tangents: Vec<Vec2>,
    /// The facing asked at each sample, rad, NaN where none is; empty when the path asks none anywhere, so such a
    /// path faces exactly along its tangent as before facings existed.
    facings: Vec<f32>,
    /// The direction of each tangent, rad, so that facing along the path costs no arctangent per lookup.
    tangent_yaws: Vec<f32>,
    /// How far each direction turns to the next sample's on the shorter arc, rad, so that between samples a
    /// direction is a plain lerp: for lookups that only compare directions, four at a time. (Directions unwrapped
    /// along the whole path instead drifted with f32 rounding, 0.14 rad over an hour's loops.)
    tangent_turns: Vec<f32>,
    /// The greatest speed between samples over each run of [`SPEED_BLOCK`] samples, m/s.
    block_speeds_mps: Vec<f32>,
}

/// Samples per run whose greatest speed is kept, for bounding how far the path goes in a time: 1/15 s.
const SPEED_BLOCK: usize = 16;

impl SampledPath {
    /// Tabulates `path` at `rate_hz` over its duration, and [`PAST_END_S`] beyond where it ends under way.
    pub fn new(path: &Path, rate_hz: f32) -> Self {
        let rate_hz = rate_hz.max(1.0);
        let past_s = if path.constraints().ends_under_way { PAST_END_S } else { 0.0 };
        let count = ((path.duration_s() + past_s) * rate_hz).ceil() as usize + 1;
        let (mut positions, mut tangents) = (Vec::with_capacity(count), Vec::with_capacity(count));
        for i in 0..count {
            let s = path.at(path.start_s() + i as f32 / rate_hz);
            positions.push(s.position);
            tangents.push(s.tangent);
        }
        let facings = if path.constraints().asks_facing() {
            (0..count).map(|i| path.requested_facing(path.start_s() + i as f32 / rate_hz).unwrap_or(f32::NAN)).collect()
        } else {
            Vec::new()
        };
        let block_speeds_mps = positions
            .windows(2)
            .map(|p| p[0].distance(p[1]) * rate_hz)
            .collect::<Vec<f32>>()
            .chunks(SPEED_BLOCK)
            .map(|c| c.iter().copied().fold(0.0, f32::max))
            .collect();
        let tangent_yaws: Vec<f32> = tangents.iter().map(|&t| yaw_of(t)).collect();
        let tangent_turns = tangent_yaws.windows(2).map(|y| wrap_angle(y[1] - y[0])).chain([0.0]).collect();
        Self {
            start_s: path.start_s(),
            rate_hz,
            positions,
            tangents,
            facings,
            tangent_yaws,
            tangent_turns,
            block_speeds_mps,
        }
    }

    fn index(&self, t_s: f32) -> (usize, f32) {
        let x = ((t_s - self.start_s) * self.rate_hz).clamp(0.0, (self.positions.len() - 1) as f32);
        let i = (x as usize).min(self.positions.len().saturating_sub(2));
        (i, x - i as f32)
    }

    /// Samples and fractions at four times, for lookups four at a time; `None` for a table of one sample.
    #[inline]
    fn index4(&self, t_s: Vec4) -> Option<([usize; 4], Vec4)> {
        if self.positions.len() < 2 {
            return None;
        }
        let x = ((t_s - self.start_s) * self.rate_hz).clamp(Vec4::ZERO, Vec4::splat((self.positions.len() - 1) as f32));
        let last = self.positions.len() - 2;
        let i = x.to_array().map(|x| (x as usize).min(last));
        Some((i, x - Vec4::new(i[0] as f32, i[1] as f32, i[2] as f32, i[3] as f32)))
    }

    /// [`Self::position`] at four times, as x and y lanes.
    #[inline]
    pub fn position4(&self, t_s: Vec4) -> [Vec4; 2] {
        let Some((i, f)) = self.index4(t_s) else {
            let p = self.positions[0];
            return [Vec4::splat(p.x), Vec4::splat(p.y)];
        };
        let (a, b) = (i.map(|i| self.positions[i]), i.map(|i| self.positions[i + 1]));
        let lane = |p: [Vec2; 4], y: bool| {
            let c = |k: usize| if y { p[k].y } else { p[k].x };
            Vec4::new(c(0), c(1), c(2), c(3))
        };
        let (ax, ay, bx, by) = (lane(a, false), lane(a, true), lane(b, false), lane(b, true));
        [ax + (bx - ax) * f, ay + (by - ay) * f]
    }

    /// [`Self::facing`] at four times, to within a few float steps and not wrapped (where the path asks no facing,
    /// a sample's direction turned towards the next's, within a little more than half a turn of 0): for differences
    /// of directions that are wrapped after.
    #[inline]
    pub fn facing4(&self, t_s: Vec4) -> Vec4 {
        if self.facings.len() >= 2 {
            return Vec4::from_array(t_s.to_array().map(|t| self.facing(t)));
        }
        let Some((i, f)) = self.index4(t_s) else { return Vec4::splat(self.tangent_yaws[0]) };
        let (yaws, turns) = (&self.tangent_yaws, &self.tangent_turns);
        Vec4::from_array(i.map(|i| yaws[i])) + Vec4::from_array(i.map(|i| turns[i])) * f
    }

    /// Where the walker should be at `t_s` (clamped to the time span tabulated).
    #[inline]
    pub fn position(&self, t_s: f32) -> Vec2 {
        if self.positions.len() == 1 {
            return self.positions[0];
        }
        let (i, f) = self.index(t_s);
        self.positions[i].lerp(self.positions[i + 1], f)
    }

    /// At least the greatest speed of [`Self::position`] between `from_s` and `to_s`, m/s (it may be more: the
    /// greatest over the runs of samples the span touches), so the path stays within that speed times the time
    /// from where it is at any moment of the span.
    pub fn max_speed_mps(&self, from_s: f32, to_s: f32) -> f32 {
        if self.block_speeds_mps.is_empty() {
            return 0.0;
        }
        let segment = |t: f32| {
            let x = ((t - self.start_s) * self.rate_hz).clamp(0.0, (self.positions.len() - 2) as f32);
            x as usize / SPEED_BLOCK
        };
        let (a, b) = (segment(from_s.min(to_s)), segment(from_s.max(to_s)));
        self.block_speeds_mps[a..=b.min(self.block_speeds_mps.len() - 1)].iter().copied().fold(0.0, f32::max)
    }

    /// Unit direction of travel at `t_s`.
    pub fn tangent(&self, t_s: f32) -> Vec2 {
        if self.tangents.len() == 1 {
            return self.tangents[0];
        }
        let (i, f) = self.index(t_s);
        self.tangents[i].lerp(self.tangents[i + 1], f).normalize_or(self.tangents[i])
    }

    /// The direction of travel at `t_s`, rad: between samples turned on the shorter arc, which for samples a few
    /// milliseconds apart is the direction of [`Self::tangent`] to within a microradian.
    fn tangent_yaw(&self, t_s: f32) -> f32 {
        if self.tangent_yaws.len() == 1 {
            return self.tangent_yaws[0];
        }
        let (i, f) = self.index(t_s);
        let (a, b) = (self.tangent_yaws[i], self.tangent_yaws[i + 1]);
        wrap_angle(a + wrap_angle(b - a) * f)
    }

    /// The world yaw the body should face at `t_s`: the facing the path asks (turning on the shortest arc between
    /// samples), else along the tangent, rad.
    #[inline]
    pub fn facing(&self, t_s: f32) -> f32 {
        if self.facings.len() < 2 {
            return self.tangent_yaw(t_s);
        }
        let (i, f) = self.index(t_s);
        let (a, b) = (self.facings[i], self.facings[i + 1]);
        match (a.is_nan(), b.is_nan()) {
            (true, true) => self.tangent_yaw(t_s),
            // At the edge of a stretch that asks a facing: the asked one, not a blend with the tangent.
            (true, false) => b,
            (false, true) => a,
            (false, false) => wrap_angle(a + wrap_angle(b - a) * f),
        }
    }

    /// True when the path asks a facing anywhere.
    pub fn asks_any_facing(&self) -> bool {
        self.facings.len() >= 2
    }

    /// True when the path asks a facing at `t_s` (not merely along its tangent).
    pub fn asks_facing(&self, t_s: f32) -> bool {
        if self.facings.len() < 2 {
            return false;
        }
        let (i, _) = self.index(t_s);
        !self.facings[i].is_nan() || !self.facings[i + 1].is_nan()
    }
}

#[cfg(test)]
mod tests {
    use glam::{Vec2, Vec4};

    use crate::motion::ground::{wrap_angle, yaw_of};
    use crate::planning::path::{Constraints, Path, Stance};

    fn line(facings: Vec<Option<f32>>) -> Path {
        let positions: Vec<Vec2> = (0..=4).map(|i| Vec2::new(i as f32, 0.0)).collect();
        let path = Path::one_second_apart("line", &positions).expect("valid");
        path.with_constraints(Constraints { facing_rad: facings, ..Constraints::default() }).expect("valid")
    }

    #[test]
    fn no_facing_is_exactly_the_tangent() {
        let positions: Vec<Vec2> =
            [(0.0, 0.0), (1.0, 0.3), (1.5, 1.2), (1.0, 2.0)].map(|(x, z)| Vec2::new(x, z)).into();
        let path = Path::one_second_apart("bend", &positions).expect("valid");
        let table = path.sampled(240.0);
        for i in 0..300 {
            let t = i as f32 * 0.01;
            // Interpolated between the samples' directions rather than taken from the interpolated tangent (an
            // arctangent per lookup, a tenth of planning's time): the same to within a few float steps.
            let off = wrap_angle(table.facing(t) - yaw_of(table.tangent(t))).abs();
            assert!(off < 1e-5, "at {t} s the facing is {off} rad off the tangent");
            assert!(!table.asks_facing(t));
            assert_eq!(path.requested_facing(t), None);
        }
    }

    #[test]
    fn four_facings_at_once_are_the_facing_to_a_few_float_steps_even_after_an_hour_of_loops() {
        // A circle of 3 m radius walked once every 20 s for an hour: 180 turns, where directions unwrapped along the
        // path drifted by 0.1 rad or more.
        let positions: Vec<Vec2> = (0..=3600)
            .map(|i| {
                let a = i as f32 * std::f32::consts::TAU / 20.0;
                Vec2::new(3.0 * a.cos(), 3.0 * a.sin())
            })
            .collect();
        let path = Path::one_second_apart("loops", &positions).expect("valid");
        let table = path.sampled(240.0);
        let mut worst = 0.0f32;
        for k in 0..4000 {
            let t = Vec4::new(0.0, 0.3, 0.6, 0.9) + k as f32 * 0.9;
            let four = table.facing4(t).to_array();
            for (lane, &t) in t.to_array().iter().enumerate() {
                worst = worst.max(wrap_angle(four[lane] - table.facing(t)).abs());
            }
        }
        assert!(worst < 1e-5, "{worst} rad off");
        let at = Vec4::new(0.0, 1.0, 2.5, 3599.0);
        for (lane, p) in table.position4(at)[0].to_array().iter().zip(at.to_array()) {
            assert_eq!(*lane, table.position(p).x);
        }
    }

    #[test]
    fn facings_turn_on_the_shortest_arc() {
        // 170° to -170° is 20° through 180°, not 340° back through 0.
        let (a, b) = (170f32.to_radians(), -170f32.to_radians());
        let path = line(vec![None, Some(a), Some(b), None, None]);
        let table = path.sampled(240.0);
        let mid = path.requested_facing(1.5).expect("asked");
        assert!(wrap_angle(mid - std::f32::consts::PI).abs() < 1e-4, "{}", mid.to_degrees());
        assert!(wrap_angle(table.facing(1.5) - std::f32::consts::PI).abs() < 1e-3);
        assert!(wrap_angle(table.facing(1.25) - 175f32.to_radians()).abs() < 1e-3);
        // From a facing to a point without one it comes round to the direction of travel (0 on this line).
        assert!(wrap_angle(path.requested_facing(2.5).expect("blend") - (-85f32).to_radians()).abs() < 1e-3);
        assert!(path.requested_facing(3.5).is_none() && !table.asks_facing(3.5));
        assert!(wrap_angle(path.requested_facing(0.5).expect("blend") - 85f32.to_radians()).abs() < 1e-3);
        assert!(table.facing(3.5).abs() < 1e-5);
    }

    #[test]
    fn a_stance_asks_its_facing_at_the_end() {
        let positions: Vec<Vec2> = (0..=2).map(|i| Vec2::new(i as f32, 0.0)).collect();
        let stance = Stance { left: Vec2::new(2.0, -0.1), right: Vec2::new(2.0, 0.1), facing_rad: 1.0 };
        let path = Path::one_second_apart("to a stance", &positions)
            .and_then(|p| p.with_constraints(Constraints { stance: Some(stance), ..Constraints::default() }))
            .expect("valid");
        assert!((path.facing(2.0) - 1.0).abs() < 1e-5);
        assert!((path.facing(1.5) - 0.5).abs() < 1e-3);
        assert_eq!(path.requested_facing(0.5), None);
    }
}
