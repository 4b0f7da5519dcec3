//! A plain description of one frame to draw: camera, ground, filled ground shapes, footprints, lines, dots and
//! skinned meshes, in world space with no GPU types, so the core can build it, tests can inspect it, and any
//! renderer can draw it.

pub mod build;
pub mod camera;
pub mod framing;
pub mod moving;
pub mod shot;

use glam::{Vec2, Vec3};

use crate::motion::feet::Side;
use crate::scene::camera::OrbitCamera;
// The skinned meshes a scene carries are the character's own, defined in the walk layer that loads them.
pub use crate::walk::character::mesh::{MeshData, SkinnedInstance, TextureData};

/// Most blob shadows a scene carries (the ground shader's array size).
pub const MAX_SHADOWS: usize = 16;

/// A linear RGBA colour, components 0..1 (not sRGB-encoded).
pub type Rgba = [f32; 4];

/// Converts an sRGB-encoded 8-bit colour to linear RGBA.
pub fn srgb(r: u8, g: u8, b: u8, a: f32) -> Rgba {
    let f = |c: u8| {
        let c = c as f32 / 255.0;
        if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
    };
    [f(r), f(g), f(b), a]
}

/// The ground plane's look.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ground {
    /// Base colour.
    pub color: Rgba,
    /// Colour of the metre lines.
    pub line_color: Rgba,
    /// Grid spacing, m.
    pub grid_m: f32,
    /// Distance from the eye at which the grid has faded out, m.
    pub fade_m: f32,
}

impl Default for Ground {
    fn default() -> Self {
        Self { color: srgb(214, 210, 200, 1.0), line_color: srgb(165, 161, 153, 1.0), grid_m: 1.0, fade_m: 40.0 }
    }
}

/// A soft round shadow on the ground (under a foot or the body).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BlobShadow {
    /// Centre on the ground, `(x, z)`, m.
    pub center: Vec2,
    /// Radius at which it has faded out, m.
    pub radius_m: f32,
    /// Darkening at the centre, 0..1.
    pub strength: f32,
}

/// A footprint mark on the ground.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootprintMark {
    /// Ankle position on the ground, m.
    pub position: Vec2,
    /// Heel-to-toe yaw, rad.
    pub yaw: f32,
    /// Which foot (mirrors the shape and picks the colour).
    pub side: Side,
    /// Drawn highlighted (the current step during playback).
    pub highlight: bool,
    /// A running step's print: the forefoot alone, as a runner lands, so the pace reads on the ground.
    pub running: bool,
    /// A colour of its own (a goal stance's ghost feet); `None` is the side's.
    pub color: Option<Rgba>,
}

/// The outline of a filled ground shape.
#[derive(Clone, Debug, PartialEq)]
pub enum FillShape {
    /// A convex polygon, corners `(x, z)` in order either way round, m.
    Polygon(Vec<Vec2>),
    /// A disc.
    Disc {
        /// Centre `(x, z)`, m.
        centre: Vec2,
        /// Radius, m.
        radius_m: f32,
    },
}

impl FillShape {
    /// Its outline as a closed ring of ground points (first repeated last); a disc as `segments` chords.
    pub fn ring(&self, segments: usize) -> Vec<Vec2> {
        let mut ring = match self {
            FillShape::Polygon(points) => points.clone(),
            FillShape::Disc { centre, radius_m } => (0..segments.max(3))
                .map(|k| {
                    let a = k as f32 / segments.max(3) as f32 * std::f32::consts::TAU;
                    *centre + Vec2::new(a.cos(), a.sin()) * *radius_m
                })
                .collect(),
        };
        if let Some(&first) = ring.first() {
            ring.push(first);
        }
        ring
    }
}

/// A shape filled flat on the ground, under the footprints (keep-out ground, stepping stones).
#[derive(Clone, Debug, PartialEq)]
pub struct GroundFill {
    /// Its outline.
    pub shape: FillShape,
    /// Fill colour; translucent to show the grid and the footprints' shadows through it.
    pub color: Rgba,
}

