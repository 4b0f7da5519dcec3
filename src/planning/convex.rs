//! Convex polygons on the ground: the signed distance from a point (a keep-out region's edge, [`crate::planning::path::Region`])
//! and the signed gap between two (a footprint and a region, [`crate::planning::footprint`]).

use glam::Vec2;

/// Signed distance from `p` to a convex polygon (either winding): positive outside, negative inside.
pub fn signed_distance_to_convex(polygon: &[Vec2], p: Vec2) -> f32 {
    let n = polygon.len();
    let mut outside = f32::INFINITY;
    let mut inside = f32::NEG_INFINITY;
    let sign = winding(polygon);
    let mut is_inside = true;
    for i in 0..n {
        let (a, b) = (polygon[i], polygon[(i + 1) % n]);
        outside = outside.min(segment_distance(p, a, b));
        // Distance past the edge's line, positive outward.
        let edge = b - a;
        let normal = sign * Vec2::new(edge.y, -edge.x).normalize_or_zero();
        let beyond = (p - a).dot(normal);
        if beyond > 0.0 {
            is_inside = false;
        }
        inside = inside.max(beyond);
    }
    if is_inside { inside } else { outside }
}

/// +1 for a polygon of positive signed area in (x, z), −1 for negative: the sign that turns `(edge.z, −edge.x)`
/// into its outward normal.
fn winding(polygon: &[Vec2]) -> f32 {
    let n = polygon.len();
    let twice_area: f32 = (0..n).map(|i| polygon[i].perp_dot(polygon[(i + 1) % n])).sum();
    if twice_area >= 0.0 { 1.0 } else { -1.0 }
}

fn segment_distance(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    let ab = b - a;
    let t = if ab.length_squared() > 0.0 { ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0) } else { 0.0 };
    p.distance(a + ab * t)
}

/// Signed gap between two convex polygons: their distance when apart, minus the depth of overlap (the least
/// translation along an edge normal that separates them) when they overlap.
pub fn convex_gap(a: &[Vec2], b: &[Vec2]) -> f32 {
    let mut separation = f32::NEG_INFINITY;
    for (poly, other) in [(a, b), (b, a)] {
        let sign = winding(poly);
        let n = poly.len();
        for i in 0..n {
            let edge = poly[(i + 1) % n] - poly[i];
            let normal = sign * Vec2::new(edge.y, -edge.x).normalize_or_zero();
            let reach = poly.iter().map(|p| p.dot(normal)).fold(f32::NEG_INFINITY, f32::max);
            let nearest = other.iter().map(|p| p.dot(normal)).fold(f32::INFINITY, f32::min);
            separation = separation.max(nearest - reach);
        }
    }
    if separation <= 0.0 {
        return separation;
    }
    // Apart: the separating axis only bounds the distance, the nearest vertex-edge pair gives it.
    let mut best = f32::INFINITY;
    for (poly, other) in [(a, b), (b, a)] {
        for &p in poly {
            for i in 0..other.len() {
                best = best.min(segment_distance(p, other[i], other[(i + 1) % other.len()]));
            }
        }
    }
    best
}
