//! Ground truth for the BVH export: every bundled data set (each skeleton layout: CC_Base, CMU, Bandai's
//! `joint_Root` with 6-channel joints) on `line`, `spiral` and `zigzag`, and the whole library's mixed plan on other
//! skeletons, written as BVH and read back by PyPI bvhio, an independent reader. On every frame and every joint the
//! positions bvhio computes must be within 1 mm of the stitched walk's own (the forward kinematics of the walk that
//! footfall poses), and the motion must be a body's: hips above the floor, no joint jumping between frames, ankles
//! not under their standing height.

use std::path::{Path, PathBuf};

use footfall::motion::bvh::Bvh;
use footfall::motion::library::Library;
use footfall::motion::take::{LoadOptions, Take};
use footfall::planning::path::PathFile;
use footfall::planning::{Method, fit};
use footfall::walk::Walk;
use footfall::walk::character::Character;
use footfall::walk::export::{
    BvhUnits, SkeletonWalk, euler_near, most_used_source, skeleton_walk, standing_source, standing_take,
    stitch_onto_skeleton, write_bvh,
};
use footfall::walk::retarget::{Role, character_map};
use footfall::walk::stitch::{StitchOptions, stitch};
use glam::{EulerRot, Vec3};

use crate::common::root;

fn whole_library() -> &'static Library {
    crate::common::prepared("")
}

/// One export to check: the walk as footfall poses it, and what was written.
struct Case {
    label: String,
    target: Character,
    walk: Walk,
    written: SkeletonWalk,
    units: BvhUnits,
    file: PathBuf,
}

/// World positions of the target's nodes in every frame of the walk, by node name.
fn truth(case: &Case) -> Vec<Vec<Vec3>> {
    case.walk
        .poses
        .iter()
        .map(|pose| {
            case.target.world_from_nodes(pose, case.walk.world_from_model).iter().map(|m| m.w_axis.truncate()).collect()
        })
        .collect()
}

/// Reads every case's file with bvhio and returns, per case, the worst joint error in metres and frames checked.
fn read_back(cases: &[Case]) -> Vec<(f32, usize)> {
    let out = std::process::Command::new(crate::common::python())
        .arg(root().join("tests/tools/bvh_world.py"))
        .args(cases.iter().map(|c| &c.file))
        .output()
        .expect("python runs");
    assert!(out.status.success(), "bvhio: {}", String::from_utf8_lossy(&out.stderr));
    cases
        .iter()
        .map(|case| {
            let names: Vec<String> = std::fs::read_to_string(case.file.with_extension("bvh.names"))
                .expect("names")
                .lines()
                .map(str::to_string)
                .collect();
            let bytes = std::fs::read(case.file.with_extension("bvh.world")).expect("positions");
            let values: Vec<f32> =
                bytes.chunks_exact(4).map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect();
            let frames = case.written.rotations.len();
            assert_eq!(names.len(), case.written.skeleton.joint_count(), "{}: joints read", case.label);
            assert_eq!(values.len(), frames * names.len() * 3, "{}: every frame read", case.label);
            let per_metre = if case.units == BvhUnits::Cm { 100.0 } else { 1.0 };
            // Written names are the node names (made one word); map them back to the target's nodes.
            let node_of: Vec<usize> = names
                .iter()
                .map(|n| {
                    case.target
                        .nodes
                        .iter()
                        .position(|node| node.name.replace(char::is_whitespace, "_") == *n)
                        .unwrap_or_else(|| panic!("{}: joint {n} is not a node of the target", case.label))
                })
                .collect();
            let truth = truth(case);
            let mut worst = 0.0f32;
            for (frame, expected) in truth.iter().enumerate() {
                for (j, &node) in node_of.iter().enumerate() {
                    let k = (frame * names.len() + j) * 3;
                    let got = Vec3::new(values[k], values[k + 1], values[k + 2]) / per_metre;
                    worst = worst.max(got.distance(expected[node]));
                }
            }
            (worst, frames)
        })
        .collect()
}

