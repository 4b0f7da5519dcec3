//! What changes from frame to frame of a walk seen by a still camera: the character, its shadows and the two
//! highlighted footprints of the step under way. Everything else a frame shows (the ground, the path, the other
//! footprints) is the same in every frame, so an animation can draw it once and, for each frame, draw only the
//! rectangle round what moved ([`Scene::moving_rect`]): a tenth of the picture or less for a walk seen whole, where
//! a software rasterizer's time goes by the pixel.

use glam::{Vec2, Vec3};

use super::Scene;
use super::camera::OrbitCamera;

/// A rectangle of a picture's pixels: columns `x..x + width`, rows `y..y + height` (rows top to bottom).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PixelRect {
    /// Leftmost column.
    pub x: u32,
    /// Top row.
    pub y: u32,
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
}

/// Parts are whole multiples of this many pixels each way: of a few sizes, so the renderer keeps its targets from
/// frame to frame (made anew for every size, they cost lavapipe more than drawing a small part).
const SIZE_STEP_PX: u32 = 64;

impl PixelRect {
    /// This rectangle grown about its centre to whole multiples of `step` pixels each way (or the picture's whole
    /// width or height), moved where it would reach past the edges of a `width` × `height` picture, and starting
    /// on an even column and row: a rasterizer shades pixels in 2 × 2 blocks from the corner of what it draws and
    /// takes screen-space derivatives (the grid's and the prints' anti-aliasing) within them, so a part drawn from
    /// an odd pixel would shade its edges a little differently from the whole picture.
    pub fn rounded_up(self, step: u32, width: u32, height: u32) -> PixelRect {
        let grow = |start: u32, len: u32, whole: u32| {
            let grown = len.div_ceil(step.max(1)).saturating_mul(step.max(1)).min(whole);
            let start = start.saturating_sub(grown.saturating_sub(len) / 2).min(whole - grown) & !1;
            (start, grown)
        };
        let (x, w) = grow(self.x, self.width, width);
        let (y, h) = grow(self.y, self.height, height);
        PixelRect { x, y, width: w, height: h }
    }

    /// True if the two share a pixel.
    pub fn overlaps(&self, other: &PixelRect) -> bool {
        self.x < other.x + other.width
            && other.x < self.x + self.width
            && self.y < other.y + other.height
            && other.y < self.y + self.height
    }
}

/// Farthest a footprint's drawn quad (with a highlight's outline) reaches from its ankle, m: the toe's corner of
/// `shaders/footprints.wgsl`'s quad is 0.23 m away.
const FOOTPRINT_REACH_M: f32 = 0.25;

/// Pixels added round the moving things' bounds: their anti-aliased edges, and lines a few pixels wide crossing them
/// are drawn the same either way.
const MARGIN_PX: f32 = 4.0;

/// Corners of a disc on the ground of `radius_m` about `centre`, enough to bound it in a picture from above the
/// ground: eight points round it at 1/cos(22.5°) of the radius, so the octagon holds the disc.
fn disc(centre: Vec2, radius_m: f32) -> impl Iterator<Item = Vec3> {
    let r = radius_m / (std::f32::consts::PI / 8.0).cos();
    (0..8).map(move |k| {
        let a = k as f32 * std::f32::consts::FRAC_PI_4;
        Vec3::new(centre.x + r * a.cos(), 0.0, centre.y + r * a.sin())
    })
}

impl Scene {
    /// The scene without what moves from frame to frame of a walk: no character, no shadows, no footprint
    /// highlighted.
    pub fn still(&self) -> Scene {
        let mut still = self.clone();
        still.meshes.clear();
        still.shadows.clear();
        for f in &mut still.footprints {
            f.highlight = false;
        }
        still
    }

    /// True if this scene is `still` (a scene's [`Scene::still`]) with only the character, the shadows and
    /// footprint highlights added: the same camera, ground, marks and lines, so that outside
    /// [`Scene::moving_rect`] the two are drawn alike.
    pub fn moves_only_over(&self, still: &Scene) -> bool {
        self.camera == still.camera
            && self.sky == still.sky
            && self.ground == still.ground
            && self.fills == still.fills
            && self.lines == still.lines
            && self.dots == still.dots
            && self.fade == still.fade
            && self.footprints.len() == still.footprints.len()
            && self.footprints.iter().zip(&still.footprints).all(|(a, b)| a.highlight || a == b)
    }

