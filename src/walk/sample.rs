//! Sampling a plan at a time: which of its steps plays, and where every joint of that step's source skeleton is in
//! the world. The step's captured frames are resampled at the fractional frame (rotations slerped, translations
//! lerped, so 30, 60 and 120 fps captures play alike), posed by the source's kinematics in the step's frame, adapted
//! as the planner adapted them, and placed in the world by the step's footprint transform. Every export goes through
//! [`crate::walk::stitch::stitch`], which samples here, so a GLB and a BVH of one plan show the same motion.

use glam::{Quat, Vec3};

use crate::motion::kinematics::pose_frame;
use crate::motion::library::{Library, Source};
use crate::motion::steps::Step;
use crate::planning::Adaptation;
use crate::planning::plan::{Plan, PlannedStep};
use crate::walk::{Error, PlanMismatch};

/// What a plan shows at one instant.
pub struct PlanSample<'a> {
    /// Index in the plan of the step playing.
    pub step_index: usize,
    /// That step in the library.
    pub step: &'a Step,
    /// The capture it was cut from.
    pub source: &'a Source,
    /// Where every joint of the source's skeleton is in the world, m.
    pub world_positions: Vec<Vec3>,
}

/// A plan read forward in time.
pub struct PlanSampler<'a> {
    library: &'a Library,
    plan: &'a Plan,
    step_index: usize,
}

impl<'a> PlanSampler<'a> {
    /// Starts at the plan's first step; `library` is the one the plan was made from.
    pub fn new(library: &'a Library, plan: &'a Plan) -> Self {
        Self { library, plan, step_index: 0 }
    }

    /// The plan at time `t_s`. The step playing is searched for from the last one found, so times must not go back
    /// from one call to the next. Before the first step it holds that step's first frame, after the last its last.
    pub fn at(&mut self, t_s: f32) -> Result<PlanSample<'a>, Error> {
        let (step_index, step, source) = self.locate(t_s)?;
        let world_positions = world_positions(source, step, &self.plan.steps[step_index], t_s);
        Ok(PlanSample { step_index, step, source, world_positions })
    }

    /// Which step plays at `t_s` (as [`Self::at`] finds it), that step in the library and its capture, without
    /// posing it: the stitch finds every frame's step in order, then poses the frames in parallel.
    pub fn locate(&mut self, t_s: f32) -> Result<(usize, &'a Step, &'a Source), Error> {
        let steps = &self.plan.steps;
        while self.step_index + 1 < steps.len() && t_s >= steps[self.step_index].end_s() {
            self.step_index += 1;
        }
        let step_index = self.step_index;
        let planned = steps.get(step_index).ok_or(PlanMismatch::NoSteps("stitch"))?;
        let step = self.library.steps.get(planned.library_step).ok_or(PlanMismatch::StepPastLibrary {
            planned: step_index,
            library_step: planned.library_step,
            steps: self.library.steps.len(),
        })?;
        let source = self
            .library
            .sources
            .get(step.source)
            .ok_or(PlanMismatch::SourcePastLibrary { index: step.source, sources: self.library.sources.len() })?;
        Ok((step_index, step, source))
    }
}

/// Where every joint of `source`'s skeleton is in the world at plan time `t_s`, playing `step` as `planned` places it.
pub fn world_positions(source: &Source, step: &Step, planned: &PlannedStep, t_s: f32) -> Vec<Vec3> {
    world_positions_with(&mut Scratch::default(), source, step, planned, t_s)
}

/// The buffers [`world_positions_with`] poses a frame in, kept from one frame to the next: allocations made afresh in
/// every frame were about a tenth of stitching's instructions.
#[derive(Default)]
pub struct Scratch {
    rotations: Vec<Quat>,
    translations: Vec<Vec3>,
    positions: Vec<Vec3>,
    world_rotations: Vec<Quat>,
}

/// [`world_positions`] in the buffers of `scratch`.
pub fn world_positions_with(
    scratch: &mut Scratch,
    source: &Source,
    step: &Step,
    planned: &PlannedStep,
    t_s: f32,
) -> Vec<Vec3> {
    let n = step.frame_count();
    // A step lasts its frames' count of frame times, but its last frame is one frame time before its end, where the
    // next step's first frame is: past that frame the motion is carried on at its last frame's pace (extrapolated
    // from the last two), not held. Held, every seam stood still for a capture frame (33 ms at Bandai's 30 fps) and
    // a flight stopped falling just before it landed.
    let f = ((t_s - planned.start_s) / planned.frame_time_s).clamp(0.0, n as f32);
    let (f0, f1) = if n >= 2 && f > (n - 1) as f32 {
        (n - 2, n - 1)
    } else {
        let f0 = (f.floor() as usize).min(n.saturating_sub(1));
        (f0, (f0 + 1).min(n.saturating_sub(1)))
    };
    let u = f - f0 as f32;
    let joints = source.skeleton.joint_count();
    let Scratch { rotations, translations, positions, world_rotations } = scratch;
    rotations.clear();
    rotations.extend(
        (0..joints).map(|j| step.pose_rotations[f0 * joints + j].slerp(step.pose_rotations[f1 * joints + j], u)),
    );
    translations.clear();
    translations.extend_from_slice(&source.skeleton.rest_translations);
    let tj = source.translating_joints.len();
    for (i, &j) in source.translating_joints.iter().enumerate() {
        translations[j] = step.pose_translations[f0 * tj + i].lerp(step.pose_translations[f1 * tj + i], u);
    }
    positions.clear();
    positions.resize(joints, Vec3::ZERO);
    world_rotations.clear();
    world_rotations.resize(joints, Quat::IDENTITY);
    pose_frame(&source.skeleton, translations, rotations, positions, world_rotations);
    let (adapt, to_world) =
        (planned.adapt.points_at(Adaptation::weight(step, f)), planned.world_from_step.to_parent_3d_fn());
    positions.iter().map(|p| to_world(adapt(*p))).collect()
}
