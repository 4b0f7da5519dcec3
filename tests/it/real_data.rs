//! The motion core on the bundled real captures (assets/mocap): every data set, skeleton, unit and frame rate.

use std::path::PathBuf;

use footfall::motion::feet::Side;
use footfall::motion::ground::{ground, yaw_of};
use footfall::motion::library::Library;
use footfall::motion::units::Units;
use footfall::motion::{LibraryFileError, Warning};

fn assets() -> PathBuf {
    crate::common::mocap("")
}

fn library() -> &'static Library {
    crate::common::captured("")
}

fn steps_in(dataset: &str) -> Vec<&'static footfall::motion::steps::Step> {
    let lib = library();
    lib.steps.iter().filter(|s| lib.sources[s.source].dataset == dataset).collect()
}

#[test]
fn every_dataset_parses_and_yields_steps() {
    let lib = library();
    assert_eq!(lib.sources.len(), 12 + 2 + 2 + 24 + 12);
    // Lower bounds a little under what the figures show (47, 5, 19, 224, 108): losing a few steps to a parameter
    // change is fine, losing a data set's worth is a bug.
    for (dataset, min_steps) in [("cmu-07", 40), ("cmu-03", 4), ("cmu-131", 12), ("bandai", 190), ("bandai-1", 95)] {
        let n = steps_in(dataset).len();
        assert!(n >= min_steps, "{dataset}: {n} steps, expected at least {min_steps}");
        let left = steps_in(dataset).iter().filter(|s| s.swing == Side::Left).count();
        assert!(left * 3 >= n && left * 3 <= 2 * n, "{dataset}: {left} of {n} steps swing left");
    }
}

#[test]
fn units_and_rates_are_found_per_skeleton() {
    for src in &library().sources {
        let (units, fps) = match src.dataset.as_str() {
            "cmu-131" => (Units::Cmu, 120.0),
            "bandai" | "bandai-1" => (Units::Cm, 30.0),
            _ => (Units::Cm, 60.0),
        };
        assert_eq!(src.units, units, "{}", src.path.display());
        assert!(src.units_inferred);
        assert!((src.fps - fps).abs() < 0.1, "{}: {} fps", src.path.display(), src.fps);
        // A human pelvis-to-ankle chain, whichever unit the file was written in.
        let leg = src.skeleton.chain_length(src.feet.pelvis, src.feet.foot(Side::Left).ankle);
        assert!((0.75..1.15).contains(&leg), "{}: leg {leg} m", src.path.display());
    }
}

#[test]
fn t_pose_frames_of_subject_07_are_dropped() {
    for src in library().sources.iter().filter(|s| s.dataset == "cmu-07") {
        let name = src.path.file_name().unwrap().to_string_lossy().into_owned();
        let expected = if name == "007_01.bvh" || name == "007_02.bvh" { 0 } else { 1 };
        assert_eq!(src.dropped_frames, expected, "{name}");
    }
    assert!(library().sources.iter().filter(|s| s.dataset != "cmu-07").all(|s| s.dropped_frames == 0));
}

#[test]
fn walking_steps_are_human_sized() {
    for dataset in ["cmu-07", "bandai", "bandai-1", "cmu-03"] {
        for s in steps_in(dataset) {
            let (len, dur) = (s.length_m(), s.duration_s());
            assert!((0.2..1.2).contains(&len), "{dataset} step {}..{}: length {len} m", s.first_frame, s.end_frame);
            assert!((0.2..1.5).contains(&dur), "{dataset} step {}..{}: duration {dur} s", s.first_frame, s.end_frame);
        }
    }
    // Subject 131 shuffles, crouches and stops: its steps may be short, but never longer than a stride or a pause.
    for s in steps_in("cmu-131") {
        assert!(
            s.length_m() < 1.2 && (0.1..1.5).contains(&s.duration_s()),
            "131 step {}: {} m {} s",
            s.first_frame,
            s.length_m(),
            s.duration_s()
        );
    }
}

#[test]
fn every_step_lands_its_swing_foot_within_itself() {
    // Subject 131's 131_01 lifts the support foot 7 frames before the swing foot lands (contact detection trims
    // both): the step still ends at touchdown, and the next one starts there (found by tests/it/properties.rs).
    for s in &library().steps {
        assert!(
            s.first_frame < s.touchdown_frame && s.touchdown_frame <= s.end_frame,
            "{:?} step of source {}: frames {}..{}, touchdown {}",
            s.swing,
            s.source,
            s.first_frame,
            s.end_frame,
            s.touchdown_frame
        );
    }
}

