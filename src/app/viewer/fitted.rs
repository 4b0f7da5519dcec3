//! A finished refit: the plan, its walk on the character and their scores, with what they were made from.

use std::sync::Arc;

use crate::motion::library::Library;
use crate::planning::metrics::PlanMetrics;
use crate::planning::path::Path;
use crate::planning::plan::Plan;
use crate::walk::Walk;
use crate::walk::character::Character;
use crate::walk::metrics::WalkMetrics;

/// A finished refit.
pub struct Fitted {
    /// The plan.
    pub(in crate::app) plan: Plan,
    /// Its stitched walk on the character.
    pub(in crate::app) walk: Walk,
    /// How well it follows the path.
    pub(in crate::app) plan_metrics: PlanMetrics,
    /// How clean the walk is; `None` for a first walk while the planner refines it (measuring the walk is a third
    /// of showing it, and the refined walk may replace it).
    pub(in crate::app) walk_metrics: Option<WalkMetrics>,
    /// The path it was planned on.
    pub(in crate::app) path: Path,
    /// The character it was stitched onto (the walk's poses are this rig's).
    pub(in crate::app) character: Arc<Character>,
    /// The library it was planned with: the next refit keeps what it can of the plan while this is the library.
    pub(in crate::app) library: Arc<Library>,
    /// The walk's poses before blending, which the next refit onto this character takes for the steps it keeps.
    pub(in crate::app) posed: Option<Arc<crate::walk::stitch::Posed>>,
}

impl Fitted {
    /// The plan.
    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    /// Its stitched walk.
    pub fn walk(&self) -> &Walk {
        &self.walk
    }

    /// How well it follows the path.
    pub fn plan_metrics(&self) -> &PlanMetrics {
        &self.plan_metrics
    }

    /// The same, to pin the planning time (the one figure that changes from run to run) for a picture.
    pub fn plan_metrics_mut(&mut self) -> &mut PlanMetrics {
        &mut self.plan_metrics
    }

    /// How clean the walk is, once measured (a walk shown while the planner refines it is not yet).
    pub fn walk_metrics(&self) -> Option<&WalkMetrics> {
        self.walk_metrics.as_ref()
    }

    /// The path it was planned on.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The character it was stitched onto.
    pub fn character(&self) -> &Arc<Character> {
        &self.character
    }
}
