//! A plain description of one frame to draw: camera, ground, footprints, lines, dots and skinned meshes, in world
//! space with no GPU types, so the core can build it, tests can inspect it, and any renderer can draw it.

pub mod build;
pub mod camera;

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
    /// Footprints.
    pub footprints: Vec<FootprintMark>,
    /// Lines: the path, the plan's root path, skeleton bones.
    pub lines: Vec<Polyline>,
    /// Dots: control points, joints.
    pub dots: Vec<Dot>,
    /// Skinned meshes.
    pub meshes: Vec<SkinnedInstance>,
}

impl Default for Scene {
    fn default() -> Self {
        Self {
            camera: OrbitCamera::default(),
            sky: srgb(236, 240, 245, 1.0),
            ground: Some(Ground::default()),
            shadows: Vec::new(),
            footprints: Vec::new(),
            lines: Vec::new(),
            dots: Vec::new(),
            meshes: Vec::new(),
        }
    }
}

impl Scene {
    /// Every point the scene shows, for framing the camera on it.
    pub fn points(&self) -> Vec<Vec3> {
        let mut out: Vec<Vec3> = self.footprints.iter().map(|f| Vec3::new(f.position.x, 0.0, f.position.y)).collect();
        out.extend(self.lines.iter().flat_map(|l| l.points.iter().copied()));
        out.extend(self.dots.iter().map(|d| d.position));
        for m in &self.meshes {
            // The joints bound a skinned character well enough for framing.
            out.extend(m.joint_positions.iter().copied());
        }
        out
    }
}
