//! A plan: the steps a planner chose, placed in the world, with where each came from and what it cost.

use std::path::{Path as FsPath, PathBuf};

use glam::Vec2;
use serde::{Deserialize, Serialize};

use crate::files::{FileError, write_atomically};
use crate::motion::ease::smoothstep;
use crate::motion::feet::Side;
use crate::motion::ground::{GroundFrame, rotate, wrap_angle};
use crate::motion::library::Library;
use crate::motion::steps::Gait;
use crate::planning::Adaptation;
use crate::planning::Error;

/// A foot planted in the world.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct WorldFootprint {
    /// Which foot.
    pub side: Side,
    /// Ankle on the ground, `(x, z)`, m.
    pub position: Vec2,
    /// Heel-to-toe yaw, rad.
    pub yaw: f32,
    /// When it is planted, s.
    pub time_s: f32,
}

/// The report's error terms for one placed step: `total = path_m + final_m + time_s / 10`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CostTerms {
    /// E_path: mean ground distance of the step's root to the path at the same times, m.
    pub path_m: f32,
    /// E_final: distance of its last root to the path at that time, m.
    pub final_m: f32,
    /// E_time: minus its duration, s.
    pub time_s: f32,
    /// Everything the planner minimised, including terms beyond the report's.
    pub total: f32,
}

/// One library step placed along the path.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlannedStep {
    /// Index of the step in the library it was planned from.
    pub library_step: usize,
    /// The capture it was cut from.
    pub source_file: PathBuf,
    /// First frame in that capture.
    pub first_frame: usize,
    /// One past its last frame.
    pub end_frame: usize,
    /// Foot in the air.
    pub swing: Side,
    /// Walk or run, as captured (absent in a plan file: a walk, as plans were before running steps).
    #[serde(default, skip_serializing_if = "Gait::is_walk")]
    pub gait: Gait,
    /// When it starts on the path's clock, s.
    pub start_s: f32,
    /// Seconds between its frames.
    pub frame_time_s: f32,
    /// Where its support foot stands: maps the step's normalised frame onto the world's ground.
    pub world_from_step: GroundFrame,
    /// The support foot.
    pub support: WorldFootprint,
    /// Where the swing foot lands.
    pub landing: WorldFootprint,
    /// What it cost when chosen.
    pub cost: CostTerms,
    /// How the captured step was changed (identity for the report's greedy fit).
    #[serde(default)]
    pub adapt: Adaptation,
    /// Pelvis on the ground, per frame, world `(x, z)`, m.
    pub root: Vec<Vec2>,
    /// Body heading per frame, world yaw, rad.
    pub root_heading: Vec<f32>,
    /// Where the swing foot stood before it lifted, on the first step of a path with a standing start stance: the
    /// foot that stance is measured against (absent on every other step, and under way, where it is in the air).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lifted: Option<WorldFootprint>,
}

impl PlannedStep {
    /// Places library step `index` in the world by `world_from_step`, starting at `start_s`.
    pub fn place(library: &Library, index: usize, world_from_step: GroundFrame, start_s: f32, cost: CostTerms) -> Self {
        Self::place_adapted(library, index, world_from_step, start_s, cost, Adaptation::default())
    }

