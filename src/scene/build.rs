//! Builds the [`Scene`] of one moment of a walk: path, control points, what the path asks (keep-out ground, stones,
//! a goal stance, facings), plan, footprints and character.

use glam::{Mat4, Quat, Vec2, Vec3};

use crate::motion::feet::Side;
use crate::motion::ground::{dir_of, lift};
use crate::motion::steps::Gait;
use crate::planning::gait::RUN_FROM_MPS;
use crate::planning::metrics::STONE_WARNING_M;
use crate::planning::path::{Constraints, Path, Region};
use crate::planning::plan::Plan;
use crate::scene::{BlobShadow, Dot, FillShape, FootprintMark, GroundFill, Polyline, Rgba, Scene, srgb};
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
    /// What the path asks: keep-out ground, stones, the goal stance and facing arrows.
    pub constraints: bool,
}

impl Default for Layers {
    fn default() -> Self {
        Self { mesh: true, skeleton: false, footprints: true, path: true, root_path: true, constraints: true }
    }
}

/// Colour of a side's footprints: left blue, right orange.
pub fn footprint_color(side: Side) -> Rgba {
    match side {
        Side::Left => srgb(40, 90, 205, 0.92),
        Side::Right => srgb(230, 115, 35, 0.92),
    }
}

/// The drawn path and its control points: near black, under the footprints (opaque, so its dots are not taken
/// for a stone's slate rim).
pub fn path_color() -> Rgba {
    srgb(25, 25, 30, 1.0)
}

/// The drawn path where it goes at a run's pace: crimson, told from the walking path's near black and from both feet.
pub fn running_path_color() -> Rgba {
    srgb(205, 25, 85, 1.0)
}

/// Time between the points of the path's drawn line, s.
pub const PATH_LINE_S: f32 = 0.05;

/// The path's drawn line: where it is every [`PATH_LINE_S`], on the ground.
pub fn path_line(path: &Path) -> Vec<Vec3> {
    let n = ((path.duration_s() / PATH_LINE_S).ceil() as usize).max(1);
    (0..=n).map(|i| lift(path.at(path.start_s() + i as f32 * PATH_LINE_S).position, 0.0)).collect()
}

/// The runs of `points` (sampled `dt_s` apart) where the path goes at least [`RUN_FROM_MPS`]: where the planner
/// takes running steps.
pub fn running_stretches(points: &[Vec3], dt_s: f32) -> Vec<Vec<Vec3>> {
    let mut out: Vec<Vec<Vec3>> = Vec::new();
    let mut open = false;
    for pair in points.windows(2) {
        let fast = pair[0].distance(pair[1]) / dt_s >= RUN_FROM_MPS;
        match (fast, open) {
            (true, true) => out.last_mut().into_iter().for_each(|run| run.push(pair[1])),
            (true, false) => out.push(vec![pair[0], pair[1]]),
            _ => {}
        }
        open = fast;
    }
    out
}

/// The plan's root (pelvis) track: white, so it is told from the path and from the left foot's blue.
pub fn root_color() -> Rgba {
    srgb(255, 255, 255, 0.85)
}

/// Width of the path's line, px.
pub const PATH_WIDTH_PX: f32 = 2.5;
/// Width of the root track's line, px.
pub const ROOT_WIDTH_PX: f32 = 2.0;
/// Diameter of a control point's dot, px: small, so it marks the point without hiding the footprints round it.
pub const POINT_DIAMETER_PX: f32 = 6.0;

/// Fill of keep-out ground: red, translucent so the grid and any footprint wrongly on it show through.
pub fn keep_out_fill() -> Rgba {
    srgb(225, 45, 35, 0.35)
}

/// Outline of keep-out ground.
pub fn keep_out_edge() -> Rgba {
    srgb(185, 25, 20, 0.95)
}

/// A stepping stone's disc: grey, tinted towards the colour of the foot it asks for (left blue, right orange).
pub fn stone_fill(side: Option<Side>) -> Rgba {
    match side {
        None => srgb(105, 110, 120, 0.45),
        Some(Side::Left) => srgb(85, 115, 190, 0.45),
        Some(Side::Right) => srgb(205, 130, 70, 0.45),
    }
}

