//! An orbit camera: pure math, so the viewer's controls and the headless renderer agree and are unit tested.
//!
//! The eye sits `distance_m` from `target`, at compass angle `yaw` (ground yaw convention: 0 looks from +X) and
//! elevation `pitch` above the ground plane. Matrices follow wgpu's clip space: depth 0..1, y up.

use glam::{Mat4, Vec2, Vec3};

use crate::motion::ground::dir_of;

/// Lowest elevation, rad: just above the ground, so the grid never degenerates to a line.
pub const MIN_PITCH: f32 = 0.03;
/// Highest elevation, rad: just short of straight down, where yaw would become undefined.
pub const MAX_PITCH: f32 = 1.53;
/// Closest the eye may come to the target, m.
pub const MIN_DISTANCE_M: f32 = 0.3;
/// Furthest, m.
pub const MAX_DISTANCE_M: f32 = 500.0;

/// An orbit camera around a target point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    /// The point looked at, m.
    pub target: Vec3,
    /// Direction from the target to the eye, as ground yaw, rad.
    pub yaw: f32,
    /// Elevation of the eye above the target's horizontal plane, rad.
    pub pitch: f32,
    /// Eye to target, m.
    pub distance_m: f32,
    /// Vertical field of view, rad.
    pub fov_y: f32,
    /// Sideways lens shift in normalised device coordinates (0: the target at the centre); a viewer with a side
    /// panel shifts the picture into the space beside it without the parallax a sideways camera move would add.
    pub shift_ndc_x: f32,
}

impl Default for OrbitCamera {
    fn default() -> Self {
        Self {
            target: Vec3::new(0.0, 0.9, 0.0),
            yaw: -0.9,
            pitch: 0.6,
            distance_m: 6.0,
            fov_y: 40f32.to_radians(),
            shift_ndc_x: 0.0,
        }
    }
}

impl OrbitCamera {
    /// A camera with yaw, pitch (rad) and distance (m) around `target`, clamped to the allowed ranges.
    pub fn new(target: Vec3, yaw: f32, pitch: f32, distance_m: f32) -> Self {
        let mut c = Self { target, yaw, pitch, distance_m, ..Self::default() };
        c.clamp();
        c
    }

    fn clamp(&mut self) {
        self.pitch = self.pitch.clamp(MIN_PITCH, MAX_PITCH);
        self.distance_m = self.distance_m.clamp(MIN_DISTANCE_M, MAX_DISTANCE_M);
    }

    /// Where the eye is, m.
    pub fn eye(&self) -> Vec3 {
        let flat = dir_of(self.yaw) * self.pitch.cos();
        self.target + Vec3::new(flat.x, self.pitch.sin(), flat.y) * self.distance_m
    }

    /// Turns around the target by `d_yaw` and tilts by `d_pitch` (rad); pitch stays within its limits.
    pub fn orbit(&mut self, d_yaw: f32, d_pitch: f32) {
        self.yaw += d_yaw;
        self.pitch += d_pitch;
        self.clamp();
    }

    /// Moves the target (and eye) in the view plane by a drag of `pixels` on a viewport `viewport_height_px`
    /// tall, so the point under the cursor follows it at the target's depth.
    pub fn pan(&mut self, pixels: Vec2, viewport_height_px: f32) {
        let metres_per_px = 2.0 * self.distance_m * (0.5 * self.fov_y).tan() / viewport_height_px.max(1.0);
        let forward = (self.target - self.eye()).normalize_or(Vec3::NEG_Z);
        let right = forward.cross(Vec3::Y).normalize_or(Vec3::X);
        let up = right.cross(forward);
        self.target += (-right * pixels.x + up * pixels.y) * metres_per_px;
    }

