//! The motion core: plain CPU code with no GPU or window dependency.

pub mod bvh;
pub mod camera;
pub mod character;
pub mod clip;
pub mod contact;
pub mod error;
pub mod export;
pub mod feet;
pub mod fit;
pub mod ground;
pub mod kinematics;
pub mod library;
pub mod metrics;
pub mod mirror;
pub mod path;
pub mod plan;
pub mod report;
pub mod retarget;
pub mod scene;
pub mod scene_build;
pub mod skeleton;
pub mod steps;
pub mod stitch;
pub mod take;
pub mod units;
pub mod walk_metrics;

pub use error::Error;
