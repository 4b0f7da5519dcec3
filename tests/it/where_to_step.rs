//! Where the feet go (issue 15): facing, a goal stance, keep-out ground and stepping stones, on the built-in courses
//! planned with `best` over the bundled library; the path format against its JSON schema.
//!
//! `cargo test --release --test it -- where_to_step::course_table --nocapture` prints the measured table (alone, so
//! the planning times are not shared with other tests).

use std::path::{Path as FsPath, PathBuf};
use std::sync::OnceLock;
use std::time::Instant;

use footfall::motion::feet::Side;
use footfall::motion::ground::{wrap_angle, yaw_of};
use footfall::motion::kinematics::heading_from_hips;
use footfall::motion::library::Library;
use footfall::planning::footprint::FootOutline;
use footfall::planning::metrics::{PlanMetrics, final_feet, lag_warnings, measure, stance_errors, stone_errors};
use footfall::planning::path::{COURSE_NAMES, Path, PathFile, Region};
use footfall::planning::plan::Plan;
use footfall::planning::warning::{FacingCause, LagCause, StoneCause, Warning};
use footfall::planning::{Method, StepFeatures, fit, walks_forwards};
use footfall::walk::character::Character;
use footfall::walk::retarget::character_map;
use footfall::walk::stitch::{StitchOptions, stitch};
use glam::{Vec2, Vec3};
use serde_json::Value;

use crate::common::root;

/// The default library, mirrored as `best` plans with it.
fn library() -> &'static Library {
    crate::common::prepared("")
}

/// One course planned and measured.
struct Row {
    name: &'static str,
    path: Path,
    plan: Plan,
    metrics: PlanMetrics,
    stones_m: Vec<f32>,
    warnings: Vec<Warning>,
}

fn plan_course(name: &'static str) -> Row {
    let path = PathFile::builtin(name).expect("built-in course");
    // Timed on the second run, as the viewer's refits are: the first also starts the thread pool.
    fit(library(), &path, Method::BEST).expect("fits");
    let started = Instant::now();
    let plan = fit(library(), &path, Method::BEST).expect("fits");
    let metrics = measure(&plan, &path, started.elapsed().as_secs_f64() * 1e3);
    let stones_m = stone_errors(&plan, &path);
    let warnings = lag_warnings(&plan, &path, library());
    Row { name, path, plan, metrics, stones_m, warnings }
}

fn rows() -> &'static [Row] {
    static ROWS: OnceLock<Vec<Row>> = OnceLock::new();
    ROWS.get_or_init(|| COURSE_NAMES.iter().map(|&n| plan_course(n)).collect())
}

fn row(name: &str) -> &'static Row {
    rows().iter().find(|r| r.name == name).expect("a course")
}

fn show(v: Option<f32>, digits: usize) -> String {
    v.map_or("-".into(), |v| format!("{v:.digits$}"))
}

#[test]
fn course_table() {
    println!(
        "| course | keep-out violations | stone error max (m) | stance error L / R (m) | stance foot yaw / body facing \
         (deg) | mean facing error (deg) | path error mean (m) | planning (ms) |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for r in rows() {
        let m = &r.metrics;
        let stance = stance_errors(&r.plan, &r.path);
        println!(
            "| {} | {} | {} | {} | {} | {} | {:.3} | {:.1} |",
            r.name,
            m.keep_out_violations.map_or("-".into(), |n| n.to_string()),
            show(m.max_stone_error_m, 3),
            stance.map_or("-".into(), |s| format!("{:.3} / {:.3}", s.left_m, s.right_m)),
            stance.map_or("-".into(), |s| format!("{:.1} / {}", s.foot_yaw_deg, show(m.final_facing_error_deg, 1))),
            show(m.mean_facing_error_deg, 1),
            m.mean_path_error_m,
            m.runtime_ms
        );
    }
    for r in rows() {
        for w in &r.warnings {
            println!("{}: warning: {w}", r.name);
        }
    }
}

#[test]
fn no_foot_touches_keep_out_ground() {
    for name in ["door", "curb", "puddles"] {
        let r = row(name);
        assert_eq!(r.metrics.keep_out_violations, Some(0), "{name}: {:?}", r.warnings);
        // Independently of the metric: every outline clear of every region.
        for f in r.plan.footprints() {
            let outline = FootOutline::of(f.position, f.yaw);
            assert!(r.path.constraints().keep_out.iter().all(|k| !outline.touches(k)), "{name}: {f:?}");
        }
        assert!(r.metrics.reached_fraction > 0.95, "{name} reached {}", r.metrics.reached_fraction);
    }
}

#[test]
fn the_foot_before_the_curb_lands_close_short_of_it() {
    let r = row("curb");
    let Region::Polygon(strip) = &r.path.constraints().keep_out[0] else { panic!("the curb is a polygon") };
    let near_x = strip.iter().map(|p| p.x).fold(f32::INFINITY, f32::min);
    let prints = r.plan.footprints();
    let before = prints.iter().filter(|f| f.position.x < near_x).max_by(|a, b| a.position.x.total_cmp(&b.position.x));
    let before = before.expect("a footprint before the curb");
    let gap = FootOutline::of(before.position, before.yaw).gap_m(&r.path.constraints().keep_out[0]);
    // Measured: 0.096 m.
    assert!((0.05..=0.25).contains(&gap), "the last foot before the curb stops {gap:.3} m short of it");
}

