//! The viewer state's edits, tools, undo and playback, without a window.

use super::*;

fn v(x: f32, z: f32) -> Vec2 {
    Vec2::new(x, z)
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

fn close(a: Vec2, b: Vec2) -> bool {
    a.distance(b) < 1e-4
}

#[test]
fn facings_follow_their_points_through_edits_and_undo() {
    let mut s = AppState::new(vec![v(0.0, 0.0), v(1.0, 0.0), v(2.0, 0.0)]);
    s.select_point(1);
    // The handle starts along travel; dragging it sets the facing towards the pointer.
    let handle = s.facing_handle(1).expect("handle");
    assert!(close(handle, v(1.0 + FACING_HANDLE_M, 0.0)), "{handle}");
    let mut grab = s.press(handle, 0.1, 1.0).expect("grabs the handle");
    assert_eq!(grab, Grab::Facing(1));
    s.drag(&mut grab, v(1.0, -1.0), 1.1);
    let yaw = s.constraints().facing_at_point(1).expect("asked");
    assert!((yaw - std::f32::consts::FRAC_PI_2).abs() < 1e-5, "−Z is 90°: {yaw}");
    // Points inserted before it and deleted keep each facing on its own point.
    s.insert_point(v(0.5, 0.1), 2.0);
    assert_eq!(s.constraints().facing_rad.len(), 4);
    assert_eq!(s.constraints().facing_at_point(2), Some(yaw));
    s.delete_point(0, 3.0);
    assert_eq!(s.constraints().facing_at_point(1), Some(yaw));
    assert_eq!(s.path().expect("valid").constraints().facing_at_point(1), Some(yaw));
    // A right click on the handle clears it.
    s.select_point(1);
    let handle = s.facing_handle(1).expect("handle");
    assert!(s.remove_at(handle, 0.1, 4.0));
    assert_eq!(s.constraints().facing_at_point(1), None);
    assert_eq!(s.points().len(), 3, "the point stays");
    assert!(s.path().expect("valid").constraints().is_empty(), "no facing left: none asked");
    // Undo: the clear, the deletion, the insertion, the drag.
    for _ in 0..3 {
        assert!(s.undo(5.0));
    }
    assert_eq!(s.constraints().facing_rad, vec![None, Some(yaw), None]);
    assert!(s.undo(5.0));
    assert_eq!(s.constraints().facing_rad, vec![None, None, None]);
}

#[test]
fn the_stance_is_placed_turned_moved_and_ends_the_walk() {
    let mut s = AppState::new(vec![v(0.0, 0.0), v(1.0, 0.0), v(2.0, 0.0)]);
    // A path opened from a file that walks on past its end stops there once a stance is placed.
    s.asks.ends_under_way = true;
    s.set_tool(Tool::Stance);
    let mut grab = s.press(v(3.0, 1.0), 0.1, 1.0).expect("places it");
    assert_eq!(grab, Grab::StanceTurn(End::Goal));
    let st = s.asks.stance.expect("placed");
    assert!(close(stance_centre(&st), v(3.0, 1.0)) && close(s.points()[2], v(3.0, 1.0)), "the walk ends in it");
    assert!(!s.asks.ends_under_way && s.path().is_ok(), "{:?}", s.path().err());
    assert!((st.left.distance(st.right) - DEFAULT_STANCE_WIDTH_M).abs() < 1e-5);
    // Facing +X the left foot is at −Z.
    assert!(st.facing_rad.abs() < 1e-5 && st.left.y < st.right.y, "{st:?}");
    // Dragged towards −Z it turns to face there: the left foot goes to −X.
    s.drag(&mut grab, v(3.0, 0.0), 1.1);
    let st = s.asks.stance.expect("placed");
    assert!((st.facing_rad - std::f32::consts::FRAC_PI_2).abs() < 1e-5 && st.left.x < st.right.x, "{st:?}");
    // Its body drags it, the last point with it; the width is edited about its centre.
    let mut grab = s.press(v(3.0, 1.02), 0.1, 2.0).expect("on its feet");
    assert!(matches!(grab, Grab::Stance(End::Goal, _)));
    s.drag(&mut grab, v(4.0, 1.02), 2.1);
    assert!(close(s.points()[2], v(4.0, 1.0)));
    s.set_stance_width(End::Goal, 0.3, 3.0);
    s.set_stance_width(End::Goal, 0.05, 3.1);
    assert!((s.stance_width_m(End::Goal) - MIN_STANCE_WIDTH_M).abs() < 1e-5, "never narrower than two feet");
    assert!(s.path().is_ok());
    // Moving the last point carries the stance; adding one past it moves the stance to the new end.
    s.begin_drag(2, 4.0);
    s.drag_to(2, v(4.0, 2.0), 4.1);
    assert!(close(stance_centre(&s.asks.stance.expect("kept")), v(4.0, 2.0)));
    s.add_point(v(5.0, 2.0), 5.0);
    assert!(close(stance_centre(&s.asks.stance.expect("kept")), v(5.0, 2.0)));
    // A start stance (from a file) goes with the first point the same way, and the goal stance stays.
    s.asks.start = Some(stance_at(s.points()[0], 0.0, 0.2));
    s.begin_drag(0, 5.5);
    s.drag_to(0, s.points()[0] + v(0.0, 1.0), 5.6);
    assert!(close(stance_centre(&s.asks.start.expect("kept")), s.points()[0]));
    assert!(close(stance_centre(&s.asks.stance.expect("kept")), v(5.0, 2.0)));
    // Deleted with Delete once selected; undone back, then every edit undone to no stance at all.
    s.set_tool(Tool::Stance);
    s.select_item(Item::Stance);
    s.delete_selected(6.0);
    assert!(s.asks.stance.is_none());
    assert!(s.undo(7.0));
    assert!(s.asks.stance.is_some());
    while s.undo(8.0) {}
    assert!(s.asks.stance.is_none());
    assert!(close(s.points()[2], v(2.0, 0.0)));
}

#[test]
fn the_start_stance_is_placed_turned_moved_and_begins_the_walk() {
    let mut s = AppState::new(vec![v(0.0, 0.0), v(1.0, 0.0), v(2.0, 0.0)]);
    s.set_tool(Tool::Start);
    assert_eq!(Tool::from_name("start"), Some(Tool::Start));
    let mut grab = s.press(v(-1.0, 0.5), 0.1, 1.0).expect("places it");
    assert_eq!((grab, s.item), (Grab::StanceTurn(End::Start), Some(Item::Start)));
    let st = s.asks.start.expect("placed");
    assert!(close(stance_centre(&st), v(-1.0, 0.5)) && close(s.points()[0], v(-1.0, 0.5)), "the walk starts in it");
    assert!(s.asks.stance.is_none() && close(s.points()[2], v(2.0, 0.0)), "the goal end is left alone");
    assert!((st.left.distance(st.right) - DEFAULT_STANCE_WIDTH_M).abs() < 1e-5);
    // It faces the way the path sets off from its first point, +X, so its left foot is at −Z.
    assert!(st.facing_rad.abs() < 1e-5 && st.left.y < st.right.y, "{st:?}");
    assert!(s.path().is_ok(), "{:?}", s.path().err());
    // Dragged towards −Z it turns to face there.
    s.drag(&mut grab, v(-1.0, -0.5), 1.1);
    let st = s.asks.start.expect("placed");
    assert!((st.facing_rad - std::f32::consts::FRAC_PI_2).abs() < 1e-5 && st.left.x < st.right.x, "{st:?}");
    // Its body drags it, the first point with it.
    let mut grab = s.press(v(-0.98, 0.5), 0.1, 2.0).expect("on its feet");
    assert!(matches!(grab, Grab::Stance(End::Start, _)));
    s.drag(&mut grab, v(-0.48, 0.0), 2.1);
    assert!(close(stance_centre(&s.asks.start.expect("kept")), v(-0.5, 0.0)));
    assert!(close(s.points()[0], v(-0.5, 0.0)));
    // The panel's width and facing, about its centre; never narrower than two feet.
    s.set_stance_width(End::Start, 0.05, 3.0);
    assert!((s.stance_width_m(End::Start) - MIN_STANCE_WIDTH_M).abs() < 1e-5);
    s.set_stance_width(End::Start, 0.3, 3.1);
    s.set_stance_facing(End::Start, 1.0, 4.0);
    let st = s.asks.start.expect("kept");
    assert!((st.left.distance(st.right) - 0.3).abs() < 1e-5 && (st.facing_rad - 1.0).abs() < 1e-5, "{st:?}");
    assert!(close(stance_centre(&st), v(-0.5, 0.0)) && close(s.points()[0], v(-0.5, 0.0)));
    assert!(s.path().is_ok(), "{:?}", s.path().err());
    // Placed again elsewhere it keeps its facing and width, and a file's hand-over under way stays as it was.
    s.asks.under_way = true;
    s.asks.swinging = Some(Side::Left);
    s.press(v(-1.0, -1.0), 0.1, 5.0).expect("placed again");
    let st = s.asks.start.expect("kept");
    assert!(close(stance_centre(&st), v(-1.0, -1.0)) && close(s.points()[0], v(-1.0, -1.0)));
    assert!((st.facing_rad - 1.0).abs() < 1e-5 && (s.stance_width_m(End::Start) - 0.3).abs() < 1e-5);
    assert_eq!((s.asks.under_way, s.asks.swinging), (true, Some(Side::Left)));
    assert!(s.path().is_ok(), "{:?}", s.path().err());
    s.asks.under_way = false;
    s.asks.swinging = None;
    // Beside a goal stance, each tool edits its own.
    s.set_tool(Tool::Stance);
    s.press(v(3.0, 0.0), 0.1, 6.0).expect("a goal stance");
    assert!(close(s.points()[0], v(-1.0, -1.0)) && close(s.points()[2], v(3.0, 0.0)));
    let path = s.path().expect("valid with both");
    assert!(path.constraints().start.is_some() && path.constraints().stance.is_some());
    // Deleted with Delete once selected, the goal kept; undone and redone; a right click removes it too.
    s.select_item(Item::Start);
    assert_eq!(s.tool, Tool::Start, "a start stance is edited with the start tool");
    s.delete_selected(7.0);
    assert!(s.asks.start.is_none() && s.asks.stance.is_some());
    assert!(s.undo(8.0));
    assert!(close(stance_centre(&s.asks.start.expect("back")), v(-1.0, -1.0)));
    assert!(s.redo(8.5) && s.asks.start.is_none());
    assert!(s.undo(9.0));
    assert!(s.remove_at(v(-1.0, -1.0), 0.1, 9.5));
    assert!(s.asks.start.is_none());
    while s.undo(10.0) {}
    assert!(s.asks.start.is_none() && s.asks.stance.is_none());
    assert!(close(s.points()[0], v(0.0, 0.0)));
}

#[test]
fn the_planner_starts_the_walk_from_a_drawn_start_stance() {
    use crate::motion::library::{BuildOptions, Library};
    use crate::planning::metrics::measure;
    use crate::planning::{Method, fit};
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/mocap/bandai");
    let (library, _) = Library::build(&[dir], &BuildOptions::default(), &|_| {}).expect("builds");
    let mut s = AppState::new(vec![v(0.0, 0.0), v(1.0, 0.0), v(2.0, 0.0), v(3.0, 0.0)]);
    s.set_tool(Tool::Start);
    s.press(v(-0.2, 0.1), 0.1, 1.0).expect("places it");
    let path = s.path().expect("valid");
    let plan = fit(&library, &path, Method::BEST).expect("plans from it");
    let st = s.asks.start.expect("placed");
    let first = &plan.steps[0];
    let stood_on = if first.support.side == Side::Left { st.left } else { st.right };
    assert!(first.support.position.distance(stood_on) < 1e-4, "the first step stands on one of its feet");
    // The foot it lifts starts as near its place as Bandai's few start steps allow (0.17 m here).
    let error = measure(&plan, &path, 0.0).start_stance_error_m.expect("measured against it");
    assert!(error < 0.2, "the lifted foot starts {error} m from the stance's");
}

#[test]
fn the_ends_of_the_walk_are_said_to_go_on_only_where_they_can() {
    let mut s = AppState::new(vec![v(0.0, 0.0), v(1.0, 0.0), v(2.0, 0.0)]);
    // Without a start stance there is nothing to hand over, and no foot to swing.
    s.set_under_way(true, 1.0);
    s.set_swinging(Some(Side::Left), 1.1);
    assert!(!s.asks.under_way && s.asks.swinging.is_none());
    s.set_stance(End::Start, v(0.0, 0.0), 0.0, 0.2, 2.0);
    s.set_under_way(true, 2.1);
    s.set_swinging(Some(Side::Left), 2.2);
    assert!(s.asks.under_way && s.asks.swinging == Some(Side::Left));
    assert!(s.path().is_ok_and(|p| p.constraints().swinging == Some(Side::Left)));
    // Standing again, no foot is in the air; undo brings both back, one step each.
    s.set_under_way(false, 2.3);
    assert_eq!((s.asks.under_way, s.asks.swinging), (false, None));
    assert!(s.undo(2.4));
    assert_eq!((s.asks.under_way, s.asks.swinging), (true, Some(Side::Left)));
    // Walking on past the end, until a goal stance is placed; with one it cannot be asked.
    s.set_ends_under_way(true, 3.0);
    assert!(s.path().is_ok_and(|p| p.constraints().ends_under_way));
    s.set_stance(End::Goal, v(2.0, 0.0), 0.0, 0.2, 3.1);
    assert!(!s.asks.ends_under_way);
    s.set_ends_under_way(true, 3.2);
    assert!(!s.asks.ends_under_way && s.path().is_ok());
}

#[test]
fn a_start_stance_removed_takes_its_swinging_foot_with_it() {
    // A path file handed over under way, one foot in the air: without a start stance no foot can be.
    let mut s = AppState::new(vec![v(0.0, 0.0), v(1.0, 0.0)]);
    s.set_stance(End::Start, v(0.0, 0.0), 0.0, 0.2, 1.0);
    s.asks.under_way = true;
    s.asks.swinging = Some(Side::Right);
    assert!(s.path().is_ok());
    s.delete_item(Item::Start, 2.0);
    assert_eq!((s.asks.start, s.asks.swinging), (None, None));
    assert!(s.path().is_ok(), "{:?}", s.path().err());
    // A start placed by hand where the walk is not under way is a standing one.
    s.asks.swinging = Some(Side::Right);
    s.asks.under_way = false;
    s.set_stance(End::Start, v(0.0, 0.0), 0.0, 0.2, 3.0);
    assert_eq!(s.asks.swinging, None);
    assert!(s.path().is_ok(), "{:?}", s.path().err());
}

#[test]
fn keep_out_discs_and_rectangles_are_drawn_dragged_and_deleted() {
    let mut s = AppState::new(vec![v(0.0, 0.0), v(4.0, 0.0)]);
    s.set_tool(Tool::Circle);
    // Press at the centre, drag out the radius.
    let mut grab = s.press(v(1.0, 1.0), 0.1, 1.0).expect("a new disc");
    let disc = |s: &AppState, i: usize, centre: Vec2, radius: f32| match s.asks.keep_out[i] {
        Region::Circle { centre: c, radius_m } => close(c, centre) && (radius_m - radius).abs() < 1e-5,
        Region::Polygon(_) => false,
    };
    s.drag(&mut grab, v(1.0, 1.01), 1.05);
    assert!(disc(&s, 0, v(1.0, 1.0), DEFAULT_RADIUS_M), "a twitch keeps the default radius");
    s.drag(&mut grab, v(1.4, 1.3), 1.1);
    assert!(disc(&s, 0, v(1.0, 1.0), 0.5));
    // A click is a disc of the default radius; inside an existing one it picks that one up and moves it.
    s.press(v(3.0, -1.0), 0.1, 2.0);
    let mut grab = s.press(v(1.2, 1.0), 0.1, 3.0).expect("the first disc");
    assert_eq!((grab, s.item), (Grab::Region(0, v(1.2, 1.0)), Some(Item::Region(0))));
    s.drag(&mut grab, v(1.2, 0.0), 3.1);
    assert!(disc(&s, 0, v(1.0, 0.0), 0.5));
    // Its rim handle, once selected, sets the radius.
    let mut grab = s.press(v(1.5, 0.0), 0.05, 4.0).expect("the rim");
    assert_eq!(grab, Grab::Radius(0));
    s.drag(&mut grab, v(1.0, 0.3), 4.1);
    assert!(disc(&s, 0, v(1.0, 0.0), 0.3));
    // Rectangles, corner to corner, whichever way the drag goes.
    s.set_tool(Tool::Rectangle);
    let mut grab = s.press(v(2.0, 2.0), 0.1, 5.0).expect("a new rectangle");
    s.drag(&mut grab, v(1.0, 2.5), 5.1);
    let Region::Polygon(corners) = &s.asks.keep_out[2] else { panic!("a polygon") };
    assert_eq!(corners, &vec![v(2.0, 2.0), v(1.0, 2.0), v(1.0, 2.5), v(2.0, 2.5)]);
    assert!(s.path().is_ok(), "a convex region");
    // A right click inside one removes it; Delete removes the selected one.
    assert!(s.remove_at(v(1.5, 2.2), 0.1, 6.0));
    assert_eq!(s.asks.keep_out.len(), 2);
    s.select_item(Item::Region(1));
    assert_eq!(s.tool, Tool::Circle, "a disc is edited with the circle tool");
    s.delete_selected(7.0);
    assert_eq!(s.asks.keep_out.len(), 1);
    assert!(s.undo(8.0) && s.undo(8.0));
    assert_eq!(s.asks.keep_out.len(), 3);
    assert!(s.redo(9.0));
    assert_eq!(s.asks.keep_out.len(), 2);
    // The points tool clicks through regions: a press inside one picks nothing up.
    s.set_tool(Tool::Points);
    assert_eq!(s.press(v(1.0, 0.0), 0.1, 10.0), None);
}

#[test]
fn stones_are_placed_in_order_moved_sided_and_deleted() {
    let mut s = AppState::new(vec![v(0.0, 0.0), v(4.0, 0.0)]);
    s.set_tool(Tool::Stone);
    for (k, x) in [1.0, 1.7, 2.4].into_iter().enumerate() {
        let mut grab = s.press(v(x, 0.1), 0.05, k as f64).expect("a stone");
        s.drag(&mut grab, v(x, 0.1 * (-1.0f32).powi(k as i32)), k as f64 + 0.1);
    }
    let at: Vec<Vec2> = s.asks.stones.iter().map(|st| st.position).collect();
    assert_eq!(at, vec![v(1.0, 0.1), v(1.7, -0.1), v(2.4, 0.1)]);
    // Pressed on, a stone moves; it keeps its place in the order.
    let mut grab = s.press(v(1.75, -0.1), 0.05, 5.0).expect("stone 1");
    assert_eq!(s.item, Some(Item::Stone(1)));
    s.drag(&mut grab, v(1.75, -0.2), 5.1);
    assert!(close(s.asks.stones[1].position, v(1.7, -0.2)));
    s.set_stone_side(1, Some(Side::Right), 6.0);
    assert_eq!(s.asks.stones[1].side, Some(Side::Right));
    assert_eq!(s.path().expect("valid").stone_times_s().len(), 3);
    assert!(s.remove_at(v(1.0, 0.1), 0.05, 7.0));
    assert_eq!(s.asks.stones.len(), 2);
    assert!(s.undo(8.0) && s.undo(8.0));
    assert_eq!(s.asks.stones[1].side, None);
    assert_eq!(s.asks.stones.len(), 3);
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
fn footprints_are_picked_near_the_cursor_and_described() {
    use crate::motion::library::{BuildOptions, Library};
    use crate::planning::{Method, fit};
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/mocap/bandai");
    let (library, _) = Library::build(&[dir], &BuildOptions::default(), &|_| {}).expect("builds");
    let path = crate::planning::path::PathFile::builtin("line").expect("line");
    let plan = fit(&library, &path, Method::BEST).expect("fits");
    let prints = plan.footprints();
    let third = prints[3].position;
    assert_eq!(AppState::pick_footprint(&plan, third + Vec2::new(0.03, 0.0), 0.1), Some(3));
    assert_eq!(AppState::pick_footprint(&plan, Vec2::new(5.0, 3.0), 0.1), None, "far from every footprint");
    let info = AppState::footprint_info(&plan, 3);
    assert!(info[1].contains(".bvh") && info[1].contains(&format!("frames {}", plan.steps[2].first_frame)));
    assert!(info[2].starts_with("E_path"));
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
    s.playing = true;
    s.advance(1.5, 2.0);
    s.advance(1.0, 2.0);
    assert!((s.time_s - 0.5).abs() < 1e-5);
    s.looping = false;
    s.advance(5.0, 2.0);
    assert!(!s.playing && s.time_s == 2.0);
}
