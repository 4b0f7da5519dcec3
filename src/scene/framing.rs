//! The camera rules of `render`, in one place: the hero shot (a fixed camera showing the character large, in a
//! three-quarter view, with the whole walk in view or, where the walk is too long for that, the part of it around
//! the character with the rest fading out) and the follow shot (the whole body with room round it, and the path
//! ahead). Pure math over world points, so the rules are unit tested here and measured in rendered pictures by the
//! integration tests.

use glam::{Vec2, Vec3};

use super::GroundFade;
use super::camera::OrbitCamera;
use crate::motion::ground::{dir_of, yaw_of};

/// Least height of the character in a hero shot, as a share of the picture's height: about a hundred pixels in a
/// 960×540 picture, where CesiumMan's head and arms can be told apart.
pub const MIN_BODY_SHARE: f32 = 0.2;
/// Least size of a footprint in a hero shot (the square root of its area in the picture), as a share of the
/// picture's height: 8.6 pixels in a 960×540 picture, a print some 20 pixels long, where a foot's heel and toes can
/// be told apart.
pub const MIN_PRINT_SHARE: f32 = 0.016;
/// A hero shot is scored by its smallest footprint's size up to this share (16 pixels at 960×540).
pub const ENOUGH_PRINT_SHARE: f32 = 0.03;
/// A hero shot is scored by the character's height up to this share; past it a bigger character only hides more
/// of the walk.
pub const ENOUGH_BODY_SHARE: f32 = 0.45;
/// Height a hero shot too long for one view aims the character at: the window round the character shrinks until
/// the character is this tall.
pub const WINDOW_BODY_SHARE: f32 = 0.3;
/// Share of the picture's size every point of a hero shot keeps from its edges.
pub const HERO_MARGIN: f32 = 0.05;
/// Share of the picture's height the character's head and feet keep from its edges in a follow shot.
pub const FOLLOW_MARGIN: f32 = 0.1;
/// Slack a follow shot frames its subject with on top of [`FOLLOW_MARGIN`]: the camera rides a smoothed track, and
/// the body sways and surges round it by up to 0.2 m.
pub const FOLLOW_SLACK: f32 = 0.06;
/// Radius of the ground round the character a follow shot keeps in view, m: the next two seconds or so of the path
/// at walking pace, whichever way it turns.
pub const FOLLOW_GROUND_M: f32 = 2.0;
/// Width of the band over which a long walk's marks fade out beyond the window round the character, m.
pub const FADE_M: f32 = 1.5;
/// The views a hero shot tries: the eye's bearing from the character's facing, deg (front quarters first, then
/// rear quarters), the camera's elevation, deg, and its vertical field of view, deg. A narrower lens, further
/// away, flattens the perspective, so the far end of a long path is not drawn much smaller than the near.
const QUARTERS_DEG: [f32; 12] = [45.0, -45.0, 35.0, -35.0, 55.0, -55.0, 135.0, -135.0, 145.0, -145.0, 125.0, -125.0];
const PITCHES_DEG: [f32; 6] = [28.0, 22.0, 34.0, 40.0, 48.0, 56.0];
const LENSES_DEG: [f32; 3] = [40.0, 30.0, 22.0];
/// Follow shots look from the front quarter, a little lower than hero shots.
const FOLLOW_QUARTER_DEG: f32 = 40.0;
const FOLLOW_PITCH_DEG: f32 = 20.0;
const FOLLOW_LENS_DEG: f32 = 40.0;
/// Points a body is thinned to for framing (its extremes along each axis always kept).
pub const BODY_POINTS: usize = 160;

/// What a picture, or every picture of a sequence, has to show.
#[derive(Clone, Debug, Default)]
pub struct Subject {
    /// The character's points (its skinned mesh) at each moment shown: one for a frame, samples over a sequence.
    pub bodies: Vec<Vec<Vec3>>,
    /// The moment the camera is framed at (a single frame's, a sequence's first), an index into `bodies`.
    pub key: usize,
    /// The ground direction of the view's three quarters: where the character faces at the key moment, or where
    /// a sequence's walk goes.
    pub facing: Vec2,
    /// Marks on the ground to keep in view: the path, the footprints' outlines, what the path asks.
    pub ground: Vec<Vec3>,
    /// The footprints' outlines (four corners each, on the ground), each to be seen large enough to read.
    pub prints: Vec<[Vec3; 4]>,
}

