//! The viewer state's path edits, timing, undo, files and refits, without a window (each tool's tests are beside
//! it in `tools/`, playback's in `playback.rs`).

use super::*;
use crate::motion::feet::Side;
use crate::planning::path::Region;

/// A ground point `(x, z)`, for the state's tests here and beside each tool.
pub(super) fn v(x: f32, z: f32) -> Vec2 {
    Vec2::new(x, z)
}

/// Equal to within a tenth of a millimetre.
pub(super) fn close(a: Vec2, b: Vec2) -> bool {
    a.distance(b) < 1e-4
}

#[test]
fn editing_with_undo_and_redo() {
    let mut s = AppState::new(vec![v(0.0, 0.0), v(2.0, 0.0)]);
    s.add_point(v(4.0, 0.0), 1.0);
    s.insert_point(v(1.0, 0.5), 2.0);
    assert_eq!(s.points(), vec![v(0.0, 0.0), v(1.0, 0.5), v(2.0, 0.0), v(4.0, 0.0)]);
    s.begin_drag(3, 3.0);
    s.drag_to(3, v(4.0, 1.0), 3.1);
    s.drag_to(3, v(4.0, 2.0), 3.2);
    s.delete_point(0, 4.0);
    assert_eq!(s.points().len(), 3);
    assert!(s.undo(5.0));
    assert!(s.undo(5.0), "the whole drag is one step");
    assert_eq!(s.points()[3], v(4.0, 0.0));
    assert!(s.redo(6.0));
    assert_eq!(s.points()[3], v(4.0, 2.0));
    s.add_point(v(9.0, 9.0), 7.0);
    assert!(!s.redo(7.0), "a new edit clears redo");
    s.replace_path(vec![v(0.0, 0.0), v(1.0, 1.0)], &[0.0, 1.0], 8.0);
    assert!(s.undo(8.0));
    assert_eq!(s.points().last(), Some(&v(9.0, 9.0)));
}

#[test]
fn picking_and_timing() {
    let mut s = AppState::new(vec![v(0.0, 0.0), v(3.0, 0.0), v(3.0, 4.0)]);
    assert_eq!(s.pick_point(v(2.9, 0.1), 0.3), Some(1));
    assert_eq!(s.pick_point(v(1.5, 0.0), 0.3), None);
    assert_eq!(s.nearest_segment(v(3.2, 2.0)), Some(1));
    assert!((s.path().expect("valid").duration_s() - 2.0).abs() < 1e-5);
    s.set_timing(Timing::Speed(0.5), 0.0);
    assert!((s.path().expect("valid").duration_s() - 14.0).abs() < 1e-4);
    s.delete_point(2, 0.0);
    s.delete_point(1, 0.0);
    assert!(s.path().is_err(), "one point is no path");
}

#[test]
fn per_point_times_survive_edits_and_undo() {
    let mut s = AppState::new(vec![v(0.0, 0.0), v(1.0, 0.0), v(2.0, 0.0), v(3.0, 0.0)]);
    s.set_gap(2, 2.5, 1.0);
    s.set_gap(2, 3.0, 1.1);
    assert_eq!(s.timing(), Timing::PerPoint);
    assert_eq!(s.times_s(), vec![0.0, 1.0, 4.0, 5.0]);
    // Inserting splits a segment's time; deleting hands a point's gap to the next: later points keep their times.
    s.insert_point(v(1.5, 0.2), 2.0);
    assert_eq!(s.times_s(), vec![0.0, 1.0, 2.5, 4.0, 5.0]);
    s.delete_point(1, 3.0);
    assert_eq!(s.times_s(), vec![0.0, 2.5, 4.0, 5.0]);
    s.delete_point(0, 4.0);
    assert_eq!(s.times_s(), vec![0.0, 1.5, 2.5]);
    assert!((s.path().expect("valid").duration_s() - 2.5).abs() < 1e-5);
    // Two deletions, the insertion, then the two gap changes as one undo step: back to even spacing.
    for _ in 0..4 {
        assert!(s.undo(5.0));
    }
    assert_eq!(s.times_s(), vec![0.0, 1.0, 2.0, 3.0]);
    assert_eq!(s.timing(), Timing::Spacing(1.0));
    assert!(!s.undo(5.0));
    // Switching modes keeps the current times; loading uneven times picks per-point timing.
    s.set_timing(Timing::Speed(0.5), 6.0);
    s.set_timing(Timing::PerPoint, 8.0);
    assert_eq!(s.times_s(), vec![0.0, 2.0, 4.0, 6.0]);
    s.replace_path(vec![v(0.0, 0.0), v(1.0, 0.0), v(2.0, 0.0)], &[0.0, 0.5, 2.0], 9.0);
    assert_eq!((s.timing(), s.times_s()), (Timing::PerPoint, vec![0.0, 0.5, 2.0]));
    s.add_point(v(3.0, 0.0), 10.0);
    assert_eq!(s.times_s()[3], 3.5, "a new point repeats the last gap");
    s.set_gap(1, -4.0, 11.0);
    assert_eq!(s.gap_s(1), MIN_GAP_S, "gaps stay positive");
}