    /// Places library step `index`, changed by `adapt`, in the world by `world_from_step`, starting at `start_s`.
    pub fn place_adapted(
        library: &Library,
        index: usize,
        world_from_step: GroundFrame,
        start_s: f32,
        cost: CostTerms,
        adapt: Adaptation,
    ) -> Self {
        let step = &library.steps[index];
        let dt = step.frame_time_s * adapt.time_scale;
        let touchdown_s = start_s + step.touchdown_frame.saturating_sub(step.first_frame) as f32 * dt;
        let weight = |k: usize| Adaptation::weight(step, k as f32);
        let support = WorldFootprint {
            side: step.support(),
            position: world_from_step.origin,
            yaw: world_from_step.yaw,
            time_s: start_s,
        };
        let landing = WorldFootprint {
            side: step.swing,
            position: world_from_step.to_parent(adapt.ground(step.swing_end.position, 1.0)),
            yaw: wrap_angle(world_from_step.yaw + step.swing_end.yaw + adapt.bend_rad),
            time_s: touchdown_s,
        };
        Self {
            library_step: index,
            source_file: library.sources.get(step.source).map(|s| s.path.clone()).unwrap_or_default(),
            first_frame: step.first_frame,
            end_frame: step.end_frame,
            swing: step.swing,
            gait: step.gait,
            start_s,
            frame_time_s: dt,
            world_from_step,
            support,
            landing,
            cost,
            adapt,
            root: step
                .root
                .iter()
                .enumerate()
                .map(|(k, &p)| world_from_step.to_parent(adapt.ground(p, weight(k))))
                .collect(),
            root_heading: step
                .root_heading
                .iter()
                .enumerate()
                .map(|(k, &h)| wrap_angle(h + world_from_step.yaw + adapt.at(weight(k)).1))
                .collect(),
            lifted: None,
        }
    }

    /// Duration, s.
    pub fn duration_s(&self) -> f32 {
        self.root.len() as f32 * self.frame_time_s
    }

    /// Where the swing foot stands as the step begins (`library` is the one it was planned from).
    pub fn swing_start(&self, library: &Library) -> Option<WorldFootprint> {
        let step = library.steps.get(self.library_step)?;
        Some(WorldFootprint {
            side: self.swing,
            position: self.world_from_step.to_parent(step.swing_start.position),
            yaw: wrap_angle(self.world_from_step.yaw + step.swing_start.yaw),
            time_s: self.start_s,
        })
    }

    /// When the next step starts, s.
    pub fn end_s(&self) -> f32 {
        self.start_s + self.duration_s()
    }
}

/// Records on the first of `steps` where its swing foot lifts from, where `path` starts from a standing stance: the
/// foot that stance is measured against besides the one the step stands on.
pub fn record_lifted(steps: &mut [PlannedStep], library: &Library, path: &crate::planning::path::Path) {
    let c = path.constraints();
    if c.start.is_some()
        && !c.under_way
        && let Some(first) = steps.first_mut()
    {
        first.lifted = first.swing_start(library);
    }
}

/// A planned walk along a path.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// The planner that made it.
    pub method: String,
    /// The path's name.
    pub path: String,
    /// Steps in time order; each support foot stands where the previous step's swing foot landed.
    pub steps: Vec<PlannedStep>,
    /// The turn in place after the last step onto a goal stance, where it needs one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settle: Option<Settle>,
}

/// A turn in place after the last step (found by [`crate::planning::settle`]: `Settle::onto_stance`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Settle {
    /// When it starts (the last step's touchdown: from then both feet are down), s.
    pub start_s: f32,
    /// How long it takes, s.
    pub duration_s: f32,
    /// Where the body turns about: the middle of the two ankles, `(x, z)`, m.
    pub pivot: Vec2,
    /// The body's turn about `pivot`, rad (counter-clockwise from above, as yaw).
    pub body_turn_rad: f32,
    /// Each foot's turn about its ankle, rad, by `Side::index`.
    pub foot_turn_rad: [f32; 2],
}

impl Settle {
    /// When it ends, s.
    pub fn end_s(&self) -> f32 {
        self.start_s + self.duration_s
    }

    /// How far it has turned at `t_s`: 0 before it starts, 1 once it ends.
    pub fn weight(&self, t_s: f32) -> f32 {
        smoothstep((t_s - self.start_s) / self.duration_s.max(1e-4))
    }

