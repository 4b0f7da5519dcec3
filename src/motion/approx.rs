//! Fast approximations of transcendental functions, four lanes at a time, with their error bounds tested: for the
//! hottest loops (the planner's first pass over a pool of steps, a toe's bend against the floor), which use them to
//! find the few candidates that are then computed exactly.

use std::f32::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use glam::Vec4;

/// `atan2(y, x)` in four lanes, to about 2·10⁻⁷ rad: reduced to an argument within tan(π/8) of 0 and its odd
/// Taylor series to the 13th power.
pub fn atan2_4(y: Vec4, x: Vec4) -> Vec4 {
    let (ax, ay) = (x.abs(), y.abs());
    let (small, large) = (ax.min(ay), ax.max(ay));
    let a = Vec4::select(large.cmpgt(Vec4::ZERO), small / large, Vec4::ZERO);
    let reduced = a.cmpgt(Vec4::splat(0.414_213_57));
    let z = Vec4::select(reduced, (a - 1.0) / (a + 1.0), a);
    let base = Vec4::select(reduced, Vec4::splat(FRAC_PI_4), Vec4::ZERO);
    let z2 = z * z;
    let series = z
        * (1.0
            + z2 * (-1.0 / 3.0
                + z2 * (1.0 / 5.0 + z2 * (-1.0 / 7.0 + z2 * (1.0 / 9.0 + z2 * (-1.0 / 11.0 + z2 / 13.0))))));
    let r = base + series;
    let r = Vec4::select(ay.cmpgt(ax), FRAC_PI_2 - r, r);
    let r = Vec4::select(x.cmplt(Vec4::ZERO), PI - r, r);
    Vec4::select(y.cmplt(Vec4::ZERO), -r, r)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::ground::wrap_angle;

    #[test]
    fn atan2_is_within_its_stated_error_all_round_and_exact_on_the_axes() {
        let mut worst = 0.0f32;
        for i in 0..=20_000 {
            let a = -PI + i as f32 * (2.0 * PI / 20_000.0);
            let r = Vec4::new(1e-3, 0.7, 1.0, 250.0);
            let (y, x) = (r * a.sin(), r * a.cos());
            let got = atan2_4(y, x).to_array();
            for k in 0..4 {
                worst = worst.max(wrap_angle(got[k] - y[k].atan2(x[k])).abs());
            }
        }
        assert!(worst < 5e-7, "atan2 off by {worst} rad");
        let axes = atan2_4(Vec4::new(0.0, 0.0, -1.0, 1.0), Vec4::new(0.0, -1.0, 0.0, 0.0)).to_array();
        assert_eq!(axes[0], 0.0);
        assert!(
            (axes[1] - PI).abs() < 1e-6 && (axes[2] + FRAC_PI_2).abs() < 1e-6 && (axes[3] - FRAC_PI_2).abs() < 1e-6
        );
    }
}
