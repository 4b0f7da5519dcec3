//! The ground a foot covers, and how far it is from a region it must keep out of.
//!
//! A footprint is a rectangle about the ankle: from the heel 9 cm behind it to the toes 20 cm ahead, 6.5 cm either
//! side. These are the numbers `shaders/footprints.wgsl` draws its quad with (`HEEL_X`, `TOE_X`, `HALF_W`), so a
//! footprint the planner keeps clear of a region is one the viewer shows clear of it; change both together.

use glam::Vec2;

use crate::motion::ground::rotate;
use crate::planning::convex::convex_gap;
// Where app/state.rs and the tests have always found it.
pub use crate::planning::convex::signed_distance_to_convex;
use crate::planning::path::Region;

/// From the ankle back to the heel, m (the shader's `-HEEL_X`).
pub const FOOT_HEEL_M: f32 = 0.09;
/// From the ankle forward to the toes, m (the shader's `TOE_X`).
pub const FOOT_TOE_M: f32 = 0.20;
/// Half the foot's width, m (the shader's `HALF_W`).
pub const FOOT_HALF_WIDTH_M: f32 = 0.065;

/// A footprint's outline on the ground: a rectangle, the same for either foot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootOutline {
    /// Its corners in order around it.
    pub corners: [Vec2; 4],
}

impl FootOutline {
    /// The outline of a foot with its ankle at `ankle` and heel-to-toe yaw `yaw_rad`.
    pub fn of(ankle: Vec2, yaw_rad: f32) -> Self {
        let corner = |x: f32, y: f32| ankle + rotate(Vec2::new(x, y), yaw_rad);
        Self {
            corners: [
                corner(-FOOT_HEEL_M, -FOOT_HALF_WIDTH_M),
                corner(FOOT_TOE_M, -FOOT_HALF_WIDTH_M),
                corner(FOOT_TOE_M, FOOT_HALF_WIDTH_M),
                corner(-FOOT_HEEL_M, FOOT_HALF_WIDTH_M),
            ],
        }
    }

    /// Signed gap between the outline and `region`, m: the distance between them when apart, minus how deep they
    /// overlap when they do (0 touching).
    pub fn gap_m(&self, region: &Region) -> f32 {
        match region {
            Region::Circle { centre, radius_m } => signed_distance_to_convex(&self.corners, *centre) - radius_m,
            Region::Polygon(points) => convex_gap(&self.corners, points),
        }
    }

    /// True when the outline touches or overlaps `region`.
    pub fn touches(&self, region: &Region) -> bool {
        self.gap_m(region) <= 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(centre: Vec2, half: f32) -> Region {
        let c = |x: f32, z: f32| centre + Vec2::new(x, z) * half;
        Region::Polygon(vec![c(-1.0, -1.0), c(1.0, -1.0), c(1.0, 1.0), c(-1.0, 1.0)])
    }

    #[test]
    fn the_outline_spans_heel_to_toe_along_its_yaw() {
        let o = FootOutline::of(Vec2::new(1.0, 2.0), 0.0);
        let xs: Vec<f32> = o.corners.iter().map(|c| c.x).collect();
        assert!((xs.iter().copied().fold(f32::INFINITY, f32::min) - (1.0 - FOOT_HEEL_M)).abs() < 1e-6);
        assert!((xs.iter().copied().fold(f32::NEG_INFINITY, f32::max) - (1.0 + FOOT_TOE_M)).abs() < 1e-6);
        // Yaw 90° faces −Z: the toes are at smaller z.
        let turned = FootOutline::of(Vec2::ZERO, std::f32::consts::FRAC_PI_2);
        let zs: Vec<f32> = turned.corners.iter().map(|c| c.y).collect();
        assert!((zs.iter().copied().fold(f32::INFINITY, f32::min) + FOOT_TOE_M).abs() < 1e-5);
    }

    #[test]
    fn circles_are_measured_from_the_whole_outline_not_the_ankle() {
        let foot = FootOutline::of(Vec2::ZERO, 0.0);
        // Ankle 30 cm from the centre, toes 10 cm: a 15 cm circle overlaps the toes by 5 cm.
        let ahead = Region::Circle { centre: Vec2::new(0.3, 0.0), radius_m: 0.15 };
        assert!((foot.gap_m(&ahead) + 0.05).abs() < 1e-5, "{}", foot.gap_m(&ahead));
        assert!(foot.touches(&ahead));
        let beside = Region::Circle { centre: Vec2::new(0.0, 0.265), radius_m: 0.1 };
        assert!((foot.gap_m(&beside) - 0.1).abs() < 1e-5);
        assert!(!foot.touches(&beside));
        // Centre inside the foot: overlap is the radius plus the distance to the nearest edge.
        let under = Region::Circle { centre: Vec2::new(0.0, 0.0), radius_m: 0.02 };
        assert!((foot.gap_m(&under) + 0.085).abs() < 1e-5, "{}", foot.gap_m(&under));
        // Off a corner: the distance to the corner, not to either edge's line.
        let corner = Region::Circle { centre: Vec2::new(0.23, 0.095), radius_m: 0.01 };
        assert!((foot.gap_m(&corner) - (0.03f32.hypot(0.03) - 0.01)).abs() < 1e-5);
    }

    #[test]
    fn polygons_give_distance_apart_and_depth_overlapping() {
        let foot = FootOutline::of(Vec2::ZERO, 0.0);
        assert!((foot.gap_m(&square(Vec2::new(0.5, 0.0), 0.1)) - 0.2).abs() < 1e-5);
        assert!((foot.gap_m(&square(Vec2::new(0.25, 0.0), 0.1)) + 0.05).abs() < 1e-5);
        // Diagonally off the toe corner: Euclidean, 5 cm each way.
        let diagonal = foot.gap_m(&square(Vec2::new(0.35, 0.215), 0.1));
        assert!((diagonal - 0.05f32.hypot(0.05)).abs() < 1e-5, "{diagonal}");
        // Winding does not matter.
        let Region::Polygon(mut points) = square(Vec2::new(0.5, 0.0), 0.1) else { unreachable!() };
        points.reverse();
        assert!((foot.gap_m(&Region::Polygon(points)) - 0.2).abs() < 1e-5);
        // A turned foot reaches further sideways.
        let turned = FootOutline::of(Vec2::ZERO, -std::f32::consts::FRAC_PI_2);
        assert!(turned.touches(&square(Vec2::new(0.0, 0.25), 0.1)));
        assert!(!foot.touches(&square(Vec2::new(0.0, 0.25), 0.1)));
    }
}
