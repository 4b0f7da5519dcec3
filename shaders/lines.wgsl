// Lines and dots of constant screen width, anti-aliased: each segment is a screen-space quad around it, and the
// fragment's distance to the segment in pixels gives its coverage (round caps; a zero-length segment is a dot).
// Loaded after common.wgsl, which declares `camera`.

struct Segment {
    // xyz: start (m), w: width (px)
    @location(0) start_width: vec4<f32>,
    // xyz: end (m)
    @location(1) end: vec4<f32>,
    @location(2) color: vec4<f32>,
};

struct VsOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) @interpolate(flat) a_px: vec2<f32>,
    @location(1) @interpolate(flat) b_px: vec2<f32>,
    @location(2) @interpolate(flat) half_width_px: f32,
    @location(3) @interpolate(flat) color: vec4<f32>,
};

// Framebuffer pixel coordinates (y down) of a clip-space point.
fn to_pixels(c: vec4<f32>) -> vec2<f32> {
    let ndc = c.xy / c.w;
    return vec2<f32>((ndc.x * 0.5 + 0.5) * camera.viewport.x, (0.5 - ndc.y * 0.5) * camera.viewport.y);
}

// Moves a point towards the eye by `px` pixels' worth of world size at its distance, so a wide line or dot lying on
// a surface is not cut by that surface's depth across its screen-space quad.
fn towards_eye(p: vec3<f32>, px: f32) -> vec3<f32> {
    let to_eye = camera.eye.xyz - p;
    let d = length(to_eye);
    let metres_per_px = 2.0 * d * camera.eye.w * camera.viewport.w;
    return p + to_eye / max(d, 1e-6) * min(px * metres_per_px, 0.5 * d);
}

@vertex
fn vs_main(@builtin(vertex_index) index: u32, seg: Segment) -> VsOut {
    let pull = 2.0 * (0.5 * seg.start_width.w + 1.0);
    var a = camera.clip_from_world * vec4<f32>(towards_eye(seg.start_width.xyz, pull), 1.0);
    var b = camera.clip_from_world * vec4<f32>(towards_eye(seg.end.xyz, pull), 1.0);
    var out: VsOut;
    // Clip against the near plane (z = 0 in wgpu's clip space) so a segment passing behind the eye stays sane.
    if (a.z < 0.0 && b.z < 0.0) {
        out.clip = vec4<f32>(2.0, 2.0, 2.0, 1.0);
        return out;
    }
    if (a.z < 0.0) {
        a = mix(a, b, a.z / (a.z - b.z));
    }
    if (b.z < 0.0) {
        b = mix(b, a, b.z / (b.z - a.z));
    }
    let pa = to_pixels(a);
    let pb = to_pixels(b);
    let half_width = 0.5 * seg.start_width.w;
    let reach = half_width + 1.0;
    let along = pb - pa;
    let len = length(along);
    var dir = vec2<f32>(1.0, 0.0);
    if (len > 1e-4) {
        dir = along / len;
    }
    let normal = vec2<f32>(-dir.y, dir.x);
    // Corners: (end 0 or 1, side -1 or +1), two triangles.
    var ends = array<f32, 6>(0.0, 1.0, 1.0, 0.0, 1.0, 0.0);
    var sides = array<f32, 6>(-1.0, -1.0, 1.0, -1.0, 1.0, 1.0);
    let e = ends[index];
    let s = sides[index];
    var p = pa - dir * reach;
    var c = a;
    if (e > 0.5) {
        p = pb + dir * reach;
        c = b;
    }
    p = p + normal * s * reach;
    let ndc = vec2<f32>(p.x / camera.viewport.x * 2.0 - 1.0, 1.0 - p.y / camera.viewport.y * 2.0);
    out.clip = vec4<f32>(ndc * c.w, c.z, c.w);
    out.a_px = pa;
    out.b_px = pb;
    out.half_width_px = half_width;
    out.color = seg.color;
    return out;
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4<f32> {
    let p = in.clip.xy;
    let ab = in.b_px - in.a_px;
    let t = clamp(dot(p - in.a_px, ab) / max(dot(ab, ab), 1e-6), 0.0, 1.0);
    let d = distance(p, in.a_px + ab * t);
    let coverage = clamp(in.half_width_px + 0.5 - d, 0.0, 1.0);
    if (coverage <= 0.0) {
        discard;
    }
    return vec4<f32>(in.color.rgb, in.color.a * coverage);
}