#[test]
fn stones_are_stepped_on_in_order() {
    let r = row("stones");
    // Measured: every stone within a millimetre.
    assert!(r.stones_m.iter().all(|&e| e <= 0.05), "stone errors {:?}", r.stones_m);
    let prints = r.plan.footprints();
    let mut last_time = f32::NEG_INFINITY;
    for (stone, &e) in r.path.constraints().stones.iter().zip(&r.stones_m) {
        let on = prints.iter().find(|f| f.position.distance(stone.position) <= e + 1e-6).expect("its footprint");
        assert_eq!(Some(on.side), stone.side, "the foot the stone names");
        assert!(on.time_s > last_time, "stones in order");
        last_time = on.time_s;
    }
}

#[test]
fn the_door_walk_ends_standing_in_its_stance() {
    let r = row("door");
    let s = stance_errors(&r.plan, &r.path).expect("a stance");
    // Measured: left 0.033 m, right 0.000 m (the aim, 5 cm, met since the settling step may lengthen by 10 cm). The
    // closing step (a CMU 131 shuffle, one of the library's few steps that end at rest beside the other foot) pivots
    // the right foot its full 15 deg and leaves the body 22 deg off square; the settle after it turns both feet and
    // the body onto the stance's facing in place.
    assert!(s.left_m <= 0.05 && s.right_m <= 0.05, "{s:?}");
    assert!(s.foot_yaw_deg <= 5.0, "{s:?}");
    let settle = r.plan.settle.expect("a settle onto the stance");
    let last = r.plan.steps.last().expect("steps");
    // From the closing step's touchdown, when both feet are down.
    assert!((settle.start_s - last.landing.time_s).abs() < 1e-6 && settle.duration_s < 1.0, "{settle:?}");
    // Without the settle the feet end as the steps left them: the pivoted support foot as it pivoted.
    let unsettled = Plan { settle: None, ..r.plan.clone() };
    let feet = final_feet(&unsettled);
    assert_eq!(feet[last.support.side.index()], Some(last.support), "a pivoted support foot ends as it pivoted");
    assert!(stance_errors(&unsettled, &r.path).expect("a stance").foot_yaw_deg > 10.0, "the settle had work to do");
    assert_eq!(r.metrics.final_stance_error_m, Some(s.worst_m()));
    // The root track ends turned all the way, and the drawn footprints end as the feet do.
    assert!(r.metrics.final_facing_error_deg.expect("a facing") < 0.01, "{:?}", r.metrics);
    let settled = final_feet(&r.plan);
    for side in [Side::Left, Side::Right] {
        let drawn = r.plan.footprints().into_iter().rev().find(|f| f.side == side).expect("a footprint");
        assert_eq!(Some(drawn.yaw), settled[side.index()].map(|f| f.yaw), "{side:?}");
    }
    // The walk stops on a step that comes to rest, not mid-stride.
    assert!(library().steps[last.library_step].ends_at_rest, "{}", last.source_file.display());
}

#[test]
fn a_stance_the_walk_cannot_reach_is_not_squared_up_to_and_says_why() {
    // The stance a metre to the side of the path's end: the feet end far from it, and a turn in place there would
    // not reach it.
    let text = r#"{"control_points": [{"x": 0, "z": 0, "time_s": 0}, {"x": 2, "z": 0, "time_s": 2,
        "stance": {"left": {"x": 2, "z": -1.1}, "right": {"x": 2, "z": -0.9}, "facing_deg": 0}}]}"#;
    let origin = FsPath::new("far.json");
    let path = PathFile::parse(text, origin).and_then(|f| f.to_path(origin)).expect("a valid path");
    let plan = fit(library(), &path, Method::BEST).expect("a best attempt");
    assert!(plan.settle.is_none(), "{:?}", plan.settle);
    let warnings = lag_warnings(&plan, &path, library());
    assert!(
        warnings.iter().any(|w| matches!(w, Warning::NoSquareUp { off_m, reach_m } if off_m > reach_m)),
        "says why: {warnings:?}"
    );
}

