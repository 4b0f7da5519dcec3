//! The search: the first steps the path's start allows, then partial plans extended step by step and pruned to
//! the beam's width.

use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;

use super::{Asks, BeamFit, Node, Seam};
use crate::planning::gait::{choose, pace_mps};
use crate::planning::greedy::place_first_step;
use crate::planning::path::{Path, SampledPath};

/// Over how long the path's speed at its start is measured, s: a few frames, under a tenth of a step.
const DEPARTURE_S: f32 = 0.05;

/// Times a first step may wait for, s apart: a tenth of a step.
const WAIT_STEP_S: f32 = 0.05;

/// How far the path must have moved from its first point before the walk has to be under way, m.
const DEPARTED_M: f32 = 0.05;

/// When the path has moved [`DEPARTED_M`] from where it is at `t0` (`end_s` if it never does), s.
fn departure_s(table: &SampledPath, t0: f32, end_s: f32) -> f32 {
    let from = table.position(t0);
    let mut t = t0;
    while t < end_s && table.position(t).distance(from) < DEPARTED_M {
        t += WAIT_STEP_S;
    }
    t.min(end_s)
}

/// A pool is placed whole unless the tree's budget of places is under this share of it (1 in 4): searching the tree
/// for a large share of a small pool saves little and may miss the best candidates, while placing every step keeps
/// exactly the best. So the bundled library (about 350 steps a side) is planned exactly as before the tree, and a
/// capture database of thousands of steps through it.
pub(super) const WHOLE_POOL_SHARE: usize = 4;

/// The most steps a choice places with the default options, both sides together: each side's pool whole up to
/// [`WHOLE_POOL_SHARE`] times the tree's budget, and about the budget beyond.
pub(super) const PLACED_AT_MOST: usize = 2 * WHOLE_POOL_SHARE * super::CANDIDATES * super::SHORTLIST;

/// How many times more candidates are scored, and partial plans kept, within [`NEAR_TARGET_S`] of the goal stance.
const NEAR_TARGET_FACTOR: usize = 4;

/// How far ahead of the goal stance the search widens, s: the two or three steps that lead onto it.
const NEAR_TARGET_S: f32 = 1.5;

