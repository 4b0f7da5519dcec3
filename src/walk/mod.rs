//! A plan and a character → a [`stitch::Walk`]: the glTF character, retargeting the captured joints onto its bones,
//! stitching the plan's steps into one continuous motion with foot locks and leg IK, the walk's metrics, and its
//! exports (GLB, BVH). Depends on [`crate::motion`] and [`crate::planning`].

pub mod blend;
pub mod character;
mod error;
pub mod export;
pub mod metrics;
pub mod retarget;
pub mod sample;
pub mod stitch;
mod toes;
pub mod travel;

pub use error::{Error, PlanMismatch};