#[test]
fn sides_alternate_within_a_trial() {
    let lib = library();
    let (mut chained, mut double_taps) = (0, 0);
    for (i, src) in lib.sources.iter().enumerate() {
        let steps: Vec<_> = lib.steps_of(i).collect();
        for pair in steps.windows(2) {
            assert!(
                pair[0].end_frame <= pair[1].first_frame,
                "{}: steps overlap at {}",
                src.path.display(),
                pair[1].first_frame
            );
            if pair[0].end_frame != pair[1].first_frame {
                continue;
            }
            chained += 1;
            if pair[0].swing == pair[1].swing {
                // Only subject 131, who shuffles and stops, taps one foot twice while the other stays down.
                assert_eq!(
                    src.dataset,
                    "cmu-131",
                    "{}: same side twice at frame {}",
                    src.path.display(),
                    pair[1].first_frame
                );
                double_taps += 1;
            }
        }
    }
    // Most steps of these walks follow one another without a gap.
    assert!(chained * 10 >= (lib.steps.len() - lib.sources.len()) * 8, "{chained} of {} steps chain", lib.steps.len());
    assert!(double_taps <= 3, "{double_taps} double taps");
}

#[test]
fn normalised_steps_start_on_the_support_foot_facing_x() {
    let lib = library();
    for s in &lib.steps {
        let src = &lib.sources[s.source];
        let foot = src.feet.foot(s.support());
        let first = s.joint_positions(&src.skeleton, &src.translating_joints, 0);
        let mid = s.joint_positions(&src.skeleton, &src.translating_joints, (s.touchdown_frame - s.first_frame) / 2);
        // The footprint is the ankle's mean over the whole stance; a planted ankle stays within a few cm of it.
        for (when, pose) in [("first frame", &first), ("mid swing", &mid)] {
            let at = ground(pose[foot.ankle]);
            assert!(at.length() < 0.08, "{}: support ankle {at} m from the origin at {when}", src.path.display());
        }
        let toe = ground(mid[foot.toe.unwrap()] - mid[foot.ankle]);
        // Subject 131 pivots on its planted feet as it turns and crouches; the footprint holds its mean yaw.
        let max_yaw = if src.dataset == "cmu-131" { 0.8 } else { 0.2 };
        assert!(yaw_of(toe).abs() < max_yaw, "{}: support foot yaw {} rad", src.path.display(), yaw_of(toe));
        // And the floor under it is at height 0: flat at mid swing, maybe still rolling onto the toes at the start.
        for (pose, above) in [(&mid, 0.04), (&first, 0.08)] {
            let low = pose[foot.ankle].y.min(pose[foot.toe.unwrap()].y);
            assert!(
                (-1e-4..above).contains(&low),
                "{} step {}: support foot {low} m above its floor",
                src.path.display(),
                s.first_frame
            );
        }
        // The stored root path is the replayed pelvis.
        assert!((ground(first[src.feet.pelvis]) - s.root[0]).length() < 1e-4);
    }
}

#[test]
fn backward_and_sideways_walks_give_their_counted_steps_going_their_way() {
    // SOURCES.md counts 11–15 steps in each backward take and 5–9 in each sideways one. Backward, the swing foot lands
    // behind the support foot (whose toes face +X in a step) and the pelvis goes back; the "sideways" takes are
    // diagonal walks (assets/README.md), so their feet land ahead and to the side they head for.
    let lib = library();
    for (i, src) in lib.sources.iter().enumerate().filter(|(_, s)| s.dataset == "bandai-1") {
        let name = src.path.file_name().unwrap().to_string_lossy().into_owned();
        let steps: Vec<_> = lib.steps_of(i).collect();
        let backward = name.contains("walk-back");
        let counted = if backward { 11..=15 } else { 5..=9 };
        assert!(counted.contains(&steps.len()), "{name}: {} steps", steps.len());
        for s in steps {
            let (to, moved) = (s.swing_end.position, s.root[s.root.len() - 1] - s.root[0]);
            if backward {
                assert!(to.x < -0.25 && moved.x < -0.2, "{name} step {}: lands at {to}, pelvis {moved}", s.first_frame);
            } else {
                assert!(to.x > 0.2 && moved.x > 0.2, "{name} step {}: lands at {to}, pelvis {moved}", s.first_frame);
            }
            assert!(s.root_heading.iter().all(|h| h.abs() < 1.2), "{name} step {}: hips turned away", s.first_frame);
        }
    }
}

