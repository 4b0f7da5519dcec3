//! The interactive viewer: its state logic (no window, tested on its own) and the winit/egui window.

pub mod state;
#[cfg(feature = "render")]
pub mod window;