/// The motion must be a body's: hips above half their standing height (subject 131 crouches) and, with the root, moving under 5 cm a
/// frame at 60 fps (3 m/s; walking is under 2), no leg joint jumping 20 cm in a frame (a knee flipping through, a
/// lever swinging), ankles no more than 10 mm below their standing height. Returns the lowest hips height, the
/// fastest hips or root and the fastest leg joint, m and m per frame.
fn assert_plausible(case: &Case) -> [f32; 3] {
    let names: Vec<String> = case.target.nodes.iter().map(|n| n.name.clone()).collect();
    let map = character_map(&case.target, None).expect("map");
    let hips = map.get(Role::Hips).expect("hips");
    let truth = truth(case);
    let lowest_hips = truth.iter().map(|p| p[hips].y).fold(f32::INFINITY, f32::min);
    let standing = case.target.world_from_nodes(&case.target.rest_pose(), case.walk.world_from_model)[hips].w_axis.y;
    assert!(
        lowest_hips > 0.5 * standing,
        "{}: hips down to {lowest_hips:.2} m, standing at {standing:.2} m",
        case.label
    );
    let fastest = |joints: &mut dyn Iterator<Item = usize>| {
        let joints: Vec<usize> = joints.collect();
        let mut worst = (0.0f32, 0, 0);
        for (k, pair) in truth.windows(2).enumerate() {
            for &j in &joints {
                let d = pair[1][j].distance(pair[0][j]);
                if d > worst.0 {
                    worst = (d, k, j);
                }
            }
        }
        worst
    };
    let legs = Role::ALL.iter().filter(|r| format!("{r:?}").contains("Leg") || format!("{r:?}").contains("Foot"));
    let legs: Vec<usize> = legs.filter_map(|&r| map.get(r)).collect();
    let roots: Vec<usize> = (0..names.len()).filter(|&j| case.target.nodes[j].parent.is_none()).collect();
    let (body, leg) = (fastest(&mut std::iter::once(hips).chain(roots)), fastest(&mut legs.iter().copied()));
    for (limit, worst) in [(0.05, body), (0.2, leg)] {
        assert!(
            worst.0 < limit,
            "{}: {} moves {:.3} m between frames {} and {}",
            case.label,
            names[worst.2],
            worst.0,
            worst.1,
            worst.1 + 1
        );
    }
    // The upper body goes with the hips: CC_Base's spine hangs from the pelvis's parent, and moving only the pelvis
    // left its neck standing at the start, 2 m from the feet by frame 300 of `spiral`.
    if let Some(neck) = map.get(Role::Neck).or(map.get(Role::Head)).or(map.get(Role::Chest)) {
        let standing = truth[0][neck].distance(truth[0][hips]);
        let farthest = truth.iter().map(|p| p[neck].distance(p[hips])).fold(0.0f32, f32::max);
        assert!(
            farthest < 1.25 * standing,
            "{}: {} up to {farthest:.2} m from the hips, {standing:.2} m on the first frame",
            case.label,
            names[neck]
        );
    }
    for s in 0..2 {
        let ankle = case.walk.legs[s][2];
        let lowest = truth.iter().map(|p| p[ankle].y).fold(f32::INFINITY, f32::min);
        assert!(
            lowest > case.walk.ankle_height_m[s] - 0.010,
            "{}: {} down to {:.1} mm below its standing height",
            case.label,
            names[ankle],
            (case.walk.ankle_height_m[s] - lowest) * 1e3
        );
    }
    // The feet's other joints stand on the floor too: mapped ones (toe bases) within 1 cm, unmapped ones (CC_Base's
    // five toe tips beyond its toe base, which the foot carries rigidly) within 3 cm.
    let floor = case.target.world_from_nodes(&case.target.rest_pose(), case.walk.world_from_model);
    let mapped: Vec<usize> = Role::ALL.iter().filter_map(|&r| map.get(r)).collect();
    let mut feet: Vec<usize> = case.walk.legs.iter().map(|l| l[2]).collect();
    for (j, node) in case.target.nodes.iter().enumerate() {
        if node.parent.is_some_and(|p| feet.contains(&p)) {
            feet.push(j);
        }
    }
    let below = truth
        .iter()
        .flat_map(|p| feet.iter().map(move |&j| (p[j].y, j)))
        .filter(|&(y, j)| y < floor[j].w_axis.y.min(0.0) - if mapped.contains(&j) { 0.010 } else { 0.030 })
        .min_by(|a, b| a.0.total_cmp(&b.0));
    assert!(below.is_none(), "{}: {:?} under the floor", case.label, below.map(|(y, j)| (&names[j], y)));
    [lowest_hips, body.0, leg.0]
}

/// How the rotation channels move between frames against how far their joints turn: per frame and joint, the
/// largest change of one channel and the joint's own turn (the angle between its local rotations), degrees.
struct ChannelMotion {
    /// Frames where some channel changes by more than 30°.
    frames_over_30: usize,
    /// The largest change of one channel in one frame.
    steepest_deg: f64,
    /// The largest amount by which a channel's change exceeds twice its joint's turn.
    worst_excess_deg: f64,
}