impl BeamFit<'_> {
    /// Every first step the path's start allows, each with the best `candidates` of its openings scored.
    pub(super) fn first_steps(&self, path: &Path, table: &SampledPath, asks: &Asks) -> Vec<Node> {
        let t0 = path.start_s();
        // The first step's gait by the pace the path sets off at (each side falling back on the other gait where
        // the library has none of it).
        let gait = choose(None, pace_mps(table, t0, path.end_s()));
        let pools = if table.asks_facing(t0) { &self.t.by_support } else { &self.t.forward_by_support };
        let mut first_pool = [0, 1].map(|side| pools[self.pool_gait(gait, side)][side].as_slice()).concat();
        first_pool.sort_unstable();
        let start = path.constraints().start;
        let under_way = start.is_some() && path.constraints().under_way;
        // Standing in a start stance, the walker waits for the path to leave: the first step may start at any of
        // these times up to when the path has moved away from its first point. A walk under way does not wait.
        let delays: Vec<f32> = match start {
            Some(_) if !under_way => {
                let leaves_s = departure_s(table, t0, path.end_s());
                (0..).map(|k| t0 + k as f32 * WAIT_STEP_S).take_while(|&t| t <= leaves_s).collect()
            }
            _ => vec![t0],
        };
        // Each first step with the frame the path's start joins it at: its first, or for a walk under way any
        // frame WAIT_STEP_S apart, since the walker may be anywhere in a step when the path takes over.
        // Under way with the foot in the air named, the first step swings that foot and is joined before it lands.
        let swinging = path.constraints().swinging.filter(|_| under_way);
        let openings: Vec<(usize, usize)> = first_pool
            .iter()
            .filter(|&&i| swinging.is_none_or(|side| self.library.steps[i].swing == side))
            .flat_map(|&i| {
                let step = &self.library.steps[i];
                let every = ((WAIT_STEP_S / step.frame_time_s.max(1e-4)).round() as usize).max(1);
                let phases = match (under_way, swinging) {
                    (false, _) => 1,
                    (true, None) => step.root.len().saturating_sub(1),
                    (true, Some(_)) => step.touchdown_frame.saturating_sub(step.first_frame),
                };
                (0..phases.max(1)).step_by(every).map(move |k| (i, k))
            })
            .collect();
        let mut first = Vec::new();
        for &t in &delays {
            // How fast the path leaves: about 0 where it starts from standing.
            let departure = (table.position(t + DEPARTURE_S) - table.position(t)) / DEPARTURE_S;
            let turn_about = self.turns_about(table, t);
            first.extend(self.expand(
                0..openings.len(),
                |o| {
                    let (i, phase) = openings[o];
                    let step = &self.library.steps[i];
                    let (origin, yaw, previous) = match start {
                        // From the start stance: the first step stands on one of its feet, trails the other, and
                        // leaves as fast as the path does, so its seam is scored like any other (where the path
                        // starts slowly, that favours steps that start from standing) and it is adapted like any
                        // other.
                        Some(stance) => (
                            stance.foot(step.support()),
                            stance.facing_rad,
                            Some((table.position(t), departure, stance.foot(step.swing))),
                        ),
                        None => {
                            let frame = place_first_step(step, table, t);
                            (frame.origin, frame.yaw, None)
                        }
                    };
                    let seam = Seam {
                        origin,
                        yaw,
                        previous,
                        next_target: 0,
                        on_target: false,
                        owed_s: f32::INFINITY,
                        phase,
                        standing: start.is_some() && !under_way,
                        turn_about,
                    };
                    self.place_on(i, &self.stand(seam, t, table, asks), table, asks)
                },
                None,
                table,
                self.options.candidates,
            ));
        }
        first
    }

    /// The cheapest plan a search keeping `width` partial plans finds from the `first` steps, its steps in order,
    /// with its score (infinite where no plan reaches the end, or none and infinite once `cancelled` is set).
    pub(super) fn search(
        &self,
        path: &Path,
        table: &SampledPath,
        asks: &Asks,
        first: &[Node],
        width: usize,
        cancelled: Option<&AtomicBool>,
    ) -> (f32, Vec<Node>) {
        let t0 = path.start_s();
        let ends_under_way = path.constraints().ends_under_way;
        // Partial plans are ranked with the miss they already owe (a run of stones broken, paid only when the walk
        // passes the stone so that reaching the run early is not punished): ranked without it, a wide beam filled
        // with plans that had broken the run and looked cheap until they paid, and on the stones course 32 partial
        // plans returned one missing a stone (cost 13.3 against 3.3 with 8).
        let owes = |n: &Node| self.options.weights.stone_miss * f32::from(u8::from(n.owed_s.is_finite()));
        let rate = |n: &Node| (n.total + owes(n)) / (n.end_s - t0).max(1e-3);
        let mut arena: Vec<Node> = Vec::new();
        let mut beam: Vec<u32> = Vec::new();
        let mut done: Vec<u32> = Vec::new();
        // A plan that has stood both feet of the goal stance stops there, whatever the clock says.
        let finished = |n: &Node| n.end_s >= path.end_s() - 1e-4 || n.stood;
        let near_target = |n: &Node| {
            asks.targets.get(n.next_target as usize).is_some_and(|t| t.stance && t.time_s - n.end_s < NEAR_TARGET_S)
        };
        let push = |arena: &mut Vec<Node>, nodes: Vec<Node>, beam: &mut Vec<u32>| {
            for n in nodes {
                arena.push(n);
                beam.push((arena.len() - 1) as u32);
            }
        };
        push(&mut arena, first.to_vec(), &mut beam);
        let most_steps = (path.duration_s() / 0.05).ceil() as usize + 1;
        for _ in 0..most_steps {
            let (ended, open): (Vec<u32>, Vec<u32>) = beam.iter().partition(|&&i| finished(&arena[i as usize]));
            done.extend(ended);
            // A plan may also stop short of the end by less than half its last step: with no step short enough
            // left, walking on past the end would be further off than stopping. A path that goes on past its end
            // is never closer where the walk stops short of it.
            done.extend(open.iter().copied().filter(|&i| {
                let n = &arena[i as usize];
                !ends_under_way && path.end_s() - n.end_s < 0.5 * (n.end_s - n.start_s)
            }));
            if open.is_empty() {
                break;
            }
            if cancelled.is_some_and(|c| c.load(Ordering::Relaxed)) {
                return (f32::INFINITY, Vec::new());
            }
            // Partial plans expand independently; collecting in order keeps the result the same on any thread count.
            let expanded: Vec<Vec<Node>> = open
                .par_iter()
                .map(|&i| {
                    let node = arena[i as usize];
                    let seam = Seam {
                        origin: node.landing,
                        yaw: node.landing_yaw,
                        previous: Some((node.root_end, node.velocity_end, node.support)),
                        next_target: node.next_target as usize,
                        on_target: node.on_target,
                        owed_s: node.owed_s,
                        phase: 0,
                        standing: false,
                        turn_about: self.turns_about(table, node.end_s),
                    };
                    let facing = table.asks_facing(node.end_s);
                    let stand = self.stand(seam, node.end_s, table, asks);
                    let place = |c| self.place_on(c, &stand, table, asks);
                    // The last few steps, onto the goal stance, decide how the walk ends: score more of them frame
                    // by frame (stones need no more: each is one step on from the one before).
                    let keep = self.options.candidates * if near_target(&node) { NEAR_TARGET_FACTOR } else { 1 };
                    let side = node.swing.index();
                    let previous = self.library.steps[node.step as usize].gait;
                    let g = self.pool_gait(choose(Some(previous), pace_mps(table, node.end_s, path.end_s())), side);
                    let pool = if facing { &self.t.by_support[g][side] } else { &self.t.forward_by_support[g][side] };
                    let budget = keep * self.options.shortlist;
                    if budget > 0 && budget * WHOLE_POOL_SHARE < pool.len() {
                        let tree = if facing { &self.t.trees[g][side] } else { &self.t.forward_trees[g][side] };
                        let bound = self.seam_bound(&seam, node.end_s, table, asks);
                        let placed = tree.best(keep, budget, &bound, place);
                        placed.iter().map(|p| self.score(p, Some((i, &node)), table)).collect()
                    } else {
                        let quick = if facing { &self.t.quick_pools[g][side] } else { &self.t.quick_forward[g][side] };
                        self.expand_on(quick, &stand, Some((i, &node)), table, asks, keep)
                    }
                })
                .collect();
            let mut children: Vec<Node> = expanded.into_iter().flatten().collect();
            children.sort_by(|a, b| rate(a).total_cmp(&rate(b)));
            // Near the stance keep more partial plans too: how the steps before it are spaced decides whether the
            // feet can land on it, which the cost per second cannot see until they do.
            let near = open.iter().any(|&i| near_target(&arena[i as usize]));
            children.truncate(width.max(1) * if near { 2 } else { 1 });
            beam.clear();
            push(&mut arena, children, &mut beam);
        }
        done.extend(beam.iter().copied().filter(|&i| finished(&arena[i as usize])));
        let end = table.position(path.end_s());
        let score = |i: u32| {
            let n = &arena[i as usize];
            // Where the walk goes on past the end, its steps' own ends were scored against the path carried on;
            // only a walk that stops there is measured from where it stops.
            let stop_m = if ends_under_way { 0.0 } else { n.root_end.distance(end) };
            let mut s = rate(n) + self.options.weights.final_m * stop_m / path.duration_s().max(1.0);
            if !asks.targets.is_empty() {
                // Targets the plan ended before reaching are missed too (one it owes is in its rate).
                let left = asks.targets.len().saturating_sub(n.next_target as usize) as f32;
                s += self.options.weights.stone_miss * left / path.duration_s().max(1.0);
            }
            s
        };
        let best = done
            .iter()
            .map(|&i| (score(i), i))
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .or_else(|| beam.first().map(|&i| (f32::INFINITY, i)));
        let mut chain = Vec::new();
        let mut at = best.map(|(_, i)| i);
        while let Some(i) = at {
            let n = &arena[i as usize];
            chain.push(*n);
            at = n.parent;
        }
        chain.reverse();
        (best.map_or(f32::INFINITY, |(s, _)| s), chain)
    }
}
