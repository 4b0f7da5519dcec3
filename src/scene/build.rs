//! Builds the [`Scene`] of one moment of a walk: path, control points, plan, footprints and character.

use glam::{Mat4, Quat, Vec3};

use crate::motion::ground::lift;
use crate::planning::path::Path;
use crate::planning::plan::Plan;
use crate::scene::{BlobShadow, Dot, FootprintMark, Polyline, Scene, srgb};
use crate::walk::character::{Character, Transform};

/// What to show.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Layers {
    /// The character's skinned mesh.
    pub mesh: bool,
    /// Its skeleton as lines.
    pub skeleton: bool,
    /// The plan's footprints.
    pub footprints: bool,
    /// The path and its control points.
    pub path: bool,
    /// The plan's root path.
    pub root_path: bool,
}

impl Default for Layers {
    fn default() -> Self {
        Self { mesh: true, skeleton: false, footprints: true, path: true, root_path: true }
    }
}

/// A posed character placed in the world.
pub struct PosedCharacter<'a> {
    /// The rig.
    pub character: &'a Character,
    /// Local transform of every node.
    pub pose: Vec<Transform>,
    /// Where its model space sits in the world.
    pub world_from_model: Mat4,
}

/// One moment of a walk.
#[derive(Default)]
pub struct Moment<'a> {
    /// The drawn path.
    pub path: Option<&'a Path>,
    /// The plan along it.
    pub plan: Option<&'a Plan>,
    /// The character, posed.
    pub character: Option<PosedCharacter<'a>>,
    /// The time shown, s (picks the highlighted step).
    pub time_s: f32,
}

/// Places a character's model on the ground at `(x, z)` facing ground direction `facing`: turned from the yaw its
/// model space faces (`model_yaw`, see [`Character::rest_facing_yaw`]) and lifted by `floor_m` so its lowest rest-pose
/// point touches the ground.
pub fn place_model(position: glam::Vec2, facing: glam::Vec2, model_yaw: f32, floor_m: f32) -> Mat4 {
    let turn = crate::motion::ground::yaw_of(facing) - model_yaw;
    Mat4::from_rotation_translation(Quat::from_rotation_y(turn), lift(position, -floor_m))
}

/// The index of the plan step under way at `time_s`, if any.
pub fn step_at(plan: &Plan, time_s: f32) -> Option<usize> {
    plan.steps.iter().position(|s| time_s >= s.start_s && time_s < s.end_s())
}

/// Builds the scene; `camera` is left as given in the returned scene.
pub fn build_scene(moment: &Moment, layers: &Layers, camera: crate::scene::camera::OrbitCamera) -> Scene {
    let mut scene = Scene { camera, ..Scene::default() };
    if let (Some(path), true) = (moment.path, layers.path) {
        let n = ((path.duration_s() / 0.05).ceil() as usize).max(1);
        let points = (0..=n).map(|i| lift(path.at(path.start_s() + i as f32 * 0.05).position, 0.0)).collect();
        scene.lines.push(Polyline { points, color: srgb(25, 25, 30, 1.0), width_px: 2.5 });
        scene.dots.extend(path.points().iter().map(|p| Dot {
            position: lift(p.position, 0.0),
            color: srgb(220, 30, 30, 1.0),
            diameter_px: 8.0,
        }));
    }
    if let Some(plan) = moment.plan {
        if layers.root_path {
            let points = plan.root_track().map(|r| lift(r.position, 0.0)).collect();
            scene.lines.push(Polyline { points, color: srgb(35, 85, 215, 0.9), width_px: 2.0 });
        }
        if layers.footprints {
            let current = step_at(plan, moment.time_s);
            scene.footprints = plan
                .footprints()
                .iter()
                .enumerate()
                .map(|(k, f)| FootprintMark {
                    position: f.position,
                    yaw: f.yaw,
                    side: f.side,
                    // Footprint k is step k's support and step k-1's landing.
                    highlight: current.is_some_and(|c| k == c || k == c + 1),
                })
                .collect();
        }
    }
    if let Some(posed) = &moment.character {
        let instances = posed.character.instances(&posed.pose, posed.world_from_model);
        if let Some(first) = instances.first() {
            scene.shadows = shadows(&first.joint_positions);
        }
        if layers.skeleton {
            for (a, b) in posed.character.bones(&posed.pose, posed.world_from_model) {
                scene.lines.push(Polyline { points: vec![a, b], color: srgb(20, 140, 70, 1.0), width_px: 3.0 });
            }
        }
        if layers.mesh {
            scene.meshes = instances;
        }
    }
    scene
}

