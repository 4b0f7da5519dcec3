// Ground: a large plane with a metre grid that fades with distance, soft blob shadows, and a horizon that melts into
// the sky colour.
// Loaded after common.wgsl, which declares `camera`.

struct Ground {
    color: vec4<f32>,
    line_color: vec4<f32>,
    sky: vec4<f32>,
    // x: grid spacing (m), y: grid fade distance (m), z: shadow count, w: half extent of the plane (m)
    params: vec4<f32>,
    // xy: centre of the plane on the ground (x, z)
    center: vec4<f32>,
    // xy: centre (x, z), z: radius (m), w: strength
    shadows: array<vec4<f32>, 16>,
};

@group(1) @binding(0) var<uniform> ground: Ground;

struct VsOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) index: u32) -> VsOut {
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0),
    );
    let c = corners[index] * ground.params.w + ground.center.xy;
    var out: VsOut;
    out.world = vec3<f32>(c.x, 0.0, c.y);
    out.clip = camera.clip_from_world * vec4<f32>(out.world, 1.0);
    return out;
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4<f32> {
    let cell = in.world.xz / ground.params.x;
    let width = max(fwidth(cell), vec2<f32>(1e-5));
    // Distance to the nearest grid line, in pixels; a line is about one pixel wide at any distance.
    let to_line = abs(fract(cell - 0.5) - 0.5) / width;
    var line = 1.0 - min(min(to_line.x, to_line.y), 1.0);
    // Where cells shrink below a few pixels the grid would alias: fade it out first.
    line = line * (1.0 - smoothstep(0.15, 0.5, max(width.x, width.y)));
    let dist = distance(in.world, camera.eye.xyz);
    line = line * (1.0 - smoothstep(0.4 * ground.params.y, ground.params.y, dist));
    var color = mix(ground.color.rgb, ground.line_color.rgb, line);
    var shade = 1.0;
    let count = u32(ground.params.z);
    for (var k = 0u; k < count; k = k + 1u) {
        let s = ground.shadows[k];
        let d = distance(in.world.xz, s.xy) / max(s.z, 1e-4);
        shade = shade * (1.0 - s.w * (1.0 - smoothstep(0.0, 1.0, d)));
    }
    color = color * shade;
    let horizon = smoothstep(0.5 * ground.params.w, 0.95 * ground.params.w, dist);
    return vec4<f32>(mix(color, ground.sky.rgb, horizon), 1.0);
}
