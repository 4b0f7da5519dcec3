//! Where a stitched walk's feet are planted: contact spans found on the blended motion, before locking, by the same
//! rule as for the captures ([`crate::motion::contact`]).

use glam::Vec3;

use crate::motion::contact::{ContactParams, Span, body_pace, foot_contacts, foot_contacts_paced, spans_of};
use crate::motion::feet::Side;
use crate::motion::library::Library;
use crate::motion::steps::Gait;
use crate::planning::plan::Plan;
use crate::walk::character::Character;
use crate::walk::{Walk, node_tracks};

/// Per side, the frames its foot is planted in `walk`.
pub fn find_planted(walk: &Walk, character: &Character) -> [Vec<Span>; 2] {
    let dt = 1.0 / walk.fps;
    // One pass over the frames for both ankles and toes (a toe-less foot tracks its ankle twice, unused).
    let [l, r] = walk.legs.map(|leg| leg[2]);
    let [lt, rt] = [0, 1].map(|s| walk.toes[s].unwrap_or(walk.legs[s][2]));
    let [l, r, lt, rt] = node_tracks(walk, character, [l, r, lt, rt]);
    let (ankles, toes) = ([l, r], [lt, rt]);
    [0, 1].map(|s| {
        let toe = walk.toes[s].map(|_| toes[s].as_slice());
        foot_contacts(&ankles[s], toe, dt, &ContactParams::default())
    })
}

/// Per side, the frames its foot is planted in `walk`, stitched from `plan`: found on the blended motion
/// ([`find_planted`]) in walking steps, and in running steps taken from the steps themselves. A running foot is
/// down for a fifth of a second right at the seam, where blending moves it, so on the blended walk its contacts
/// are not found at all (`jog`: no planted frame); each running step's support foot is planted from the step's
/// start for as long as it is down in its own capture (`running`, from [`run_contacts_until_s`]), and no foot is
/// planted in the flight after. `step_of_frame` gives each of the walk's frames its plan step.
pub fn planted_with_runs(
    walk: &Walk,
    character: &Character,
    plan: &Plan,
    running: &[Option<f32>],
    step_of_frame: &[usize],
) -> [Vec<Span>; 2] {
    let found = find_planted(walk, character);
    if running.iter().all(Option::is_none) {
        return found;
    }
    let frames = step_of_frame.len();
    [Side::Left, Side::Right].map(|side| {
        let mut down = vec![false; frames];
        for span in &found[side.index()] {
            down[span.start.min(frames)..span.end.min(frames)].fill(true);
        }
        for (k, &i) in step_of_frame.iter().enumerate() {
            if let Some(until_s) = running[i] {
                let t = walk.start_s + k as f32 / walk.fps;
                down[k] = plan.steps[i].support.side == side && t < until_s;
            }
        }
        spans_of(&down)
    })
}

/// Per step of `plan`, where it is a running one, until when its support foot is down on the plan's clock, s
/// ([`run_contact_frames`]): what [`planted_with_runs`] plants, and where the stitcher's hips stop standing on that
/// foot, worked out once for both.
pub fn run_contacts_until_s(library: &Library, plan: &Plan) -> Vec<Option<f32>> {
    plan.steps
        .iter()
        .map(|s| {
            let step = library.steps.get(s.library_step).filter(|l| l.gait == Gait::Run)?;
            // A step joined part-way (a walk under way) has spent that much of its contact already.
            let spent = s.first_frame.saturating_sub(step.first_frame);
            let down = run_contact_frames(library, s.library_step).saturating_sub(spent);
            Some(s.start_s + down as f32 * s.frame_time_s)
        })
        .collect()
}

/// Frames library step `index`'s support foot is down from the step's first frame, found on the step's own motion
/// by the rule its capture's contacts were (paced by the body's speed): a running step starts as its support foot
/// lands. At least one frame; the whole step where the foot is never seen lifting.
pub fn run_contact_frames(library: &Library, index: usize) -> usize {
    let Some(step) = library.steps.get(index) else { return 1 };
    let Some(source) = library.sources.get(step.source) else { return 1 };
    let foot = source.feet.foot(step.support());
    let n = step.frame_count();
    let poses: Vec<Vec<Vec3>> =
        (0..n).map(|k| step.joint_positions(&source.skeleton, &source.translating_joints, k)).collect();
    let track = |j: usize| poses.iter().map(|p| p[j]).collect::<Vec<Vec3>>();
    let (ankle, pelvis) = (track(foot.ankle), track(source.feet.pelvis));
    let toe = foot.toe.map(track);
    let params = ContactParams::default();
    let pace = body_pace(&pelvis, step.frame_time_s, &params);
    let spans = foot_contacts_paced(&ankle, toe.as_deref(), &pace, step.frame_time_s, &params);
    // The contact the step starts in: detection may trim its first frame or two.
    let lead = (0.05 / step.frame_time_s.max(1e-4)).ceil() as usize;
    spans.iter().find(|s| s.start <= lead).map_or(n, |s| s.end).clamp(1, n.max(1))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::walk::test_rig::{legged, walk_of};

    #[test]
    fn a_foot_standing_still_is_planted_and_one_sweeping_forward_is_not() {
        let c = legged();
        // The body slides at 1.2 m/s for the first half second and stands for the next: both feet move, then stand.
        let x = |k: usize| 0.02 * k.min(30) as f32;
        let walk = walk_of(&c, 60, |k, p| p[0].translation.x = x(k), [Vec::new(), Vec::new()]);
        let spans = find_planted(&walk, &c);
        for side in &spans {
            assert_eq!(side.len(), 1, "{spans:?}");
            assert!((28..=34).contains(&side[0].start) && side[0].end == 60, "{spans:?}");
        }
    }
}
