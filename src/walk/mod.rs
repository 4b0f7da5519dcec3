//! A plan and a character → a [`Walk`]: the glTF character, retargeting the captured joints onto its bones,
//! stitching the plan's steps into one continuous motion ([`stitch`]) with foot locks ([`lock`]) and leg IK
//! ([`ik`]), the turn in place at the end ([`turn`]), the walk's metrics, and its exports (GLB, BVH). Depends on
//! [`crate::motion`] and [`crate::planning`].

pub mod blend;
pub mod character;
mod error;
pub mod export;
pub mod ik;
pub mod lock;
pub mod metrics;
pub mod planted;
pub mod retarget;
pub mod sample;
pub mod stitch;
mod toes;
pub mod travel;
pub mod turn;

pub use error::{Error, PlanMismatch};

use glam::{Mat4, Vec3};
use rayon::prelude::*;

use crate::motion::contact::Span;
use crate::walk::character::{Character, Transform};

/// A stitched walk on a character.
#[derive(Clone, Debug)]
pub struct Walk {
    /// Frames per second.
    pub fps: f32,
    /// Local transform of every character node, per frame.
    pub poses: Vec<Vec<Transform>>,
    /// Where the character's model space sits in the world.
    pub world_from_model: Mat4,
    /// First frame of each step after the first.
    pub seams: Vec<usize>,
    /// Per side, the frames its foot is planted (found before locking).
    pub planted: [Vec<Span>; 2],
    /// Target leg nodes per side (upper, lower, foot) and toes.
    pub legs: [[usize; 3]; 2],
    /// Toe nodes per side.
    pub toes: [Option<usize>; 2],
    /// Rest height of each ankle above the floor, m.
    pub ankle_height_m: [f32; 2],
    /// Plan time of frame 0, s.
    pub start_s: f32,
}

impl Walk {
    /// From the first frame to the last, s: the exported animation's length, its last key's time. It was the frame
    /// count over the rate, one frame longer than the GLB's animation.
    pub fn duration_s(&self) -> f32 {
        self.poses.len().saturating_sub(1) as f32 / self.fps
    }

    /// The frame shown at plan time `t_s`.
    pub fn frame_at(&self, t_s: f32) -> usize {
        (((t_s - self.start_s) * self.fps).round().max(0.0) as usize).min(self.poses.len().saturating_sub(1))
    }
}

/// World positions of `node` in every frame.
pub fn node_track(walk: &Walk, character: &Character, node: usize) -> Vec<Vec3> {
    let [track] = node_tracks(walk, character, [node]);
    track
}

/// World positions of each of `nodes` in every frame, from one pass over each frame's hierarchy above them, the
/// frames in parallel.
pub fn node_tracks<const N: usize>(walk: &Walk, character: &Character, nodes: [usize; N]) -> [Vec<Vec3>; N] {
    let needed = character.nodes_and_above(&nodes);
    let per_frame: Vec<[Vec3; N]> = walk
        .poses
        .par_iter()
        .map_init(
            || vec![Mat4::IDENTITY; character.nodes.len()],
            |world, pose| {
                character.world_from_some_nodes_into(pose, walk.world_from_model, &needed, world);
                nodes.map(|node| world[node].w_axis.truncate())
            },
        )
        .collect();
    std::array::from_fn(|i| per_frame.iter().map(|p| p[i]).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::walk::test_rig::{legged, walk_of};

    #[test]
    fn tracks_are_bit_for_bit_the_whole_hierarchys_from_the_nodes_above_alone() {
        let c = legged();
        let mut walk = walk_of(
            &c,
            30,
            |k, p| {
                for (j, t) in p.iter_mut().enumerate() {
                    let (k, j) = (k as f32, j as f32);
                    t.rotation =
                        glam::Quat::from_euler(glam::EulerRot::YXZ, 0.1 * k + 0.3 * j, 0.2 - 0.05 * j, 0.01 * k)
                            .normalize();
                }
                p[0].translation.x = 0.01 * k as f32;
            },
            [Vec::new(), Vec::new()],
        );
        walk.world_from_model = Mat4::from_translation(Vec3::new(0.5, -0.02, 3.0));
        // The left ankle and the right knee: both legs' chains, not the right foot.
        assert_eq!(c.nodes_and_above(&[3, 5]), [true, true, true, true, true, true, false]);
        let [ankle, knee] = node_tracks(&walk, &c, [3, 5]);
        for (k, pose) in walk.poses.iter().enumerate() {
            let world = c.world_from_nodes(pose, walk.world_from_model);
            assert_eq!(ankle[k], world[3].w_axis.truncate(), "frame {k}");
            assert_eq!(knee[k], world[5].w_axis.truncate(), "frame {k}");
        }
    }
}

#[cfg(test)]
pub(crate) mod test_rig {
    //! A small legged rig for the walk's unit tests: hips 0.9 m up, each leg's thigh and shin 0.427 m with the knee
    //! bent 0.15 m forwards (+z, the way the rig faces), so an ankle can be moved 0.3 m about without straightening
    //! the leg; no toes, no mesh.

    use super::*;

    /// Hips, then per side upper leg, lower leg, foot.
    pub(crate) fn legged() -> Character {
        let names = ["Hips", "UpperLegL", "LowerLegL", "FootL", "UpperLegR", "LowerLegR", "FootR"];
        let parents = [None, Some(0), Some(1), Some(2), Some(0), Some(4), Some(5)];
        let t = [
            Vec3::new(0.0, 0.9, 0.0),
            Vec3::new(0.1, 0.0, 0.0),
            Vec3::new(0.0, -0.4, 0.15),
            Vec3::new(0.0, -0.4, -0.15),
            Vec3::new(-0.1, 0.0, 0.0),
            Vec3::new(0.0, -0.4, 0.15),
            Vec3::new(0.0, -0.4, -0.15),
        ];
        Character::from_joints(&names, &parents, &t, "legged.glb")
    }

    /// `frames` poses of `character` at 60 fps, each from `pose(k)`; feet planted as given, ankles standing 0.1 m up.
    pub(crate) fn walk_of(
        character: &Character,
        frames: usize,
        pose: impl Fn(usize, &mut [Transform]),
        planted: [Vec<Span>; 2],
    ) -> Walk {
        let poses = (0..frames)
            .map(|k| {
                let mut p = character.rest_pose();
                pose(k, &mut p);
                p
            })
            .collect();
        Walk {
            fps: 60.0,
            poses,
            world_from_model: Mat4::IDENTITY,
            seams: Vec::new(),
            planted,
            legs: [[1, 2, 3], [4, 5, 6]],
            toes: [None, None],
            ankle_height_m: [0.1; 2],
            start_s: 0.0,
        }
    }
}