    /// Scales the distance by `factor` (below 1 moves closer), within its limits.
    pub fn zoom(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            self.distance_m *= factor;
            self.clamp();
        }
    }

    /// Near and far planes for the current distance, m: tight enough for depth precision at any zoom.
    pub fn depth_range_m(&self) -> (f32, f32) {
        let near = (self.distance_m * 0.01).clamp(0.02, 1.0);
        (near, (self.distance_m * 20.0).max(200.0))
    }

    /// View matrix: camera space from world space.
    pub fn view_from_world(&self) -> Mat4 {
        glam::camera::rh::view::look_at_mat4(self.eye(), self.target, Vec3::Y)
    }

    /// Projection matrix for a viewport of `aspect` width over height.
    pub fn clip_from_view(&self, aspect: f32) -> Mat4 {
        let (near, far) = self.depth_range_m();
        let projection = glam::camera::rh::proj::directx::perspective(self.fov_y, aspect.max(1e-3), near, far);
        Mat4::from_translation(Vec3::new(self.shift_ndc_x, 0.0, 0.0)) * projection
    }

    /// Clip space from world space.
    pub fn clip_from_world(&self, aspect: f32) -> Mat4 {
        self.clip_from_view(aspect) * self.view_from_world()
    }

    /// Keeps yaw and pitch and moves target and distance so every point is in view: the target goes to the centre
    /// of their bounds, and the distance is the least at which every point projects inside 92% of the viewport.
    pub fn frame_all(&mut self, points: &[Vec3], aspect: f32) {
        self.frame_within(points, aspect, Vec2::splat(0.92));
    }

    /// As [`OrbitCamera::frame_all`], every point within `half_extent` of the viewport's centre (in normalised
    /// device coordinates: 1 is the edge), each axis its own.
    pub fn frame_within(&mut self, points: &[Vec3], aspect: f32, half_extent: Vec2) {
        let finite: Vec<Vec3> = points.iter().copied().filter(|p| p.is_finite()).collect();
        let Some(&first) = finite.first() else { return };
        let (lo, hi) = finite.iter().fold((first, first), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
        self.target = 0.5 * (lo + hi);
        let fits = |c: &OrbitCamera| {
            let m = c.clip_from_world(aspect);
            finite.iter().all(|p| {
                let clip = m * p.extend(1.0);
                clip.w > 0.0
                    && clip.z >= 0.0
                    && (clip.x / clip.w).abs() <= half_extent.x
                    && (clip.y / clip.w).abs() <= half_extent.y
            })
        };
        // Fitting is monotone in distance for points around the target, so bisect on a log scale. Perspective makes
        // the near side of the bounds look bigger, so the picture is then re-centred on what is seen and refitted.
        for _ in 0..3 {
            let (mut near, mut far) = (MIN_DISTANCE_M.ln(), MAX_DISTANCE_M.ln());
            for _ in 0..40 {
                let mid = 0.5 * (near + far);
                let trial = OrbitCamera { distance_m: mid.exp(), ..*self };
                if fits(&trial) { far = mid } else { near = mid }
            }
            self.distance_m = far.exp();
            self.clamp();
            let m = self.clip_from_world(aspect);
            let ndc: Vec<Vec2> = finite.iter().map(|p| m.project_point3(*p).truncate()).collect();
            let (lo, hi) = ndc.iter().fold((Vec2::MAX, Vec2::MIN), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
            let centre = 0.5 * (lo + hi) - Vec2::new(self.shift_ndc_x, 0.0);
            if centre.length() < 0.01 {
                break;
            }
            let half_height_m = self.distance_m * (0.5 * self.fov_y).tan();
            let forward = (self.target - self.eye()).normalize_or(Vec3::NEG_Z);
            let right = forward.cross(Vec3::Y).normalize_or(Vec3::X);
            let up = right.cross(forward);
            self.target += (right * centre.x * aspect + up * centre.y) * half_height_m;
        }
    }

    /// The ray from the eye through a point of the viewport given in normalised device coordinates (x, y in −1..1,
    /// y up): origin and unit direction.
    pub fn ray(&self, ndc: Vec2, aspect: f32) -> (Vec3, Vec3) {
        let world_from_clip = self.clip_from_world(aspect).inverse();
        let near = world_from_clip.project_point3(Vec3::new(ndc.x, ndc.y, 0.0));
        let far = world_from_clip.project_point3(Vec3::new(ndc.x, ndc.y, 1.0));
        (near, (far - near).normalize_or(Vec3::NEG_Y))
    }

    /// Where the ray through `ndc` meets the ground plane (y = 0), if it does in front of the eye.
    pub fn ground_point(&self, ndc: Vec2, aspect: f32) -> Option<Vec2> {
        let (origin, dir) = self.ray(ndc, aspect);
        if dir.y >= -1e-6 {
            return None;
        }
        let t = -origin.y / dir.y;
        let p = origin + dir * t;
        Some(Vec2::new(p.x, p.z))
    }
}

/// Standard deviation of the Gaussian a follow camera smooths its subject's ground track with, s. The gait's longest
/// period is a stride (two steps, about 1.1 s), whose sideways sway of about 3 cm this leaves at 7%; the filter is
/// centred, so it does not lag on a steady walk, and it cuts a 2 m-radius turn at walking pace by under 5 cm.
pub const FOLLOW_SMOOTHING_S: f32 = 0.4;

/// A subject's ground track, low-pass filtered so that a camera following it neither sways nor bobs with the gait.
#[derive(Clone, Debug)]
pub struct FollowTrack {
    start_s: f32,
    fps: f32,
    raw: Vec<Vec2>,
    smooth: Vec<Vec2>,
    /// Samples of `smooth` before the first of `raw`.
    lead_in: usize,
}

impl FollowTrack {
    /// `positions` sampled at `fps` from time `start_s`: their ground (x, z) smoothed by a centred Gaussian of
    /// [`FOLLOW_SMOOTHING_S`]. Before the first sample and after the last the subject is taken to stand still, as a
    /// render shows it there, so the camera eases in and out of a walk that starts or stops at speed (leading or
    /// trailing it by up to 0.16 s of travel at those ends) instead of stopping dead.
    pub fn new(positions: &[Vec3], fps: f32, start_s: f32) -> Self {
        let raw: Vec<Vec2> = positions.iter().map(|p| Vec2::new(p.x, p.z)).collect();
        let fps = if fps.is_finite() && fps > 0.0 { fps } else { 1.0 };
        let sigma = (FOLLOW_SMOOTHING_S * fps).max(1e-3);
        let radius = (3.0 * sigma).ceil() as isize;
        let weights: Vec<f32> = (-radius..=radius).map(|j| (-0.5 * (j as f32 / sigma).powi(2)).exp()).collect();
        let total: f32 = weights.iter().sum();
        // The smoothed track runs a kernel radius past each end of the samples, where it settles on the still subject.
        let last = raw.len() as isize - 1;
        let smooth = if raw.is_empty() {
            Vec::new()
        } else {
            (-radius..=last + radius)
                .map(|i| {
                    let sum: Vec2 =
                        (-radius..=radius).zip(&weights).map(|(j, w)| raw[(i + j).clamp(0, last) as usize] * *w).sum();
                    sum / total
                })
                .collect()
        };
        let lead_in = radius as usize;
        Self { start_s, fps, raw, smooth, lead_in }
    }

    /// Samples `track`, whose sample `first` is at `start_s`, at time `t_s`: linearly between samples, held past the
    /// ends; None when it is empty.
    fn sample(&self, track: &[Vec2], first: usize, t_s: f32) -> Option<Vec2> {
        let last = track.len().checked_sub(1)?;
        let x = ((t_s - self.start_s) * self.fps + first as f32).clamp(0.0, last as f32);
        let x = if x.is_finite() { x } else { 0.0 };
        let i = (x.floor() as usize).min(last);
        Some(track[i].lerp(track[(i + 1).min(last)], x - i as f32))
    }

    /// The smoothed ground position at time `t_s`; None for an empty track.
    pub fn at(&self, t_s: f32) -> Option<Vec2> {
        self.sample(&self.smooth, self.lead_in, t_s)
    }

    /// `camera`, framed on the subject as it was at time `from_s`, carried along to time `t_s`: the same view, its
    /// target moved on the ground to keep its offset from the smoothed track (its height kept, so the gait's bob does
    /// not move it). The offset is taken from where the subject itself was when framed, so the smoothing's small
    /// lead at a walk's start is not carried through the whole walk.
    pub fn carry(&self, camera: &OrbitCamera, from_s: f32, t_s: f32) -> OrbitCamera {
        let (Some(framed), Some(to)) = (self.sample(&self.raw, 0, from_s), self.at(t_s)) else { return *camera };
        let d = to - framed;
        OrbitCamera { target: camera.target + Vec3::new(d.x, 0.0, d.y), ..*camera }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn project(c: &OrbitCamera, p: Vec3, aspect: f32) -> Vec3 {
        c.clip_from_world(aspect).project_point3(p)
    }

    #[test]
    fn target_is_at_the_centre_and_in_the_depth_range() {
        let c = OrbitCamera::new(Vec3::new(2.0, 0.5, -1.0), 0.7, 0.4, 5.0);
        let ndc = project(&c, c.target, 1.5);
        assert!(ndc.x.abs() < 1e-5 && ndc.y.abs() < 1e-5);
        assert!((0.0..1.0).contains(&ndc.z));
        assert!((c.eye().distance(c.target) - 5.0).abs() < 1e-4);
        // Above the target, so up on screen.
        assert!(project(&c, c.target + Vec3::Y, 1.5).y > 0.0);
    }

    #[test]
    fn yaw_zero_looks_from_plus_x_and_pitch_raises_the_eye() {
        let c = OrbitCamera::new(Vec3::ZERO, 0.0, 0.0, 4.0);
        let eye = c.eye();
        assert!(eye.x > 3.9 && eye.y > 0.0 && eye.y < 0.2 && eye.z.abs() < 1e-5);
        let high = OrbitCamera::new(Vec3::ZERO, 0.0, 1.2, 4.0);
        assert!(high.eye().y > 3.5);
    }

    #[test]
    fn pitch_and_distance_are_clamped() {
        let mut c = OrbitCamera::default();
        c.orbit(0.0, 10.0);
        assert_eq!(c.pitch, MAX_PITCH);
        c.orbit(0.0, -20.0);
        assert_eq!(c.pitch, MIN_PITCH);
        c.zoom(1e-6);
        assert_eq!(c.distance_m, MIN_DISTANCE_M);
        c.zoom(1e9);
        assert_eq!(c.distance_m, MAX_DISTANCE_M);
        c.zoom(f32::NAN);
        assert_eq!(c.distance_m, MAX_DISTANCE_M);
    }

    #[test]
    fn panning_moves_the_point_under_the_cursor_with_it() {
        let mut c = OrbitCamera::new(Vec3::ZERO, 0.3, 0.5, 6.0);
        let before = c.target;
        let aspect = 1.0;
        c.pan(Vec2::new(100.0, 0.0), 400.0);
        // The old target now appears 100 px right of centre: NDC x = 100 / (400 / 2).
        let ndc = project(&c, before, aspect);
        assert!((ndc.x - 0.5).abs() < 1e-3, "{ndc:?}");
        assert!(ndc.y.abs() < 1e-3);
    }

    #[test]
    fn a_lens_shift_moves_the_picture_and_picking_follows_it() {
        let mut c = OrbitCamera::new(Vec3::ZERO, -0.8, 0.6, 5.0);
        let p = Vec3::new(1.0, 0.0, 0.5);
        let before = project(&c, p, 1.5);
        c.shift_ndc_x = 0.3;
        let after = project(&c, p, 1.5);
        assert!((after.x - before.x - 0.3).abs() < 1e-5 && (after.y - before.y).abs() < 1e-5);
        let picked = c.ground_point(after.truncate(), 1.5).expect("on the ground");
        assert!(picked.distance(Vec2::new(p.x, p.z)) < 1e-3, "{picked}");
    }

    #[test]
    fn frame_all_keeps_every_point_on_screen() {
        let mut c = OrbitCamera::new(Vec3::ZERO, -0.8, 0.6, 1.0);
        let points = [Vec3::new(-10.0, 0.0, 3.0), Vec3::new(25.0, 0.0, -8.0), Vec3::new(5.0, 1.8, 0.0)];
        for aspect in [0.5, 1.0, 16.0 / 9.0] {
            c.frame_all(&points, aspect);
            let (mut lo, mut hi) = (Vec2::MAX, Vec2::MIN);
            for p in points {
                let ndc = project(&c, p, aspect);
                assert!(ndc.x.abs() < 1.0 && ndc.y.abs() < 1.0 && (0.0..1.0).contains(&ndc.z), "{p} at {ndc}");
                (lo, hi) = (lo.min(ndc.truncate()), hi.max(ndc.truncate()));
            }
            // Centred on what is seen, not on the bounds in the world (perspective makes those lopsided).
            assert!((0.5 * (lo + hi)).length() < 0.03, "centre {}", 0.5 * (lo + hi));
        }
    }

    #[test]
    fn the_ray_through_the_centre_hits_the_ground_below_the_target() {
        let c = OrbitCamera::new(Vec3::new(1.0, 0.0, 2.0), 1.0, 0.7, 8.0);
        let hit = c.ground_point(Vec2::ZERO, 1.3).expect("looks down");
        assert!((hit - Vec2::new(1.0, 2.0)).length() < 1e-3, "{hit}");
        let level = OrbitCamera::new(Vec3::new(0.0, 1.0, 0.0), 0.0, MIN_PITCH, 8.0);
        assert!(level.ground_point(Vec2::new(0.0, 0.9), 1.0).is_none(), "above the horizon");
    }

    #[test]
    fn a_follow_track_keeps_the_walk_and_drops_the_sway() {
        // 1 m/s along +x with a 3 cm sideways sway over a 1.1 s stride and a 4 cm bob over a step, at 60 fps, for
        // 10 s from t = 2 s; seen from 1 s before it starts to 1 s after it ends, at 15 fps.
        let fps = 60.0;
        let walk: Vec<Vec3> = (0..=600)
            .map(|k| {
                let t = k as f32 / fps;
                let phase = std::f32::consts::TAU * t / 1.1;
                Vec3::new(t, 0.9 + 0.04 * (2.0 * phase).sin(), 0.03 * phase.sin())
            })
            .collect();
        let track = FollowTrack::new(&walk, fps, 2.0);
        let base = OrbitCamera::new(Vec3::new(0.0, 0.8, 0.0), -0.9, 0.3, 3.0);
        let mut targets = Vec::new();
        for k in 0..=180 {
            let t = 1.0 + k as f32 / 15.0;
            let c = track.carry(&base, 2.0, t);
            assert!((c.target.y - 0.8).abs() < 1e-6, "the bob does not move the camera");
            let walked = (t - 2.0).clamp(0.0, 10.0);
            let offset = c.target - Vec3::new(walked, 0.8, 0.0);
            if (1.2..8.8).contains(&walked) {
                // Centred: no lag behind the walker, and the sway is gone.
                assert!(offset.x.abs() < 2e-3 && offset.z.abs() < 3e-3, "at {t}: {offset}");
            } else {
                assert!(offset.length() < 0.17, "at {t}: {offset}");
            }
            targets.push(c.target);
        }
        // Smooth: the target's acceleration (second difference / dt^2) is at most the easing in and out at the ends
        // (about 1 m/s^2 at most), never the gait's.
        let dt = 1.0 / 15.0;
        let accel: Vec<f32> = targets.windows(3).map(|w| (w[0] - 2.0 * w[1] + w[2]).length() / (dt * dt)).collect();
        let worst = accel.iter().copied().fold(0.0, f32::max);
        assert!(worst < 1.1, "acceleration {worst} m/s^2");
        // Mid-walk what is left of the sway, against its 1 m/s^2 in the subject's own track.
        let steady = accel[40..130].iter().copied().fold(0.0, f32::max);
        assert!(steady < 0.1, "acceleration mid-walk {steady} m/s^2");
        // Framed mid-walk, the first frame is as framed to within the sway at that moment.
        assert!(track.carry(&base, 7.0, 7.0).target.distance(base.target) < 0.033);
        let empty = FollowTrack::new(&[], fps, 0.0);
        assert!(empty.at(1.0).is_none());
        assert_eq!(empty.carry(&base, 0.0, 1.0), base);
    }
}
