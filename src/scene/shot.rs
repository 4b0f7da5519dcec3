//! A stitched walk as [`framing`] sees it: the character's skinned points at the moments shown,
//! where it faces, and the marks on the ground to keep in view. The render command and the tests that measure its
//! pictures build their subjects here, so both frame the same way.

use glam::{Mat4, Vec2, Vec3};

use super::camera::{FollowTrack, OrbitCamera};
use super::framing::{self, Framing, Subject};
use super::{GroundFade, Scene};
use crate::motion::ground::dir_of;
use crate::planning::footprint::FootOutline;
use crate::planning::plan::{Plan, RootSample, root_at};
use crate::walk::character::{Character, Transform};
use crate::walk::{Walk, node_track};

/// Most bodies a sequence's subject samples: enough to follow a walk's course, few enough to frame in milliseconds.
pub const MAX_BODIES: usize = 24;

/// A character's skin in `pose`, its vertices skinned on the CPU (its joints alone would leave the head out:
/// CesiumMan's top joint is 0.4 m below the top of its head), else its joints.
pub fn body_points(character: &Character, pose: &[Transform], world_from_model: Mat4) -> Vec<Vec3> {
    let mut points: Vec<Vec3> = character
        .instances(pose, world_from_model)
        .iter()
        .flat_map(|m| m.skinned_positions().collect::<Vec<_>>())
        .collect();
    if points.is_empty() {
        let world = character.world_from_nodes(pose, world_from_model);
        points = character.joints.iter().map(|&j| world[j].w_axis.truncate()).collect();
    }
    points
}

/// A walk on its character, with the plan it was stitched from.
pub struct WalkShot<'a> {
    /// The character.
    pub character: &'a Character,
    /// Its stitched walk.
    pub walk: &'a Walk,
    /// The plan.
    pub plan: &'a Plan,
}

/// How high above the ground a camera given by its angles orbits, m: about a standing person's middle.
pub const ORBIT_HEIGHT_M: f32 = 0.9;

/// How far a travelling camera's grid reaches, as a multiple of the camera's distance from its target.
pub const TRAVELLING_GRID_FADE: f32 = 1.6;

/// The camera of every frame of a drawing, and the fade round the character that goes with it.
#[derive(Clone, Debug)]
pub struct Camerawork {
    /// The camera as framed at `from_s`.
    pub camera: OrbitCamera,
    /// The window round the character beyond which marks fade out, as at `from_s`.
    pub fade: Option<GroundFade>,
    /// The smoothed ground track of the hips a travelling camera rides; None for a fixed one.
    pub track: Option<FollowTrack>,
    /// The time the camera was framed at, s.
    pub from_s: f32,
    /// The framing's own figures.
    pub framing: Framing,
}

impl Camerawork {
    /// The camera and fade at plan time `t_s`: carried along the track (the gait's sway and bob smoothed out of it,
    /// so they do not shake the picture), the fade moved with the camera.
    pub fn at(&self, t_s: f32) -> (OrbitCamera, Option<GroundFade>) {
        let moved = self.track.as_ref().map_or(self.camera, |f| f.carry(&self.camera, self.from_s, t_s));
        let d = moved.target - self.camera.target;
        (moved, self.fade.map(|f| GroundFade { centre: f.centre + Vec2::new(d.x, d.z), ..f }))
    }

    /// A camera given instead of the framed one: fixed, nothing faded.
    pub fn fixed(&mut self, camera: OrbitCamera) {
        (self.camera, self.fade, self.track) = (camera, None, None);
    }

    /// The framed camera turned to `yaw` and `pitch` (rad) at `distance_m` about what it looks at. A follow shot
    /// (`follow`) frames the character, so it orbits its target, and goes on following where it travels. Any other
    /// is fixed, nothing faded, and looks at where the framed line of sight crosses [`ORBIT_HEIGHT_M`]: the framing
    /// re-centres its target in the picture, which for a long walk seen from far off may put it metres below the
    /// ground, and a near camera orbiting that point looked up at the ground from under it.
    pub fn angled(&mut self, yaw: f32, pitch: f32, distance_m: f32, follow: bool) {
        let (eye, target) = (self.camera.eye(), self.camera.target);
        let sight = target - eye;
        let target = if follow {
            target
        } else if sight.y.abs() > 1e-4 {
            eye + sight * ((ORBIT_HEIGHT_M - eye.y) / sight.y)
        } else {
            Vec3::new(target.x, ORBIT_HEIGHT_M, target.z)
        };
        let camera = OrbitCamera::new(target, yaw, pitch, distance_m);
        if follow && self.track.is_some() {
            self.camera = camera;
        } else {
            self.fixed(camera);
        }
    }