    /// `sample`, a root of the last step (or held after it), as the settle has turned it by then.
    pub fn root_at(&self, sample: RootSample) -> RootSample {
        let w = self.weight(sample.time_s);
        if w <= 0.0 {
            return sample;
        }
        let turn = self.body_turn_rad * w;
        RootSample {
            position: self.pivot + rotate(sample.position - self.pivot, turn),
            heading: wrap_angle(sample.heading + turn),
            ..sample
        }
    }

    /// `foot` once the settle has turned it.
    pub fn turned(&self, foot: WorldFootprint) -> WorldFootprint {
        WorldFootprint { yaw: wrap_angle(foot.yaw + self.foot_turn_rad[foot.side.index()]), ..foot }
    }
}

/// Where each foot last stood in `steps`, by `Side::index`.
pub fn last_feet(steps: &[PlannedStep]) -> [Option<WorldFootprint>; 2] {
    let mut feet = [None, None];
    for s in steps {
        feet[s.support.side.index()] = Some(s.support);
        feet[s.landing.side.index()] = Some(s.landing);
    }
    feet
}

/// One frame of a plan's root.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RootSample {
    /// Time, s.
    pub time_s: f32,
    /// Pelvis on the ground, m.
    pub position: Vec2,
    /// Body heading, rad.
    pub heading: f32,
}

/// The plan's root at `t_s`, interpolated between its frames; held at its ends (a walk that stops stands there).
pub fn root_at(track: &[RootSample], t_s: f32) -> Option<RootSample> {
    let (first, last) = (track.first()?, track.last()?);
    if t_s <= first.time_s {
        return Some(*first);
    }
    if t_s >= last.time_s {
        return Some(*last);
    }
    let k = track.partition_point(|s| s.time_s <= t_s).clamp(1, track.len() - 1);
    let (a, b) = (track[k - 1], track[k]);
    let u = ((t_s - a.time_s) / (b.time_s - a.time_s).max(1e-6)).clamp(0.0, 1.0);
    Some(RootSample {
        time_s: t_s,
        position: a.position.lerp(b.position, u),
        heading: wrap_angle(a.heading + u * wrap_angle(b.heading - a.heading)),
    })
}

impl Plan {
    /// Every footprint in order: the first support foot, then each landing; each foot's last as the settle leaves it.
    pub fn footprints(&self) -> Vec<WorldFootprint> {
        let mut out: Vec<WorldFootprint> = self.steps.first().map(|s| s.support).into_iter().collect();
        out.extend(self.steps.iter().map(|s| s.landing));
        // The settle turns each foot from where it ends, a later pivot included, not from its landing.
        if let Some(settle) = self.settle {
            for (side, foot) in [Side::Left, Side::Right].into_iter().zip(last_feet(&self.steps)) {
                if let (Some(last), Some(foot)) = (out.iter_mut().rev().find(|f| f.side == side), foot) {
                    last.yaw = settle.turned(foot).yaw;
                }
            }
        }
        out
    }

