//! Studies over the whole pipeline, each a table and figures under `docs/`: the report's experiment (greedy fitting
//! on every data set and built-in path), the planner comparison, and leave-one-out resynthesis of real captures.

pub mod evaluation;
pub mod experiment;
pub mod resynth;
