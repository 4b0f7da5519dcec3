//! footfall: make a character walk a drawn path using real human steps cut out of motion capture.
//!
//! [`core`] is the motion pipeline (BVH, kinematics, contacts, steps, library, paths, planners, metrics); [`plot`]
//! draws figures of it; [`experiment`] reproduces the report's fitting experiment.

pub mod core;
pub mod experiment;
pub mod plot;