    /// The scene at plan time `t_s`, as `build` makes it for a camera, seen by this camerawork: its camera, its fade,
    /// and where the camera travels, the ground's grid fainter and faded out nearer ([`TRAVELLING_GRID_FADE`] times
    /// the camera's distance), since a far grid sliding under a moving camera shimmers, and rewrites most of every
    /// GIF frame.
    pub fn scene(&self, t_s: f32, build: impl FnOnce(OrbitCamera) -> Scene) -> Scene {
        let (camera, fade) = self.at(t_s);
        let mut scene = Scene { fade, ..build(camera) };
        if let (Some(_), Some(ground)) = (&self.track, scene.ground.as_mut()) {
            ground.fade_m = ground.fade_m.min(TRAVELLING_GRID_FADE * camera.distance_m);
            // A softer grid: still the metres, with faint edges that are left as they were from frame to frame.
            for (line, base) in ground.line_color.iter_mut().zip(ground.color).take(3) {
                *line = 0.5 * (*line + base);
            }
        }
        scene
    }
}

impl WalkShot<'_> {
    /// The cameras of frames at `times` (their first is what the camera is framed at), where `first` is the scene
    /// at that time: the follow shot of the character with `follow`, else the hero shot. A camera that travels
    /// (the follow shot, or a hero shot of a walk too long to be seen whole) rides the ground track of the node
    /// `hips`, where there is one.
    pub fn camerawork(
        &self,
        first: &Scene,
        times: &[f32],
        follow: bool,
        hips: Option<usize>,
        aspect: f32,
    ) -> Camerawork {
        let from_s = times.first().copied().unwrap_or(0.0);
        let framing = if follow {
            framing::follow(&self.body_at(from_s), self.facing_at(from_s), aspect)
        } else {
            framing::hero(&self.subject(first, times), aspect)
        };
        let track = match (framing.travels && times.len() > 1, hips) {
            (true, Some(hips)) => {
                Some(FollowTrack::new(&node_track(self.walk, self.character, hips), self.walk.fps, self.walk.start_s))
            }
            _ => None,
        };
        Camerawork { camera: framing.camera, fade: framing.fade, track, from_s, framing }
    }

    /// The character's points at plan time `t_s`.
    pub fn body_at(&self, t_s: f32) -> Vec<Vec3> {
        body_points(self.character, &self.walk.poses[self.walk.frame_at(t_s)], self.walk.world_from_model)
    }

    fn root(&self) -> Vec<RootSample> {
        self.plan.root_track().collect()
    }

    /// The ground direction the body faces at `t_s` (the plan's root heading); +X for an empty plan.
    pub fn facing_at(&self, t_s: f32) -> Vec2 {
        root_at(&self.root(), t_s).map_or(Vec2::X, |r| dir_of(r.heading))
    }

    /// What frames showing `times` (at least one) must keep in view of `scene` (as drawn at the first of them): its
    /// marks, whole footprints rather than their ankles, and the character at each time, at most [`MAX_BODIES`] of
    /// them spread over the times. The three quarters are the body's facing for one time, else the way the walk goes
    /// from the first time to the last, where it goes a metre or more.
    pub fn subject(&self, scene: &Scene, times: &[f32]) -> Subject {
        let mut ground = scene.points();
        // The meshes' joints are in `points`; the body is framed from its skin instead.
        ground.retain(|p| p.y.abs() < 0.05);
        let prints: Vec<[Vec3; 4]> = scene
            .footprints
            .iter()
            .map(|f| FootOutline::of(f.position, f.yaw).corners.map(|p| Vec3::new(p.x, 0.0, p.y)))
            .collect();
        ground.extend(prints.iter().flatten());
        let first = times.first().copied().unwrap_or(0.0);
        let last = times.last().copied().unwrap_or(first);
        let n = times.len().clamp(1, MAX_BODIES);
        let sampled: Vec<f32> =
            if n == 1 { vec![first] } else { (0..n).map(|k| times[k * (times.len() - 1) / (n - 1)]).collect() };
        let bodies = sampled.iter().map(|&t| self.body_at(t)).collect();
        let root = self.root();
        let at = |t: f32| root_at(&root, t).map(|r| r.position);
        let facing = match (at(first), at(last)) {
            (Some(a), Some(b)) if times.len() > 1 && a.distance(b) >= 1.0 => (b - a).normalize(),
            _ => self.facing_at(first),
        };
        Subject { bodies, key: 0, facing, ground, prints }
    }
}
