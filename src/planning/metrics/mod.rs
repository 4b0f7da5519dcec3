//! How well a plan follows its path: one implementation for every planner, report and test. `scoring` measures
//! (path, heading, stones, stances, where the walk lags); `diagnosis` says in words where a plan falls short of
//! what its path asks, and why.

mod diagnosis;
mod scoring;

pub use diagnosis::*;
pub use scoring::*;

#[cfg(test)]
#[path = "fixtures.rs"]
mod fixtures;