fn channel_motion(walk: &SkeletonWalk, channels: impl Fn(usize, usize) -> [f64; 3]) -> ChannelMotion {
    let mut m = ChannelMotion { frames_over_30: 0, steepest_deg: 0.0, worst_excess_deg: 0.0 };
    for f in 1..walk.rotations.len() {
        let mut over = false;
        for j in 0..walk.skeleton.joint_count() {
            let (a, b) = (channels(f - 1, j), channels(f, j));
            let change = (0..3).map(|k| (b[k] - a[k]).abs()).fold(0.0, f64::max);
            let turn = f64::from(walk.rotations[f - 1][j].angle_between(walk.rotations[f][j]).to_degrees());
            over |= change > 30.0;
            m.steepest_deg = m.steepest_deg.max(change);
            m.worst_excess_deg = m.worst_excess_deg.max(change - 2.0 * turn);
        }
        m.frames_over_30 += usize::from(over);
    }
    m
}

/// The written file's rotation channels (degrees, in the file's order) and, for comparison, Z X Y on every joint as
/// the export wrote before it picked orders.
fn written_and_zxy_motion(case: &Case) -> (ChannelMotion, ChannelMotion) {
    let bvh = Bvh::from_path(&case.file).expect("reads back");
    let written = &case.written;
    let joint_of: Vec<&footfall::motion::bvh::BvhJoint> = written
        .skeleton
        .names
        .iter()
        .map(|n| bvh.joints.iter().find(|j| j.name == *n).expect("every joint written"))
        .collect();
    let file = channel_motion(written, |f, j| {
        let joint = joint_of[j];
        let values = bvh.frame(f);
        let mut e = [0.0; 3];
        let rotations = joint.channels.iter().enumerate().filter(|(_, c)| !c.is_position());
        for (slot, (i, _)) in e.iter_mut().zip(rotations) {
            *slot = f64::from(values[joint.first_channel + i]);
        }
        e
    });
    let mut zxy: Vec<Vec<[f64; 3]>> = Vec::new();
    for frame in &written.rotations {
        let previous = zxy.last();
        zxy.push(
            frame.iter().enumerate().map(|(j, &q)| euler_near(q, EulerRot::ZXY, previous.map(|p| p[j]))).collect(),
        );
    }
    let zxy_motion = channel_motion(written, |f, j| zxy[f][j].map(f64::to_degrees));
    (file, zxy_motion)
}

fn check(cases: Vec<Case>) {
    let mut plausible = Vec::new();
    for case in &cases {
        write_bvh(&case.written, case.units, &case.file).expect("writes");
        plausible.push(assert_plausible(case));
    }
    println!(
        "| export | frames with a channel over 30° (Z X Y) | steepest channel (Z X Y) | worst over twice the joint's turn (Z X Y) |\n|---|---|---|---|"
    );
    let motions: Vec<(ChannelMotion, ChannelMotion)> = cases.iter().map(written_and_zxy_motion).collect();
    for (case, (file, zxy)) in cases.iter().zip(&motions) {
        println!(
            "| {} | {} ({}) | {:.1}° ({:.1}°) | {:.1}° ({:.1}°) |",
            case.label,
            file.frames_over_30,
            zxy.frames_over_30,
            file.steepest_deg,
            zxy.steepest_deg,
            file.worst_excess_deg,
            zxy.worst_excess_deg
        );
    }
    let results = read_back(&cases);
    println!(
        "| export | frames | joints | worst joint error (bvhio) | lowest hips | fastest hips/root | fastest leg joint \
         |\n|---|---|---|---|---|---|---|"
    );
    for ((case, (worst, frames)), p) in cases.iter().zip(&results).zip(&plausible) {
        println!(
            "| {} | {frames} | {} | {:.3} mm | {:.2} m | {:.1} mm/frame | {:.1} mm/frame |",
            case.label,
            case.written.skeleton.joint_count(),
            worst * 1e3,
            p[0],
            p[1] * 1e3,
            p[2] * 1e3
        );
    }
    for (case, (worst, _)) in cases.iter().zip(&results) {
        assert!(*worst < 1e-3, "{}: bvhio reads joints {:.2} mm from the walk", case.label, worst * 1e3);
    }
    // Z X Y on every joint moved some channel 27–79° further than twice its joint's turn on 14 of these 16 exports
    // (CC_Base's calves and feet, Bandai's feet on spiral); with each joint's order picked, 13° at most on a source
    // skeleton and 33° on Bandai's upper arm in the mixed walk, where no order keeps clear of its lock.
    for (case, (file, zxy)) in cases.iter().zip(&motions) {
        assert!(
            file.worst_excess_deg < 35.0 && file.frames_over_30 <= zxy.frames_over_30,
            "{}: a rotation channel moves {:.1}° more than twice its joint's turn; {} frames with a channel over 30° \
             (Z X Y: {})",
            case.label,
            file.worst_excess_deg,
            file.frames_over_30,
            zxy.frames_over_30
        );
    }
}

