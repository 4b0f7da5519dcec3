//! `#[repr(C)]` plain-data mirrors of the WGSL structs and vertex layouts; sizes are checked against naga's layout of
//! the shaders in `tests/it/shaders.rs`.

use bytemuck::{Pod, Zeroable};

/// Most blob shadows the ground shader takes.
pub use crate::scene::MAX_SHADOWS;

/// `Camera` in `shaders/common.wgsl`, which every shader starts with.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct CameraUniform {
    /// Clip space from world space.
    pub clip_from_world: [[f32; 4]; 4],
    /// Eye position (xyz, m) and tan(vertical fov / 2) (w).
    pub eye: [f32; 4],
    /// Viewport width, height, 1/width, 1/height (px).
    pub viewport: [f32; 4],
    /// Unit direction towards the light (xyz) and ambient share (w).
    pub light: [f32; 4],
}

/// `Ground` in `ground.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct GroundUniform {
    /// Base colour (linear).
    pub color: [f32; 4],
    /// Grid line colour.
    pub line_color: [f32; 4],
    /// Sky colour the horizon fades into.
    pub sky: [f32; 4],
    /// Grid spacing (m), grid fade distance (m), shadow count, half extent of the plane (m).
    pub params: [f32; 4],
    /// Centre of the plane (x, z).
    pub center: [f32; 4],
    /// Blob shadows: centre x, z, radius (m), strength.
    pub shadows: [[f32; 4]; MAX_SHADOWS],
}

/// `Material` in `skinned.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct MaterialUniform {
    /// Base colour factor (linear).
    pub base_color: [f32; 4],
    /// x: 1 when the texture is used.
    pub flags: [u32; 4],
}

/// One instance of `Segment` in `lines.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct SegmentInstance {
    /// Start (xyz, m) and width (px).
    pub start_width: [f32; 4],
    /// End (xyz, m).
    pub end: [f32; 4],
    /// Colour (linear RGBA).
    pub color: [f32; 4],
}

/// One instance of `Footprint` in `footprints.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct FootprintInstance {
    /// Ankle x, z (m), yaw (rad), +1 left / −1 right.
    pub place: [f32; 4],
    /// Colour (linear RGBA).
    pub color: [f32; 4],
    /// x: 1 when highlighted, y: 1 for a running step's print (the forefoot).
    pub flags: [f32; 4],
}

/// One vertex of `VsIn` in `regions.wgsl`: a corner of a ground triangle.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct RegionVertex {
    /// Position (xyz, m; w unused).
    pub position: [f32; 4],
    /// Colour (linear RGBA).
    pub color: [f32; 4],
}

/// One vertex of `VsIn` in `skinned.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct SkinVertex {
    /// Bind-pose position (m).
    pub position: [f32; 3],
    /// Bind-pose normal.
    pub normal: [f32; 3],
    /// Texture coordinates.
    pub uv: [f32; 2],
    /// Joint indices.
    pub joints: [u32; 4],
    /// Joint weights.
    pub weights: [f32; 4],
}

impl SegmentInstance {
    /// Vertex attributes, in shader location order.
    pub const ATTRIBUTES: [wgpu::VertexAttribute; 3] =
        wgpu::vertex_attr_array![0 => Float32x4, 1 => Float32x4, 2 => Float32x4];
}

impl FootprintInstance {
    /// Vertex attributes, in shader location order.
    pub const ATTRIBUTES: [wgpu::VertexAttribute; 3] =
        wgpu::vertex_attr_array![0 => Float32x4, 1 => Float32x4, 2 => Float32x4];
}

impl RegionVertex {
    /// Vertex attributes, in shader location order.
    pub const ATTRIBUTES: [wgpu::VertexAttribute; 2] = wgpu::vertex_attr_array![0 => Float32x4, 1 => Float32x4];
}

impl SkinVertex {
    /// Vertex attributes, in shader location order.
    pub const ATTRIBUTES: [wgpu::VertexAttribute; 5] = wgpu::vertex_attr_array![
        0 => Float32x3, 1 => Float32x3, 2 => Float32x2, 3 => Uint32x4, 4 => Float32x4
    ];
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The stride a layout needs: the end of its last attribute.
    fn packed_size(attributes: &[wgpu::VertexAttribute]) -> u64 {
        attributes.iter().map(|a| a.offset + a.format.size()).max().unwrap_or(0)
    }

    #[test]
    fn vertex_structs_match_their_attribute_layouts() {
        assert_eq!(size_of::<SegmentInstance>() as u64, packed_size(&SegmentInstance::ATTRIBUTES));
        assert_eq!(size_of::<FootprintInstance>() as u64, packed_size(&FootprintInstance::ATTRIBUTES));
        assert_eq!(size_of::<RegionVertex>() as u64, packed_size(&RegionVertex::ATTRIBUTES));
        assert_eq!(size_of::<SkinVertex>() as u64, packed_size(&SkinVertex::ATTRIBUTES));
        assert_eq!(size_of::<SkinVertex>(), 64);
    }
}
