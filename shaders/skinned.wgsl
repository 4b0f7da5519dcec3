// Skinned meshes: linear blend skinning in the vertex shader from a storage buffer of joint matrices, base colour
// factor times texture, one directional light plus ambient.
// Loaded after common.wgsl, which declares `camera`.

struct Material {
    base_color: vec4<f32>,
    // x: 1 when the texture is used
    flags: vec4<u32>,
};

@group(1) @binding(0) var<uniform> material: Material;
@group(1) @binding(1) var base_texture: texture_2d<f32>;
@group(1) @binding(2) var base_sampler: sampler;
@group(2) @binding(0) var<storage, read> joints: array<mat4x4<f32>>;

struct VsIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(3) joint_index: vec4<u32>,
    @location(4) weight: vec4<f32>,
};

struct VsOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal: vec3<f32>,
    @location(1) uv: vec2<f32>,
};

@vertex
fn vs_main(v: VsIn) -> VsOut {
    let skin = joints[v.joint_index.x] * v.weight.x
        + joints[v.joint_index.y] * v.weight.y
        + joints[v.joint_index.z] * v.weight.z
        + joints[v.joint_index.w] * v.weight.w;
    let world = skin * vec4<f32>(v.position, 1.0);
    var out: VsOut;
    out.clip = camera.clip_from_world * world;
    // Rigs scale uniformly, so the skin matrix itself carries normals.
    out.normal = (skin * vec4<f32>(v.normal, 0.0)).xyz;
    out.uv = v.uv;
    return out;
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4<f32> {
    var base = material.base_color;
    if (material.flags.x == 1u) {
        base = base * textureSample(base_texture, base_sampler, in.uv);
    }
    let n = normalize(in.normal);
    let lambert = max(dot(n, camera.light.xyz), 0.0);
    // A little light from below keeps the shadowed side readable.
    let fill = 0.25 * max(-n.y, 0.0);
    let ambient = camera.light.w;
    let shade = ambient + (1.0 - ambient) * lambert + fill * ambient;
    return vec4<f32>(base.rgb * shade, 1.0);
}