#[test]
fn the_character_squares_up_to_the_door_with_its_ankles_still() {
    // Measured on the stitched CesiumMan, not the plan: the walk with its settle against the same plan with a settle
    // that turns nothing (the same frames and foot locks), hips and feet at the last frame against the stance's
    // facing, and every ankle frame by frame.
    let r = row("door");
    let settle = r.plan.settle.expect("a settle");
    let facing = r.path.constraints().stance.expect("a stance").facing_rad;
    let character = Character::load(&root().join("assets/characters/CesiumMan.glb")).expect("loads");
    let map = character_map(&character, None).expect("map");
    let stitched =
        |plan: &Plan| stitch(library(), plan, &character, &map, &StitchOptions::default()).expect("stitches");
    let still = footfall::planning::settle::Settle { body_turn_rad: 0.0, foot_turn_rad: [0.0; 2], ..settle };
    let (settled, unsettled) = (stitched(&r.plan), stitched(&Plan { settle: Some(still), ..r.plan.clone() }));
    // Its last frame is the first at or past the settle's end: within a frame of it.
    let last_frame_s = settled.start_s + (settled.poses.len() - 1) as f32 / settled.fps;
    let end_off_s = last_frame_s - r.plan.end_s();
    assert!(
        (-1e-4..=1.0 / settled.fps + 1e-4).contains(&end_off_s),
        "the last frame is {end_off_s:.3} s past the plan's end"
    );
    let yaw_deg = |a: f32| wrap_angle(a - facing).to_degrees();
    let ground = |v: Vec3| Vec2::new(v.x, v.z);
    let at = |walk: &footfall::walk::Walk, k: usize, node: usize| {
        let k = k.min(walk.poses.len() - 1);
        character.world_from_nodes(&walk.poses[k], walk.world_from_model)[node].w_axis.truncate()
    };
    let [lu, ru] = [settled.legs[0][0], settled.legs[1][0]];
    let hips_deg = |walk: &footfall::walk::Walk| {
        let k = walk.poses.len() - 1;
        yaw_deg(heading_from_hips(at(walk, k, lu), at(walk, k, ru)))
    };
    let (before, after) = (hips_deg(&unsettled), hips_deg(&settled));
    let end = settled.poses.len() - 1;
    for side in [Side::Left, Side::Right] {
        let (ankle, toe) = (settled.legs[side.index()][2], settled.toes[side.index()].expect("CesiumMan has toes"));
        let foot_deg = |walk: &footfall::walk::Walk| {
            let k = walk.poses.len() - 1;
            yaw_deg(yaw_of(ground(at(walk, k, toe) - at(walk, k, ankle))))
        };
        let drift = (0..=end)
            .map(|k| ground(at(&settled, k, ankle)).distance(ground(at(&unsettled, k, ankle))))
            .fold(0.0, f32::max);
        let turned = wrap_angle((foot_deg(&settled) - foot_deg(&unsettled)).to_radians());
        println!(
            "{side:?}: foot {:.1} -> {:.1} deg off the facing, ankle {:.1} mm from the unsettled walk's at most",
            foot_deg(&unsettled),
            foot_deg(&settled),
            drift * 1e3
        );
        assert!(drift < 0.001, "{side:?} ankle moved {drift} m while turning in place");
        // The closing shuffle turns its feet as they stand, 7-10° from their footprints by the last frame; the
        // settle turns them onto the facing all the same.
        assert!(foot_deg(&settled).abs() < 1.0, "{side:?} foot {:.1}° off the facing", foot_deg(&settled));
        assert!((turned - settle.foot_turn_rad[side.index()]).abs() < 2f32.to_radians(), "{side:?} turned {turned}");
    }
    println!("hips {before:.1} -> {after:.1} deg off the facing at the last frame; {end} frames");
    assert!(before.abs() > 10.0 && after.abs() < 5.0, "hips {before:.1} -> {after:.1} deg");
}