    /// The root frame by frame, in time order, as the settle turns it: from the last step's touchdown, and held at
    /// the last step's frame rate until the settle ends.
    pub fn root_track(&self) -> impl Iterator<Item = RootSample> + '_ {
        let (settle, last) = (self.settle, self.steps.len().saturating_sub(1));
        self.steps.iter().enumerate().flat_map(move |(i, s)| {
            // Held frames on the step's own time grid, up to the first at or past the settle's end, so the track
            // ends turned all the way.
            let held = match settle {
                Some(settle) if i == last => {
                    let last_frame_s = s.end_s() - s.frame_time_s;
                    ((settle.end_s() - last_frame_s) / s.frame_time_s.max(1e-4)).ceil().max(0.0) as usize
                }
                _ => 0,
            };
            let hold = s.root.last().zip(s.root_heading.last()).into_iter().cycle().take(held);
            s.root.iter().zip(&s.root_heading).chain(hold).enumerate().map(move |(k, (&position, &heading))| {
                let sample = RootSample { time_s: s.start_s + k as f32 * s.frame_time_s, position, heading };
                match settle {
                    Some(settle) if i == last => settle.root_at(sample),
                    _ => sample,
                }
            })
        })
    }

    /// When the walk ends: the last step's end, or its settle's, s.
    pub fn end_s(&self) -> f32 {
        let last = self.steps.last().map_or(0.0, PlannedStep::end_s);
        self.settle.map_or(last, |s| s.end_s().max(last))
    }

    /// From the first step's start to the end of the walk, s.
    pub fn duration_s(&self) -> f32 {
        self.steps.first().map_or(0.0, |a| self.end_s() - a.start_s)
    }

    /// Writes the plan as JSON (atomically).
    pub fn save(&self, file: &FsPath) -> Result<(), Error> {
        let text =
            serde_json::to_string_pretty(self).map_err(|e| FileError::output(file, format!("cannot encode: {e}")))?;
        Ok(write_atomically(file, text.as_bytes())?)
    }

    /// Reads a plan written by [`Self::save`].
    pub fn load(file: &FsPath) -> Result<Self, Error> {
        let text = std::fs::read_to_string(file).map_err(|e| Error::read(file, &e))?;
        serde_json::from_str(&text)
            .map_err(|e| Error::input(file, format!("{}; expected a footfall plan", crate::files::json_problem(&e))))
    }
}

#[cfg(test)]
impl PlannedStep {
    /// Step `k` of a test walk along +x: 0.5 s (five 0.1 s frames) and 0.5 m each, the `swing` foot landing 0.5 m
    /// ahead of the support foot 0.4 s in; the unit tests of the layers above plan with these.
    pub(crate) fn along_x(k: usize, swing: Side) -> Self {
        let print = |side, x: f32, t| WorldFootprint { side, position: Vec2::new(x, 0.0), yaw: 0.0, time_s: t };
        let (x, t) = (0.5 * k as f32, 0.5 * k as f32);
        PlannedStep {
            library_step: 0,
            source_file: Default::default(),
            first_frame: 0,
            end_frame: 5,
            swing,
            gait: Gait::Walk,
            start_s: t,
            frame_time_s: 0.1,
            world_from_step: GroundFrame { origin: Vec2::new(x, 0.0), yaw: 0.0 },
            support: print(swing.other(), x, t),
            landing: print(swing, x + 0.5, t + 0.4),
            cost: CostTerms::default(),
            adapt: Default::default(),
            root: vec![Vec2::new(x, 0.0); 5],
            root_heading: vec![0.0; 5],
            lifted: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_root_is_held_past_the_plan_s_end() {
        let track = [
            RootSample { time_s: 0.0, position: Vec2::ZERO, heading: 0.0 },
            RootSample { time_s: 1.0, position: Vec2::X, heading: 0.0 },
        ];
        assert_eq!(root_at(&track, 0.5).map(|s| s.position), Some(Vec2::new(0.5, 0.0)));
        assert_eq!(root_at(&track, 3.0).map(|s| s.position), Some(Vec2::X));
        assert!(root_at(&[], 0.0).is_none());
    }

    #[test]
    fn a_plan_file_says_a_step_runs_and_leaves_a_walk_as_before() {
        let walk = PlannedStep::along_x(0, Side::Right);
        let text = serde_json::to_string(&walk).expect("serialises");
        assert!(!text.contains("gait"), "a walking step's JSON is what it was before gaits: {text}");
        let run = PlannedStep { gait: Gait::Run, ..walk.clone() };
        let text = serde_json::to_string(&run).expect("serialises");
        let back: PlannedStep = serde_json::from_str(&text).expect("reads back");
        assert_eq!(back.gait, Gait::Run);
        let old: PlannedStep = serde_json::from_str(&serde_json::to_string(&walk).expect("json")).expect("reads");
        assert_eq!(old.gait, Gait::Walk, "a plan file from before gaits reads as walking");
    }
}
