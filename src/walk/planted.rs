//! Where a stitched walk's feet are planted: contact spans found on the blended motion, before locking, by the same
//! rule as for the captures ([`crate::motion::contact`]).

use crate::motion::contact::{ContactParams, Span, foot_contacts};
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
