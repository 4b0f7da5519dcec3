//! Whether a walk's feet go along with its body: a foot joint that stands still while the hips travel is not the joint
//! the leg's mesh follows (an IK control driven as if it were in the chain, a helper, a mesh node with a foot's name),
//! and every measure of it would read 0, a perfect score for feet that never took a step.

use glam::Vec3;

use crate::walk::Error;
use crate::walk::character::Character;
use crate::walk::stitch::{Walk, node_track};

/// Under this part of the distance the hips travel, a foot is not walking: on a walk each foot goes as far as the
/// hips do.
pub const LEAST_FOOT_TRAVEL_OF_HIPS: f32 = 0.1;

/// Hips that travel less than this, m, say nothing of the feet (a turn on the spot).
const LEAST_HIPS_TRAVEL_M: f32 = 0.5;

/// How far a node travels on the ground over the walk, m: the sum of its frame-to-frame moves.
pub fn ground_travel_m(track: &[Vec3]) -> f32 {
    track.windows(2).map(|w| glam::Vec2::new(w[1].x - w[0].x, w[1].z - w[0].z).length()).sum()
}

/// The hips' node: the legs' common parent.
pub fn hips_node(walk: &Walk, character: &Character) -> usize {
    let l = walk.legs[0][0];
    character.nodes[l].parent.unwrap_or(l)
}

/// Per side, how far its foot travels on the ground, and how far the hips do, m.
pub fn feet_and_hips_travel_m(walk: &Walk, character: &Character) -> ([f32; 2], f32) {
    let feet = [0, 1].map(|s| ground_travel_m(&node_track(walk, character, walk.legs[s][2])));
    (feet, ground_travel_m(&node_track(walk, character, hips_node(walk, character))))
}

/// The sides whose foot travels less than [`LEAST_FOOT_TRAVEL_OF_HIPS`] of the hips, with both distances, m.
pub fn idle_feet(walk: &Walk, character: &Character) -> Vec<(usize, f32, f32)> {
    let (feet, hips) = feet_and_hips_travel_m(walk, character);
    if hips < LEAST_HIPS_TRAVEL_M {
        return Vec::new();
    }
    (0..2).filter(|&s| feet[s] < LEAST_FOOT_TRAVEL_OF_HIPS * hips).map(|s| (s, feet[s], hips)).collect()
}

/// Refuses a walk whose mapped foot joints travel less than a tenth of the hips, naming them.
pub fn check_feet_travel(walk: &Walk, character: &Character) -> Result<(), Error> {
    let idle = idle_feet(walk, character);
    let Some(&(side, foot_m, hips_m)) = idle.first() else { return Ok(()) };
    let names: Vec<String> =
        idle.iter().map(|&(s, ..)| format!("'{}'", character.node_label(walk.legs[s][2]))).collect();
    Err(Error::input(
        &character.path,
        format!(
            "cannot be driven: its foot joint {} travels {foot_m:.2} m while the hips travel {hips_m:.2} m (a foot \
             must go at least a tenth as far): it is not the joint {} foot's mesh follows; check which joints drive \
             the feet with walk --print-bone-map, or give a bone map with --bone-map",
            names.join(" and "),
            if idle.len() == 2 { "either" } else { ["the left", "the right"][side] }
        ),
    ))
}
