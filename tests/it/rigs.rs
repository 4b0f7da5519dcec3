//! A corpus of rig conventions, made from the bundled CesiumMan and RiggedFigure in code (see `rig_corpus`): each
//! variant walks the built-in `spiral` and is checked against what the test knows by construction (which joint is
//! the ankle, where the sole is at rest), not against footfall's own bookkeeping:
//!
//! - the bone map picks the joints the variant named for the legs and hips;
//! - no ankle goes more than 10 mm below its rest height above the floor, on any frame;
//! - no vertex of the figure, skinned or rigid, goes more than 3 mm under the floor (posed by this test);
//! - a planted ankle moves at most 1 mm per frame on the ground, and each foot travels at least a tenth as far as
//!   the hips;
//! - the hips follow the path as well as CesiumMan's do (within 5 cm of its mean error).
//!
//! `FOOTFALL_RIG_TABLE=1` prints the table of every variant, `FOOTFALL_RIG_DUMP=DIR` writes their GLBs. Every variant
//! is drawn headless against a golden in `tests/snapshots/rig_*.png` (`UPDATE_SNAPSHOTS=1` rewrites them: look at
//! them first).

use crate::rig_corpus;

use std::collections::HashMap;
use std::f32::consts::{FRAC_PI_2, PI};
use std::path::Path;
use std::sync::OnceLock;

use footfall::motion::library::Library;
use footfall::planning::path::PathFile;
use footfall::planning::plan::Plan;
use footfall::planning::{Method, fit};
use footfall::walk::Error as WalkError;
use footfall::walk::Walk;
use footfall::walk::character::Character;
use footfall::walk::metrics::{WalkMetrics, measure_walk};
use footfall::walk::retarget::{RetargetError, Role, character_map};
use footfall::walk::stitch::{StitchOptions, stitch};
use glam::{Mat4, Quat, Vec3};
use rig_corpus::{Glb, ROLES, names, role};

use crate::common::root;

/// Bandai's steps (the bulk of the bundled library) planned on `spiral` with the default planner.
fn planned() -> &'static (Library, Plan) {
    static PLAN: OnceLock<(Library, Plan)> = OnceLock::new();
    PLAN.get_or_init(|| {
        let lib = crate::common::prepared("bandai").clone();
        let path = PathFile::builtin("spiral").expect("spiral");
        let plan = fit(&lib, &path, Method::BEST).expect("plan");
        (lib, plan)
    })
}

/// A base rig and its role nodes (glTF indices, in [`ROLES`] order).
fn cesium() -> (Glb, [usize; 19]) {
    let g = Glb::read_glb(&std::fs::read(root().join("assets/characters/CesiumMan.glb")).expect("CesiumMan"));
    let n = [
        "Skeleton_torso_joint_1",
        "Skeleton_torso_joint_2",
        "torso_joint_3",
        "Skeleton_neck_joint_1",
        "Skeleton_neck_joint_2",
        "leg_joint_L_1",
        "leg_joint_L_2",
        "leg_joint_L_3",
        "leg_joint_L_5",
        "leg_joint_R_1",
        "leg_joint_R_2",
        "leg_joint_R_3",
        "leg_joint_R_5",
        "Skeleton_arm_joint_L__4_",
        "Skeleton_arm_joint_L__3_",
        "Skeleton_arm_joint_L__2_",
        "Skeleton_arm_joint_R",
        "Skeleton_arm_joint_R__2_",
        "Skeleton_arm_joint_R__3_",
    ]
    .map(|name| g.node(name));
    (g, n)
}

/// RiggedFigure: no names; its shipped bone map gives each role as a skin joint index.
fn figure() -> (Glb, [usize; 19]) {
    let g = Glb::read_gltf(&root().join("assets/characters/RiggedFigure/RiggedFigure.gltf"));
    let map: serde_json::Value = serde_json::from_slice(
        &std::fs::read(root().join("assets/characters/RiggedFigure/RiggedFigure.bonemap.json")).expect("map"),
    )
    .expect("map JSON");
    let joints = g.skin_joints(0);
    let by_role = |r: &str| joints[map["indices"][r].as_u64().expect("role") as usize];
    let n = [
        "hips",
        "spine",
        "chest",
        "neck",
        "head",
        "left_upper_leg",
        "left_lower_leg",
        "left_foot",
        "left_toe",
        "right_upper_leg",
        "right_lower_leg",
        "right_foot",
        "right_toe",
        "left_upper_arm",
        "left_lower_arm",
        "left_hand",
        "right_upper_arm",
        "right_lower_arm",
        "right_hand",
    ]
    .map(by_role);
    (g, n)
}

fn rename(g: &mut Glb, nodes: &[usize; 19], convention: &str) {
    for (node, name) in nodes.iter().zip(names(convention)) {
        g.rename(*node, &name);
    }
}

fn armature(g: &Glb, nodes: &[usize; 19]) -> usize {
    g.parents()[nodes[role("hips")]].expect("the hips have a parent")
}

/// The body's left at rest (world), from the thighs.
fn left(g: &Glb, nodes: &[usize; 19]) -> Vec3 {
    let w = g.world();
    let d = w[nodes[role("l_up")]].w_axis - w[nodes[role("r_up")]].w_axis;
    Vec3::new(d.x, 0.0, d.z).normalize()
}

/// Arms out at `below` radians under the horizontal (0: T-pose), baked as the rest.
fn arms_out(g: &mut Glb, nodes: &[usize; 19], below: f32) {
    let l = left(g, nodes);
    g.bake_pose(|g| {
        for (side, sign) in [("l", 1.0), ("r", -1.0)] {
            let dir = l * sign * below.cos() - Vec3::Y * below.sin();
            let [ua, fa, hand] = ["uarm", "farm", "hand"].map(|p| nodes[role(&format!("{side}_{p}"))]);
            g.aim(ua, fa, dir);
            g.aim(fa, hand, dir);
        }
    });
}

/// The feet made IK controls beside the body, with pole targets (see [`Glb::ik_feet`]).
fn ik_feet(g: &mut Glb, n: &[usize; 19]) {
    let forward = left(g, n).cross(Vec3::Y);
    let legs = [(n[role("l_low")], n[role("l_foot")], "L"), (n[role("r_low")], n[role("r_foot")], "R")];
    g.ik_feet(n[role("hips")], legs, forward);
}

