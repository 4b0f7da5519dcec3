//! The curve pieces a path is made of: centripetal Catmull-Rom segments for the shape, and a monotone cubic
//! (Fritsch–Carlson) for distance along the curve against time.

use glam::Vec2;

/// Centripetal exponent: 0.5 is the value proven free of cusps and self-intersections within a segment.
const ALPHA: f32 = 0.5;

/// One centripetal Catmull-Rom segment from `p[1]` to `p[2]`, with its neighbours and knots.
#[derive(Clone, Copy, Debug)]
pub struct Segment {
    p: [Vec2; 4],
    knots: [f32; 4],
}

impl Segment {
    /// The segment between `p1` and `p2`; `p0` and `p3` shape the tangents at its ends.
    pub fn new(p0: Vec2, p1: Vec2, p2: Vec2, p3: Vec2) -> Self {
        let step = |a: Vec2, b: Vec2| a.distance(b).powf(ALPHA).max(1e-6);
        let t1 = step(p0, p1);
        let t2 = t1 + step(p1, p2);
        let t3 = t2 + step(p2, p3);
        Self { p: [p0, p1, p2, p3], knots: [0.0, t1, t2, t3] }
    }

    /// The point at `u` in [0, 1] (0 at `p1`, 1 at `p2`), by the Barry–Goldman pyramid.
    pub fn point(&self, u: f32) -> Vec2 {
        let [t0, t1, t2, t3] = self.knots;
        let [p0, p1, p2, p3] = self.p;
        let t = t1 + u * (t2 - t1);
        let lerp = |a: Vec2, b: Vec2, ta: f32, tb: f32| a * ((tb - t) / (tb - ta)) + b * ((t - ta) / (tb - ta));
        let a1 = lerp(p0, p1, t0, t1);
        let a2 = lerp(p1, p2, t1, t2);
        let a3 = lerp(p2, p3, t2, t3);
        let b1 = lerp(a1, a2, t0, t2);
        let b2 = lerp(a2, a3, t1, t3);
        lerp(b1, b2, t1, t2)
    }
}

/// Slopes of the monotone cubic through `(x[i], y[i])`, `y` non-decreasing, by Fritsch–Carlson: the curve never
/// overshoots, so distance along the path never runs backwards in time.
pub fn monotone_slopes(x: &[f32], y: &[f32]) -> Vec<f32> {
    let n = x.len();
    let secant: Vec<f32> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / (x[i + 1] - x[i])).collect();
    let mut m = vec![0.0; n];
    m[0] = secant[0];
    m[n - 1] = secant[n - 2];
    for i in 1..n - 1 {
        let (a, b) = (secant[i - 1], secant[i]);
        // Weighted harmonic mean (Fritsch–Butland): zero at a pause, never above three times either secant.
        m[i] = if a * b <= 0.0 {
            0.0
        } else {
            let (h0, h1) = (x[i] - x[i - 1], x[i + 1] - x[i]);
            let (w0, w1) = (2.0 * h1 + h0, h1 + 2.0 * h0);
            (w0 + w1) / (w0 / a + w1 / b)
        };
    }
    m
}

