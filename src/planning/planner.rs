//! Planners: choose library steps that walk a path. Every planner returns a [`Plan`] scored by the shared metrics.

use super::{BeamFit, BeamOptions, GreedyFit};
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
    #[error("the step library is empty: no captures gave any steps (check the files and --contact-speed)")]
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

/// Which planner to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// The report's greedy fit, one step at a time.
    Greedy,
    /// Beam search with the richer cost, steps used as captured.
    Beam,
    /// The default: beam search over the library and its mirror image, with adapted steps.
    Best,
}

impl Method {
    /// Every method, in the order they are reported.
    pub const ALL: [Method; 3] = [Method::Greedy, Method::Beam, Method::Best];

    /// Its name on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            Method::Greedy => "greedy",
            Method::Beam => "beam",
            Method::Best => "best",
        }
    }

    /// True if it plans with mirrored steps too (see [`prepare_library`]).
    pub fn mirrors(self) -> bool {
        self == Method::Best
    }
}

impl Default for Method {
    /// The best planner.
    fn default() -> Self {
        Method::Best
    }
}

/// The library `method` plans from: `library` itself, or with its mirrored steps appended for methods that use them
/// (captured steps keep their indices, so plans of every method index it alike). Stitch with the same library.
pub fn prepare_library(library: Library, method: Method) -> (Library, Vec<String>) {
    if method.mirrors() && !library.steps.iter().any(|s| s.mirrored) {
        library.with_mirrored()
    } else {
        (library, Vec::new())
    }
}

impl std::str::FromStr for Method {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| format!("unknown method '{s}'; expected one of: {}", Self::ALL.map(Method::name).join(", ")))
    }
}

/// Roughly how long `method` takes to plan `path` with `library` on one core, s: linear in steps × path seconds,
/// from the release benchmarks (the whole mirrored library of 590 steps on the 60 s path: 34 ms for `best`).
pub fn estimated_runtime_s(library: &Library, path: &Path, method: Method) -> f64 {
    let per_step_second = match method {
        Method::Greedy => 2.5e-7,
        Method::Beam | Method::Best => 1.0e-6,
    };
    library.steps.len() as f64 * f64::from(path.duration_s()) * per_step_second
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
    Ok(match method {
        Method::Greedy => GreedyFit::new(library).fit(path),
        Method::Beam => BeamFit::new(library, BeamOptions::unadapted()).fit(path, method.name()),
        Method::Best => BeamFit::new(library, BeamOptions::default()).fit(path, method.name()),
    })
}
