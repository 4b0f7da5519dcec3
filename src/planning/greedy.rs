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
//!
//! Beyond the report: where the library holds both walking and running steps, each step is drawn from the gait the
//! path's pace asks ([`super::gait`]), as in the beam planner.

use glam::Vec2;

use super::{PATH_TABLE_HZ, PlanError, Planner, PlannerSpec};
use crate::motion::feet::Side;
use crate::motion::ground::{GroundFrame, rotate, yaw_of};
use crate::motion::library::Library;
use crate::motion::steps::{Gait, Step};
use crate::planning::gait::{choose, pace_mps};
use crate::planning::path::{Path, SampledPath};
use crate::planning::plan::{CostTerms, Plan, PlannedStep, record_lifted};

/// The greedy planner over one library, with what it precomputes per step.
pub struct GreedyFit<'a> {
    library: &'a Library,
    /// Per step: yaw of the vector from the support foot to the first root, in the step's frame.
    root_angle: Vec<f32>,
    /// Step indices by gait, then swing side.
    by_swing: [[Vec<usize>; 2]; 2],
}

/// The report's greedy fit (section 3.1).
pub const SPEC: PlannerSpec = PlannerSpec {
    name: "greedy",
    about: "the report's greedy fit, one step at a time",
    mirrors: false,
    cost_per_step_second_s: 2.5e-7,
    placed_at_most: usize::MAX,
    build: |library| Box::new(GreedyFit::new(library)),
    beam_options: None,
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
        let mut by_swing: [[Vec<usize>; 2]; 2] = Default::default();
        for (i, s) in library.steps.iter().enumerate() {
            by_swing[s.gait.index()][s.swing.index()].push(i);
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

    /// The steps swinging `side` of the gait the pace asks, else of the other gait where the library has none.
    fn pool(&self, wanted: Gait, side: Side) -> &[usize] {
        let g = wanted.index();
        let g = if self.by_swing[g][side.index()].is_empty() { 1 - g } else { g };
        &self.by_swing[g][side.index()]
    }

    /// Chains steps along `path` from its start to its end.
    pub fn fit(&self, path: &Path) -> Plan {
        let table = path.sampled(PATH_TABLE_HZ);
        let mut plan = Plan { method: SPEC.name.into(), path: path.name().into(), steps: Vec::new(), settle: None };
        let mut t = path.start_s();
        let gait = choose(None, pace_mps(&table, t, path.end_s()));
        let mut first_pool = [Side::Left, Side::Right].map(|side| self.pool(gait, side)).concat();
        first_pool.sort_unstable();
        let first =
            self.best(first_pool.into_iter(), |i| place_first_step(&self.library.steps[i], &table, t), t, &table);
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
            let previous_gait = self.library.steps[previous.library_step].gait;
            let gait = choose(Some(previous_gait), pace_mps(&table, t, path.end_s()));
            let chosen = self.best(
                self.pool(gait, swing.other()).iter().copied(),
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::ground::GroundFrame;
    use crate::planning::path::ControlPoint;

    /// A step of `swing` whose pelvis follows `root` (in its support foot's frame) at `frame_time_s`, landing the
    /// swing foot at `landing`.
    fn step(swing: Side, root: Vec<Vec2>, frame_time_s: f32, landing: Vec2) -> Step {
        Step::synthetic(swing, root, frame_time_s, landing)
    }

    fn library(steps: Vec<Step>) -> Library {
        Library { sources: Vec::new(), steps }
    }

    /// A path through `points`, one second apart from 0 s.
    fn path(points: &[(f32, f32)]) -> Path {
        let points: Vec<Vec2> = points.iter().map(|&(x, z)| Vec2::new(x, z)).collect();
        Path::one_second_apart("test", &points).expect("a valid path")
    }

    /// Along +X at 1 m/s for 4 s.
    fn line() -> Path {
        path(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (3.0, 0.0), (4.0, 0.0)])
    }

    fn close(a: f32, b: f32) -> bool {
        (a - b).abs() < 1e-5
    }

    #[test]
    fn the_cost_s_three_terms_by_hand() {
        // Placed at (1, 0) turned by atan2(0.8, 0.6) (cos 0.6, sin 0.8), the three roots land at (1, 0.2), (1.5, 0.1)
        // and (2, −0.3): local (x, y) goes to (1 + 0.6x + 0.8y, −0.8x + 0.6y). Starting at 1 s, half a second apart,
        // the path is then at (1, 0), (1.5, 0), (2, 0): 0.2, 0.1 and 0.3 m away. E_path is their mean, 0.2 m; E_final
        // the last, 0.3 m; E_time minus the 1.5 s the step lasts; the total 0.2 + 0.3 − 1.5 / 10 = 0.35.
        let roots = vec![Vec2::new(-0.16, 0.12), Vec2::new(0.22, 0.46), Vec2::new(0.84, 0.62)];
        let s = step(Side::Left, roots, 0.5, Vec2::new(0.6, -0.2));
        let frame = GroundFrame { origin: Vec2::new(1.0, 0.0), yaw: 0.8f32.atan2(0.6) };
        let table = line().sampled(PATH_TABLE_HZ);
        let cost = score(&s, frame, 1.0, &table);
        assert!(close(cost.path_m, 0.2) && close(cost.final_m, 0.3), "{cost:?}");
        assert_eq!(cost.time_s, -1.5);
        assert!(close(cost.total, 0.35), "{cost:?}");
    }

    #[test]
    fn the_first_step_stands_its_first_root_on_the_path_facing_along_it() {
        // The diagonal faces −π/4 (atan2(−1, 1)); the step's body starts 0.25 rad to the left of its foot's +X.
        let mut s = step(Side::Right, vec![Vec2::new(0.1, 0.2), Vec2::new(0.3, 0.2)], 0.5, Vec2::new(0.5, 0.2));
        s.root_heading = vec![0.25, 0.25];
        let table = path(&[(0.0, 0.0), (1.0, 1.0), (2.0, 2.0), (3.0, 3.0)]).sampled(PATH_TABLE_HZ);
        let frame = place_first_step(&s, &table, 1.0);
        assert!(close(frame.yaw, -std::f32::consts::FRAC_PI_4 - 0.25), "{}", frame.yaw);
        assert!(frame.to_parent(s.root[0]).distance(Vec2::new(1.0, 1.0)) < 1e-5, "{frame:?}");
    }

    #[test]
    fn the_best_candidate_is_the_cheapest_and_the_first_of_equals() {
        let root = |z: f32| vec![Vec2::new(0.0, z), Vec2::new(0.5, z)];
        let steps = vec![
            step(Side::Left, root(0.2), 0.5, Vec2::X),
            step(Side::Left, root(0.2), 0.5, Vec2::X),
            step(Side::Left, root(0.1), 0.5, Vec2::X),
        ];
        let lib = library(steps);
        let fit = GreedyFit::new(&lib);
        let table = line().sampled(PATH_TABLE_HZ);
        let at_origin = |_: usize| GroundFrame { origin: Vec2::ZERO, yaw: 0.0 };
        let best = |candidates: Vec<usize>| fit.best(candidates.into_iter(), at_origin, 0.0, &table).map(|b| b.0);
        assert_eq!(best(vec![0, 1]), Some(0), "equal costs: the first");
        assert_eq!(best(vec![0, 2]), Some(2), "0.1 m off the path beats 0.2 m");
        assert_eq!(best(vec![2, 0]), Some(2));
        assert_eq!(best(Vec::new()), None);
    }

    /// A left and a right step, half a second each, their pelvis 0.1 m ahead and to the swing side of the support
    /// foot moving at 1 m/s, landing the swing foot 0.5 m ahead and 0.2 m across.
    fn alternating() -> Library {
        let step_of = |swing: Side, across: f32| {
            let root = vec![Vec2::new(0.1, across / 2.0), Vec2::new(0.35, across / 2.0)];
            step(swing, root, 0.25, Vec2::new(0.5, across))
        };
        library(vec![step_of(Side::Left, -0.2), step_of(Side::Right, 0.2)])
    }

    #[test]
    fn a_walk_along_a_line_chains_the_steps_foot_to_foot() {
        // The first step stands its pelvis on the path at 0 s (the left step, first of two equals); each next one
        // stands where the last landed, turned so its pelvis points at the path: from (0.4, −0.1) to (0.5, 0) is
        // −π/4, as is the right step's first root from its support foot, so it goes straight on. Six steps fill 3 s.
        let lib = alternating();
        let fit = GreedyFit::new(&lib);
        assert_eq!(fit.name(), "greedy");
        let plan = fit.plan(&path(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (3.0, 0.0)])).expect("a plan");
        assert_eq!(plan.method, "greedy");
        assert_eq!(plan.steps.len(), 6);
        for (k, p) in plan.steps.iter().enumerate() {
            let (swing, index, across) = if k % 2 == 0 { (Side::Left, 0, 0.1) } else { (Side::Right, 1, -0.1) };
            assert_eq!((p.swing, p.library_step, p.start_s), (swing, index, 0.5 * k as f32), "step {k}");
            let origin = Vec2::new(0.5 * k as f32 - 0.1, across);
            let f = p.world_from_step;
            assert!(f.origin.distance(origin) < 1e-4 && f.yaw.abs() < 1e-4, "step {k}: {f:?}");
            assert!(p.cost.path_m < 1e-4 && p.cost.final_m < 1e-4 && close(p.cost.total, -0.05), "{:?}", p.cost);
        }
    }

    #[test]
    fn a_foot_landing_on_the_path_turns_along_its_tangent() {
        // Along +Z (yaw −π/2): the first step lands its swing foot 0.05 mm beside where the path is when it ends,
        // too close to point at, so the next step faces along the path.
        let still = || vec![Vec2::ZERO; 2];
        let landing = Vec2::new(0.5, 5e-5);
        let lib = library(vec![step(Side::Left, still(), 0.25, landing), step(Side::Right, still(), 0.25, landing)]);
        let plan = GreedyFit::new(&lib).fit(&path(&[(0.0, 0.0), (0.0, 1.0), (0.0, 2.0)]));
        let second = plan.steps[1].world_from_step;
        assert!(close(second.yaw, -std::f32::consts::FRAC_PI_2), "{second:?}");
        assert!(second.origin.distance(Vec2::new(0.0, 0.5)) < 1e-4, "{second:?}");
    }

    #[test]
    fn the_walk_stops_at_the_path_s_end_to_within_a_tenth_of_a_millisecond() {
        // One-frame steps lasting exactly the path's 1 s less 0.1 ms: the first reaches the end, no second is taken.
        let dt = 1.0f32 - 1e-4;
        let lib = library(vec![
            step(Side::Left, vec![Vec2::ZERO], dt, Vec2::X),
            step(Side::Right, vec![Vec2::ZERO], dt, Vec2::X),
        ]);
        let points =
            vec![ControlPoint { position: Vec2::ZERO, time_s: 0.0 }, ControlPoint { position: Vec2::X, time_s: 1.0 }];
        let plan = GreedyFit::new(&lib).fit(&Path::new("second", points).expect("valid"));
        assert_eq!(plan.steps.len(), 1);
    }

    #[test]
    fn steps_of_no_length_stop_after_one_per_twentieth_of_a_second() {
        // 1 s of path: at most 1 / 0.05 + 1 = 21 steps, however little time they take.
        let lib =
            library(vec![step(Side::Left, Vec::new(), 0.5, Vec2::X), step(Side::Right, Vec::new(), 0.5, Vec2::X)]);
        let plan = GreedyFit::new(&lib).fit(&path(&[(0.0, 0.0), (1.0, 0.0)]));
        assert_eq!(plan.steps.len(), 21);
    }

    #[test]
    fn each_step_is_of_the_gait_the_pace_asks_or_else_of_the_one_the_library_has() {
        // The walking pair of `alternating` and the same two steps as running ones, listed after them: equal in cost,
        // so a step of the wrong gait would be taken first. At 1 m/s every step walks, at 3 m/s (past 2.1 m/s) every
        // step runs; a library of one gait plans with it at either pace, four half-second steps over the 2 s.
        let walking = alternating().steps;
        let running: Vec<Step> = walking.iter().cloned().map(|s| Step { gait: Gait::Run, ..s }).collect();
        let slow = path(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0)]);
        let fast = path(&[(0.0, 0.0), (3.0, 0.0), (6.0, 0.0)]);
        let gaits = |steps: &[Step], path: &Path| {
            let lib = library(steps.to_vec());
            let plan = GreedyFit::new(&lib).fit(path);
            plan.steps.iter().map(|p| lib.steps[p.library_step].gait).collect::<Vec<_>>()
        };
        let both = [walking.clone(), running.clone()].concat();
        assert_eq!(gaits(&both, &slow), [Gait::Walk; 4]);
        assert_eq!(gaits(&both, &fast), [Gait::Run; 4]);
        assert_eq!(gaits(&walking, &fast), [Gait::Walk; 4], "no running steps: walked");
        assert_eq!(gaits(&running, &slow), [Gait::Run; 4], "no walking steps: run");
    }
}
