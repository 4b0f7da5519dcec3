//! Where a stitched walk's feet are planted: contact spans found on the blended motion, before locking, by the same
//! rule as for the captures ([`crate::motion::contact`]).

use crate::motion::contact::{ContactParams, Span, foot_contacts};
use crate::walk::character::Character;
use crate::walk::{Walk, node_track};

/// Per side, the frames its foot is planted in `walk`.
pub fn find_planted(walk: &Walk, character: &Character) -> [Vec<Span>; 2] {
    let dt = 1.0 / walk.fps;
    [0, 1].map(|s| {
        let ankle = node_track(walk, character, walk.legs[s][2]);
        let toe = walk.toes[s].map(|t| node_track(walk, character, t));
        foot_contacts(&ankle, toe.as_deref(), dt, &ContactParams::default())
    })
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