#[test]
fn what_a_path_asks_round_trips_through_its_json_file() {
    use crate::planning::path::PathFile;
    let mut s = AppState::new(vec![v(0.0, 0.0), v(1.0, 0.0), v(2.0, 0.5), v(3.0, 0.5)]);
    s.set_facing(1, Some(0.3), 1.0);
    s.set_stance(End::Goal, v(3.2, 0.5), -0.2, 0.25, 2.0);
    s.add_region(Region::Circle { centre: v(1.5, 0.6), radius_m: 0.2 }, 3.0);
    s.add_region(rectangle(v(2.0, -1.0), v(2.3, -0.5)), 4.0);
    s.add_stone(v(1.2, 0.1), Some(Side::Left), 5.0);
    s.add_stone(v(1.8, 0.3), None, 6.0);
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join("asks.json");
    PathFile::save(&s.path().expect("valid"), &file).expect("saved");
    let text = std::fs::read_to_string(&file).expect("read");
    assert!(text.contains("facing_deg") && text.contains("keep_out") && text.contains("stance"), "{text}");
    let loaded = PathFile::load(&file).expect("loads");
    let mut t = AppState::new(Vec::new());
    t.load_path(&loaded, 7.0);
    assert_eq!(t.points(), s.points());
    assert_eq!(t.times_s(), s.times_s());
    let (a, b) = (t.constraints(), s.constraints());
    assert_eq!((a.keep_out.len(), a.stones.len()), (2, 2));
    assert!(a.facing_rad.iter().zip(&b.facing_rad).all(|(x, y)| match (x, y) {
        (Some(x), Some(y)) => (x - y).abs() < 1e-5,
        (x, y) => x == y,
    }));
    let (sa, sb) = (a.stance.expect("stance"), b.stance.expect("stance"));
    assert!(close(sa.left, sb.left) && close(sa.right, sb.right) && (sa.facing_rad - sb.facing_rad).abs() < 1e-5);
    assert_eq!(a.stones[0].side, Some(Side::Left));
    assert_eq!(a.keep_out[1], b.keep_out[1]);
    // Loading is one undo step, back to the empty state.
    assert!(t.undo(8.0));
    assert!(t.constraints().is_empty() && t.points().is_empty());
    // A path with none writes no constraint fields at all, as before they existed.
    let plain = AppState::new(vec![v(0.0, 0.0), v(1.0, 0.0)]).path().expect("valid");
    PathFile::save(&plain, &file).expect("saved");
    let text = std::fs::read_to_string(&file).expect("read");
    assert!(!text.contains("facing") && !text.contains("keep_out") && !text.contains("stones"), "{text}");
}

#[test]
fn a_built_in_course_loads_into_the_state_with_what_it_asks() {
    for name in crate::planning::path::COURSE_NAMES {
        let path = crate::planning::path::PathFile::builtin(name).expect(name);
        let mut s = AppState::new(Vec::new());
        s.load_path(&path, 1.0);
        assert_eq!(s.constraints().facing_rad.len(), s.points().len(), "{name}");
        assert!(!s.constraints().is_empty(), "{name} asks something");
        let again = s.path().expect(name);
        assert_eq!(again.constraints(), path.constraints(), "{name}");
    }
}

#[test]
fn refits_wait_for_the_debounce_and_playback_loops() {
    let mut s = AppState::new(vec![v(0.0, 0.0), v(1.0, 0.0)]);
    s.start_refit();
    s.drag_to(1, v(1.0, 1.0), 10.0);
    assert!(!s.refit_due(10.1));
    assert!(s.refit_due(10.2));
    // A drag that never pauses still refits, live, a quarter second after it started.
    s.start_refit();
    for k in 0..8 {
        s.drag_to(1, v(1.0, 1.0 + k as f32 * 0.01), 20.0 + k as f64 * 0.05);
        assert_eq!(s.refit_due(20.0 + k as f64 * 0.05), k >= 5, "at edit {k}");
    }
    let p = s.playback_mut();
    p.set_playing(true);
    p.advance(1.5, 2.0);
    p.advance(1.0, 2.0);
    assert!((p.time_s() - 0.5).abs() < 1e-5);
    p.set_looping(false);
    p.advance(5.0, 2.0);
    assert!(!p.is_playing() && p.time_s() == 2.0);
}