/// The names of a robot's own animations.
const OWN_ANIMATIONS: [&str; 14] = [
    "Dance", "Death", "Idle", "Jump", "No", "Punch", "Running", "Sitting", "Standing", "ThumbsUp", "Walking",
    "WalkJump", "Wave", "Yes",
];

/// One variant: a name and how it is made.
struct Variant {
    name: &'static str,
    make: fn() -> (Glb, [usize; 19]),
}

fn variants() -> Vec<Variant> {
    let v = |name, make| Variant { name, make };
    vec![
        v("cesium-man", cesium),
        v("mixamo", || {
            let (mut g, n) = cesium();
            rename(&mut g, &n, "mixamo");
            // Mixamo's end bones.
            for (at, name, dy) in [
                ("l_toe", "mixamorig:LeftToe_End", 0.0),
                ("r_toe", "mixamorig:RightToe_End", 0.0),
                ("head", "mixamorig:HeadTop_End", 0.15),
            ] {
                let node = n[role(at)];
                g.add_node(name, Some(node), Mat4::from_translation(Vec3::new(0.0, dy, 0.05)));
            }
            (g, n)
        }),
        v("mixamo-no-prefix", || {
            let (mut g, n) = cesium();
            rename(&mut g, &n, "mixamo-bare");
            (g, n)
        }),
        v("mixamo-cm-armature", || {
            // What Blender writes for a Mixamo FBX: the armature ×0.01 and turned, joints in centimetres.
            let (mut g, n) = cesium();
            rename(&mut g, &n, "mixamo");
            let a = armature(&g, &n);
            g.scale_armature(a, 0.01, Quat::from_rotation_x(-FRAC_PI_2));
            (g, n)
        }),
        v("unreal", || {
            let (mut g, n) = cesium();
            rename(&mut g, &n, "unreal");
            let a = armature(&g, &n);
            g.rename(a, "root");
            // Unreal's IK helpers and twist bones, which must not be taken for the feet or thighs.
            let w = g.world();
            for side in ["l", "r"] {
                let foot = n[role(&format!("{side}_foot"))];
                let at = w[a].inverse() * w[foot];
                g.add_node(&format!("ik_foot_{side}"), Some(a), at);
                g.add_node(&format!("thigh_twist_01_{side}"), Some(n[role(&format!("{side}_up"))]), Mat4::IDENTITY);
            }
            (g, n)
        }),
        v("rigify", || {
            // Rigify's deform chain has a second segment in each thigh and shin (DEF-thigh.L.001, DEF-shin.L.001).
            let (mut g, n) = cesium();
            rename(&mut g, &n, "rigify");
            for (side, suffix) in [("l", "L"), ("r", "R")] {
                for (from, to, name) in [("up", "low", "thigh"), ("low", "foot", "shin")] {
                    let (a, b) = (n[role(&format!("{side}_{from}"))], n[role(&format!("{side}_{to}"))]);
                    let half = g.local(b).w_axis.truncate() * 0.5;
                    let mid =
                        g.insert_parent(b, &format!("DEF-{name}.{suffix}.001"), Mat4::from_translation(half), true);
                    assert_eq!(g.parents()[mid], Some(a));
                }
            }
            (g, n)
        }),
        v("vrm", || {
            let (mut g, n) = figure();
            rename(&mut g, &n, "vrm");
            (g, n)
        }),
        v("unreal-figure", || {
            let (mut g, n) = figure();
            rename(&mut g, &n, "unreal");
            (g, n)
        }),
        v("armature-x100-turned", || {
            let (mut g, n) = cesium();
            rename(&mut g, &n, "mixamo-bare");
            let a = armature(&g, &n);
            g.scale_armature(a, 100.0, Quat::from_rotation_x(-FRAC_PI_2));
            (g, n)
        }),
        v("four-skins-footl-x100", || {
            // The issue's rig: armature ×100 and turned −90° about X, four skins, FootL/FootR names.
            let (mut g, n) = cesium();
            rename(&mut g, &n, "footl");
            let a = armature(&g, &n);
            g.scale_armature(a, 100.0, Quat::from_rotation_x(-FRAC_PI_2));
            g.split_skins(&["Body", "Head", "Hands", "Shoes"]);
            (g, n)
        }),
        v("shoe-meshes-named-footl", || {
            // Four skinned parts whose mesh nodes are called FootL and FootR (shoes), beside joints named
            // LeftFoot: a node that is no joint must never be taken for one.
            let (mut g, n) = cesium();
            rename(&mut g, &n, "mixamo-bare");
            let a = armature(&g, &n);
            g.scale_armature(a, 100.0, Quat::from_rotation_x(-FRAC_PI_2));
            g.split_skins(&["Body", "Hair", "FootL", "FootR"]);
            (g, n)
        }),
        v("facing-minus-z", || {
            let (mut g, n) = cesium();
            let top = g.json["scenes"][0]["nodes"][0].as_u64().expect("root") as usize;
            g.insert_parent(top, "turn", Mat4::from_rotation_y(PI), false);
            (g, n)
        }),
        v("facing-plus-x", || {
            let (mut g, n) = figure();
            rename(&mut g, &n, "mixamo");
            let top = g.json["scenes"][0]["nodes"][0].as_u64().expect("root") as usize;
            g.insert_parent(top, "turn", Mat4::from_rotation_y(FRAC_PI_2), false);
            (g, n)
        }),
        v("t-pose", || {
            let (mut g, n) = cesium();
            rename(&mut g, &n, "mixamo");
            arms_out(&mut g, &n, 0.0);
            (g, n)
        }),
        v("a-pose", || {
            let (mut g, n) = figure();
            rename(&mut g, &n, "unreal");
            arms_out(&mut g, &n, 0.25 * PI);
            (g, n)
        }),
        v("extra-rotated-parent", || {
            // A parent turned a quarter about X whose child turns back (as Z-up exports stack them), and a root
            // node offset and yawed.
            let (mut g, n) = cesium();
            rename(&mut g, &n, "rigify");
            let a = armature(&g, &n);
            g.insert_parent(a, "Correction", Mat4::from_rotation_x(FRAC_PI_2), true);
            let top = g.json["scenes"][0]["nodes"][0].as_u64().expect("root") as usize;
            g.insert_parent(
                top,
                "Scene",
                Mat4::from_rotation_translation(Quat::from_rotation_y(0.6), Vec3::new(2.0, 0.0, -1.0)),
                false,
            );
            (g, n)
        }),
        v("ankles-high", || {
            let (mut g, n) = cesium();
            rename(&mut g, &n, "mixamo");
            g.keep_mesh(|g| ["l_foot", "r_foot"].iter().for_each(|f| g.raise(n[role(f)], 0.05)));
            (g, n)
        }),
        v("ankles-low", || {
            let (mut g, n) = cesium();
            rename(&mut g, &n, "unreal");
            g.keep_mesh(|g| ["l_foot", "r_foot"].iter().for_each(|f| g.raise(n[role(f)], -0.04)));
            (g, n)
        }),
        v("rigid-pieces", || {
            // CesiumMan cut into a rigid piece per joint, each a child node of its joint: no skin at all.
            let (mut g, n) = cesium();
            g.rigid_pieces(&[]);
            (g, n)
        }),
        v("ik-feet", || {
            // The feet children of a root bone beside the body, the shins' chains ending in LowerLegL_end, pole
            // targets beside: a rig for animating by hand.
            let (mut g, n) = cesium();
            rename(&mut g, &n, "footl");
            ik_feet(&mut g, &n);
            (g, n)
        }),
        v("robot-like", || {
            // Both, under a ×100 armature turned −90° about X, with morph targets on three pieces and 14 animations
            // of its own that animate them: the robot of the issue, made from CesiumMan. Its hands stay skinned, in
            // two skins.
            let (mut g, n) = cesium();
            rename(&mut g, &n, "footl");
            let a = armature(&g, &n);
            ik_feet(&mut g, &n);
            g.rigid_pieces(&[n[role("l_hand")], n[role("r_hand")]]);
            g.split_skins(&["HandMeshL", "HandMeshR"]);
            g.scale_armature(a, 100.0, Quat::from_rotation_x(-FRAC_PI_2));
            let morphed: Vec<usize> = ["Head.piece", "Neck.piece", "Chest.piece"].map(|p| g.node(p)).to_vec();
            g.own_animations(&morphed, n[role("head")], &OWN_ANIMATIONS);
            (g, n)
        }),
        v("ankles-uneven", || {
            let (mut g, n) = figure();
            rename(&mut g, &n, "mixamo");
            g.keep_mesh(|g| {
                g.raise(n[role("l_foot")], 0.03);
                g.raise(n[role("r_foot")], -0.02);
            });
            (g, n)
        }),
    ]
}

