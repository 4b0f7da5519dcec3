// Footprints: foot-shaped marks on the ground from a signed distance field (heel, ball, outer midfoot and toes),
// oriented by yaw, mirrored for the right foot, anti-aliased; the current step's drawn solid, ringed dark outside
// and light inside, so it reads on the ground, on the path and on the other prints. A running step's print is the
// forefoot alone (ball and toes), as a runner lands, so a run reads apart from a walk on the ground.
// Loaded after common.wgsl, which declares `camera`.

struct Footprint {
    // x, z: ankle on the ground (m), z: yaw (rad), w: +1 left foot, -1 right foot
    @location(0) place: vec4<f32>,
    @location(1) color: vec4<f32>,
    // x: 1 when highlighted, y: 1 for a running step's print
    @location(2) flags: vec4<f32>,
};

struct VsOut {
    @builtin(position) clip: vec4<f32>,
    // Foot coordinates (m): x from the ankle towards the toes, y towards the little toe.
    @location(0) local: vec2<f32>,
    @location(1) @interpolate(flat) color: vec4<f32>,
    @location(2) @interpolate(flat) highlight: f32,
    @location(3) @interpolate(flat) running: f32,
};

// The quad covering the print and a highlight's outline, in foot coordinates (m).
const HEEL_X: f32 = -0.105;
const TOE_X: f32 = 0.215;
const HALF_W: f32 = 0.08;
const LIFT_M: f32 = 0.004;
// A highlighted print's dark outline outside it and light rim inside it (m), and their colours (linear).
const OUTLINE_M: f32 = 0.014;
const RIM_M: f32 = 0.009;
const OUTLINE_COLOR: vec3<f32> = vec3<f32>(0.008, 0.008, 0.012);
const RIM_COLOR: vec3<f32> = vec3<f32>(1.0, 0.85, 0.2);

@vertex
fn vs_main(@builtin(vertex_index) index: u32, fp: Footprint) -> VsOut {
    var xs = array<f32, 6>(HEEL_X, TOE_X, TOE_X, HEEL_X, TOE_X, HEEL_X);
    var ys = array<f32, 6>(-HALF_W, -HALF_W, HALF_W, -HALF_W, HALF_W, HALF_W);
    let local = vec2<f32>(xs[index], ys[index]);
    let c = cos(fp.place.z);
    let s = sin(fp.place.z);
    // Yaw turns +x towards -z; the foot's outer side is its left for a left foot (-z when facing +x).
    let side = local.y * fp.place.w;
    let ground = fp.place.xy + vec2<f32>(c * local.x - s * side, -s * local.x - c * side);
    var out: VsOut;
    out.clip = camera.clip_from_world * vec4<f32>(ground.x, LIFT_M, ground.y, 1.0);
    out.local = local;
    out.color = fp.color;
    out.highlight = fp.flags.x;
    out.running = fp.flags.y;
    return out;
}

fn ellipse(p: vec2<f32>, centre: vec2<f32>, radii: vec2<f32>) -> f32 {
    let q = (p - centre) / radii;
    return (length(q) - 1.0) * min(radii.x, radii.y);
}

fn capsule(p: vec2<f32>, a: vec2<f32>, b: vec2<f32>, r: f32) -> f32 {
    let ab = b - a;
    let t = clamp(dot(p - a, ab) / dot(ab, ab), 0.0, 1.0);
    return distance(p, a + ab * t) - r;
}

fn foot(p: vec2<f32>, running: bool) -> f32 {
    let heel = ellipse(p, vec2<f32>(-0.035, 0.004), vec2<f32>(0.05, 0.034));
    let ball = ellipse(p, vec2<f32>(0.1, -0.004), vec2<f32>(0.05, 0.045));
    let midfoot = capsule(p, vec2<f32>(-0.02, 0.012), vec2<f32>(0.09, 0.012), 0.026);
    var d = min(min(heel, ball), midfoot);
    if (running) {
        // The ball, and the outer midfoot only up to it: no heel.
        d = min(ball, capsule(p, vec2<f32>(0.055, 0.012), vec2<f32>(0.09, 0.012), 0.026));
    }
    // Toes, big toe on the inner side (negative y).
    d = min(d, ellipse(p, vec2<f32>(0.17, -0.03), vec2<f32>(0.024, 0.018)));
    d = min(d, length(p - vec2<f32>(0.162, 0.0)) - 0.012);
    d = min(d, length(p - vec2<f32>(0.154, 0.02)) - 0.011);
    d = min(d, length(p - vec2<f32>(0.143, 0.037)) - 0.01);
    d = min(d, length(p - vec2<f32>(0.128, 0.051)) - 0.009);
    return d;
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4<f32> {
    let d = foot(in.local, in.running > 0.5);
    let aa = max(fwidth(d), 1e-5);
    let inside = clamp(0.5 - d / aa, 0.0, 1.0);
    if (in.highlight <= 0.5) {
        if (inside <= 0.0) {
            discard;
        }
        return vec4<f32>(in.color.rgb, in.color.a * inside);
    }
    let coverage = clamp(0.5 - (d - OUTLINE_M) / aa, 0.0, 1.0);
    if (coverage <= 0.0) {
        discard;
    }
    let rim = clamp(0.5 - (-d - RIM_M) / aa, 0.0, 1.0);
    let print = mix(in.color.rgb, RIM_COLOR, rim);
    return vec4<f32>(mix(OUTLINE_COLOR, print, inside), coverage);
}
