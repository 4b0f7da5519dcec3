//! Stitching and retargeting on the bundled data: a skeleton retargeted onto itself, locked feet, smooth seams,
//! export to GLB (checked by Khronos' glTF-Validator) and clear errors for rigs that cannot walk.

use std::path::PathBuf;

use footfall::motion::library::Library;
use footfall::planning::path::PathFile;
use footfall::planning::{Method, fit};
use footfall::walk::Error as WalkError;
use footfall::walk::Walk;
use footfall::walk::character::Character;
use footfall::walk::export::write_glb;
use footfall::walk::metrics::{WalkMetrics, measure_walk};
use footfall::walk::retarget::{BoneMap, BoneMapError, Joints, RetargetError, Retargeter, Role, character_map};
use footfall::walk::stitch::{StitchOptions, stitch};
use glam::{Mat4, Vec3};

use crate::common::root;

fn library() -> &'static Library {
    crate::common::captured("")
}

fn cesium_man() -> Character {
    Character::load(&root().join("assets/characters/CesiumMan.glb")).expect("loads")
}

/// The two bundled rigs the feet tests run on, under `assets/characters`.
const RIGS: [&str; 2] = ["CesiumMan.glb", "RiggedFigure/RiggedFigure.gltf"];

/// `plan` stitched with the defaults onto the bundled character `file`, with the character.
fn stitched_onto(file: &str, library: &Library, plan: &footfall::planning::plan::Plan) -> (Character, Walk) {
    let character = Character::load(&root().join("assets/characters").join(file)).expect("loads");
    let map = character_map(&character, None).expect("map");
    let walk = stitch(library, plan, &character, &map, &StitchOptions::default()).expect("stitches");
    (character, walk)
}

fn walk_on(character: &Character, path: &str, lock: bool) -> (Walk, WalkMetrics) {
    let path = PathFile::builtin(path).expect("built-in");
    let plan = fit(library(), &path, Method::GREEDY).expect("plan");
    let map = character_map(character, None).expect("map");
    let walk = stitch(library(), &plan, character, &map, &StitchOptions { lock_feet: lock, ..Default::default() })
        .expect("stitches");
    let metrics = measure_walk(&walk, character, &path);
    (walk, metrics)
}

#[test]
fn a_skeleton_retargeted_onto_itself_keeps_its_joints_within_a_millimetre() {
    // CMU subject 131's skeleton as a "character": same names, same bone lengths, its zero pose (a T-pose) as bind.
    let lib = library();
    let source = lib.sources.iter().position(|s| s.dataset == "cmu-131").expect("cmu-131");
    let skeleton = &lib.sources[source].skeleton;
    let character = Character::from_skeleton(skeleton, "skeleton");
    let map = BoneMap::find(&Joints { names: &skeleton.names, parents: &skeleton.parents });
    let retargeter = Retargeter::new(skeleton, &map, &character, &map, 0.0).expect("retargets");
    let mut worst = 0.0f32;
    for step in lib.steps.iter().filter(|s| s.source == source).take(3) {
        for f in (0..step.frame_count()).step_by(5) {
            let positions = step.joint_positions(skeleton, &lib.sources[source].translating_joints, f);
            let hips = positions[map.get(Role::Hips).expect("hips")];
            let pose = retargeter.pose(&character, &positions, hips);
            let world = character.world_from_nodes(&pose, retargeter.world_from_model);
            for role in Role::ALL {
                if let Some(j) = map.get(role) {
                    let e = world[j].w_axis.truncate().distance(positions[j]);
                    if e > 1e-3 && std::env::var_os("DEBUG_RETARGET").is_some() {
                        eprintln!("{role:?} {} {:.1} mm", skeleton.names[j], e * 1e3);
                    }
                    worst = worst.max(e);
                }
            }
        }
    }
    assert!(worst < 1e-3, "largest joint error {:.2} mm", worst * 1e3);
}

