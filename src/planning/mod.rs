//! A path and a step library → a [`plan::Plan`]: the drawn path, the planners that chain steps along it, and the
//! metrics that score a plan against its path. Depends on [`crate::motion`].

mod adapt;
mod beam;
mod cache;
pub mod convex;
mod cost;
mod error;
mod features;
pub mod footprint;
pub mod gait;
mod greedy;
pub mod metrics;
pub mod path;
pub mod plan;
mod planner;
pub mod replan;
pub mod settle;
pub mod turn_about;
pub mod warning;

pub use adapt::{AdaptLimits, Adaptation};
pub use beam::{
    BeamFit, BeamOptions, FORWARD_TOLERANCE_RAD, SHORTLIST, SHUFFLE_M, STONE_REACH_M, STONE_SLACK_S, TURNING_RAD,
    walks_forwards,
};
pub use cache::PlannerCache;
pub use cost::{CostWeights, KEEP_OUT_CLEARANCE_M};
pub use features::{REST_SPEED_MPS, StepFeatures, track_off_heading, travel_off_heading};
pub use greedy::{GreedyFit, place_first_step};
pub use planner::*;

pub use error::Error;
pub use warning::Warning;