#[test]
fn a_walk_from_a_start_stance_steps_off_one_of_its_feet_once_the_path_leaves() {
    // The path creeps 3 cm in its first second, then walks 1 m/s along +x.
    let text = |start: &str| {
        format!(
            r#"{{"control_points": [{{"x": 0, "z": 0, "time_s": 0{start}}}, {{"x": 0.03, "z": 0, "time_s": 1}},
                {{"x": 1, "z": 0, "time_s": 2}}, {{"x": 2, "z": 0, "time_s": 3}}, {{"x": 3, "z": 0, "time_s": 4}}]}}"#
        )
    };
    let parse = |t: &str| {
        PathFile::parse(t, FsPath::new("start.json")).and_then(|f| f.to_path(FsPath::new("start.json"))).expect("ok")
    };
    let stance = r#", "stance": {"left": {"x": 0.05, "z": -0.11}, "right": {"x": -0.05, "z": 0.11}, "facing_deg": 0}"#;
    let from_stance = fit(library(), &parse(&text(stance)), Method::BEST).expect("fits");
    let first = &from_stance.steps[0];
    let (stance_left, stance_right) = (glam::Vec2::new(0.05, -0.11), glam::Vec2::new(-0.05, 0.11));
    let stood_on = if first.support.side.index() == 0 { (0.05, -0.11) } else { (-0.05, 0.11) };
    assert!(
        first.support.position.distance(glam::Vec2::new(stood_on.0, stood_on.1)) < 1e-4,
        "the first step stands on the stance's {:?} foot: {:?}",
        first.support.side,
        first.support
    );
    // The foot it lifts stands where the stance puts it (within what the library's start steps allow), so it does
    // not jump when the walk begins: a plain walking step there has it 0.44 m behind.
    let lifted = library().steps[first.library_step].swing_start.position;
    let other = if first.support.side.index() == 0 { (-0.05, 0.11) } else { (0.05, -0.11) };
    let trailing = first.world_from_step.to_parent(lifted).distance(glam::Vec2::new(other.0, other.1));
    assert!(trailing < 0.15, "the lifted foot starts {trailing:.2} m from the stance's");
    // The plan says where it lifted from, and the metric is the worse of the two feet.
    let lifted_from = first.lifted.expect("a standing start records the lifted foot");
    assert_eq!(lifted_from.side, first.swing);
    assert!(lifted_from.position.distance(glam::Vec2::new(other.0, other.1)) - trailing < 1e-5);
    let path = parse(&text(stance));
    let m = measure(&from_stance, &path, 0.0);
    let worst = m.start_stance_error_m.expect("a start stance is measured");
    assert!(
        (worst - trailing.max(first.support.position.distance(glam::Vec2::new(stood_on.0, stood_on.1)))).abs() < 1e-5
    );
    // Greedy ignores the stance: its first feet are wherever the path fitted, measured all the same.
    let greedy = fit(library(), &path, Method::GREEDY).expect("fits");
    let g = &greedy.steps[0];
    let mark = |side: footfall::motion::feet::Side| if side.index() == 0 { stance_left } else { stance_right };
    let lifted = g.lifted.expect("greedy's lifted foot is recorded too");
    let off = g.support.position.distance(mark(g.support.side)).max(lifted.position.distance(mark(lifted.side)));
    assert!((measure(&greedy, &path, 0.0).start_stance_error_m.expect("measured") - off).abs() < 1e-5);
    // It stands until the path has moved 5 cm (about 1 s here), and then some of its first step's lift-off.
    assert!((0.6..1.3).contains(&first.start_s), "first step at {} s", first.start_s);
    let anywhere = fit(library(), &parse(&text("")), Method::BEST).expect("fits");
    assert_eq!(anywhere.steps[0].start_s, 0.0, "with no start stance the walk starts at once");
    assert!(anywhere.steps[0].support.position.distance(first.support.position) > 1e-3);
}