/// What the test measures on a variant's walk.
#[derive(Clone, Debug)]
struct Measured {
    name: &'static str,
    /// Lowest ankle height minus its rest height above the sole, over frames and both sides, mm.
    lowest_ankle_mm: f32,
    /// Same for the toes, mm.
    lowest_toe_mm: f32,
    /// Largest and mean ankle motion from one planted frame to the next, mm.
    planted_max_mm: f32,
    planted_mean_mm: f32,
    /// Fraction of frames each foot is planted.
    planted_fraction: [f32; 2],
    /// Mean ground distance of the hips to the path at the same time, m.
    path_error_m: f32,
    /// Lowest vertex of the whole figure over the walk minus the rest pose's lowest, mm: skinned and rigid meshes posed
    /// by this test's arithmetic from the variant's own mesh data.
    lowest_vertex_mm: f32,
    /// Per side, how far the foot travels on the ground over how far the hips do.
    foot_travel_of_hips: [f32; 2],
    metrics: WalkMetrics,
    /// Role problems: a leg role the map gave to another joint than the variant's.
    wrong_roles: Vec<String>,
}

/// A variant written to a temporary GLB and loaded as a user's file would be.
fn load(name: &str, g: &Glb) -> (tempfile::TempDir, Character) {
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join(format!("{name}.glb"));
    g.write(&file);
    // One load at a time: the loader swaps the process's panic hook while the glTF reader runs, and two loads
    // interleaving can leave the silent one installed, hiding this test's own failure messages.
    static ONE: std::sync::Mutex<()> = std::sync::Mutex::new(());
    let guard = ONE.lock().unwrap_or_else(|p| p.into_inner());
    let c = Character::load(&file).unwrap_or_else(|e| panic!("{name}: {e}"));
    drop(guard);
    (dir, c)
}

