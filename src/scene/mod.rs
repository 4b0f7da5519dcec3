//! A plain description of one frame to draw: camera, ground, footprints, lines, dots and skinned meshes, in world
//! space with no GPU types, so the core can build it, tests can inspect it, and any renderer can draw it.

pub mod build;
pub mod camera;

use std::sync::Arc;

use glam::{Mat4, Vec2, Vec3};

use crate::motion::feet::Side;
use crate::scene::camera::OrbitCamera;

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

/// An RGBA8 image (sRGB-encoded colour), rows top to bottom.
#[derive(Clone, Debug, PartialEq)]
pub struct TextureData {
    /// Width, px.
    pub width: u32,
    /// Height, px.
    pub height: u32,
    /// `width * height * 4` bytes.
    pub rgba8: Vec<u8>,
}

/// Triangles of a skinned mesh, in its bind pose, with one material.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshData {
    /// Unique for the life of the program, so renderers can cache what they upload.
    pub id: u64,
    /// Positions, m.
    pub positions: Vec<[f32; 3]>,
    /// Unit normals.
    pub normals: Vec<[f32; 3]>,
    /// Texture coordinates.
    pub uvs: Vec<[f32; 2]>,
    /// Up to four joint indices per vertex, into the instance's joint matrices.
    pub joints: Vec<[u32; 4]>,
    /// Their weights, summing to 1.
    pub weights: Vec<[f32; 4]>,
    /// Triangle list.
    pub indices: Vec<u32>,
    /// Base colour factor (linear).
    pub base_color: Rgba,
    /// Base colour texture, multiplied by the factor.
    pub texture: Option<Arc<TextureData>>,
}

impl MeshData {
    /// A fresh id for a new mesh.
    pub fn next_id() -> u64 {
        static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);
        NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
    }
}

/// A mesh drawn with a pose.
#[derive(Clone, Debug, PartialEq)]
pub struct SkinnedInstance {
    /// The triangles.
    pub mesh: Arc<MeshData>,
    /// Per joint, `world_from_joint * joint_from_bind`: maps a bind-pose vertex to the world.
    pub joint_matrices: Vec<Mat4>,
    /// World position of each joint, m (for framing and drawing the skeleton).
    pub joint_positions: Vec<Vec3>,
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