/// The cubic Hermite value and derivative on `[x0, x1]` at `x`.
pub fn hermite(x0: f32, x1: f32, y0: f32, y1: f32, m0: f32, m1: f32, x: f32) -> (f32, f32) {
    let h = x1 - x0;
    let s = ((x - x0) / h).clamp(0.0, 1.0);
    let (s2, s3) = (s * s, s * s * s);
    let value = (2.0 * s3 - 3.0 * s2 + 1.0) * y0
        + (s3 - 2.0 * s2 + s) * h * m0
        + (-2.0 * s3 + 3.0 * s2) * y1
        + (s3 - s2) * h * m1;
    let slope = (6.0 * s2 - 6.0 * s) / h * y0
        + (3.0 * s2 - 4.0 * s + 1.0) * m0
        + (-6.0 * s2 + 6.0 * s) / h * y1
        + (3.0 * s2 - 2.0 * s) * m1;
    (value, slope)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_ends_at_its_points_and_collinear_points_stay_on_the_line() {
        let s = Segment::new(Vec2::new(-1.0, 0.0), Vec2::ZERO, Vec2::new(2.0, 0.0), Vec2::new(2.5, 0.0));
        assert!(s.point(0.0).distance(Vec2::ZERO) < 1e-6);
        assert!(s.point(1.0).distance(Vec2::new(2.0, 0.0)) < 1e-6);
        for i in 0..=10 {
            assert!(s.point(i as f32 / 10.0).y.abs() < 1e-6);
        }
    }

    #[test]
    fn monotone_cubic_does_not_overshoot_a_pause() {
        let x = [0.0, 1.0, 2.0, 3.0];
        let y = [0.0, 1.0, 1.0, 2.0];
        let m = monotone_slopes(&x, &y);
        assert_eq!(m[1], 0.0);
        assert_eq!(m[2], 0.0);
        for i in 0..=20 {
            let t = 1.0 + i as f32 / 20.0;
            let (v, _) = hermite(1.0, 2.0, 1.0, 1.0, m[1], m[2], t);
            assert!((v - 1.0).abs() < 1e-6);
        }
    }

    #[test]
    fn a_segment_passes_its_knots_and_between_them_matches_the_tangent_form() {
        // Chords 1, 2 and √5 long: centripetal knots 0, 1, 1 + √2, 1 + √2 + 5^¼. Between p1 and p2 the curve is the
        // cubic Hermite with the tangents of Yuksel et al., (t2 − t1)((p1 − p0)/(t1 − t0) − (p2 − p0)/(t2 − t0) +
        // (p2 − p1)/(t2 − t1)) at p1 and likewise at p2, evaluated independently (in f64) for these values.
        let p = [Vec2::ZERO, Vec2::new(1.0, 0.0), Vec2::new(1.0, 2.0), Vec2::new(3.0, 3.0)];
        let s = Segment::new(p[0], p[1], p[2], p[3]);
        assert!(s.point(0.0).distance(p[1]) < 1e-6 && s.point(1.0).distance(p[2]) < 1e-6);
        let expected = [(0.25, 1.073_402, 0.359_268), (0.5, 0.988_632, 0.917_607), (0.75, 0.909_546, 1.517_143)];
        for (u, x, y) in expected {
            assert!(s.point(u).distance(Vec2::new(x, y)) < 1e-5, "at {u}: {}", s.point(u));
        }
        // Equal chords make the uniform spline: by symmetry the middle of this S is (1, 0.5).
        let uniform = Segment::new(Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::new(2.0, 1.0));
        assert!(uniform.point(0.5).distance(Vec2::new(1.0, 0.5)) < 1e-6);
    }

    #[test]
    fn monotone_slopes_are_the_end_secants_and_a_weighted_harmonic_mean_between() {
        // Secants 2 and 0.5 over widths 1 and 2: weights 2·2 + 1 = 5 and 2 + 2·1 = 4, so (5 + 4)/(5/2 + 4/0.5) = 6/7.
        let m = monotone_slopes(&[0.0, 1.0, 3.0], &[0.0, 2.0, 3.0]);
        assert_eq!(m[0], 2.0);
        assert_eq!(m[2], 0.5);
        assert!((m[1] - 6.0 / 7.0).abs() < 1e-6, "{m:?}");
        // Widths 0.5 and 3 from x = 1, where a width is no sum of its knots, twice a width no 2 over it, and twice the
        // second no 2 plus it: secants 2 and 1/3, weights 2·3 + 0.5 = 6.5 and 3 + 2·0.5 = 4, so
        // 10.5/(6.5/2 + 4·3) = 42/61.
        let m = monotone_slopes(&[1.0, 1.5, 4.5], &[0.0, 1.0, 2.0]);
        assert!((m[1] - 42.0 / 61.0).abs() < 1e-6, "{m:?}");
        // A fall after a rise is a turning point: slope 0.
        assert_eq!(monotone_slopes(&[0.0, 1.0, 2.0], &[0.0, 1.0, 0.5])[1], 0.0);
    }

    #[test]
    fn hermite_values_and_slopes_at_the_ends_and_between() {
        // Zero end slopes from 0 to 1 over [2, 4]: the smoothstep 3s² − 2s³, slope (6s − 6s²)/2.
        let at = |x: f32| hermite(2.0, 4.0, 0.0, 1.0, 0.0, 0.0, x);
        assert_eq!(at(2.0), (0.0, 0.0));
        assert_eq!(at(4.0), (1.0, 0.0));
        let (v, d) = at(2.5);
        assert!((v - 0.15625).abs() < 1e-6 && (d - 0.5625).abs() < 1e-6, "{v} {d}");
        // End slopes equal to the secant make a straight line; outside the interval it is clamped to the ends.
        let (v, d) = hermite(0.0, 2.0, 1.0, 3.0, 1.0, 1.0, 0.5);
        assert!((v - 1.5).abs() < 1e-6 && (d - 1.0).abs() < 1e-6, "{v} {d}");
        assert_eq!(hermite(0.0, 2.0, 1.0, 3.0, 1.0, 1.0, 5.0).0, 3.0);
        // The given slopes hold at the ends.
        assert!((hermite(0.0, 1.0, 0.0, 0.0, 2.0, -3.0, 0.0).1 - 2.0).abs() < 1e-6);
        assert!((hermite(0.0, 1.0, 0.0, 0.0, 2.0, -3.0, 1.0).1 + 3.0).abs() < 1e-6);
    }
}
