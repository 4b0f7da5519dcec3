//! footfall: make a character walk a drawn path using real human steps cut out of motion capture.
//!
//! [`core`] is the motion pipeline (BVH, kinematics, contacts, steps, library, paths, planners, metrics, characters,
//! camera, scene description), plain CPU code; [`plot`] draws figures of it; [`experiment`] reproduces the report's
//! fitting experiment; [`render`] (feature `render`) draws scenes with wgpu; [`assets`] finds the bundled captures and
//! character (a folder, else the copies built into the binary).

pub mod app;
pub mod assets;
pub mod core;
pub mod evaluation;
pub mod experiment;
pub mod plot;
#[cfg(feature = "render")]
pub mod render;
pub mod resynth;