/// Soft shadows: a wide one under the body's centre, a small one under each joint near the ground.
fn shadows(joints: &[Vec3]) -> Vec<BlobShadow> {
    if joints.is_empty() {
        return Vec::new();
    }
    let centre = joints.iter().copied().sum::<Vec3>() / joints.len() as f32;
    let mut out = vec![BlobShadow { center: glam::Vec2::new(centre.x, centre.z), radius_m: 0.5, strength: 0.35 }];
    let low = 0.2;
    for j in joints.iter().filter(|j| j.y < low) {
        let strength = 0.5 * (1.0 - j.y.max(0.0) / low);
        out.push(BlobShadow { center: glam::Vec2::new(j.x, j.z), radius_m: 0.13, strength });
        if out.len() == crate::scene::MAX_SHADOWS {
            break;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::feet::Side;
    use crate::motion::ground::GroundFrame;
    use crate::planning::plan::{CostTerms, PlannedStep, WorldFootprint};
    use crate::scene::camera::OrbitCamera;
    use glam::Vec2;

    fn plan() -> Plan {
        let print = |side, x: f32, t| WorldFootprint { side, position: Vec2::new(x, 0.0), yaw: 0.0, time_s: t };
        let step = |k: usize, swing| PlannedStep {
            library_step: 0,
            source_file: Default::default(),
            first_frame: 0,
            end_frame: 5,
            swing,
            start_s: 0.5 * k as f32,
            frame_time_s: 0.1,
            world_from_step: GroundFrame { origin: Vec2::new(0.5 * k as f32, 0.0), yaw: 0.0 },
            support: print(Side::other(swing), 0.5 * k as f32, 0.5 * k as f32),
            landing: print(swing, 0.5 * (k + 1) as f32, 0.5 * k as f32 + 0.4),
            cost: CostTerms::default(),
            adapt: Default::default(),
            root: vec![Vec2::new(0.5 * k as f32, 0.0); 5],
            root_heading: vec![0.0; 5],
        };
        Plan { method: "test".into(), path: "test".into(), steps: vec![step(0, Side::Left), step(1, Side::Right)] }
    }

    #[test]
    fn the_step_under_way_is_highlighted() {
        let plan = plan();
        assert_eq!(step_at(&plan, 0.7), Some(1));
        assert_eq!(step_at(&plan, 1.0), None);
        let moment = Moment { plan: Some(&plan), time_s: 0.7, ..Moment::default() };
        let scene = build_scene(&moment, &Layers::default(), OrbitCamera::default());
        let lit: Vec<bool> = scene.footprints.iter().map(|f| f.highlight).collect();
        assert_eq!(lit, vec![false, true, true], "step 1's support and landing");
        assert_eq!(scene.lines.len(), 1, "the root path");
    }

    #[test]
    fn layers_switch_things_off() {
        let plan = plan();
        let layers = Layers { footprints: false, root_path: false, ..Layers::default() };
        let scene = build_scene(&Moment { plan: Some(&plan), ..Moment::default() }, &layers, OrbitCamera::default());
        assert!(scene.footprints.is_empty() && scene.lines.is_empty());
    }

    #[test]
    fn models_are_turned_to_face_their_direction() {
        // A model facing +Z (yaw -90°) placed to face +X: its +Z axis must end up along world +X.
        let m = place_model(Vec2::new(1.0, 2.0), Vec2::X, -std::f32::consts::FRAC_PI_2, -0.1);
        let forward = m.transform_vector3(Vec3::Z);
        assert!((forward - Vec3::X).length() < 1e-5, "{forward}");
        assert!((m.transform_point3(Vec3::ZERO) - Vec3::new(1.0, 0.1, 2.0)).length() < 1e-5);
    }
}
