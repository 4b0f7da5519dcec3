//! The interactive viewer: its state logic and background work (no window, tested on their own), the egui
//! interface, the winit window and the same interface drawn headless.

pub mod jobs;
#[cfg(feature = "render")]
pub mod legend;
#[cfg(feature = "render")]
pub mod panel;
pub mod script;
#[cfg(feature = "render")]
pub mod shot;
pub mod sources;
pub mod state;
#[cfg(feature = "render")]
pub mod ui_paint;
#[cfg(feature = "render")]
pub mod viewer;
#[cfg(feature = "render")]
pub mod window;
