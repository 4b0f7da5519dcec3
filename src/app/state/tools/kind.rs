//! What every tool answers: its words for the panel, and what a press and a right click on the ground do with it.

use glam::Vec2;

use super::grab::{End, Grab};
use crate::app::state::AppState;

/// One kind of tool. Each kind lives in its own file with the grabs it makes; [`Tool`](super::Tool) names which
/// kind a tool is in one place, so a new tool is a new kind and a line there, not an arm in every handler.
pub(super) trait ToolKind {
    /// Its name in the panel and in `--script`'s `tool NAME`.
    fn name(&self) -> &'static str;

    /// What it does, for the panel.
    fn about(&self) -> &'static str;

    /// The stance it places, for the stance tools.
    fn end(&self) -> Option<End> {
        None
    }

    /// A left press on the ground at `p`: picks up what is within `radius_m` (its kind of thing, a handle first)
    /// or makes a new one there; `None` where it picks up nothing. Each grab is one undo step.
    fn press(&self, state: &mut AppState, p: Vec2, radius_m: f32, now: f64) -> Option<Grab>;

    /// A right click at `p`: removes what it finds within `radius_m`; true when something went.
    fn remove_at(&self, state: &mut AppState, p: Vec2, radius_m: f32, now: f64) -> bool;
}

/// True when `handle` is within `radius_m` of `p`.
pub(super) fn near(handle: Option<Vec2>, p: Vec2, radius_m: f32) -> bool {
    handle.is_some_and(|h| h.distance(p) <= radius_m)
}