/// A stone's rim while no footprint is on it.
pub fn stone_edge() -> Rgba {
    srgb(55, 58, 66, 0.95)
}

/// A stone's rim once a footprint of the foot it asks for lands on it.
pub fn stone_hit_edge() -> Rgba {
    srgb(25, 160, 60, 1.0)
}

/// The goal stance's ghost feet and facing arrow: violet, a colour no foot of the plan has.
pub fn stance_color() -> Rgba {
    srgb(150, 60, 200, 0.5)
}

/// Arrows of the facings asked at control points.
pub fn facing_color() -> Rgba {
    srgb(0, 135, 140, 1.0)
}

/// Radius of a stone's disc, m: about a foot's half length, so a foot on it covers most of it.
pub const STONE_MARK_M: f32 = 0.12;
/// Length of the facing arrow drawn at a control point, m.
pub const FACING_ARROW_M: f32 = 0.45;
/// Length of the goal stance's facing arrow, from between its feet, m.
pub const STANCE_ARROW_M: f32 = 0.55;
/// Chords a circle is drawn with.
const CIRCLE_SEGMENTS: usize = 64;

/// A ground point just above the ground, for lines drawn on it.
fn on_ground(p: Vec2) -> Vec3 {
    lift(p, 0.0)
}

/// An arrow on the ground from `from` along world yaw `yaw_rad`, `length_m` long: a shaft and a two-barbed head.
pub fn arrow(from: Vec2, yaw_rad: f32, length_m: f32, color: Rgba, width_px: f32) -> [Polyline; 2] {
    let tip = from + dir_of(yaw_rad) * length_m;
    let head = (0.3 * length_m).min(0.15);
    let barb = |turn: f32| on_ground(tip - dir_of(yaw_rad + turn) * head);
    [
        Polyline { points: vec![on_ground(from), on_ground(tip)], color, width_px },
        Polyline { points: vec![barb(0.5), on_ground(tip), barb(-0.5)], color, width_px },
    ]
}

/// The ground shape of a keep-out region.
pub fn region_shape(region: &Region) -> FillShape {
    match region {
        Region::Circle { centre, radius_m } => FillShape::Disc { centre: *centre, radius_m: *radius_m },
        Region::Polygon(points) => FillShape::Polygon(points.clone()),
    }
}

/// The closed outline of a shape, on the ground.
pub fn outline(shape: &FillShape) -> Vec<Vec3> {
    shape.ring(CIRCLE_SEGMENTS).into_iter().map(on_ground).collect()
}

/// True when a footprint of the foot `stone` asks for (either, if it asks none) lands on it: within
/// [`STONE_WARNING_M`], the distance under which the plan's metrics count it reached.
pub fn stone_hit(plan: Option<&Plan>, stone: &crate::planning::path::Stone) -> bool {
    plan.is_some_and(|p| {
        p.footprints()
            .iter()
            .any(|f| stone.side.is_none_or(|s| s == f.side) && f.position.distance(stone.position) <= STONE_WARNING_M)
    })
}

