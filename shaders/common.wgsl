// Shared by every pipeline: each shader is this file followed by its own (`wgsl!` in src/render/pipelines/mod.rs),
// so the camera has one declaration to keep in step with `CameraUniform` in src/render/gpu_data.rs.

struct Camera {
    clip_from_world: mat4x4<f32>,
    // xyz: eye (m), w: tan(vertical fov / 2)
    eye: vec4<f32>,
    // width, height, 1/width, 1/height (px)
    viewport: vec4<f32>,
    // xyz: unit direction towards the light, w: ambient share
    light: vec4<f32>,
};

// The renderer binds the camera at group 0 of every pipeline layout.
@group(0) @binding(0) var<uniform> camera: Camera;

