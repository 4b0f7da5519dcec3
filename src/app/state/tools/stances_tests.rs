//! The stance tools, goal and start: placed, turned, moved, deleted, and the walk they begin or end.

use crate::app::state::tests::{close, v};
use crate::app::state::{AppState, DEFAULT_STANCE_WIDTH_M, End, Grab, Item, Tool, stance_at, stance_centre};
use crate::motion::feet::Side;
use crate::planning::path::MIN_STANCE_WIDTH_M;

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
