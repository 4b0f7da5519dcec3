//! Planning on from the first steps of an earlier plan (see [`crate::planning::replan`]): the search starts from the
//! last kept step as its only partial plan, with that plan's cost so far, so it ranks and ends as the whole search
//! would from there.

use super::{Asks, BeamFit, Node, Placed};
use crate::planning::Early;
use crate::planning::PATH_TABLE_HZ;
use crate::planning::path::{Path, SampledPath};
use crate::planning::plan::{Plan, PlannedStep};
use crate::planning::settle::Settle;

impl BeamFit<'_> {
    /// Plans `path` keeping `kept` as its first steps, naming `method` in the plan; without kept steps, or on a path
    /// with stones or a goal stance (whose targets a partial plan tracks and kept steps do not record), the whole
    /// path is planned.
    pub fn fit_after(&self, path: &Path, kept: &[PlannedStep], method: &str) -> Plan {
        self.fit_after_early(path, kept, method, None)
    }

    /// As [`Self::fit_after`], handing `early` the narrow search's plan as soon as it is found (see [`Early`]).
    pub(super) fn fit_after_early(
        &self,
        path: &Path,
        kept: &[PlannedStep],
        method: &str,
        early: Option<&Early>,
    ) -> Plan {
        let asks = Asks::of(path);
        let Some(last) = kept.last() else { return self.fit_early(path, method, early) };
        if !asks.targets.is_empty() || last.library_step >= self.library.steps.len() {
            return self.fit_early(path, method, early);
        }
        let table = path.sampled(PATH_TABLE_HZ);
        let seed = self.resumed(last, kept.iter().map(|s| s.cost.total).sum(), &table);
        let plan_of = |chain: &[Node]| {
            let mut steps = kept.to_vec();
            // The chain starts with the seed, the last kept step.
            steps.extend(chain.iter().skip(1).map(|n| self.planned(n)));
            let settle = Settle::onto_stance(&steps, path);
            Plan { method: method.into(), path: path.name().into(), steps, settle }
        };
        plan_of(&self.best_chain(path, &table, &asks, &[seed], early.map(|e| (e, &plan_of as _))))
    }

    /// The search's node for a step of an earlier plan, as the search left it there: where it ends and lands
    /// (scored as the search scores a step), and the plan's cost to that step, `total`.
    fn resumed(&self, step: &PlannedStep, total: f32, path: &SampledPath) -> Node {
        let placed = Placed {
            step: step.library_step,
            frame: step.world_from_step,
            adapt: step.adapt,
            start_s: step.start_s,
            from_frame: 0,
            fixed: 0.0,
            estimate: 0.0,
            next_target: 0,
            stood: false,
            on_target: false,
            owed_s: f32::INFINITY,
        };
        Node { cost: step.cost, total, ..self.score(&placed, None, path) }
    }
}