/// Draws what `constraints` ask into `scene`: keep-out regions filled red inside an outline, stones as grey discs
/// (rimmed green once `plan` lands the asked foot on one), the goal stance as two violet ghost feet with an arrow
/// the way it faces, and at each of `points` (the control points) that asks a facing, an arrow along it.
pub fn draw_constraints(scene: &mut Scene, constraints: &Constraints, points: &[Vec2], plan: Option<&Plan>) {
    for region in &constraints.keep_out {
        let shape = region_shape(region);
        scene.lines.push(Polyline { points: outline(&shape), color: keep_out_edge(), width_px: 2.0 });
        scene.fills.push(GroundFill { shape, color: keep_out_fill() });
    }
    for stone in &constraints.stones {
        let shape = FillShape::Disc { centre: stone.position, radius_m: STONE_MARK_M };
        let (edge, width_px) = if stone_hit(plan, stone) { (stone_hit_edge(), 3.0) } else { (stone_edge(), 2.0) };
        scene.lines.push(Polyline { points: outline(&shape), color: edge, width_px });
        scene.fills.push(GroundFill { shape, color: stone_fill(stone.side) });
        // A small mark where the ankle should land, small enough to leave a footprint on it in view.
        scene.dots.push(Dot { position: on_ground(stone.position), color: stone_edge(), diameter_px: 3.5 });
        if let Some(yaw) = stone.facing_rad {
            scene.lines.extend(arrow(stone.position, yaw, 0.8 * STONE_MARK_M + 0.1, stone_edge(), 2.0));
        }
    }
    // The start stance is drawn like the goal.
    for stance in constraints.start.iter().chain(&constraints.stance) {
        for (side, position) in [(Side::Left, stance.left), (Side::Right, stance.right)] {
            let color = Some(stance_color());
            scene.footprints.push(FootprintMark {
                position,
                yaw: stance.facing_rad,
                side,
                highlight: false,
                running: false,
                color,
            });
        }
        let centre = 0.5 * (stance.left + stance.right);
        let solid = [stance_color()[0], stance_color()[1], stance_color()[2], 1.0];
        scene.lines.extend(arrow(centre, stance.facing_rad, STANCE_ARROW_M, solid, 3.0));
    }
    for (i, p) in points.iter().enumerate() {
        if let Some(yaw) = constraints.facing_at_point(i) {
            scene.lines.extend(arrow(*p, yaw, FACING_ARROW_M, facing_color(), 2.5));
        }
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
    // First, so the path, the plan's lines and its footprints are drawn over them.
    if let (Some(path), true) = (moment.path, layers.constraints) {
        let points: Vec<Vec2> = path.points().iter().map(|p| p.position).collect();
        draw_constraints(&mut scene, path.constraints(), &points, moment.plan);
    }
    if let (Some(path), true) = (moment.path, layers.path) {
        let points = path_line(path);
        let running = running_stretches(&points, PATH_LINE_S);
        scene.lines.push(Polyline { points, color: path_color(), width_px: PATH_WIDTH_PX });
        // Over it, where the path asks a run's pace: the planner runs there (`planning::gait`).
        scene.lines.extend(running.into_iter().map(|points| Polyline {
            points,
            color: running_path_color(),
            width_px: PATH_WIDTH_PX,
        }));
        scene.dots.extend(path.points().iter().map(|p| Dot {
            position: lift(p.position, 0.0),
            color: path_color(),
            diameter_px: POINT_DIAMETER_PX,
        }));
    }
    if let Some(plan) = moment.plan {
        if layers.root_path {
            let points = plan.root_track().map(|r| lift(r.position, 0.0)).collect();
            scene.lines.push(Polyline { points, color: root_color(), width_px: ROOT_WIDTH_PX });
        }
        if layers.footprints {
            let current = step_at(plan, moment.time_s);
            scene.footprints.extend(plan.footprints().iter().enumerate().map(|(k, f)| FootprintMark {
                position: f.position,
                yaw: f.yaw,
                side: f.side,
                // Footprint k is step k's support and step k-1's landing.
                highlight: current.is_some_and(|c| k == c || k == c + 1),
                // Of the step it carries, or for the last, the one it ends.
                running: plan.steps.get(k).or(plan.steps.last()).is_some_and(|s| s.gait == Gait::Run),
                color: None,
            }));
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
    use crate::planning::plan::PlannedStep;
    use crate::scene::camera::OrbitCamera;
    use glam::Vec2;

    fn plan() -> Plan {
        let step = PlannedStep::along_x;
        Plan {
            method: "test".into(),
            path: "test".into(),
            steps: vec![step(0, Side::Left), step(1, Side::Right)],
            settle: None,
        }
    }

    #[test]
    fn a_path_is_crimson_where_it_asks_a_run_and_only_there() {
        let at = |x: f32| Vec3::new(x, 0.0, 0.0);
        // 0.05 s apart: 1.3 m/s, then 3.5 m/s, then 1.3 m/s again.
        let mut xs = vec![0.0f32];
        for v in [1.3, 1.3, 3.5, 3.5, 3.5, 1.3] {
            let last = xs.last().copied().unwrap_or(0.0);
            xs.push(last + v * 0.05);
        }
        let points: Vec<Vec3> = xs.iter().map(|&x| at(x)).collect();
        let runs = running_stretches(&points, 0.05);
        assert_eq!(runs, vec![points[2..6].to_vec()], "one stretch, from where the run starts to where it ends");
        assert!(running_stretches(&points[..3], 0.05).is_empty(), "a walk has none");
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
    fn a_running_step_s_footprints_are_marked_and_a_walking_one_s_not() {
        let mut plan = plan();
        plan.steps[1].gait = Gait::Run;
        let scene =
            build_scene(&Moment { plan: Some(&plan), ..Moment::default() }, &Layers::default(), Default::default());
        let running: Vec<bool> = scene.footprints.iter().map(|f| f.running).collect();
        // Footprint k carries step k: step 1's support runs; the last, step 1's landing, ends a run.
        assert_eq!(running, vec![false, true, true]);
    }

    #[test]
    fn layers_switch_things_off() {
        let plan = plan();
        let layers = Layers { footprints: false, root_path: false, ..Layers::default() };
        let scene = build_scene(&Moment { plan: Some(&plan), ..Moment::default() }, &layers, OrbitCamera::default());
        assert!(scene.footprints.is_empty() && scene.lines.is_empty());
    }

    #[test]
    fn what_a_path_asks_is_drawn_and_a_plain_path_draws_as_before() {
        use crate::planning::path::PathFile;
        let line = PathFile::builtin("line").expect("line");
        let plain =
            build_scene(&Moment { path: Some(&line), ..Moment::default() }, &Layers::default(), Default::default());
        assert!(plain.fills.is_empty() && plain.footprints.is_empty());
        assert_eq!((plain.lines.len(), plain.dots.len()), (1, line.points().len()), "the path and its points alone");
        let door = PathFile::builtin("door").expect("door");
        let scene =
            build_scene(&Moment { path: Some(&door), ..Moment::default() }, &Layers::default(), Default::default());
        assert_eq!(scene.fills.len(), 1, "the door's sweep");
        let ghosts: Vec<&FootprintMark> = scene.footprints.iter().filter(|f| f.color == Some(stance_color())).collect();
        assert_eq!(ghosts.len(), 2, "the goal stance's two feet");
        assert!(ghosts.iter().any(|f| f.side == Side::Left) && ghosts.iter().any(|f| f.side == Side::Right));
        // The outline and the stance's arrow (shaft, head), then the path line over them.
        assert_eq!(scene.lines.len(), 1 + 2 + 1);
        assert_eq!((scene.lines[3].color, scene.lines[3].width_px), (plain.lines[0].color, plain.lines[0].width_px));
        let hidden = Layers { constraints: false, ..Layers::default() };
        let scene = build_scene(&Moment { path: Some(&door), ..Moment::default() }, &hidden, Default::default());
        assert!(scene.fills.is_empty() && scene.footprints.is_empty() && scene.lines.len() == 1);
        // Side-stepping asks facings: an arrow of two strokes at each point that asks one.
        let sidestep = PathFile::builtin("sidestep").expect("sidestep");
        let asked = sidestep.constraints().facing_rad.iter().filter(|f| f.is_some()).count();
        assert!(asked > 0);
        let scene =
            build_scene(&Moment { path: Some(&sidestep), ..Moment::default() }, &Layers::default(), Default::default());
        assert_eq!(scene.lines.iter().filter(|l| l.color == facing_color()).count(), 2 * asked);
    }

    #[test]
    fn a_stone_is_hit_by_a_footprint_of_its_side_on_it() {
        use crate::planning::path::Stone;
        let plan = plan();
        // Footprints: right at x 0, left at 0.5, right at 1.0 (z 0).
        let stone = |x: f32, side| Stone { position: Vec2::new(x, 0.03), side, facing_rad: None };
        assert!(stone_hit(Some(&plan), &stone(0.5, Some(Side::Left))));
        assert!(stone_hit(Some(&plan), &stone(0.5, None)));
        assert!(!stone_hit(Some(&plan), &stone(0.5, Some(Side::Right))), "the wrong foot");
        assert!(!stone_hit(Some(&plan), &stone(0.75, None)), "between footprints");
        assert!(!stone_hit(None, &stone(0.5, None)), "no plan yet");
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