#[test]
fn starts_and_stops_are_the_captures_standing_ends() {
    let lib = library();
    let marked = |dataset: &str| {
        let steps = steps_in(dataset);
        (steps.iter().filter(|s| s.starts_from_rest).count(), steps.iter().filter(|s| s.ends_at_rest).count())
    };
    // These walk from the first frame to the last.
    for dataset in ["cmu-07", "cmu-03", "bandai-1"] {
        assert_eq!(marked(dataset), (0, 0), "{dataset}");
    }
    // Of Bandai's, only walk_normal_001 sets off from standing; its pelvis is already moving (0.27 m/s) at the first
    // step's first frame, 0.3 s before the foot lifts, and at rest before that.
    assert_eq!(marked("bandai"), (1, 0));
    let steps_of = |name: &str| {
        let i = lib.sources.iter().position(|s| s.path.ends_with(name)).expect("bundled");
        lib.steps_of(i).collect::<Vec<_>>()
    };
    assert!(steps_of("dataset-2_walk_normal_001.bvh")[0].starts_from_rest);
    // Subject 131 starts, walks and stops (131_01), and shuffles from standing to standing (131_02).
    let walk = steps_of("131_01.bvh");
    let flags: Vec<(bool, bool)> = walk.iter().map(|s| (s.starts_from_rest, s.ends_at_rest)).collect();
    let last = flags.len() - 1;
    for (k, f) in flags.iter().enumerate() {
        assert_eq!(*f, (k == 0, k == last), "131_01 step {k} of {}: {flags:?}", flags.len());
    }
    let (starts, stops) = marked("cmu-131");
    assert!((5..=10).contains(&starts) && (5..=10).contains(&stops), "cmu-131: {starts} starts, {stops} stops");
}

#[test]
fn saved_library_round_trips() {
    let lib = library();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("all.fflib");
    lib.save(&path).unwrap();
    assert!(Library::is_library_file(&path));
    assert_eq!(&Library::load(&path).unwrap(), lib);
    // A damaged file is refused with a clear error, never a panic.
    let mut bytes = std::fs::read(&path).unwrap();
    bytes.truncate(bytes.len() / 2);
    let e = Library::from_bytes(&bytes, &path).unwrap_err();
    assert!(
        matches!(&e, footfall::motion::Error::Library { path: p, problem: LibraryFileError::Corrupt(_) } if p == &path),
        "{e}"
    );
    bytes[8] = 99;
    let e = Library::from_bytes(&bytes, &path).unwrap_err();
    assert!(
        matches!(&e, footfall::motion::Error::Library { problem: LibraryFileError::Version { found: 99, expected }, .. }
            if *expected != 99),
        "{e}"
    );
}

/// `bvh` as a Z-up exporter writes it: the root's offset, translation and rotation turned +90° about X, so what
/// was up along +Y is up along +Z. Rotations are written back in the root's own channel order.
fn z_up_variant(bvh: &footfall::motion::bvh::Bvh) -> footfall::motion::bvh::Bvh {
    use footfall::motion::bvh::Channel;
    use glam::{EulerRot, Quat, Vec3};
    let turn = Quat::from_rotation_x(std::f32::consts::FRAC_PI_2);
    let mut out = bvh.clone();
    let root = out.joints.iter().position(|j| j.parent.is_none()).expect("a root");
    out.joints[root].offset = turn * out.joints[root].offset;
    let (channels, first) = (out.joints[root].channels.clone(), out.joints[root].first_channel);
    let slot = |c: Channel| channels.iter().position(|&x| x == c).map(|k| first + k);
    let position = [Channel::Xposition, Channel::Yposition, Channel::Zposition].map(slot);
    let rotation: Vec<(usize, Channel)> = channels
        .iter()
        .enumerate()
        .filter(|(_, c)| matches!(c, Channel::Xrotation | Channel::Yrotation | Channel::Zrotation))
        .map(|(k, &c)| (first + k, c))
        .collect();
    let order: String = rotation.iter().map(|(_, c)| format!("{c:?}").remove(0)).collect();
    let euler = match order.as_str() {
        "XYZ" => EulerRot::XYZ,
        "XZY" => EulerRot::XZY,
        "YXZ" => EulerRot::YXZ,
        "YZX" => EulerRot::YZX,
        "ZXY" => EulerRot::ZXY,
        "ZYX" => EulerRot::ZYX,
        other => panic!("root rotation order {other}"),
    };
    for frame in out.values.chunks_mut(bvh.channel_count) {
        let p = position.map(|s| s.map_or(0.0, |s| frame[s]));
        let turned = turn * Vec3::from(p);
        for (s, v) in position.iter().zip(turned.to_array()) {
            if let Some(s) = s {
                frame[*s] = v;
            }
        }
        let cs: Vec<Channel> = rotation.iter().map(|r| r.1).collect();
        let vs: Vec<f32> = rotation.iter().map(|r| frame[r.0]).collect();
        let (a, b, c) = (turn * footfall::motion::clip::channel_rotation(&cs, &vs)).to_euler(euler);
        for ((s, _), v) in rotation.iter().zip([a, b, c]) {
            frame[*s] = v.to_degrees();
        }
    }
    out
}

