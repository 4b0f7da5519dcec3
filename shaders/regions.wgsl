// Filled ground shapes: flat triangles in one colour each, blended over the ground (keep-out ground, stones).
// Loaded after common.wgsl, which declares `camera`.

struct VsIn {
    // xyz: position (m)
    @location(0) position: vec4<f32>,
    @location(1) color: vec4<f32>,
};

struct VsOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) @interpolate(flat) color: vec4<f32>,
};

@vertex
fn vs_main(v: VsIn) -> VsOut {
    var out: VsOut;
    out.clip = camera.clip_from_world * vec4<f32>(v.position.xyz, 1.0);
    out.color = v.color;
    return out;
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4<f32> {
    return in.color;
}
