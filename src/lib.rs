//! footfall: make a character walk a drawn path using real human steps cut out of motion capture.
//!
//! [`core`] is the motion pipeline (BVH, kinematics, contacts, steps, library); [`plot`] draws figures of it.

pub mod core;
pub mod plot;