/// A polyline of constant screen width.
#[derive(Clone, Debug, PartialEq)]
pub struct Polyline {
    /// Points in world space, m.
    pub points: Vec<Vec3>,
    /// Colour.
    pub color: Rgba,
    /// Width on screen, px.
    pub width_px: f32,
}

/// A round dot of constant screen size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dot {
    /// Centre in world space, m.
    pub position: Vec3,
    /// Colour.
    pub color: Rgba,
    /// Diameter on screen, px.
    pub diameter_px: f32,
}

/// The ground round the character where a walk is too long to be seen whole: marks on the ground (lines, dots,
/// footprints, fills) are drawn as usual within `inner_m` of `centre` and fade out to nothing at `outer_m`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GroundFade {
    /// Centre `(x, z)`, m.
    pub centre: Vec2,
    /// Radius within which nothing fades, m.
    pub inner_m: f32,
    /// Radius at which marks have faded out, m.
    pub outer_m: f32,
}

impl GroundFade {
    /// How much of a mark at ground point `p` is drawn, 0..1.
    pub fn opacity_at(&self, p: Vec2) -> f32 {
        let d = p.distance(self.centre);
        let width = (self.outer_m - self.inner_m).max(1e-6);
        let t = ((d - self.inner_m) / width).clamp(0.0, 1.0);
        // Smoothstep, so the fade has no visible edge where it starts or ends.
        1.0 - t * t * (3.0 - 2.0 * t)
    }

    /// `color` with its alpha scaled for a mark at ground point `p`.
    pub fn apply(fade: Option<&GroundFade>, color: Rgba, p: Vec2) -> Rgba {
        match fade {
            Some(f) => [color[0], color[1], color[2], color[3] * f.opacity_at(p)],
            None => color,
        }
    }
}

/// Everything one frame shows.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The viewpoint.
    pub camera: OrbitCamera,
    /// Background above the horizon.
    pub sky: Rgba,
    /// The ground, if drawn.
    pub ground: Option<Ground>,
    /// Soft shadows on the ground.
    pub shadows: Vec<BlobShadow>,
    /// Filled shapes on the ground, drawn under the footprints.
    pub fills: Vec<GroundFill>,
    /// Footprints.
    pub footprints: Vec<FootprintMark>,
    /// Lines: the path, the plan's root path, skeleton bones.
    pub lines: Vec<Polyline>,
    /// Dots: control points, joints.
    pub dots: Vec<Dot>,
    /// Skinned meshes.
    pub meshes: Vec<SkinnedInstance>,
    /// Marks on the ground fade out beyond this window, if any.
    pub fade: Option<GroundFade>,
}

impl Default for Scene {
    fn default() -> Self {
        Self {
            camera: OrbitCamera::default(),
            sky: srgb(236, 240, 245, 1.0),
            ground: Some(Ground::default()),
            shadows: Vec::new(),
            fills: Vec::new(),
            footprints: Vec::new(),
            lines: Vec::new(),
            dots: Vec::new(),
            meshes: Vec::new(),
            fade: None,
        }
    }
}

impl Scene {
    /// Every point the scene shows, for framing the camera on it.
    pub fn points(&self) -> Vec<Vec3> {
        let mut out: Vec<Vec3> = self.footprints.iter().map(|f| Vec3::new(f.position.x, 0.0, f.position.y)).collect();
        out.extend(self.lines.iter().flat_map(|l| l.points.iter().copied()));
        out.extend(self.dots.iter().map(|d| d.position));
        out.extend(self.fills.iter().flat_map(|f| f.shape.ring(16)).map(|p| Vec3::new(p.x, 0.0, p.y)));
        for m in &self.meshes {
            // The joints bound a skinned character well enough for framing.
            out.extend(m.joint_positions.iter().copied());
        }
        out
    }
}
