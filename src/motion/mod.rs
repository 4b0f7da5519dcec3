//! Captures → a library of steps: BVH parsing, units and up axes, forward kinematics, feet, contacts, steps
//! normalised into their support foot's frame, mirroring, and the saved library; also the easing curve and the fast
//! approximations the layers above share. Depends on nothing else in the crate but [`crate::files`].

pub mod approx;
pub mod bvh;
pub mod clip;
pub mod contact;
pub mod ease;
mod error;
pub mod feet;
pub mod ground;
pub mod kinematics;
pub mod library;
pub mod mirror;
pub mod report;
pub mod skeleton;
pub mod steps;
pub mod take;
pub mod units;
pub mod warning;

pub use error::{Error, LibraryFileError};
pub use warning::Warning;