/// A camera and what goes with it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Framing {
    /// The camera.
    pub camera: OrbitCamera,
    /// Where the walk was too long for one view: the window round the character, beyond which marks fade out.
    pub fade: Option<GroundFade>,
    /// True when a sequence cannot be seen whole from one place, so the camera (and its fade) must travel with the
    /// character, framed as at the key moment.
    pub travels: bool,
    /// The character's least height over the subject's bodies, as a share of the picture's height.
    pub body_share: f32,
}

/// The character's vertical extent in the picture, as a share of its height, and its bounds in normalised device
/// coordinates (x, y in −1..1, y up): lower corner, upper corner.
pub fn body_extent(camera: &OrbitCamera, body: &[Vec3], aspect: f32) -> Option<(f32, Vec2, Vec2)> {
    let m = camera.clip_from_world(aspect);
    let mut bounds: Option<(Vec2, Vec2)> = None;
    for p in body {
        let clip = m * p.extend(1.0);
        if clip.w <= 0.0 {
            return None;
        }
        let ndc = Vec2::new(clip.x, clip.y) / clip.w;
        bounds = Some(bounds.map_or((ndc, ndc), |(lo, hi)| (lo.min(ndc), hi.max(ndc))));
    }
    bounds.map(|(lo, hi)| (0.5 * (hi.y - lo.y), lo, hi))
}

/// A body thinned to [`BODY_POINTS`] points for framing, its extremes along each axis kept (the top of the head,
/// the lowest toe).
pub fn thin_body(points: &[Vec3]) -> Vec<Vec3> {
    let stride = points.len().div_ceil(BODY_POINTS).max(1);
    let mut out: Vec<Vec3> = points.iter().step_by(stride).copied().filter(|p| p.is_finite()).collect();
    for axis in 0..3 {
        let key = |p: &&Vec3| p[axis];
        let finite = points.iter().filter(|p| p.is_finite());
        out.extend(finite.clone().min_by(|a, b| key(a).total_cmp(&key(b))).copied());
        out.extend(finite.max_by(|a, b| key(a).total_cmp(&key(b))).copied());
    }
    out
}

/// A view from `quarter_deg` round from `facing` and `pitch_deg` up, framed on `points` within `half_extent`.
fn view(
    facing: Vec2,
    [quarter_deg, pitch_deg, lens_deg]: [f32; 3],
    points: &[Vec3],
    aspect: f32,
    half_extent: Vec2,
) -> OrbitCamera {
    let yaw = yaw_of(facing) + quarter_deg.to_radians();
    let mut camera = OrbitCamera::new(Vec3::ZERO, yaw, pitch_deg.to_radians(), 5.0);
    camera.fov_y = lens_deg.to_radians();
    camera.frame_within(points, aspect, half_extent);
    camera
}

/// The size of the smallest of `prints` as seen by `camera`: the square root of its outline's area in the picture,
/// as a share of the picture's height; infinite with none, 0 with one behind the eye. A print seen end-on is as
/// hard to read as a small one, so the area, not the length, decides.
pub fn least_print_share(camera: &OrbitCamera, prints: &[[Vec3; 4]], aspect: f32) -> f32 {
    let m = camera.clip_from_world(aspect);
    prints
        .iter()
        .map(|corners| {
            let mut ndc = [Vec2::ZERO; 4];
            for (out, p) in ndc.iter_mut().zip(corners) {
                let clip = m * p.extend(1.0);
                if clip.w <= 0.0 {
                    return 0.0;
                }
                *out = Vec2::new(clip.x * aspect, clip.y) / clip.w;
            }
            // The quad's area from its diagonals; NDC spans 2 per picture height.
            let area = 0.5 * (ndc[2] - ndc[0]).perp_dot(ndc[3] - ndc[1]).abs();
            0.5 * area.sqrt()
        })
        .fold(f32::INFINITY, f32::min)
}

