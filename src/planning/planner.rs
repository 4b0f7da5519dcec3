//! Planners: choose library steps that walk a path. Every planner returns a [`Plan`] scored by the shared metrics.

use std::sync::atomic::AtomicBool;

use crate::motion::feet::Side;
use crate::motion::library::Library;
use crate::planning::path::Path;
use crate::planning::plan::Plan;

/// Rate at which planners tabulate the path, Hz: 4 ms between samples, far finer than any capture's frames.
pub const PATH_TABLE_HZ: f32 = 240.0;

/// Why a library cannot be fitted to a path at all.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// Nothing to choose from.
    #[error("the step library is empty: no captures gave any steps")]
    EmptyLibrary,
    /// Walking alternates feet, so both swing sides are needed.
    #[error(
        "the step library has {found} {} steps but no {} ones; walking alternates feet, so it needs steps of both sides",
        have.name(),
        have.other().name()
    )]
    OneSideOnly {
        /// The side it has.
        have: Side,
        /// How many.
        found: usize,
    },
}

/// A way to choose library steps along a path, built over one library by its [`PlannerSpec`].
pub trait Planner {
    /// Its name on the command line and in plans and reports.
    fn name(&self) -> &'static str;
    /// Plans a walk along `path` from its start to its end.
    fn plan(&self, path: &Path) -> Result<Plan, PlanError>;
    /// Plans a walk along `path` whose first steps are `kept` (the start of an earlier plan of a path that is the
    /// same as `path` until they end), planning on from the last of them; planners that cannot resume plan the whole
    /// path (see [`super::replan`]).
    fn plan_after(&self, path: &Path, kept: &[crate::planning::plan::PlannedStep]) -> Result<Plan, PlanError> {
        let _ = kept;
        self.plan(path)
    }
    /// As [`Self::plan_after`], handing `early` a first plan as soon as one is found, before the final one (which
    /// may be the same plan); once `early.cancelled` is set the search gives up its refinement and returns the first
    /// plan. Planners with nothing faster to offer plan as [`Self::plan_after`] and never call `early`.
    fn plan_after_early(
        &self,
        path: &Path,
        kept: &[crate::planning::plan::PlannedStep],
        early: &Early,
    ) -> Result<Plan, PlanError> {
        let _ = early;
        self.plan_after(path, kept)
    }
}

/// What a caller that shows plans as they come gives a planner ([`Planner::plan_after_early`]): the viewer, so that
/// a drag redraws the walk from the beam planner's narrow search (`long`: about a third of the whole plan's time)
/// while the wide one is still refining it.
pub struct Early<'a> {
    /// Called once with the first plan, from the planner's threads.
    pub first: &'a (dyn Fn(&Plan) + Sync),
    /// Set when the final plan is no longer wanted (the path changed again): the refinement stops at its next step.
    pub cancelled: &'a AtomicBool,
}

/// One registered planner: what the command line, the viewer and the reports know of it, and how to build it.
pub struct PlannerSpec {
    /// Its name on the command line and in reports.
    pub name: &'static str,
    /// One line for `--help` and the viewer.
    pub about: &'static str,
    /// True if it plans with mirrored steps too (see [`prepare_library`]).
    pub mirrors: bool,
    /// Seconds it takes per library step per path second on one core, from the release benchmarks.
    pub cost_per_step_second_s: f64,
    /// Most library steps it places per choice, however large the library: beyond this the beam planners search
    /// their step tree instead of placing every step (`usize::MAX`: every step, always).
    pub placed_at_most: usize,
    /// Builds it over a library that has steps of both sides (see [`check_library`]).
    pub build: for<'a> fn(&'a Library) -> Box<dyn Planner + 'a>,
    /// For a beam search, its options: a planner whose tables [`super::PlannerCache`] may keep between plans.
    pub beam_options: Option<fn() -> super::BeamOptions>,
}

/// Every planner, in the order they are reported and offered. A new planner is a file with its [`PlannerSpec`] and
/// one line here.
const REGISTRY: &[Method] = &[Method(&super::greedy::SPEC), Method(&super::beam::BEAM), Method(&super::beam::BEST)];

/// Which planner to use: a handle on one entry of the registry.
#[derive(Clone, Copy)]
pub struct Method(&'static PlannerSpec);

impl Method {
    /// The report's greedy fit, one step at a time.
    pub const GREEDY: Method = Method(&super::greedy::SPEC);
    /// Beam search with the richer cost, steps used as captured.
    pub const BEAM: Method = Method(&super::beam::BEAM);
    /// The default: beam search over the library and its mirror image, with adapted steps.
    pub const BEST: Method = Method(&super::beam::BEST);

    /// Every method, in the order they are reported.
    pub fn all() -> &'static [Method] {
        REGISTRY
    }

    /// Its name on the command line and in reports.
    pub fn name(self) -> &'static str {
        self.0.name
    }

    /// Its registry entry.
    pub fn spec(self) -> &'static PlannerSpec {
        self.0
    }

    /// True if it plans with mirrored steps too (see [`prepare_library`]).
    pub fn mirrors(self) -> bool {
        self.0.mirrors
    }
}

impl PartialEq for Method {
    fn eq(&self, other: &Self) -> bool {
        self.name() == other.name()
    }
}

impl Eq for Method {}

impl std::fmt::Debug for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl Default for Method {
    /// The best planner.
    fn default() -> Self {
        Method::BEST
    }
}

/// The library `method` plans from: `library` itself, or with its mirrored steps appended for methods that use them
/// (captured steps keep their indices, so plans of every method index it alike). Stitch with the same library.
pub fn prepare_library(library: Library, method: Method) -> (Library, Vec<String>) {
    if method.mirrors() && !library.steps.iter().any(|s| s.mirrored) {
        crate::motion::mirror::with_mirrored(&library)
    } else {
        (library, Vec::new())
    }
}

impl std::str::FromStr for Method {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        REGISTRY.iter().copied().find(|m| m.name() == s).ok_or_else(|| {
            let names: Vec<&str> = REGISTRY.iter().map(|m| m.name()).collect();
            format!("unknown method '{s}'; expected one of: {}", names.join(", "))
        })
    }
}

/// Roughly how long `method` takes to plan `path` with `library`, s: linear in the steps it places (the library,
/// up to [`PlannerSpec::placed_at_most`]) × path seconds, from the release benchmarks on this project's 2-core
/// machine (the whole mirrored library of 806 steps on the 60 s path: 155 ms for `best`, 99 ms for `beam` with its
/// 403).
pub fn estimated_runtime_s(library: &Library, path: &Path, method: Method) -> f64 {
    let placed = library.steps.len().min(method.0.placed_at_most);
    placed as f64 * f64::from(path.duration_s()) * method.0.cost_per_step_second_s
}

/// Checks that `library` can be planned with: steps on both sides.
pub fn check_library(library: &Library) -> Result<(), PlanError> {
    let left = library.count(Side::Left);
    let right = library.steps.len() - left;
    match (left, right) {
        (0, 0) => Err(PlanError::EmptyLibrary),
        (0, found) => Err(PlanError::OneSideOnly { have: Side::Right, found }),
        (found, 0) => Err(PlanError::OneSideOnly { have: Side::Left, found }),
        _ => Ok(()),
    }
}

/// Plans a walk along `path` with steps from `library`.
pub fn fit(library: &Library, path: &Path, method: Method) -> Result<Plan, PlanError> {
    check_library(library)?;
    (method.0.build)(library).plan(path)
}