#[test]
fn locked_feet_stay_put_and_seams_are_smooth() {
    let c = cesium_man();
    let (walk, locked) = walk_on(&c, "line", true);
    let (_, free) = walk_on(&c, "line", false);
    assert_eq!(walk.fps, 60.0);
    assert!((locked.duration_s - walk.duration_s()).abs() < 1e-4 && locked.frames > 550, "{locked:?}");
    // Inside a contact the IK holds the ankle exactly; only rounding remains, so 0.5 mm/frame is a generous bound
    // that a lock which drifts with the body (several mm/frame, as unlocked) breaks.
    assert!(locked.foot_skate_mm_per_frame < 0.5, "{locked:?}");
    assert!(free.foot_skate_mm_per_frame > 1.0, "unlocked feet slide: {free:?}");
    assert!(locked.max_seam_jump_ratio < 3.0, "{locked:?}");
    assert!(locked.feet_below_floor_mm < 10.0, "{locked:?}");
    assert!(locked.mean_path_error_m < 0.1, "{locked:?}");
    // A planted foot's ankle is within 1 mm of where it was planted on the ground throughout each contact, and the
    // foot's skin touches the floor: its lowest vertex within 5 mm above it and 0.5 mm under. The ankle itself rises a
    // little where the foot is pitched (heel strike, heel-off), as the heel or the ball stays on the floor.
    let ankle = footfall::walk::node_track(&walk, &c, walk.legs[0][2]);
    let ground = |v: Vec3| glam::Vec2::new(v.x, v.z);
    for span in &walk.planted[0] {
        let first = ground(ankle[span.start]);
        for (k, a) in ankle.iter().enumerate().take(span.end).skip(span.start) {
            let moved = ground(*a).distance(first);
            assert!(moved < 1e-3, "frame {k} moved {:.2} mm", moved * 1e3);
            // Rising and settling as the foot rolls, never popping.
            let rose = (a.y - ankle[k.saturating_sub(1).max(span.start)].y).abs();
            assert!(rose < 0.005, "frame {k}: the planted ankle moved {:.1} mm up or down in a frame", rose * 1e3);
            let sole = c
                .instances(&walk.poses[k], walk.world_from_model)
                .iter()
                .flat_map(|i| i.skinned_positions().collect::<Vec<_>>())
                .filter(|p| ground(*p).distance(first) < 0.25)
                .map(|p| p.y)
                .fold(f32::INFINITY, f32::min);
            assert!((-5e-4..0.005).contains(&sole), "frame {k}: the planted foot's sole at {:.1} mm", sole * 1e3);
        }
    }
}

#[test]
fn the_body_does_not_stand_still_where_a_step_ends() {
    // A step's last frame is a frame time before its end, where the next step's first is. Held there, the hips of
    // a 30 fps capture stood still for two of the walk's 60 fps frames at every seam, then caught up in the blend:
    // on `line` the frame before each of its 16 seams moved under 0.3 of a median frame's motion.
    let c = cesium_man();
    let (walk, _) = walk_on(&c, "line", true);
    // The left hip joint: it rides with the pelvis.
    let hips = footfall::walk::node_track(&walk, &c, walk.legs[0][0]);
    let moved = |k: usize| glam::Vec2::new(hips[k].x - hips[k - 1].x, hips[k].z - hips[k - 1].z).length();
    let mut motion: Vec<f32> = (1..hips.len()).map(moved).collect();
    motion.sort_by(f32::total_cmp);
    let median = motion[motion.len() / 2];
    let stills: Vec<usize> = walk.seams.iter().copied().filter(|&k| k >= 2 && moved(k - 1) < 0.3 * median).collect();
    assert!(walk.seams.len() > 5, "{} seams", walk.seams.len());
    assert!(stills.is_empty(), "the hips stand still before the seams at frames {stills:?} (median motion {median})");
}