/// The character's least height over `bodies` as seen by `camera`, share of the picture's height (0 for a body
/// behind the eye).
fn least_share(camera: &OrbitCamera, bodies: &[Vec<Vec3>], aspect: f32) -> f32 {
    bodies.iter().map(|b| body_extent(camera, b, aspect).map_or(0.0, |e| e.0)).fold(f32::INFINITY, f32::min)
}

/// The best of the hero views of `bodies`, `ground` and `prints` round `facing`, with the character's least share:
/// of those that show the character at least [`MIN_BODY_SHARE`] tall and every footprint readable
/// ([`MIN_PRINT_SHARE`]), or of all where none does, the one with the best sum of the character's height and the
/// smallest print's size, each as a share of what is enough ([`ENOUGH_BODY_SHARE`], [`ENOUGH_PRINT_SHARE`]); front
/// quarters and a bearing of 45° preferred.
fn best_view(
    facing: Vec2,
    bodies: &[Vec<Vec3>],
    ground: &[Vec3],
    prints: &[[Vec3; 4]],
    aspect: f32,
) -> (OrbitCamera, f32) {
    let points: Vec<Vec3> = ground.iter().chain(bodies.iter().flatten()).copied().collect();
    let half = Vec2::splat(1.0 - 2.0 * HERO_MARGIN);
    let mut best: Option<(bool, f32, OrbitCamera, f32)> = None;
    let views = QUARTERS_DEG.iter().flat_map(|&q| PITCHES_DEG.iter().flat_map(move |&p| LENSES_DEG.map(|l| [q, p, l])));
    for angles in views {
        let camera = view(facing, angles, &points, aspect, half);
        let share = least_share(&camera, bodies, aspect);
        let print = least_print_share(&camera, prints, aspect);
        let good = share >= MIN_BODY_SHARE + 0.01 && print >= MIN_PRINT_SHARE;
        // A front quarter shows the face; a rear one is taken only where it shows the walk much better.
        let quarter = angles[0];
        let front = if quarter.abs() < 90.0 { 1.1 } else { 1.0 };
        let bearing = 1.0 - 0.002 * (quarter.abs() % 90.0 - 45.0).abs();
        let seen = (share / ENOUGH_BODY_SHARE).min(1.0) + (print / ENOUGH_PRINT_SHARE).min(1.0);
        let score = seen * front * bearing;
        if best.is_none_or(|(g, s, _, _)| (good, score) > (g, s)) {
            best = Some((good, score, camera, share));
        }
    }
    best.map_or((OrbitCamera::default(), 0.0), |(_, _, c, share)| (c, share))
}

/// The hero shot of `subject`: every body and every ground mark in view with the character at least
/// [`MIN_BODY_SHARE`] of the picture's height, where one view can; else the key body with the ground within the
/// widest window round it that leaves the character [`WINDOW_BODY_SHARE`] tall, the marks beyond fading out.
pub fn hero(subject: &Subject, aspect: f32) -> Framing {
    let bodies: Vec<Vec<Vec3>> = subject.bodies.iter().map(|b| thin_body(b)).collect();
    let facing = if subject.facing.length_squared() > 0.0 { subject.facing.normalize() } else { Vec2::X };
    let (camera, share) = best_view(facing, &bodies, &subject.ground, &subject.prints, aspect);
    if share >= MIN_BODY_SHARE + 0.01 || bodies.is_empty() {
        return Framing { camera, fade: None, travels: false, body_share: share };
    }
    let key = &bodies[subject.key.min(bodies.len() - 1)];
    let n = key.len().max(1) as f32;
    let centre = key.iter().map(|p| Vec2::new(p.x, p.z)).sum::<Vec2>() / n;
    let near = |p: &Vec3, radius_m: f32| Vec2::new(p.x, p.z).distance(centre) <= radius_m;
    let within = |radius_m: f32| -> (Vec<Vec3>, Vec<[Vec3; 4]>) {
        let ground = subject.ground.iter().copied().filter(|p| near(p, radius_m)).collect();
        let prints = subject.prints.iter().copied().filter(|c| c.iter().all(|p| near(p, radius_m))).collect();
        (ground, prints)
    };
    let windowed = |radius_m: f32| {
        let (ground, prints) = within(radius_m);
        best_view(facing, std::slice::from_ref(key), &ground, &prints, aspect)
    };
    // The widest window that keeps the character tall enough: bisected between a stride round it and the whole walk
    // (eight halvings: to a 256th of the walk's reach).
    let reach = subject.ground.iter().map(|p| Vec2::new(p.x, p.z).distance(centre)).fold(1.0, f32::max);
    let (mut lo, mut hi) = (1.0f32, reach);
    for _ in 0..8 {
        let mid = 0.5 * (lo + hi);
        if windowed(mid).1 >= WINDOW_BODY_SHARE { lo = mid } else { hi = mid }
    }
    let (camera, share) = windowed(lo);
    let fade = GroundFade { centre, inner_m: lo, outer_m: lo + FADE_M };
    Framing { camera, fade: Some(fade), travels: bodies.len() > 1, body_share: share }
}

