//! The report's greedy fit (section 3.1), kept faithful: it is the baseline every other planner is measured against.
//!
//! At time `t`, every step whose support foot is the previous step's swing foot is tried: moved so its support foot
//! stands where that swing foot landed, turned so the vector from its support foot to its first root points from the
//! landing towards the path at `t`, and scored `E = E_path + E_final + E_time / 10`. The best is taken and `t`
//! advances by its duration, until the path's end. Cost: O(path duration / step duration × library steps × frames
//! per step), no search state.
//!
//! The report does not say how the first step is placed, as there is no previous landing: here every step of either
//! side is tried with its first root on the path's start and its body facing along the path's tangent.

use glam::Vec2;

use super::{PATH_TABLE_HZ, PlanError, Planner, PlannerSpec};
use crate::motion::feet::Side;
use crate::motion::ground::{GroundFrame, rotate, yaw_of};
use crate::motion::library::Library;
use crate::motion::steps::Step;
use crate::planning::path::{Path, SampledPath};
use crate::planning::plan::{CostTerms, Plan, PlannedStep, record_lifted};

/// The greedy planner over one library, with what it precomputes per step.
pub struct GreedyFit<'a> {
    library: &'a Library,
    /// Per step: yaw of the vector from the support foot to the first root, in the step's frame.
    root_angle: Vec<f32>,
    /// Step indices by swing side.
    by_swing: [Vec<usize>; 2],
}

/// The report's greedy fit (section 3.1).
pub const SPEC: PlannerSpec = PlannerSpec {
    name: "greedy",
    about: "the report's greedy fit, one step at a time",
    mirrors: false,
    cost_per_step_second_s: 2.5e-7,
    placed_at_most: usize::MAX,
    build: |library| Box::new(GreedyFit::new(library)),
};

impl Planner for GreedyFit<'_> {
    fn name(&self) -> &'static str {
        SPEC.name
    }

    fn plan(&self, path: &Path) -> Result<Plan, PlanError> {
        Ok(self.fit(path))
    }
}

/// The E terms of `step` placed by `frame` at `start_s`.
fn score(step: &Step, frame: GroundFrame, start_s: f32, path: &SampledPath) -> CostTerms {
    let dt = step.frame_time_s;
    let (sin, cos) = frame.yaw.sin_cos();
    let place = |p: Vec2| frame.origin + Vec2::new(cos * p.x + sin * p.y, -sin * p.x + cos * p.y);
    let mut sum = 0.0;
    let mut last = 0.0;
    for (k, &p) in step.root.iter().enumerate() {
        last = place(p).distance(path.position(start_s + k as f32 * dt));
        sum += last;
    }
    let path_m = sum / step.root.len().max(1) as f32;
    let time_s = -step.duration_s();
    CostTerms { path_m, final_m: last, time_s, total: path_m + last + time_s / 10.0 }
}

/// Places step `index` for the first step of a walk: first root on the path at `start_s`, body facing the way the
/// path asks there (along the tangent unless it asks otherwise).
pub fn place_first_step(step: &Step, path: &SampledPath, start_s: f32) -> GroundFrame {
    let yaw = path.facing(start_s) - step.root_heading.first().copied().unwrap_or(0.0);
    let root0 = step.root.first().copied().unwrap_or(Vec2::ZERO);
    GroundFrame { origin: path.position(start_s) - rotate(root0, yaw), yaw }
}

impl<'a> GreedyFit<'a> {
    /// Prepares the planner; `library` must have steps of both sides (see [`super::check_library`]).
    pub fn new(library: &'a Library) -> Self {
        let root_angle = library.steps.iter().map(|s| yaw_of(s.root.first().copied().unwrap_or(Vec2::X))).collect();
        let mut by_swing = [Vec::new(), Vec::new()];
        for (i, s) in library.steps.iter().enumerate() {
            by_swing[s.swing.index()].push(i);
        }
        Self { library, root_angle, by_swing }
    }

    /// The best of `candidates` placed by `place`, lowest total cost first-found on ties.
    fn best(
        &self,
        candidates: impl Iterator<Item = usize>,
        place: impl Fn(usize) -> GroundFrame,
        start_s: f32,
        path: &SampledPath,
    ) -> Option<(usize, GroundFrame, CostTerms)> {
        let mut best: Option<(usize, GroundFrame, CostTerms)> = None;
        for i in candidates {
            let frame = place(i);
            let cost = score(&self.library.steps[i], frame, start_s, path);
            if best.as_ref().is_none_or(|b| cost.total < b.2.total) {
                best = Some((i, frame, cost));
            }
        }
        best
    }

    /// Chains steps along `path` from its start to its end.
    pub fn fit(&self, path: &Path) -> Plan {
        let table = path.sampled(PATH_TABLE_HZ);
        let mut plan = Plan { method: SPEC.name.into(), path: path.name().into(), steps: Vec::new(), settle: None };
        let mut t = path.start_s();
        let first =
            self.best(0..self.library.steps.len(), |i| place_first_step(&self.library.steps[i], &table, t), t, &table);
        let Some((index, frame, cost)) = first else { return plan };
        plan.steps.push(PlannedStep::place(self.library, index, frame, t, cost));
        // Every step lasts at least a frame, but bound the loop anyway against a library of zero-length steps.
        let most_steps = (path.duration_s() / 0.05).ceil() as usize + 1;
        while let Some(previous) = plan.steps.last()
            && previous.end_s() < path.end_s() - 1e-4
            && plan.steps.len() < most_steps
        {
            t = previous.end_s();
            let (landing, swing): (Vec2, Side) = (previous.landing.position, previous.swing);
            let towards = table.position(t) - landing;
            let target = if towards.length() > 1e-4 { yaw_of(towards) } else { yaw_of(table.tangent(t)) };
            let chosen = self.best(
                self.by_swing[swing.other().index()].iter().copied(),
                |i| GroundFrame { origin: landing, yaw: target - self.root_angle[i] },
                t,
                &table,
            );
            let Some((index, frame, cost)) = chosen else { break };
            plan.steps.push(PlannedStep::place(self.library, index, frame, t, cost));
        }
        // Greedy ignores a start stance, but its first step is measured against it all the same.
        record_lifted(&mut plan.steps, self.library, path);
        plan
    }
}