fn walk_variant(v: &Variant) -> Walked {
    let (g, nodes) = (v.make)();
    // `FOOTFALL_RIG_DUMP=DIR` keeps each variant's file, to try with the command line or another program.
    if let Some(dump) = std::env::var_os("FOOTFALL_RIG_DUMP") {
        g.write(&Path::new(&dump).join(format!("{}.glb", v.name)));
    }
    let (dir, c) = load(v.name, &g);
    let (lib, plan) = planned();
    let map = character_map(&c, None).unwrap_or_else(|e| panic!("{}: {e}", v.name));
    // Every skinned part is loaded, however many skins carry them.
    let parts = (0..g.node_count()).filter(|&i| g.json["nodes"][i].get("mesh").is_some()).count();
    assert_eq!(c.meshes.len(), parts, "{}: meshes loaded", v.name);
    let walk = stitch(lib, plan, &c, &map, &StitchOptions::default()).unwrap_or_else(|e| panic!("{}: {e}", v.name));
    let path = PathFile::builtin("spiral").expect("spiral");
    let metrics = measure_walk(&walk, &c, &path);
    // footfall's nodes are reordered parents first; the variant's indices are the file's.
    let ours = |gltf: usize| c.gltf_order.iter().position(|&i| i == gltf).expect("node kept");
    let mut wrong_roles = Vec::new();
    for (r, key) in [
        (Role::Hips, "hips"),
        (Role::LeftUpperLeg, "l_up"),
        (Role::LeftLowerLeg, "l_low"),
        (Role::LeftFoot, "l_foot"),
        (Role::RightUpperLeg, "r_up"),
        (Role::RightLowerLeg, "r_low"),
        (Role::RightFoot, "r_foot"),
        (Role::LeftToe, "l_toe"),
        (Role::RightToe, "r_toe"),
    ] {
        let want = ours(nodes[role(key)]);
        if map.get(r) != Some(want) {
            wrong_roles.push(format!(
                "{r:?}: {:?} instead of {}",
                map.get(r).map(|j| &c.nodes[j].name),
                c.nodes[want].name
            ));
        }
    }
    // Rest heights from the variant's own description: joints and skinned mesh by this test's arithmetic.
    let rest = g.world();
    let floor = g.rest_floor();
    let height = |key: &str| rest[nodes[role(key)]].w_axis.y - floor;
    let track = |key: &str| footfall::walk::node_track(&walk, &c, ours(nodes[role(key)]));
    let lowest = |keys: [&str; 2]| {
        keys.iter()
            .map(|k| {
                let h = height(k);
                track(k).iter().map(|p| p.y - h).fold(f32::INFINITY, f32::min)
            })
            .fold(f32::INFINITY, f32::min)
            * 1e3
    };
    let (mut most, mut sum, mut n) = (0.0f32, 0.0f32, 0usize);
    let mut planted_fraction = [0.0; 2];
    for (s, key) in ["l_foot", "r_foot"].into_iter().enumerate() {
        let ankle = track(key);
        for span in &walk.planted[s] {
            planted_fraction[s] += span.len() as f32 / walk.poses.len() as f32;
            for k in span.start + 1..span.end {
                // On the ground: a planted ankle rises a little where its foot is pitched (heel strike, heel-off).
                let ground = |v: Vec3| glam::Vec2::new(v.x, v.z);
                let d = ground(ankle[k]).distance(ground(ankle[k - 1])) * 1e3;
                most = most.max(d);
                sum += d;
                n += 1;
            }
        }
    }
    let hips = track("hips");
    let path_error_m = hips
        .iter()
        .enumerate()
        .map(|(k, h)| glam::Vec2::new(h.x, h.z).distance(path.at(walk.start_s + k as f32 / walk.fps).position))
        .sum::<f32>()
        / hips.len() as f32;
    let ground_travel = |track: &[Vec3]| -> f32 {
        track.windows(2).map(|w| glam::Vec2::new(w[1].x - w[0].x, w[1].z - w[0].z).length()).sum()
    };
    let foot_travel_of_hips = ["l_foot", "r_foot"].map(|k| ground_travel(&track(k)) / ground_travel(&hips));
    // The lower legs' and feet's vertices (under 0.3 m at rest): a walk puts nothing else near the floor, and
    // posing the whole figure on every frame tripled the corpus's time.
    let meshes = g.posed_meshes_below(g.rest_floor() + 0.3);
    let lowest_vertex_mm = walk
        .poses
        .iter()
        .map(|pose| {
            let ours = c.world_from_nodes(pose, walk.world_from_model);
            let mut world = vec![Mat4::IDENTITY; g.node_count()];
            for (k, &file) in c.gltf_order.iter().enumerate() {
                world[file] = ours[k];
            }
            Glb::posed_vertices(&meshes, &world).iter().map(|p| p.y).fold(f32::INFINITY, f32::min)
        })
        .fold(f32::INFINITY, f32::min)
        * 1e3;
    // footfall stands the rest pose on the ground, y = 0: its lift is this test's rest floor.
    let floor_m = walk.world_from_model.w_axis.y + g.rest_floor();
    assert!(floor_m.abs() < 1e-4, "{}: rest floor at {floor_m} m in the walk's world", v.name);
    let m = Measured {
        name: v.name,
        lowest_vertex_mm,
        foot_travel_of_hips,
        lowest_ankle_mm: lowest(["l_foot", "r_foot"]),
        lowest_toe_mm: lowest(["l_toe", "r_toe"]),
        planted_max_mm: most,
        planted_mean_mm: if n > 0 { sum / n as f32 } else { f32::NAN },
        planted_fraction,
        path_error_m,
        metrics,
        wrong_roles,
    };
    (m, c, walk, dir)
}

/// A variant's measures, character and walk, and the folder its file stays in (the GLB export reads it again).
type Walked = (Measured, Character, Walk, tempfile::TempDir);

fn results() -> &'static HashMap<&'static str, Walked> {
    static RESULTS: OnceLock<HashMap<&'static str, Walked>> = OnceLock::new();
    RESULTS.get_or_init(|| {
        let all: Vec<Walked> = std::thread::scope(|s| {
            let handles: Vec<_> = variants().into_iter().map(|v| s.spawn(move || walk_variant(&v))).collect();
            handles.into_iter().map(|h| h.join().expect("variant walks")).collect()
        });
        if std::env::var_os("FOOTFALL_RIG_TABLE").is_some() {
            println!(
                "| variant | lowest ankle vs rest (mm) | lowest toe vs rest (mm) | lowest vertex (mm) \
                 | planted ankle max / mean (mm/frame) | planted L / R | foot travel / hips L / R | path error (m) \
                 | feet_below_floor_mm | skin_below_floor_mm | foot_skate_mm_per_frame |"
            );
            println!("|---|---|---|---|---|---|---|---|---|---|---|");
            // -0.0 prints as 0.0: the sign of a rounding error says nothing.
            let z = |v: f32| if v.abs() < 0.05 { 0.0 } else { v };
            for (m, ..) in &all {
                println!(
                    "| {} | {:.1} | {:.1} | {:.1} | {:.3} / {:.3} | {:.0}% / {:.0}% | {:.2} / {:.2} | {:.3} | {:.1} | {:.1} \
                     | {:.3} |",
                    m.name,
                    z(m.lowest_ankle_mm),
                    z(m.lowest_toe_mm),
                    z(m.lowest_vertex_mm),
                    m.planted_max_mm,
                    m.planted_mean_mm,
                    100.0 * m.planted_fraction[0],
                    100.0 * m.planted_fraction[1],
                    m.foot_travel_of_hips[0],
                    m.foot_travel_of_hips[1],
                    m.path_error_m,
                    z(m.metrics.feet_below_floor_mm),
                    z(m.metrics.skin_below_floor_mm),
                    m.metrics.foot_skate_mm_per_frame
                );
            }
        }
        all.into_iter().map(|r| (r.0.name, r)).collect()
    })
}