/// No skin goes through the floor. The joints did not (at most 0.2 mm under their standing heights), but the toe
/// segment's skin reaches 15 cm ahead of CesiumMan's toe joint and went 64 mm under on `spiral` with the whole
/// library at toe-off (67 frames more than 2 cm under), and the heel 22 mm at heel strike on `line`, where the foot
/// is pitched toe-up on an ankle held at its standing height. Now the toe bends up at its joint and the ankle stands
/// as high as the heel needs: measured 0.2 mm at most on CesiumMan and 0.5 mm on RiggedFigure.
#[test]
fn no_skin_goes_through_the_floor() {
    let library = footfall::planning::prepare_library(library().clone(), Method::BEST).0;
    for file in RIGS {
        for name in ["line", "spiral"] {
            let path = PathFile::builtin(name).expect("built-in");
            let plan = fit(&library, &path, Method::BEST).expect("plan");
            let (character, walk) = stitched_onto(file, &library, &plan);
            let m = measure_walk(&walk, &character, &path);
            println!("{file} on {name}: skin {:.1} mm below the floor at most", m.skin_below_floor_mm);
            assert!(m.skin_below_floor_mm < 3.0, "{file} on {name}: skin {:.1} mm under", m.skin_below_floor_mm);
        }
    }
}

#[test]
fn a_standing_foot_points_where_its_footprint_does_on_every_rig() {
    // Subject 07 toes out and stands its foot→toe bone at another pitch than CesiumMan's or RiggedFigure's. Mapping
    // that pitch by turning the foot about the body's left (as first built) turned the feet on the ground too: 16°
    // from their footprints on average on CesiumMan, 22° at most. Measured now: 0.3° on average, 0.8° at most, on
    // both rigs.
    let lib = crate::common::captured("cmu-07");
    let path = PathFile::builtin("line").expect("built-in");
    let plan = fit(lib, &path, Method::GREEDY).expect("plan");
    for file in RIGS {
        let (character, walk) = stitched_onto(file, lib, &plan);
        let mut errors = Vec::new();
        for step in &plan.steps {
            // Halfway through the step its support foot stands flat on its footprint.
            let t = 0.5 * (step.start_s + step.end_s());
            let k = (((t - walk.start_s) * walk.fps).round() as usize).min(walk.poses.len() - 1);
            let side = step.support.side.index();
            let (ankle, toe) = (walk.legs[side][2], walk.toes[side].expect("toes mapped"));
            let world = character.world_from_nodes(&walk.poses[k], walk.world_from_model);
            let d = world[toe].w_axis.truncate() - world[ankle].w_axis.truncate();
            let yaw = footfall::motion::ground::yaw_of(glam::Vec2::new(d.x, d.z));
            errors.push(footfall::motion::ground::wrap_angle(yaw - step.support.yaw).to_degrees().abs());
        }
        let mean = errors.iter().sum::<f32>() / errors.len() as f32;
        let worst = errors.iter().copied().fold(0.0, f32::max);
        println!("{file}: feet {mean:.1}° from their footprints on average, {worst:.1}° at most");
        assert!(
            mean < 1.5 && worst < 3.0,
            "{file}: feet {mean:.1}° from their footprints on average, {worst:.1}° at most"
        );
    }
}

#[test]
fn riggedfigure_walks_with_its_shipped_bone_map() {
    let c = Character::load(&root().join("assets/characters/RiggedFigure/RiggedFigure.gltf")).expect("loads");
    let map = character_map(&c, None).expect("the shipped map beside it");
    assert!(map.missing().len() <= 2, "{:?}", map.missing());
    let (_, m) = walk_on(&c, "spiral", true);
    assert!(m.foot_skate_mm_per_frame < 0.5 && m.feet_below_floor_mm < 10.0, "{m:?}");
}