/// The follow shot of a character whose points are `body`, facing `facing`: seen from its front quarter, the whole
/// body within [`FOLLOW_MARGIN`] and [`FOLLOW_SLACK`] of the picture's top and bottom, and the ground within
/// [`FOLLOW_GROUND_M`] of it in view.
pub fn follow(body: &[Vec3], facing: Vec2, aspect: f32) -> Framing {
    let body = thin_body(body);
    let n = body.len().max(1) as f32;
    let centre = body.iter().map(|p| Vec2::new(p.x, p.z)).sum::<Vec2>() / n;
    let mut points = body.clone();
    points.extend((0..24).map(|k| {
        let p = centre + dir_of(k as f32 / 24.0 * std::f32::consts::TAU) * FOLLOW_GROUND_M;
        Vec3::new(p.x, 0.0, p.y)
    }));
    let facing = if facing.length_squared() > 0.0 { facing.normalize() } else { Vec2::X };
    let half = Vec2::new(1.0 - 2.0 * HERO_MARGIN, 1.0 - 2.0 * (FOLLOW_MARGIN + FOLLOW_SLACK));
    let camera = view(facing, [FOLLOW_QUARTER_DEG, FOLLOW_PITCH_DEG, FOLLOW_LENS_DEG], &points, aspect, half);
    let share = least_share(&camera, std::slice::from_ref(&body), aspect);
    Framing { camera, fade: None, travels: true, body_share: share }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A stand-in character 1.8 m tall and 0.5 m wide at `(x, z)` on the ground.
    fn body_at(x: f32, z: f32) -> Vec<Vec3> {
        let mut out = Vec::new();
        for k in 0..=18 {
            let y = k as f32 * 0.1;
            for (dx, dz) in [(-0.25, 0.0), (0.25, 0.0), (0.0, -0.15), (0.0, 0.15)] {
                out.push(Vec3::new(x + dx, y, z + dz));
            }
        }
        out
    }

    fn line(length_m: f32) -> Vec<Vec3> {
        // A point every 0.25 m: enough to frame on, few enough for a quick debug-build test.
        (0..=(length_m * 4.0) as usize).map(|i| Vec3::new(i as f32 * 0.25, 0.0, 0.0)).collect()
    }

    fn in_view(camera: &OrbitCamera, points: &[Vec3], aspect: f32, half: f32) -> bool {
        let m = camera.clip_from_world(aspect);
        points.iter().all(|p| {
            let c = m * p.extend(1.0);
            c.w > 0.0 && (c.x / c.w).abs() <= half + 1e-3 && (c.y / c.w).abs() <= half + 1e-3
        })
    }

    #[test]
    fn a_ten_metre_walk_is_seen_whole_with_the_character_a_fifth_of_the_picture_tall_all_along() {
        let aspect = 16.0 / 9.0;
        let bodies: Vec<Vec<Vec3>> = (0..=10).map(|x| body_at(x as f32, 0.0)).collect();
        let subject = Subject { bodies: bodies.clone(), facing: Vec2::X, ground: line(10.0), ..Subject::default() };
        let framing = hero(&subject, aspect);
        assert!(framing.fade.is_none() && !framing.travels, "{framing:?}");
        assert!(framing.body_share >= MIN_BODY_SHARE, "{}", framing.body_share);
        assert!(in_view(&framing.camera, &line(10.0), aspect, 1.0 - 2.0 * HERO_MARGIN));
        for b in &bodies {
            assert!(in_view(&framing.camera, b, aspect, 1.0 - 2.0 * HERO_MARGIN));
        }
        // A three-quarter view: the eye 25-65° round from the walk's direction, in front or behind.
        let bearing = (framing.camera.yaw.to_degrees().rem_euclid(360.0) + 360.0) % 360.0;
        let off = bearing.min(360.0 - bearing) % 180.0;
        let off = off.min(180.0 - off);
        assert!((25.0..=65.0).contains(&off), "bearing {bearing} deg");
    }

    #[test]
    fn a_long_walk_is_windowed_round_the_character_and_fades_beyond() {
        let aspect = 16.0 / 9.0;
        let ground = line(60.0);
        let bodies = vec![body_at(30.0, 0.0)];
        let subject = Subject { bodies, facing: Vec2::X, ground: ground.clone(), ..Subject::default() };
        let framing = hero(&subject, aspect);
        let fade = framing.fade.expect("windowed");
        assert!(framing.body_share >= WINDOW_BODY_SHARE - 0.01, "{}", framing.body_share);
        assert!(fade.inner_m > 1.0 && fade.inner_m < 30.0 && fade.centre.distance(Vec2::new(30.0, 0.0)) < 0.1);
        assert!(!in_view(&framing.camera, &ground, aspect, 1.0), "the whole walk does not fit");
        let near: Vec<Vec3> = ground.iter().copied().filter(|p| (p.x - 30.0).abs() <= fade.inner_m).collect();
        assert!(in_view(&framing.camera, &near, aspect, 1.0 - 2.0 * HERO_MARGIN), "the window is in view");
        // A sequence over that walk cannot be framed from one place: the camera travels.
        let walk = Subject { bodies: (0..=6).map(|k| body_at(10.0 * k as f32, 0.0)).collect(), ..subject };
        assert!(hero(&walk, aspect).travels);
    }

    #[test]
    fn a_follow_shot_keeps_the_body_clear_of_the_edges_and_the_ground_round_it_in_view() {
        for aspect in [16.0 / 9.0, 1.0, 0.6] {
            let body = body_at(3.0, -2.0);
            let framing = follow(&body, Vec2::new(0.0, 1.0), aspect);
            let (share, lo, hi) = body_extent(&framing.camera, &body, aspect).expect("in front");
            let limit = 1.0 - 2.0 * FOLLOW_MARGIN;
            assert!(lo.y >= -limit && hi.y <= limit, "aspect {aspect}: body from {} to {}", lo.y, hi.y);
            // A portrait picture is narrow for the ground round the body, so the body is smaller there.
            let least = if aspect >= 1.0 { 0.3 } else { 0.2 };
            assert!(share > least, "aspect {aspect}: body {share} of the height");
            let ring: Vec<Vec3> = (0..8)
                .map(|k| {
                    let p = Vec2::new(3.0, -2.0) + dir_of(k as f32 * 0.785) * (FOLLOW_GROUND_M - 0.1);
                    Vec3::new(p.x, 0.0, p.y)
                })
                .collect();
            assert!(in_view(&framing.camera, &ring, aspect, 1.0), "aspect {aspect}: the ground round it");
        }
    }

    #[test]
    fn thinning_keeps_the_extremes() {
        let body = body_at(0.0, 0.0);
        let thin = thin_body(&body);
        assert!(thin.len() <= BODY_POINTS + 6);
        let top = thin.iter().map(|p| p.y).fold(f32::MIN, f32::max);
        assert!((top - 1.8).abs() < 1e-6);
    }
}