#[test]
fn every_rig_convention_maps_its_legs_and_walks_the_spiral() {
    let all = results();
    let cesium = all["cesium-man"].0.path_error_m;
    let mut failures = Vec::new();
    for v in variants() {
        let m = &all[v.name].0;
        let mut fail = |what: String| failures.push(format!("{}: {what}", m.name));
        if !m.wrong_roles.is_empty() {
            fail(format!("bone map: {}", m.wrong_roles.join("; ")));
        }
        if m.lowest_ankle_mm < -10.0 {
            fail(format!("an ankle goes {:.1} mm below its rest height", -m.lowest_ankle_mm));
        }
        if m.planted_max_mm.is_nan() || m.planted_max_mm > 1.0 {
            fail(format!("a planted ankle moves {:.2} mm in a frame", m.planted_max_mm));
        }
        if m.planted_fraction.iter().any(|&f| f < 0.2) {
            fail(format!("feet planted {:?} of the time", m.planted_fraction));
        }
        if (m.path_error_m - cesium).abs() > 0.05 {
            fail(format!("path error {:.3} m against CesiumMan's {cesium:.3} m", m.path_error_m));
        }
        if m.metrics.feet_below_floor_mm.is_nan() || m.metrics.feet_below_floor_mm >= 10.0 {
            fail(format!("feet_below_floor_mm {}", m.metrics.feet_below_floor_mm));
        }
        // By the mesh: no vertex of the figure, skinned or rigid, more than 3 mm under the floor.
        if m.lowest_vertex_mm.is_nan() || m.lowest_vertex_mm < -3.0 {
            fail(format!("the mesh goes {:.1} mm under the floor", -m.lowest_vertex_mm));
        }
        // Feet that walk: each goes at least a tenth as far as the hips (a foot standing still while the body
        // travels once scored a perfect 0 on every measure).
        if m.foot_travel_of_hips.iter().any(|&r| r.is_nan() || r < 0.1) {
            fail(format!("feet travel {:?} of the hips' distance", m.foot_travel_of_hips));
        }
        if !m.metrics.not_measured.is_empty() {
            fail(format!("not measured: {:?}", m.metrics.not_measured));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn every_rig_convention_squares_up_to_the_door_in_place() {
    // The settle turns the hips and re-solves the legs on the rig's own nodes: measured on each variant against the
    // same plan with a settle that turns nothing (same frames, same foot locks), the hips at the last frame and every
    // ankle on every frame.
    let (lib, _) = planned();
    let path = PathFile::builtin("door").expect("door");
    let plan = fit(lib, &path, Method::BEST).expect("plan");
    let settle = plan.settle.expect("Bandai's steps stand the door's stance and settle onto it");
    let facing = path.constraints().stance.expect("a stance").facing_rad;
    let still = footfall::planning::settle::Settle { body_turn_rad: 0.0, foot_turn_rad: [0.0; 2], ..settle };
    let unsettled = Plan { settle: Some(still), ..plan.clone() };
    let mut failures = Vec::new();
    let mut names: Vec<&&str> = results().keys().collect();
    names.sort();
    for name in names {
        let (_, c, _, _) = &results()[*name];
        let map = character_map(c, None).expect("map");
        let stitched = |p: &Plan| stitch(lib, p, c, &map, &StitchOptions::default()).expect("stitches");
        let (settled, held) = (stitched(&plan), stitched(&unsettled));
        let at = |w: &Walk, k: usize, node: usize| {
            c.world_from_nodes(&w.poses[k.min(w.poses.len() - 1)], w.world_from_model)[node].w_axis.truncate()
        };
        let hips_deg = |w: &Walk| {
            let k = w.poses.len() - 1;
            let h = footfall::motion::kinematics::heading_from_hips(at(w, k, w.legs[0][0]), at(w, k, w.legs[1][0]));
            footfall::motion::ground::wrap_angle(h - facing).to_degrees()
        };
        let drift_m = (0..settled.poses.len())
            .flat_map(|k| (0..2).map(move |s| (k, settled.legs[s][2])))
            .map(|(k, ankle)| {
                let (a, b) = (at(&settled, k, ankle), at(&held, k, ankle));
                glam::Vec2::new(a.x - b.x, a.z - b.z).length()
            })
            .fold(0.0, f32::max);
        let (before, after) = (hips_deg(&held), hips_deg(&settled));
        println!("{name}: hips {before:.1} -> {after:.1} deg off the facing, ankles within {:.2} mm", drift_m * 1e3);
        // The hips turn by what the plan asked, on every rig (the turn is at most 30 deg; Bandai's closing step leaves
        // the body 36 deg off, so it ends 6 deg off).
        let turned = footfall::motion::ground::wrap_angle((after - before).to_radians());
        if (turned - settle.body_turn_rad).abs() > 1.5f32.to_radians() || drift_m > 0.001 {
            failures.push(format!("{name}: hips turned {:.1} deg, an ankle moved {drift_m:.4} m", turned.to_degrees()));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_corpus_is_what_it_says() {
    let make = |name: &str| (variants().into_iter().find(|v| v.name == name).expect("variant").make)();
    // Rests: arms horizontal for the T-pose, 45° down for the A-pose.
    for (name, below_deg) in [("t-pose", 0.0f32), ("a-pose", 45.0)] {
        let (g, n) = make(name);
        let w = g.world();
        for side in ["l", "r"] {
            let d =
                (w[n[role(&format!("{side}_farm"))]].w_axis - w[n[role(&format!("{side}_uarm"))]].w_axis).truncate();
            let angle = (-d.y / d.length()).asin().to_degrees();
            assert!((angle - below_deg).abs() < 3.0, "{name} {side}: upper arm {angle:.1}° below horizontal");
        }
    }
    // Units: the joints below a ×100 armature count in hundredths, the mesh does not.
    let (g, n) = make("armature-x100-turned");
    let a = armature(&g, &n);
    let (scale, _, _) = g.local(a).to_scale_rotation_translation();
    assert!((scale.x - 100.0).abs() < 1e-3, "{scale}");
    let (c, base) = (load("x100", &g).1, load("base", &cesium().0).1);
    let base_floor = base.rest_floor_m();
    assert!((c.rest_floor_m() - base_floor).abs() < 1e-4, "same figure, same floor");
    // Facing: CesiumMan faces +Z (yaw −90°); turned half round it faces −Z.
    let c = load("minus-z", &make("facing-minus-z").0).1;
    let yaw = c.rest_facing_yaw().rem_euclid(2.0 * PI);
    assert!((yaw - FRAC_PI_2).abs() < 0.1, "{yaw}");
    // Ankles: raised 5 cm, lowered 4 cm, and 5 cm apart.
    let ankle = |name: &str, key: &str| {
        let (g, n) = make(name);
        g.world()[n[role(key)]].w_axis.y - g.rest_floor()
    };
    let base = ankle("cesium-man", "l_foot");
    assert!((ankle("ankles-high", "l_foot") - base - 0.05).abs() < 1e-3);
    assert!((ankle("ankles-low", "r_foot") - base + 0.04).abs() < 1e-3);
    assert!((ankle("ankles-uneven", "l_foot") - ankle("ankles-uneven", "r_foot") - 0.05).abs() < 0.01);
    // Skins: four, each with its own joint order.
    let (g, _) = make("four-skins-footl-x100");
    assert_eq!(g.json["skins"].as_array().map(Vec::len), Some(4));
    assert_ne!(g.skin_joints(0), g.skin_joints(1));
    // Rigid pieces: no skin, a mesh per joint that carries triangles, each on a child of its joint; the figure
    // stands where CesiumMan stands.
    let (g, n) = make("rigid-pieces");
    assert!(g.json.get("skins").is_none());
    let pieces: Vec<usize> = (0..g.node_count()).filter(|&i| g.json["nodes"][i].get("mesh").is_some()).collect();
    assert!(pieces.len() >= 15, "{} pieces", pieces.len());
    let parents = g.parents();
    assert!(pieces.iter().all(|&p| parents[p].is_some_and(|j| g.json["nodes"][j].get("mesh").is_none())));
    assert!(pieces.iter().any(|&p| parents[p] == Some(n[role("l_foot")])), "a piece on the left foot");
    assert!((g.rest_floor() - cesium().0.rest_floor()).abs() < 1e-5);
    let (_dir, c) = load("pieces", &g);
    assert_eq!(c.skin_joint_count, 0);
    assert_eq!(c.meshes.len(), pieces.len(), "every piece loads, as a one-joint skin of its node");
    assert!((c.rest_floor_m() - base_floor).abs() < 1e-4, "footfall stands the pieces on CesiumMan's floor");
    // IK feet: each foot a child of the root beside the hips, out of its leg's chain, with the chain's end joint and
    // a pole target beside it.
    let (g, n) = make("ik-feet");
    let root = g.node("Root");
    let parents = g.parents();
    assert_eq!(parents[n[role("l_foot")]], Some(root));
    assert_eq!(parents[n[role("hips")]], Some(root));
    assert_eq!(parents[g.node("LowerLegL_end")], Some(n[role("l_low")]));
    assert_eq!(parents[g.node("PoleTargetL")], Some(root));
    assert!(g.skin_joints(0).contains(&g.node("PoleTargetR")), "every bone is a joint, as Blender writes them");
    // The robot: both, under the ×100 armature, with morph targets and 14 animations of its own, said in one line.
    let (g, _) = make("robot-like");
    assert_eq!(g.json["animations"].as_array().map(Vec::len), Some(14));
    let (_dir, c) = load("robot", &g);
    assert_eq!(c.warnings.len(), 1, "{:?}", c.warnings);
    assert!(
        matches!(&c.warnings[..], [footfall::walk::character::Warning::Unused(u)] if u.morph_weights == 14),
        "{:?}",
        c.warnings
    );
    assert!((c.rest_floor_m() - base_floor).abs() < 1e-4);
}

#[test]
fn a_rig_that_cannot_be_mapped_is_refused_naming_the_missing_roles() {
    let (mut g, n) = cesium();
    // Legs named so nothing says which is which or what they are.
    for (k, key) in ["l_low", "l_foot", "l_toe", "r_low", "r_foot", "r_toe"].into_iter().enumerate() {
        g.rename(n[role(key)], &format!("bone{k}"));
    }
    let (_dir, c) = load("unmappable", &g);
    let (lib, plan) = planned();
    let err = character_map(&c, None)
        .and_then(|map| stitch(lib, plan, &c, &map, &StitchOptions::default()).map(|_| ()))
        .expect_err("no legs to drive");
    // The character's fault, named on the character (not a capture's `CaptureRetarget`).
    assert!(
        matches!(&err, WalkError::Retarget(RetargetError::NoLegs { what, missing, .. })
            if what.ends_with("unmappable.glb")
                && missing == &[Role::LeftLowerLeg, Role::LeftFoot, Role::RightLowerLeg, Role::RightFoot]),
        "{err}"
    );
    assert_eq!(ROLES.len(), 19);
}

// `walk` is built with the renderer (it can draw a GIF).
#[cfg(feature = "render")]
#[test]
fn the_command_line_says_which_flag_maps_a_rig_it_cannot() {
    let (mut g, n) = cesium();
    for (k, key) in ["l_low", "l_foot", "l_toe", "r_low", "r_foot", "r_toe"].into_iter().enumerate() {
        g.rename(n[role(key)], &format!("bone{k}"));
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join("unmappable.glb");
    g.write(&file);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_footfall"))
        .args(["walk", "--library"])
        .arg(root().join("assets/mocap/cmu-03"))
        .args(["--path", "line", "--method", "greedy", "--out"])
        .arg(dir.path().join("walk.glb"))
        .arg("--character")
        .arg(&file)
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2), "{}", String::from_utf8_lossy(&out.stderr));
    // The library's error says what is missing; the command line adds the flag that gives a map.
    let line = crate::common::only_stderr_line(&out);
    let (_, said) = line.split_once("unmappable.glb: ").expect("the character named");
    assert_eq!(
        said,
        "no legs found: missing LeftLowerLeg, LeftFoot, RightLowerLeg, RightFoot (joints: Z_UP, Armature, \
         Skeleton_torso_joint_1, Skeleton_torso_joint_2, torso_joint_3, Skeleton_neck_joint_1, Skeleton_neck_joint_2, \
         Skeleton_arm_joint_L__4_, Skeleton_arm_joint_L__3_, Skeleton_arm_joint_L__2_, Skeleton_arm_joint_R, \
         Skeleton_arm_joint_R__2_, Skeleton_arm_joint_R__3_, leg_joint_L_1, bone0, bone1, bone2, leg_joint_R_1, bone3, \
         bone4, bone5, Cesium_Man); give a bone map with --bone-map"
    );
}

/// The error of stitching variant `name`, loaded as `label`.glb, with the bone map `map_json`.
fn refused_with_map(name: &str, label: &str, map_json: &str) -> WalkError {
    let v = variants().into_iter().find(|v| v.name == name).expect("variant");
    let (g, _) = (v.make)();
    let (dir, c) = load(label, &g);
    let map_file = dir.path().join(format!("{label}.json"));
    std::fs::write(&map_file, map_json).expect("write");
    let map = character_map(&c, Some(&map_file)).expect("the names exist");
    let (lib, plan) = planned();
    match stitch(lib, plan, &c, &map, &StitchOptions::default()) {
        Ok(_) => panic!("{name} with {map_json} walked"),
        Err(e) => e,
    }
}

#[test]
fn a_foot_off_its_leg_far_from_where_the_leg_ends_is_refused_naming_the_joints() {
    // A bone map that gives the feet to the pole targets (half a metre before the knees): no leg ends there.
    let err =
        refused_with_map("ik-feet", "poles", r#"{"names": {"left_foot": "PoleTargetL", "right_foot": "PoleTargetR"}}"#);
    assert!(
        matches!(&err, WalkError::Retarget(RetargetError::FootOffChain { what, side: "left", reason })
            if what.ends_with("poles.glb")
                && reason
                    == "'PoleTargetL' is not below its lower leg 'LowerLegL' (an IK control?), and it stands 0.63 m \
                        from 'LowerLegL_end', where that leg ends (0.28 m below the knee)"),
        "{err}"
    );
}

#[test]
fn a_rig_whose_legs_move_no_mesh_is_refused_with_its_reason() {
    // The shoes' mesh nodes are called FootL and FootR; a bone map that points the feet at them drives nothing.
    let err = refused_with_map(
        "shoe-meshes-named-footl",
        "shoes",
        r#"{"names": {"left_foot": "FootL", "right_foot": "FootR"}}"#,
    );
    assert!(
        matches!(&err, WalkError::Retarget(RetargetError::Undriven { what, idle })
            if what.ends_with("shoes.glb")
                && idle == &[(Role::LeftFoot, "FootL".to_string()), (Role::RightFoot, "FootR".to_string())]),
        "{err}"
    );
}

#[test]
fn exported_walks_of_converted_rigs_stand_on_the_floor_in_an_independent_reader() {
    // What Blender showed for the ×100 four-skin rig (feet 0.5 m under the floor) is checked on the exported GLB
    // with pygltflib and the forward kinematics of tests/tools/glb_fk.py, which share no code with footfall.
    if std::env::var_os("FOOTFALL_SKIP_PYTHON_TESTS").is_some_and(|v| v == "1") {
        eprintln!("FOOTFALL_SKIP_PYTHON_TESTS=1: pygltflib check skipped on request");
        return;
    }
    let python = crate::common::python();
    let dir = tempfile::tempdir().expect("temp dir");
    let names = [
        "four-skins-footl-x100",
        "mixamo-cm-armature",
        "extra-rotated-parent",
        "rigify",
        "rigid-pieces",
        "ik-feet",
        "robot-like",
    ];
    let mut requests = Vec::new();
    let mut expected = Vec::new();
    for name in names {
        let (m, c, walk, _) = &results()[name];
        let file = dir.path().join(format!("{name}.glb"));
        footfall::walk::export::write_glb(c, walk, &file).unwrap_or_else(|e| panic!("{name}: {e}"));
        // Khronos' validator finds nothing wrong with the variant as made, nor with its walk as written.
        if std::env::var_os("FOOTFALL_SKIP_NODE_TESTS").is_none_or(|v| v != "1") {
            for f in [&c.path, &file] {
                let (errors, _, report) = crate::roundtrip_glb::validate(f);
                assert_eq!(errors, 0, "{}: {report}", f.display());
            }
        }
        let frames: Vec<usize> = (0..walk.poses.len()).step_by(37).collect();
        let times: Vec<f64> = frames.iter().map(|&k| k as f64 / walk.fps as f64).collect();
        // Ankles, toes and hips, skin joints or not (the rigid pieces' file has no skin).
        let nodes: Vec<usize> = [walk.legs[0][2], walk.legs[1][2], walk.legs[0][0]]
            .into_iter()
            .chain(walk.toes.iter().flatten().copied())
            .collect();
        let gltf_nodes: Vec<usize> = nodes.iter().map(|&n| c.gltf_order[n]).collect();
        // The lowest vertex at every fourth of those times: glb_fk.py skins every vertex in Python.
        let every = 4;
        requests.push(serde_json::json!(
            {"file": file, "times": times, "nodes": gltf_nodes, "lowest_vertex": true, "lowest_every": every}
        ));
        let (positions, lowest): (Vec<Vec<Vec3>>, Vec<f32>) = frames
            .iter()
            .map(|&k| {
                let world = c.world_from_nodes(&walk.poses[k], walk.world_from_model);
                let drawn = c.instances(&walk.poses[k], walk.world_from_model);
                let low = drawn.iter().flat_map(|i| i.skinned_positions().map(|p| p.y).collect::<Vec<_>>());
                (nodes.iter().map(|&n| world[n].w_axis.truncate()).collect(), low.fold(f32::INFINITY, f32::min))
            })
            .unzip();
        expected.push((m.name, positions, lowest, walk.ankle_height_m));
    }
    let request_file = dir.path().join("requests.json");
    std::fs::write(&request_file, serde_json::to_vec(&requests).expect("json")).expect("write");
    let out = std::process::Command::new(&python)
        .arg(root().join("tests/tools/glb_fk.py"))
        .arg(&request_file)
        .output()
        .expect("python runs");
    assert!(out.status.success(), "glb_fk.py failed: {}", String::from_utf8_lossy(&out.stderr));
    let answers: Vec<serde_json::Value> = serde_json::from_slice(&out.stdout).expect("glb_fk.py prints JSON");
    let mut failures = Vec::new();
    for (answer, (name, positions, lowest, rest)) in answers.iter().zip(expected) {
        let theirs: Vec<Vec<[f64; 3]>> = serde_json::from_value(answer["nodes"].clone()).expect("nodes");
        let their_lowest: Vec<Option<f64>> = serde_json::from_value(answer["lowest_vertex"].clone()).expect("lowest");
        let (mut node_mm, mut vertex_mm, mut floor_mm) = (0.0f32, 0.0f32, f32::INFINITY);
        for ((at_time, ours), (low, their_low)) in theirs.iter().zip(&positions).zip(lowest.iter().zip(&their_lowest)) {
            for (k, ours) in ours.iter().enumerate() {
                let p = Vec3::new(at_time[k][0] as f32, at_time[k][1] as f32, at_time[k][2] as f32);
                node_mm = node_mm.max(p.distance(*ours) * 1e3);
                if k < 2 && p.y < rest[k] - 0.01 {
                    failures.push(format!("{name}: ankle {:.3} m, rest height {:.3} m", p.y, rest[k]));
                }
            }
            if let Some(their_low) = their_low {
                vertex_mm = vertex_mm.max((*their_low as f32 - low).abs() * 1e3);
                floor_mm = floor_mm.min(*their_low as f32 * 1e3);
            }
        }
        println!(
            "{name}: export read by pygltflib: joints within {node_mm:.3} mm of the walk, lowest vertex within \
             {vertex_mm:.3} mm, at {floor_mm:.1} mm"
        );
        if node_mm > 1.0 || vertex_mm > 1.0 || floor_mm < -3.0 {
            failures.push(format!(
                "{name}: joints {node_mm:.3} mm and lowest vertex {vertex_mm:.3} mm off the walk, {floor_mm:.1} mm \
                 from the floor"
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// `walk --print-bone-map` (Bandai, greedy, `line`, and `extra` arguments) on `g` written as `name`.
#[cfg(feature = "render")]
fn walk_with_bone_map(g: &Glb, name: &str, extra: &[&str]) -> std::process::Output {
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join(name);
    g.write(&file);
    std::process::Command::new(env!("CARGO_BIN_EXE_footfall"))
        .args(["walk", "--library"])
        .arg(root().join("assets/mocap/bandai"))
        .args(["--path", "line", "--method", "greedy", "--print-bone-map"])
        .args(extra)
        .arg("--character")
        .arg(&file)
        .output()
        .expect("runs")
}

// `walk` is built with the renderer (it can draw a GIF).
#[cfg(feature = "render")]
#[test]
fn walk_prints_the_bone_map_it_used() {
    let (mut g, n) = cesium();
    rename(&mut g, &n, "mixamo");
    let out = walk_with_bone_map(&g, "mixamo.glb", &[]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}{}", String::from_utf8_lossy(&out.stderr));
    for line in [
        "  left_foot        → mixamorig:LeftFoot",
        "  hips             → mixamorig:Hips",
        "  right_toe        → mixamorig:RightToeBase",
        "  unmapped (keep their bind pose): left_shoulder, right_shoulder",
    ] {
        crate::common::assert_line(&text, line);
    }
}

// `walk` is built with the renderer (it can draw a GIF).
#[cfg(feature = "render")]
#[test]
fn walk_on_the_robot_says_how_it_drives_its_feet_and_warns_once() {
    let v = variants().into_iter().find(|v| v.name == "robot-like").expect("variant");
    let (g, _) = (v.make)();
    let out = walk_with_bone_map(&g, "ROBOT.glb", &["--json"]);
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "{stdout}{stderr}");
    println!("{stderr}");
    for line in [
        "left_foot is an IK control: 'FootL' is not below 'LowerLegL'",
        "solved to 'LowerLegL_end'",
        "right_foot is an IK control: 'FootR' is not below 'LowerLegR'",
    ] {
        assert!(stderr.contains(line), "{line} missing from:\n{stderr}");
    }
    let warnings: Vec<&str> = stderr.lines().filter(|l| l.starts_with("warning")).collect();
    assert_eq!(warnings.len(), 1, "{warnings:#?}");
    let (_, said) = warnings[0].split_once("ROBOT.glb: ").expect("the character named");
    assert_eq!(
        said,
        "14 of its own animations animate morph target weights; footfall does not play them; 3 meshes have morph \
         targets, drawn in their base shape"
    );
    let metrics: serde_json::Value = serde_json::from_str(&stdout).expect("JSON");
    assert!(metrics["skin_below_floor_mm"].as_f64().is_some_and(|mm| mm < 3.0), "{metrics}");
    assert!(metrics["foot_skate_mm_per_frame"].as_f64().is_some(), "{metrics}");
    assert_eq!(metrics["not_measured"], serde_json::json!([]), "{metrics}");
}

#[cfg(feature = "render")]
mod snapshots {
    use crate::common::snapshot;

    use super::*;
    use footfall::render::{GpuContext, Headless};
    use footfall::scene::build::{Layers, Moment, PosedCharacter, build_scene};
    use footfall::scene::camera::OrbitCamera;
    use snapshot::check_snapshot;

    #[test]
    fn rig_variants_mid_walk_against_goldens() {
        if std::env::var_os("FOOTFALL_SKIP_GPU_TESTS").is_some_and(|v| v == "1") {
            eprintln!("FOOTFALL_SKIP_GPU_TESTS=1: GPU snapshot test skipped on request");
            return;
        }
        let ctx = GpuContext::headless_on(Some(wgpu::Backends::VULKAN))
            .unwrap_or_else(|e| panic!("GPU tests need an adapter: {e}"));
        let mut gpu = Headless::with_context(ctx);
        let path = PathFile::builtin("spiral").expect("spiral");
        let (_, plan) = planned();
        let mut failures = Vec::new();
        // Every variant: each must draw whole and in its place (the ×100 armature drew as a giant block once).
        let mut names: Vec<&str> = results().keys().copied().collect();
        names.sort_unstable();
        for name in names {
            let (_, c, walk, _) = &results()[name];
            let t = 6.0;
            let pose = walk.poses[walk.frame_at(t)].clone();
            let hips = c.world_from_nodes(&pose, walk.world_from_model)[walk.legs[0][0]].w_axis;
            let posed = PosedCharacter { character: c, pose, world_from_model: walk.world_from_model };
            let moment = Moment { path: Some(&path), plan: Some(plan), character: Some(posed), time_s: t };
            let camera = OrbitCamera::new(Vec3::new(hips.x, 0.7, hips.z), -0.7, 0.3, 3.4);
            let frame = gpu.render(&build_scene(&moment, &Layers::default(), camera), 320, 180).expect("renders");
            if let Err(e) = check_snapshot(&format!("rig_{}", name.replace('-', "_")), &frame, (320, 180)) {
                failures.push(e);
            }
        }
        assert!(failures.is_empty(), "{}", failures.join("\n"));
    }
}