/// A Z-up export of a capture reads as the capture: the up axis is found from where its legs point, with nothing to
/// pass, and the steps are the same. Read as Y up on purpose, it says why its steps are wrong.
#[test]
fn a_z_up_capture_is_read_as_z_up_without_being_told() {
    use footfall::motion::bvh::Bvh;
    use footfall::motion::steps::{StepParams, extract_steps};
    use footfall::motion::take::{LoadOptions, Take};
    use footfall::motion::units::UpAxis;
    for file in ["bandai/dataset-2_walk_normal_001.bvh", "cmu-07/007_05.bvh", "cmu-131/131_01.bvh"] {
        let path = assets().join(file);
        let bvh = Bvh::from_path(&path).unwrap();
        let steps = |bvh: &Bvh, up: Option<UpAxis>| {
            let take = Take::from_bvh(bvh, &path, &LoadOptions { up, ..LoadOptions::default() }).unwrap();
            let lengths: Vec<f32> =
                extract_steps(&take, 0, &StepParams::default()).steps.iter().map(|s| s.length_m()).collect();
            (take.up, take.warnings, lengths)
        };
        let (up, warnings, original) = steps(&bvh, None);
        assert_eq!(up, UpAxis::Y, "{file}");
        let about_up =
            |w: &Warning| matches!(w, Warning::ReadAsZUp | Warning::LegsNotDown { .. } | Warning::UpUnclear { .. });
        assert!(!warnings.iter().any(about_up), "{file}: {warnings:?}");
        assert!(original.len() >= 2, "{file}: {} steps", original.len());
        let z_up = z_up_variant(&bvh);
        let (up, warnings, lengths) = steps(&z_up, None);
        assert_eq!(up, UpAxis::Z, "{file}");
        assert!(warnings.contains(&Warning::ReadAsZUp), "{file}: {warnings:?}");
        assert_eq!(lengths.len(), original.len(), "{file}");
        for (a, b) in lengths.iter().zip(&original) {
            assert!((a - b).abs() < 1e-3, "{file}: step {a} m, as captured {b} m");
        }
        // Told Y up, the same file walks on its side: steps a fraction of their length, and a warning that says so.
        let (_, warnings, wrong) = steps(&z_up, Some(UpAxis::Y));
        assert!(
            warnings
                .iter()
                .any(|w| matches!(w, Warning::LegsNotDown { up: UpAxis::Y, legs } if legs.y > -0.5 * legs.length())),
            "{file}: {warnings:?}"
        );
        let mean = |v: &[f32]| v.iter().sum::<f32>() / v.len().max(1) as f32;
        assert!(mean(&wrong) < 0.5 * mean(&original), "{file}: {} against {}", mean(&wrong), mean(&original));
    }
}

/// A unit that makes no human leg is said to be wrong, with the unit that would make one.
#[test]
fn a_unit_that_makes_no_person_is_named() {
    use footfall::motion::take::{LoadOptions, Take};
    let path = assets().join("bandai/dataset-2_walk_normal_001.bvh");
    let take = |units| Take::load(&path, &LoadOptions { units, ..LoadOptions::default() }).unwrap().warnings;
    let about_unit = |w: &Warning| matches!(w, Warning::UnlikelyLegs { .. });
    assert!(!take(None).iter().any(about_unit), "{:?}", take(None));
    for wrong in [Units::M, Units::Mm] {
        let warnings = take(Some(wrong));
        assert!(
            warnings
                .iter()
                .any(|w| matches!(w, Warning::UnlikelyLegs { inferred: false, other: Some((Units::Cm, m)), .. }
                if (m - 0.87).abs() < 0.005)),
            "{wrong}: {warnings:?}"
        );
    }
}