#[test]
fn rigs_that_cannot_walk_say_why() {
    let simple = Character::load(&root().join("assets/characters/RiggedSimple/RiggedSimple.gltf")).expect("loads");
    let path = PathFile::builtin("line").expect("line");
    let plan = fit(library(), &path, Method::GREEDY).expect("plan");
    let map = character_map(&simple, None).expect("a map, even if empty");
    let err = stitch(library(), &plan, &simple, &map, &StitchOptions::default()).expect_err("no legs");
    assert!(matches!(err, WalkError::Retarget(RetargetError::NoLegs { .. })), "{err}");
    let dir = tempfile::tempdir().expect("temp dir");
    let bad = dir.path().join("bad.json");
    std::fs::write(&bad, r#"{"names": {"left_foot": "NoSuchJoint"}}"#).expect("write");
    let err = character_map(&cesium_man(), Some(&bad)).expect_err("unknown joint");
    let unknown = |e: &WalkError| matches!(e, WalkError::BoneMap(BoneMapError::NoSuchJoint { role: Role::LeftFoot, name, .. }) if name == "NoSuchJoint");
    assert!(unknown(&err), "{err}");
    let err = err.to_string();
    assert_eq!(err.matches("bad.json").count(), 1, "the file named once: {err}");
    std::fs::write(&bad, r#"{"indices": {"hips": 99}}"#).expect("write");
    let err = character_map(&cesium_man(), Some(&bad)).expect_err("index past the skin");
    let skin = cesium_man().joints.len();
    assert!(
        matches!(&err, WalkError::BoneMap(BoneMapError::PastTheSkin { origin, role: Role::Hips, index: 99, joints })
            if origin == &bad && *joints == skin),
        "{err}"
    );
    // CesiumMan in centimetres with no scale to metres: a figure 150 m tall, which walks with feet never planted.
    // The size says what is wrong; one scaled back to metres at a new root walks.
    for (scale, walks) in [(100.0, false), (0.01, false), (1.0, true)] {
        let mut g =
            crate::rig_corpus::Glb::read_glb(&std::fs::read(root().join("assets/characters/CesiumMan.glb")).unwrap());
        let top = g.parents().iter().position(|p| p.is_none()).expect("a scene root");
        g.insert_parent(top, "units", glam::Mat4::from_scale(glam::Vec3::splat(scale)), false);
        let file = dir.path().join(format!("scaled_{scale}.glb"));
        g.write(&file);
        let rig = Character::load(&file).expect("loads");
        let map = character_map(&rig, None).expect("a map");
        match stitch(library(), &plan, &rig, &map, &StitchOptions::default()) {
            Ok(_) => assert!(walks, "×{scale} walked"),
            Err(e) => {
                assert!(!walks, "×{scale}: {e}");
                let named = format!("scaled_{scale}.glb");
                let oversized = |e: &WalkError| matches!(e, WalkError::Retarget(RetargetError::NotPersonSized { what, .. }) if what.ends_with(&named));
                assert!(oversized(&e), "×{scale}: {e}");
            }
        }
    }
}

fn validator() -> Option<PathBuf> {
    let dir = std::env::var_os("FOOTFALL_GLTF_VALIDATOR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join("target/gltf-validator"));
    dir.join("node_modules/gltf-validator").exists().then_some(dir)
}

#[test]
fn exported_glb_reads_back_and_passes_the_khronos_validator() {
    let c = cesium_man();
    let (walk, _) = walk_on(&c, "line", true);
    let dir = tempfile::tempdir().expect("temp dir");
    let glb = dir.path().join("walk.glb");
    write_glb(&c, &walk, &glb).expect("writes");
    let back = Character::load(&glb).expect("reads back");
    assert_eq!(back.animations.len(), 1);
    assert!((back.animations[0].duration_s - walk.duration_s()).abs() < 1e-3);
    // The animation replays the walk: same ankle position at a frame in the middle.
    let k = walk.poses.len() / 2;
    let t = k as f32 / walk.fps;
    let ours = c.world_from_nodes(&walk.poses[k], walk.world_from_model)[walk.legs[0][2]].w_axis.truncate();
    let theirs = back.world_from_nodes(&back.animated_pose(0, t), Mat4::IDENTITY)[walk.legs[0][2]].w_axis.truncate();
    assert!(ours.distance(theirs) < 1e-3, "{ours} vs {theirs}");
    if std::env::var_os("FOOTFALL_SKIP_NODE_TESTS").is_some_and(|v| v == "1") {
        eprintln!("FOOTFALL_SKIP_NODE_TESTS=1: glTF-Validator skipped on request");
        return;
    }
    let modules = validator().unwrap_or_else(|| {
        panic!("glTF-Validator not found: run ./scripts/test.sh (npm install --prefix target/gltf-validator gltf-validator)")
    });
    let out = std::process::Command::new("node")
        .arg(root().join("tests/tools/validate_gltf.js"))
        .arg(&glb)
        .env("NODE_PATH", modules.join("node_modules"))
        .output()
        .expect("node runs");
    let report = String::from_utf8_lossy(&out.stdout);
    let counts: serde_json::Value = serde_json::from_str(&report)
        .unwrap_or_else(|e| panic!("{e}: {report}{}", String::from_utf8_lossy(&out.stderr)));
    assert!(out.status.success() && counts["errors"] == 0, "{report}{}", String::from_utf8_lossy(&out.stderr));
}

fn skeleton_fk(walk: &footfall::walk::export::SkeletonWalk, frame: usize) -> Vec<Vec3> {
    let s = &walk.skeleton;
    let mut translations = s.rest_translations.clone();
    for (i, &j) in walk.translating.iter().enumerate() {
        translations[j] = walk.translations[frame][i];
    }
    let (mut p, mut r) = (vec![Vec3::ZERO; s.joint_count()], vec![glam::Quat::IDENTITY; s.joint_count()]);
    footfall::motion::kinematics::pose_frame(s, &translations, &walk.rotations[frame], &mut p, &mut r);
    p
}

#[test]
fn exported_bvh_reads_back_in_footfall() {
    // bvhio's reading of every data set's export is tests/it/roundtrip_bvh.rs; this is footfall's own reader.
    use footfall::walk::export::{BvhUnits, bvh_on_most_used_skeleton, write_bvh};
    let library = crate::common::captured("cmu-131");
    let path = PathFile::builtin("spiral").expect("spiral");
    let plan = fit(library, &path, Method::GREEDY).expect("plan");
    let (walk, _) = bvh_on_most_used_skeleton(library, &plan, &StitchOptions::default()).expect("one skeleton");
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join("walk.bvh");
    write_bvh(&walk, BvhUnits::Cm, &file).expect("writes");
    let options =
        footfall::motion::take::LoadOptions { units: Some(footfall::motion::units::Units::Cm), ..Default::default() };
    let take = footfall::motion::take::Take::load(&file, &options).expect("footfall reads it");
    assert_eq!(take.clip.frame_count(), walk.rotations.len());
    let ankle = walk.skeleton.find("LeftAnkle").expect("LeftAnkle");
    for frame in [0, 100, 600] {
        let expected = skeleton_fk(&walk, frame);
        let got = take.poses.position(frame, ankle);
        assert!(got.distance(expected[ankle]) < 1e-3, "frame {frame}: {got} vs {}", expected[ankle]);
    }
}

#[test]
fn the_hips_turn_with_a_cmu_walk() {
    // CMU's LHipJoint and RHipJoint sit exactly on the pelvis (zero offsets), so an across axis taken from them is
    // no direction at all: the character's hips kept one orientation for the whole walk while the path turned.
    let library = crate::common::captured("cmu-131");
    let path = PathFile::builtin("spiral").expect("spiral");
    let plan = fit(library, &path, Method::GREEDY).expect("plan");
    let c = cesium_man();
    let map = character_map(&c, None).expect("map");
    let walk = stitch(library, &plan, &c, &map, &StitchOptions::default()).expect("stitches");
    let hips = map.get(Role::Hips).expect("hips");
    let yaw: Vec<f32> = walk
        .poses
        .iter()
        .map(|p| {
            let x = c.world_from_nodes(p, walk.world_from_model)[hips].transform_vector3(Vec3::X);
            x.z.atan2(x.x)
        })
        .collect();
    let turned: f32 = yaw
        .windows(2)
        .map(|w| (w[1] - w[0] + std::f32::consts::PI).rem_euclid(std::f32::consts::TAU) - std::f32::consts::PI)
        .sum();
    assert!(turned.abs().to_degrees() > 270.0, "the hips turned {:.0}° over the spiral", turned.to_degrees());
}

#[test]
fn a_plan_from_another_library_is_refused_naming_the_step() {
    // Planned with the whole library, stitched with CMU 03's five steps: a plan file saved with another library.
    let plan = fit(library(), &PathFile::builtin("line").expect("built-in"), Method::GREEDY).expect("plan");
    let small = crate::common::captured("cmu-03");
    let character = cesium_man();
    let map = character_map(&character, None).expect("map");
    let err = stitch(small, &plan, &character, &map, &StitchOptions::default()).expect_err("refused");
    let (planned, step) =
        plan.steps.iter().enumerate().find(|(_, p)| p.library_step >= small.steps.len()).expect("a step past it");
    let text = err.to_string();
    assert!(
        text.contains(&format!("step {planned} refers to library step {}", step.library_step))
            && text.contains(&format!("past the library's {} steps", small.steps.len())),
        "{text}"
    );
    assert!(err.is_bad_input());
    // No steps at all says so.
    let empty = footfall::planning::plan::Plan { steps: Vec::new(), ..plan };
    let err = stitch(library(), &empty, &character, &map, &StitchOptions::default()).expect_err("refused");
    assert_eq!(err.to_string(), "plan: the plan has no steps to stitch");
}

/// Outputs are checked before the walk is planned: two on one file are refused (the file would hold only the last),
/// and one that cannot be written stops the command before any other is written.
#[test]
fn outputs_that_collide_or_cannot_be_written_are_refused_before_any_is_written() {
    let dir = tempfile::tempdir().expect("temp dir");
    let run = |args: &[&str]| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_footfall"))
            .current_dir(dir.path())
            .arg("walk")
            .args(args)
            .output()
            .expect("runs");
        (out.status.code(), crate::common::only_stderr_line(&out))
    };
    let (code, stderr) = run(&["--out", "w.glb", "--bvh", "./w.glb"]);
    assert_eq!(code, Some(2), "{stderr}");
    assert_eq!(stderr, "error: --out and --bvh both name w.glb: give each output its own file");
    assert!(!dir.path().join("w.glb").exists());
    // A folder where the BVH should go: nothing is written, not even the GLB before it.
    std::fs::create_dir(dir.path().join("taken.bvh")).expect("a folder");
    let (code, stderr) = run(&["--out", "new/w.glb", "--bvh", "taken.bvh"]);
    assert_eq!(code, Some(2), "a folder given for a file is bad input: {stderr}");
    assert_eq!(stderr, "error: taken.bvh: is a folder: give a file name in it (e.g. out/walk.png)");
    // No scratch file is left behind by the checks, nor the folder the GLB would have gone in.
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(left, vec![std::ffi::OsString::from("taken.bvh")], "{left:?}");
    // Through `..` or a link to the folder, one file is still one file.
    std::os::unix::fs::symlink(dir.path(), dir.path().join("here")).expect("a link");
    let (code, stderr) = run(&["--out", "here/w.glb", "--bvh", "taken.bvh/../w.glb"]);
    assert_eq!(code, Some(2), "{stderr}");
    assert_eq!(stderr, "error: --out and --bvh both name here/w.glb: give each output its own file");
}

/// For `nodes` of `character` over `walk`: the frames (per node) where one turns more than `limit_deg` in the world
/// from the frame before, and the most any turns in a frame, degrees.
fn fast_turns(character: &Character, walk: &Walk, nodes: &[usize], limit_deg: f32) -> (usize, f32) {
    let world: Vec<Vec<Mat4>> =
        walk.poses.iter().map(|pose| character.world_from_nodes(pose, walk.world_from_model)).collect();
    let (mut count, mut worst) = (0, 0.0f32);
    for &node in nodes {
        for k in 1..world.len() {
            let rotation = |k: usize| world[k][node].to_scale_rotation_translation().1;
            let turn = rotation(k - 1).angle_between(rotation(k)).to_degrees();
            worst = worst.max(turn);
            count += usize::from(turn > limit_deg);
        }
    }
    (count, worst)
}

/// A foot turns smoothly from frame to frame, toe-off included. Where the source's foot points nearly straight down,
/// the retargeter's and the toe clamp's directions on the ground were taken from a vector with almost none, the
/// foot's flat-pitch turn took it past vertical, and on the line CesiumMan's feet turned more than 20° from one frame
/// to the next in 72 frames (65° at most). Then 17 on CesiumMan and 22 on RiggedFigure (50° and 51° at most), the
/// toe clamp turning a foot that pointed back past vertical forward where its toe dipped. Since the ankle stands as
/// high as the foot's skin needs (the foot pivoting on its ball, `walk::toes`), the clamp has little left to do:
/// none, 12.6° and 11.9° at most.
#[test]
fn feet_do_not_snap_at_toe_off() {
    let path = PathFile::builtin("line").expect("line");
    let plan = fit(library(), &path, Method::BEST).expect("plan");
    for file in RIGS {
        let (character, walk) = stitched_onto(file, library(), &plan);
        let (snaps, worst) = fast_turns(&character, &walk, &[walk.legs[0][2], walk.legs[1][2]], 20.0);
        println!("{file}: {snaps} frames with a foot turning more than 20°, {worst:.1}° at most");
        assert!(snaps == 0, "{file}: {snaps} frames with a foot turning more than 20° ({worst:.1}° at most)");
    }
}

/// Arms swing; they do not spin about themselves. Each arm bone's frame once took the chest's forward as its second
/// axis, and where a forearm or upper arm pointed forward (a bent elbow; subject 131 walks crouched, elbows bent) it
/// turned half a turn about its own length from one frame to the next: the hand and sleeve of the mesh spun. With
/// the elbow's hinge as the second axis, measured on CesiumMan walking `line` with subject 131's steps: frames where
/// an upper arm or forearm turns more than 30° in a frame, 56 before (174° at most), none now (8.5° at most).
#[test]
fn arms_do_not_spin_about_themselves() {
    let library = crate::common::prepared("cmu-131");
    let plan = fit(library, &PathFile::builtin("line").expect("line"), Method::BEST).expect("plan");
    let character = Character::load(&root().join("assets/characters/CesiumMan.glb")).expect("loads");
    let map = character_map(&character, None).expect("map");
    let walk = stitch(library, &plan, &character, &map, &StitchOptions::default()).expect("stitches");
    let arms = [Role::LeftUpperArm, Role::LeftLowerArm, Role::RightUpperArm, Role::RightLowerArm];
    let (spins, worst) = fast_turns(&character, &walk, &arms.map(|r| map.get(r).expect("CesiumMan has arms")), 30.0);
    println!("{spins} frames with an arm bone turning more than 30°, {worst:.1}° at most");
    assert!(spins == 0, "{spins} frames with an arm bone turning more than 30° ({worst:.1}° at most)");
}

/// The character stands where the plan puts its feet: on the stones course every support ankle, halfway through its
/// step, is on its footprint, so the stones the plan lands on are the ones the exported character steps on. The
/// character's own ankle stood 4.4 cm from the capture's on CesiumMan (2.5 cm on RiggedFigure), its legs and feet
/// proportioned otherwise, and was held there.
#[test]
fn planted_ankles_stand_on_the_plan_s_footprints() {
    let path = PathFile::builtin("stones").expect("stones");
    let plan = fit(library(), &path, Method::BEST).expect("plan");
    for file in RIGS {
        let (character, walk) = stitched_onto(file, library(), &plan);
        let worst = plan
            .steps
            .iter()
            .map(|step| {
                let t = 0.5 * (step.start_s + step.end_s());
                let k = (((t - walk.start_s) * walk.fps).round() as usize).min(walk.poses.len() - 1);
                let world = character.world_from_nodes(&walk.poses[k], walk.world_from_model);
                let a = world[walk.legs[step.support.side.index()][2]].w_axis;
                glam::Vec2::new(a.x, a.z).distance(step.support.position)
            })
            .fold(0.0, f32::max);
        assert!(worst < 0.005, "{file}: a support ankle {worst:.3} m from its footprint");
    }
}
