//! footfall: make a character walk a drawn path using real human steps cut out of motion capture.
//!
//! The crate is layered, each layer using only those above it in this list (`tests/it/audit.rs` checks the `use`
//! lines); ARCHITECTURE.md draws the data that flows between them.
//!
//! - [`files`]: atomic writes and JSON problem text, shared by every layer.
//! - [`motion`]: BVH captures → a library of steps.
//! - [`planning`]: a path and a library → a plan.
//! - [`walk`]: a plan and a glTF character → a continuous walk, its metrics and exports.
//! - [`scene`]: what one frame shows (camera, ground, footprints, lines, meshes), no GPU types.
//! - [`render`] (feature `render`): wgpu draws a scene into any texture view; [`plot`]: figures as PNG.
//! - [`assets`]: the bundled captures and character; [`session`]: the one resolve → plan → stitch → measure run.
//! - [`studies`]: the report's experiment, the planner comparison and leave-one-out resynthesis.
//! - [`app`]: the interactive viewer.

pub mod app;
pub mod assets;
pub mod error;
pub mod files;
pub mod motion;
pub mod planning;
pub mod plot;
#[cfg(feature = "render")]
pub mod render;
pub mod scene;
pub mod session;
pub mod studies;
pub mod walk;

pub use error::Error;