#[test]
fn a_walk_handed_over_under_way_joins_its_first_step_part_way() {
    // Walking along +x at 1.2 m/s from the first point, the left foot planted and the right one 0.6 m behind it
    // coming through (mid-stride, as a capture that begins walking is).
    let text = |under_way: &str| {
        format!(
            r#"{{"control_points": [{{"x": 0, "z": 0, "time_s": 0, "stance": {{"left": {{"x": 0.1, "z": -0.1}},
                "right": {{"x": -0.3, "z": 0.1}}, "facing_deg": 0{under_way}}}}},
                {{"x": 1.2, "z": 0, "time_s": 1}}, {{"x": 2.4, "z": 0, "time_s": 2}}, {{"x": 3.6, "z": 0, "time_s": 3}}]}}"#
        )
    };
    let parse = |t: &str| {
        PathFile::parse(t, FsPath::new("handover.json"))
            .and_then(|f| f.to_path(FsPath::new("handover.json")))
            .expect("valid")
    };
    let joined = fit(library(), &parse(&text(r#", "under_way": true"#)), Method::BEST).expect("fits");
    let first = &joined.steps[0];
    assert!(first.start_s < -0.05, "joined part-way: its first frame at {} s, before the path's start", first.start_s);
    let feet = [glam::Vec2::new(0.1, -0.1), glam::Vec2::new(-0.3, 0.1)];
    assert!(feet.iter().any(|f| f.distance(first.support.position) < 1e-4), "{:?}", first.support);
    // The path error counts the path's own time only, and stays that of a walk that follows it.
    let m = measure(&joined, &parse(&text(r#", "under_way": true"#)), 0.0);
    assert!(m.mean_path_error_m < 0.08, "{m:?}");
    // Standing in the same stance (not under way) it steps off from the start of a step, at or after the path's.
    let standing = fit(library(), &parse(&text("")), Method::BEST).expect("fits");
    assert!(standing.steps[0].start_s >= 0.0, "{}", standing.steps[0].start_s);
    // Naming the foot in the air decides which foot the first step swings, and it is joined before that foot lands.
    for side in ["left", "right"] {
        let path = parse(&text(&format!(r#", "under_way": true, "swinging": "{side}""#)));
        let plan = fit(library(), &path, Method::BEST).expect("fits");
        let first = &plan.steps[0];
        assert_eq!(format!("{:?}", first.swing).to_lowercase(), side);
        assert!(first.landing.time_s > 0.0, "{side} lands at {} s, before the path starts", first.landing.time_s);
    }
}

#[test]
fn a_walk_cut_from_a_longer_one_walks_on_through_its_end() {
    // Along +x at 1.3 m/s, ending at 3.25 s mid-stride, as a take cut from a longer walk does.
    let text = |ends: &str| {
        format!(
            r#"{{"control_points": [{{"x": 0, "z": 0, "time_s": 0}}, {{"x": 1.3, "z": 0, "time_s": 1}},
                {{"x": 2.6, "z": 0, "time_s": 2}}, {{"x": 4.225, "z": 0, "time_s": 3.25}}]{ends}}}"#
        )
    };
    let parse = |t: &str| {
        PathFile::parse(t, FsPath::new("cut.json")).and_then(|f| f.to_path(FsPath::new("cut.json"))).expect("valid")
    };
    let end = glam::Vec2::new(4.225, 0.0);
    // Where the root is at `t_s`, and how fast it moves there.
    let at = |plan: &footfall::planning::plan::Plan, t_s: f32| {
        let track: Vec<_> = plan.root_track().collect();
        let k = track.partition_point(|r| r.time_s < t_s).min(track.len() - 1);
        let back = track[k.saturating_sub(6)];
        let speed = track[k].position.distance(back.position) / (track[k].time_s - back.time_s).max(1e-3);
        (track[k].position, speed)
    };
    let on = parse(&text(r#", "ends_under_way": true"#));
    let walking = fit(library(), &on, Method::BEST).expect("fits");
    let last = walking.steps.last().expect("steps");
    assert!(last.end_s() > on.end_s() + 0.05, "its last step ends at {} s, not past the end", last.end_s());
    let (root, speed) = at(&walking, on.end_s());
    assert!(root.distance(end) < 0.1, "at the path's end the root is {root:?}, {} m off", root.distance(end));
    assert!(speed > 1.0, "still walking there: {speed:.2} m/s");
    // Only the path's own time is measured, and the walker's frames past the end are not held against it.
    let m = measure(&walking, &on, 0.0);
    // Measured: 0.031 m along the way, 0.046 m at the end (where the root is then, between its frames).
    assert!(m.mean_path_error_m < 0.06 && m.final_error_m < 0.08, "{m:?}");
    // The same path ending standing stops at or short of its end.
    let stopping = fit(library(), &parse(&text("")), Method::BEST).expect("fits");
    assert!(stopping.end_s() < last.end_s(), "{} s against {} s", stopping.end_s(), last.end_s());
}

#[test]
fn backing_up_faces_the_way_asked() {
    let r = row("backup");
    // The library has backward steps (bandai-1's walk-back); measured 7.4 deg.
    let mean = r.metrics.mean_facing_error_deg.expect("asked");
    assert!(mean <= 10.0, "mean facing error {mean:.1} deg; {:?}", r.warnings);
    assert!(r.metrics.final_facing_error_deg.expect("asked") <= 10.0);
}

#[test]
fn side_stepping_faces_as_far_round_as_the_library_goes() {
    let r = row("sidestep");
    let mean = r.metrics.mean_facing_error_deg.expect("asked");
    // bandai-1's "sideways" captures walk at most about 55 deg off the pelvis' heading, not 90: measured 19 deg
    // over the whole course. Facing along the travel instead would be 90 deg off for the 8 s of side-stepping.
    assert!(mean <= 30.0, "mean facing error {mean:.1} deg");
    if mean > 10.0 {
        let no_step = |w: &Warning| matches!(w, Warning::MeanFacing { cause: FacingCause::NoStepWalksSo { .. }, .. });
        assert!(r.warnings.iter().any(no_step), "{:?}", r.warnings);
    }
}

#[test]
fn live_refit_of_a_minute_with_constraints_stays_quick() {
    // The 60 s path with a puddle on it and a stance at its end, as the viewer would refit it.
    let long = PathFile::builtin("long").expect("long");
    let mut file = PathFile::from_path(&long);
    let last = file.control_points.len() - 1;
    let (a, b) = (file.control_points[last - 1], file.control_points[last]);
    let along = glam::Vec2::new(b.x - a.x, b.z - a.z).normalize();
    let side = glam::Vec2::new(-along.y, along.x) * 0.1;
    file.control_points[last].stance = Some(footfall::planning::path::FileStance {
        left: footfall::planning::path::FileXZ { x: b.x - side.x, z: b.z - side.y },
        right: footfall::planning::path::FileXZ { x: b.x + side.x, z: b.z + side.y },
        facing_deg: footfall::motion::ground::yaw_of(along).to_degrees(),
        under_way: false,
        swinging: None,
    });
    let mid = file.control_points[30];
    file.keep_out = vec![footfall::planning::path::FileRegion::Circle(footfall::planning::path::FileCircle {
        x: mid.x,
        z: mid.z + 0.2,
        radius_m: 0.25,
    })];
    let path = file.to_path(FsPath::new("long-constrained.json")).expect("valid");
    let time = |p: &Path| {
        fit(library(), p, Method::BEST).expect("warm up the thread pool");
        let started = Instant::now();
        let plan = fit(library(), p, Method::BEST).expect("fits");
        (started.elapsed().as_secs_f64() * 1e3, measure(&plan, p, 0.0))
    };
    let (plain_ms, _) = time(&long);
    let (ms, m) = time(&path);
    // Reported, not asserted: debug builds and shared machines vary by 10x.
    println!(
        "60 s path, {} library steps: {plain_ms:.1} ms as drawn, {ms:.1} ms with a keep-out disc and a stance ({} \
         footprints on the disc, stance off by {:.3} m)",
        library().steps.len(),
        m.keep_out_violations.unwrap_or(0),
        m.final_stance_error_m.unwrap_or(f32::NAN)
    );
    assert_eq!(m.keep_out_violations, Some(0));
}

#[test]
fn ground_too_wide_to_step_over_is_named_as_why_the_walk_falls_behind() {
    // A 1.5 m strip across a line: no step of the library (at most 1.28 m stretched) reaches over it.
    let text = r#"{"name": "moat", "control_points": [{"x": 0, "z": 0}, {"x": 1, "z": 0}, {"x": 2, "z": 0},
        {"x": 3, "z": 0}, {"x": 4, "z": 0}, {"x": 5, "z": 0}, {"x": 6, "z": 0}],
        "keep_out": [{"polygon": [[2.5, -3], [4.0, -3], [4.0, 3], [2.5, 3]]}]}"#;
    let origin = FsPath::new("moat.json");
    let path = PathFile::parse(text, origin).and_then(|f| f.to_path(origin)).expect("a valid path");
    let plan = fit(library(), &path, Method::BEST).expect("a best attempt, not an error");
    let m = measure(&plan, &path, 0.0);
    assert_eq!(m.keep_out_violations, Some(0), "the region is kept, the path is not");
    assert!(m.reached_fraction < 0.6, "{m:?}");
    let warnings = lag_warnings(&plan, &path, library());
    assert!(
        warnings
            .iter()
            .any(|w| matches!(w, Warning::Lag { cause: LagCause::KeepOut { index: 0, crossing, stride, .. }, .. }
                if crossing.across_m > stride.stretched_m())),
        "the region named as why: {warnings:?}"
    );
    assert!(
        !warnings.iter().any(|w| matches!(w, Warning::Lag { cause: LagCause::Drifted { .. }, .. })),
        "{warnings:?}"
    );
}

#[test]
fn an_impossible_course_says_which_constraint_and_why() {
    // Stones 3 m apart: no step of the library is half as long.
    let text = r#"{"name": "leaps", "control_points": [{"x": 0, "z": 0}, {"x": 1, "z": 0}, {"x": 2, "z": 0},
        {"x": 3, "z": 0}, {"x": 4, "z": 0}, {"x": 5, "z": 0}, {"x": 6, "z": 0}, {"x": 7, "z": 0}],
        "stones": [{"x": 1.0, "z": -0.1}, {"x": 4.0, "z": 0.1}, {"x": 7.0, "z": -0.1}]}"#;
    let origin = FsPath::new("leaps.json");
    let path = PathFile::parse(text, origin).and_then(|f| f.to_path(origin)).expect("a valid path");
    let plan = fit(library(), &path, Method::BEST).expect("a best attempt, not an error");
    let m = measure(&plan, &path, 0.0);
    let warnings = lag_warnings(&plan, &path, library());
    for w in &warnings {
        println!("warning: {w}");
    }
    assert!(m.max_stone_error_m.expect("stones") > 0.25, "{m:?}");
    assert!(m.reached_fraction > 0.9, "the walk still goes on along the path");
    assert!(
        warnings
            .iter()
            .any(|w| matches!(w, Warning::Stone { index: 1, cause: StoneCause::TooFar { gap_m, stride }, .. }
            if gap_m > &stride.stretched_m())),
        "a warning about the gap after stone 0: {warnings:?}"
    );
    // The CLI prints the same lines.
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join("leaps.json");
    std::fs::write(&file, text).expect("written");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_footfall"))
        .args(["fit", "--path", file.to_str().expect("utf-8")])
        .current_dir(root())
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(0));
    let stderr = String::from_utf8_lossy(&out.stderr);
    for w in &warnings {
        assert!(stderr.lines().any(|l| l == format!("warning: {w}")), "{w} in {stderr}");
    }
    // The same plan as above, so the same miss, in the summary's words.
    let missed = m.max_stone_error_m.expect("stones");
    crate::common::assert_line(
        &String::from_utf8_lossy(&out.stdout),
        &format!("  stones missed by up to {missed:.3} m"),
    );
}

#[test]
fn greedy_ignores_the_ground_but_its_metrics_do_not() {
    let path = PathFile::builtin("puddles").expect("puddles");
    let m = measure(&fit(library(), &path, Method::GREEDY).expect("fits"), &path, 0.0);
    assert!(m.keep_out_violations.is_some());
    assert_eq!(m.max_stone_error_m, None);
    assert_eq!(m.final_stance_error_m, None);
    assert_eq!(m.mean_facing_error_deg, None);
}

#[test]
fn fit_json_has_the_constraint_keys_null_where_not_asked() {
    let run = |path: &str| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_footfall"))
            .args(["fit", "--library", "assets/mocap/bandai", "--path", path, "--json"])
            .current_dir(root())
            .output()
            .expect("runs");
        assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_slice::<Value>(&out.stdout).expect("JSON")
    };
    let keys = [
        "keep_out_violations",
        "max_stone_error_m",
        "start_stance_error_m",
        "final_stance_error_m",
        "final_facing_error_deg",
        "mean_facing_error_deg",
    ];
    let line = run("line");
    for key in keys {
        assert_eq!(line.get(key), Some(&Value::Null), "{key} on the line");
    }
    let door = run("door");
    for key in keys {
        let asked = !matches!(key, "max_stone_error_m" | "start_stance_error_m");
        assert_eq!(door[key].is_number(), asked, "{key} on the door course: {door}");
    }
}

// --- The path format against docs/path.schema.json -------------------------------------------------------------

fn schema() -> Value {
    serde_json::from_str(&std::fs::read_to_string(root().join("docs/path.schema.json")).expect("schema")).expect("JSON")
}

/// Follows a `$ref` within the schema.
fn resolve<'a>(schema: &'a Value, node: &'a Value) -> &'a Value {
    match node.get("$ref").and_then(Value::as_str) {
        Some(r) => {
            let name = r.strip_prefix("#/$defs/").expect("local refs only");
            resolve(schema, &schema["$defs"][name])
        }
        None => node,
    }
}

/// What is wrong with `v` against `node` of `schema`, checking the parts the format uses: types, required and
/// known keys, array lengths, enums, exclusive minimums and one-of. Empty when it agrees.
fn check(schema: &Value, node: &Value, v: &Value, at: &str) -> Vec<String> {
    let node = resolve(schema, node);
    let mut out = Vec::new();
    if let Some(options) = node.get("oneOf").and_then(Value::as_array) {
        let fits = options.iter().filter(|o| check(schema, o, v, at).is_empty()).count();
        if fits != 1 {
            out.push(format!("{at}: matches {fits} of the oneOf options"));
        }
        return out;
    }
    if let Some(allowed) = node.get("enum").and_then(Value::as_array)
        && !allowed.contains(v)
    {
        out.push(format!("{at}: {v} is not one of {allowed:?}"));
    }
    match node.get("type").and_then(Value::as_str) {
        Some("object") => {
            let Some(map) = v.as_object() else { return vec![format!("{at}: expected an object")] };
            let props = node.get("properties").and_then(Value::as_object);
            for r in node.get("required").and_then(Value::as_array).into_iter().flatten() {
                let key = r.as_str().expect("a key");
                if !map.contains_key(key) {
                    out.push(format!("{at}: missing required key {key}"));
                }
            }
            for (key, value) in map {
                match props.and_then(|p| p.get(key)) {
                    Some(sub) => out.extend(check(schema, sub, value, &format!("{at}.{key}"))),
                    None if node.get("additionalProperties") == Some(&Value::Bool(false)) => {
                        out.push(format!("{at}: unknown key {key}"))
                    }
                    None => {}
                }
            }
        }
        Some("array") => {
            let Some(items) = v.as_array() else { return vec![format!("{at}: expected an array")] };
            let len = items.len() as u64;
            if node.get("minItems").and_then(Value::as_u64).is_some_and(|m| len < m) {
                out.push(format!("{at}: {len} items, fewer than allowed"));
            }
            if node.get("maxItems").and_then(Value::as_u64).is_some_and(|m| len > m) {
                out.push(format!("{at}: {len} items, more than allowed"));
            }
            let prefix = node.get("prefixItems").and_then(Value::as_array);
            for (i, item) in items.iter().enumerate() {
                let sub = prefix.and_then(|p| p.get(i)).or(node.get("items"));
                if let Some(sub) = sub {
                    out.extend(check(schema, sub, item, &format!("{at}[{i}]")));
                }
            }
        }
        Some("number") => match v.as_f64() {
            None => out.push(format!("{at}: expected a number")),
            Some(x) => {
                if node.get("exclusiveMinimum").and_then(Value::as_f64).is_some_and(|m| x <= m) {
                    out.push(format!("{at}: {x} is not above the minimum"));
                }
            }
        },
        Some("string") if !v.is_string() => out.push(format!("{at}: expected a string")),
        Some("boolean") if !v.is_boolean() => out.push(format!("{at}: expected true or false")),
        _ => {}
    }
    out
}

fn json_files(dir: &str) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(root().join(dir))
        .expect("dir")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_bundled_path_agrees_with_the_schema() {
    let schema = schema();
    let files = json_files("assets/paths");
    assert!(files.len() >= 11);
    for file in files {
        let v: Value = serde_json::from_str(&std::fs::read_to_string(&file).expect("read")).expect("JSON");
        let problems = check(&schema, &schema, &v, "$");
        assert!(problems.is_empty(), "{}: {problems:?}", file.display());
        PathFile::load(&file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
    }
}

#[test]
fn bad_paths_fail_the_parser_and_the_schema_agrees_on_keys() {
    let schema = schema();
    for file in json_files("tests/paths_bad") {
        let text = std::fs::read_to_string(&file).expect("read");
        let err = PathFile::load(&file).expect_err(&file.display().to_string()).to_string();
        // Where the schema itself refuses a key, the parser names that key too.
        if let Ok(v) = serde_json::from_str::<Value>(&text) {
            for problem in check(&schema, &schema, &v, "$") {
                if let Some(key) = problem.split("unknown key ").nth(1) {
                    assert!(
                        err.contains(&format!("`{key}`")),
                        "{}: schema says {problem}, parser says {err}",
                        file.display()
                    );
                }
            }
        }
    }
}

#[test]
fn the_schema_knows_every_key_the_parser_writes_and_no_other() {
    let schema = schema();
    let text = r#"{"name": "all", "description": "every field", "control_points": [
        {"x": 0, "z": 0, "time_s": 0, "facing_deg": 0,
         "stance": {"left": {"x": 0, "z": -0.1}, "right": {"x": 0, "z": 0.1}, "facing_deg": 0, "under_way": true,
                    "swinging": "left"}},
        {"x": 1, "z": 0, "time_s": 1, "facing_deg": 10,
         "stance": {"left": {"x": 1, "z": -0.1}, "right": {"x": 1, "z": 0.1}, "facing_deg": 0}}],
        "keep_out": [{"circle": {"x": 3, "z": 3, "radius_m": 0.3}}, {"polygon": [[5, 5], [6, 5], [6, 6]]}],
        "stones": [{"x": 0.5, "z": 0.1, "side": "left", "facing_deg": 5}]}"#;
    let file: PathFile = PathFile::parse(text, FsPath::new("all.json")).expect("parses");
    let written = serde_json::to_value(&file).expect("JSON");
    assert!(check(&schema, &schema, &written, "$").is_empty());
    // Every key the schema lists is one the parser reads: a document using them all parses (above), and each
    // definition's keys appear in what it writes.
    fn keys(v: &Value, out: &mut std::collections::BTreeSet<String>) {
        match v {
            Value::Object(m) => m.iter().for_each(|(k, v)| {
                out.insert(k.clone());
                keys(v, out);
            }),
            Value::Array(a) => a.iter().for_each(|v| keys(v, out)),
            _ => {}
        }
    }
    let mut written_keys = std::collections::BTreeSet::new();
    keys(&written, &mut written_keys);
    // A walk that goes on past its end has no goal stance, so that key comes from a path of its own (with a cadence).
    let walking_on =
        r#"{"control_points": [{"x": 0, "z": 0}, {"x": 1, "z": 0}], "ends_under_way": true, "cadence_spm": 170}"#;
    let walking_on = PathFile::parse(walking_on, FsPath::new("on.json")).expect("parses");
    walking_on.to_path(FsPath::new("on.json")).expect("valid");
    let walking_on = serde_json::to_value(&walking_on).expect("JSON");
    assert!(check(&schema, &schema, &walking_on, "$").is_empty());
    keys(&walking_on, &mut written_keys);
    let mut schema_keys = std::collections::BTreeSet::new();
    let mut collect = |node: &Value| {
        if let Some(p) = node.get("properties").and_then(Value::as_object) {
            schema_keys.extend(p.keys().cloned());
        }
    };
    collect(&schema);
    for (_, d) in schema["$defs"].as_object().expect("defs") {
        collect(d);
        for o in d.get("oneOf").and_then(Value::as_array).into_iter().flatten() {
            collect(o);
        }
    }
    assert_eq!(schema_keys, written_keys);
    // Angles in the file are degrees, inside radians.
    let path = file.to_path(FsPath::new("all.json")).expect("valid");
    let ten = path.constraints().facing_at_point(1).expect("asked");
    assert!(wrap_angle(ten - 10f32.to_radians()).abs() < 1e-6);
}

#[test]
fn where_no_facing_is_asked_the_walk_goes_forwards() {
    let lib = library();
    let forwards = |plan: &Plan| {
        plan.steps
            .iter()
            .filter(|p| walks_forwards(&lib.steps[p.library_step], &StepFeatures::of(&lib.steps[p.library_step])))
            .count()
    };
    // The library holds bandai-1's side and back walks (off their heading by more than the tolerance)...
    assert!(lib.steps.iter().filter(|s| !walks_forwards(s, &StepFeatures::of(s))).count() > 50);
    // ...which a path asking no facing never gets: with them, `best` crabbed round the spiral (59 mm against 30).
    for name in ["spiral", "zigzag", "stopgo"] {
        let plan = fit(lib, &PathFile::builtin(name).expect("built in"), Method::BEST).expect("fits");
        assert_eq!(forwards(&plan), plan.steps.len(), "{name}");
    }
    // Where the path asks to be walked backwards, it takes them.
    let backup = &row("backup").plan;
    assert!(forwards(backup) < backup.steps.len(), "backup walks backwards");
}