fn on_source_skeleton(library: &Library, label: &str, path: &str, dir: &Path, units: BvhUnits) -> Case {
    let plan = fit(library, &PathFile::builtin(path).expect("built-in"), Method::BEST).expect("plan");
    let source = most_used_source(library, &plan).expect("a source");
    let target = standing_source(library, source).expect("standing");
    let end_sites = library.sources[source].skeleton.end_sites.clone();
    let (written, walk) =
        stitch_onto_skeleton(library, &plan, &target, Some(&end_sites), &StitchOptions::default()).expect("stitches");
    Case {
        label: format!("{label} × {path}"),
        target,
        walk,
        written,
        units,
        file: dir.join(format!("{label}-{path}.bvh")),
    }
}

#[test]
fn every_data_set_on_every_path_reads_back_in_bvhio_within_a_millimetre() {
    let dir = tempfile::tempdir().expect("temp dir");
    let mut cases = Vec::new();
    for dataset in ["bandai", "cmu-07", "cmu-131", "cmu-03"] {
        let library = crate::common::prepared(dataset);
        for path in ["line", "spiral", "zigzag"] {
            cases.push(on_source_skeleton(library, dataset, path, dir.path(), BvhUnits::M));
        }
    }
    // Bandai's root is a reference joint with 6-channel joints below it: the layout whose export was broken.
    assert!(cases[0].written.skeleton.names[0] == "joint_Root" && cases[0].written.translating.len() >= 2);
    check(cases);
}

#[test]
fn the_whole_librarys_walk_is_written_on_one_skeleton_in_metres_or_centimetres() {
    let dir = tempfile::tempdir().expect("temp dir");
    let library = whole_library();
    // Mixed plans: steps of several skeletons retargeted onto the one that gave the most.
    let mut cases = vec![
        on_source_skeleton(library, "all", "stopgo", dir.path(), BvhUnits::M),
        on_source_skeleton(library, "all-cm", "zigzag", dir.path(), BvhUnits::Cm),
    ];
    // stopgo's starts and stops take steps from every data set (measured: all five).
    let plan = fit(library, &PathFile::builtin("stopgo").expect("stopgo"), Method::BEST).expect("plan");
    let sources: std::collections::BTreeSet<&str> =
        plan.steps.iter().map(|p| library.sources[library.steps[p.library_step].source].dataset.as_str()).collect();
    assert!(sources.len() > 1, "the stopgo plan should mix data sets, has {sources:?}");
    // A skeleton from a BVH file the user gives (--bvh-skeleton), here CMU subject 131's.
    let file = root().join("assets/mocap/cmu-131").read_dir().expect("cmu-131").flatten().next().expect("a file");
    let take = Take::load(&file.path(), &LoadOptions::default()).expect("loads");
    let target = standing_take(&take);
    let (written, walk) =
        stitch_onto_skeleton(library, &plan, &target, Some(&take.clip.skeleton.end_sites), &StitchOptions::default())
            .expect("stitches");
    println!("fps {} seams {:?}", walk.fps, walk.seams);
    for p in &plan.steps {
        let st = &library.steps[p.library_step];
        println!(
            "{:.2}s {} {} {:?} mirrored {} rest {}{} adapt {:?}",
            p.start_s,
            library.sources[st.source].dataset,
            p.source_file.display(),
            p.swing,
            st.mirrored,
            st.starts_from_rest as u8,
            st.ends_at_rest as u8,
            p.adapt
        );
    }
    cases.push(Case {
        label: "all × stopgo on cmu-131's file".into(),
        target,
        walk,
        written,
        units: BvhUnits::M,
        file: dir.path().join("file.bvh"),
    });
    // The character's own joints (--bvh-skeleton character).
    let character = Character::load(&root().join("assets/characters/CesiumMan.glb")).expect("loads");
    let map = character_map(&character, None).expect("map");
    let walk = stitch(library, &plan, &character, &map, &StitchOptions::default()).expect("stitches");
    let written = skeleton_walk(&character, &walk, None);
    cases.push(Case {
        label: "all × stopgo on CesiumMan".into(),
        target: character,
        walk,
        written,
        units: BvhUnits::Cm,
        file: dir.path().join("cesium.bvh"),
    });
    check(cases);
}