    /// The pixels of a `width` × `height` picture of this scene that its character, shadows and highlighted
    /// footprints may touch, with a margin; `None` where there is none of them, or one is behind the camera or
    /// beyond the picture's edges (then the whole picture is drawn). The character is bounded by its skin as the
    /// shader skins it.
    pub fn moving_rect(&self, width: u32, height: u32) -> Option<PixelRect> {
        let mut points: Vec<Vec3> = self.meshes.iter().flat_map(|m| m.skinned_positions()).collect();
        points.extend(self.shadows.iter().flat_map(|s| disc(s.center, s.radius_m)));
        points.extend(self.footprints.iter().filter(|f| f.highlight).flat_map(|f| disc(f.position, FOOTPRINT_REACH_M)));
        pixel_bounds(&self.camera, &points, width, height).map(|r| r.rounded_up(SIZE_STEP_PX, width, height))
    }
}

/// The pixels `points` fall on in a `width` × `height` picture seen by `camera`, with [`MARGIN_PX`] round them;
/// `None` for no points, or a point behind the camera.
fn pixel_bounds(camera: &OrbitCamera, points: &[Vec3], width: u32, height: u32) -> Option<PixelRect> {
    let (w, h) = (width as f32, height as f32);
    let clip_from_world = camera.clip_from_world(w / h.max(1.0));
    let mut lo = Vec2::splat(f32::INFINITY);
    let mut hi = Vec2::splat(f32::NEG_INFINITY);
    for p in points {
        let clip = clip_from_world * p.extend(1.0);
        if clip.w <= 1e-6 {
            return None;
        }
        // Pixel coordinates, rows down.
        let px = Vec2::new((clip.x / clip.w * 0.5 + 0.5) * w, (0.5 - clip.y / clip.w * 0.5) * h);
        lo = lo.min(px);
        hi = hi.max(px);
    }
    if !lo.is_finite() || !hi.is_finite() {
        return None;
    }
    let x0 = (lo.x - MARGIN_PX).floor().clamp(0.0, w);
    let y0 = (lo.y - MARGIN_PX).floor().clamp(0.0, h);
    let x1 = (hi.x + MARGIN_PX).ceil().clamp(0.0, w);
    let y1 = (hi.y + MARGIN_PX).ceil().clamp(0.0, h);
    (x1 > x0 && y1 > y0).then_some(PixelRect {
        x: x0 as u32,
        y: y0 as u32,
        width: (x1 - x0) as u32,
        height: (y1 - y0) as u32,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::feet::Side;
    use crate::scene::{BlobShadow, FootprintMark};

    fn print(x: f32, highlight: bool) -> FootprintMark {
        FootprintMark {
            position: Vec2::new(x, 0.0),
            yaw: 0.0,
            side: Side::Left,
            highlight,
            running: false,
            color: None,
        }
    }

    fn looking_at_origin() -> OrbitCamera {
        OrbitCamera::new(Vec3::ZERO, 0.3, 0.6, 6.0)
    }

    #[test]
    fn only_highlights_shadows_and_the_character_may_move_over_a_still_scene() {
        let scene = Scene {
            camera: looking_at_origin(),
            footprints: vec![print(0.0, true), print(1.0, false)],
            shadows: vec![BlobShadow { center: Vec2::ZERO, radius_m: 0.5, strength: 0.3 }],
            ..Scene::default()
        };
        let still = scene.still();
        assert!(still.shadows.is_empty() && still.footprints.iter().all(|f| !f.highlight));
        assert!(scene.moves_only_over(&still));
        let mut moved = scene.clone();
        moved.footprints[1].position.x = 1.5;
        assert!(!moved.moves_only_over(&still), "an unhighlighted print moved");
        let mut turned = scene.clone();
        turned.camera.yaw += 0.1;
        assert!(!turned.moves_only_over(&still), "the camera turned");
    }

    #[test]
    fn the_moving_rect_holds_a_shadow_and_a_highlighted_print_and_nothing_else() {
        let camera = looking_at_origin();
        let (w, h) = (960, 540);
        let shadow = BlobShadow { center: Vec2::new(0.5, 0.2), radius_m: 0.3, strength: 0.3 };
        let scene = Scene {
            camera,
            footprints: vec![print(-1.0, true), print(2.0, false)],
            shadows: vec![shadow],
            ..Scene::default()
        };
        let rect = scene.moving_rect(w, h).expect("something moves");
        let inside = |p: Vec3| {
            let b = pixel_bounds(&camera, &[p], w, h).expect("in front");
            // A single point's bounds are its pixel with the margin round it.
            let (px, py) = (b.x as f32 + MARGIN_PX, b.y as f32 + MARGIN_PX);
            (rect.x as f32..(rect.x + rect.width) as f32).contains(&px)
                && (rect.y as f32..(rect.y + rect.height) as f32).contains(&py)
        };
        // The shadow's rim all round, and the highlighted print's toe and heel.
        for k in 0..16 {
            let a = k as f32 * std::f32::consts::TAU / 16.0;
            assert!(inside(Vec3::new(0.5 + 0.3 * a.cos(), 0.0, 0.2 + 0.3 * a.sin())), "shadow rim at {a}");
        }
        assert!(inside(Vec3::new(-1.0 + 0.215, 0.0, 0.08)) && inside(Vec3::new(-1.0 - 0.105, 0.0, -0.08)));
        // The print that does not move is left out: it is three metres from the others.
        assert!(!inside(Vec3::new(2.0, 0.0, 0.0)), "{rect:?}");
        assert!(rect.width < w && rect.height < h);
        assert_eq!(Scene { camera, ..Scene::default() }.moving_rect(w, h), None, "nothing moves");
    }

    #[test]
    fn a_rectangle_rounds_up_to_whole_steps_within_the_picture() {
        let r = PixelRect { x: 100, y: 10, width: 70, height: 30 }.rounded_up(64, 960, 540);
        assert_eq!(r, PixelRect { x: 70, y: 0, width: 128, height: 64 }, "grown about its centre, kept inside, even");
        let edge = PixelRect { x: 930, y: 500, width: 30, height: 40 }.rounded_up(64, 961, 541);
        assert_eq!(edge, PixelRect { x: 896, y: 476, width: 64, height: 64 }, "moved back from the corner, even");
        let huge = PixelRect { x: 0, y: 0, width: 950, height: 530 }.rounded_up(64, 960, 540);
        assert_eq!(huge, PixelRect { x: 0, y: 0, width: 960, height: 540 }, "no larger than the picture");
    }

    #[test]
    fn rectangles_overlap_only_where_they_share_a_pixel() {
        // Columns and rows 10..20; on each side a neighbour that touches it and one that shares a line of pixels.
        let a = PixelRect { x: 10, y: 10, width: 10, height: 10 };
        let cases = [
            (PixelRect { x: 3, y: 12, width: 7, height: 3 }, false, "touching on the left"),
            (PixelRect { x: 3, y: 12, width: 8, height: 3 }, true, "sharing the leftmost column"),
            (PixelRect { x: 20, y: 12, width: 7, height: 3 }, false, "touching on the right"),
            (PixelRect { x: 19, y: 12, width: 7, height: 3 }, true, "sharing the rightmost column"),
            (PixelRect { x: 12, y: 3, width: 3, height: 7 }, false, "touching above"),
            (PixelRect { x: 12, y: 3, width: 3, height: 8 }, true, "sharing the top row"),
            (PixelRect { x: 12, y: 20, width: 3, height: 7 }, false, "touching below"),
            (PixelRect { x: 12, y: 19, width: 3, height: 7 }, true, "sharing the bottom row"),
            (PixelRect { x: 2, y: 2, width: 30, height: 30 }, true, "round it"),
            (PixelRect { x: 30, y: 30, width: 2, height: 2 }, false, "far off"),
        ];
        for (b, shared, what) in cases {
            assert_eq!((a.overlaps(&b), b.overlaps(&a)), (shared, shared), "{what}: {b:?}");
        }
    }

    #[test]
    fn a_disc_is_bounded_by_the_octagon_round_it() {
        let (centre, r) = (Vec2::new(2.0, -1.0), 0.4);
        let corners: Vec<Vec3> = disc(centre, r).collect();
        assert_eq!(corners.len(), 8);
        for (k, c) in corners.iter().enumerate() {
            let d = Vec2::new(c.x, c.z) - centre;
            assert!((d.length() - r / (std::f32::consts::PI / 8.0).cos()).abs() < 1e-5, "corner {k} at {}", d.length());
            let off = d.y.atan2(d.x) - k as f32 * std::f32::consts::FRAC_PI_4;
            let off = (off + std::f32::consts::PI).rem_euclid(std::f32::consts::TAU) - std::f32::consts::PI;
            assert!(off.abs() < 1e-4, "corner {k} is {off} rad from every 45°");
            assert_eq!(c.y, 0.0, "on the ground");
        }
        // Every point of the disc's rim is inside the octagon: on the centre's side of each of its edges.
        let ground: Vec<Vec2> = corners.iter().map(|c| Vec2::new(c.x, c.z)).collect();
        for k in 0..64 {
            let a = k as f32 * std::f32::consts::TAU / 64.0;
            let p = centre + Vec2::new(a.cos(), a.sin()) * r;
            for i in 0..8 {
                let (from, to) = (ground[i], ground[(i + 1) % 8]);
                let side = |q: Vec2| (to - from).perp_dot(q - from);
                assert!(side(p) * side(centre) >= -1e-6, "rim point {k} outside edge {i}");
            }
        }
    }
}
