//! Whether a walk's feet go along with its body: a foot joint that stands still while the hips travel is not the joint
//! the leg's mesh follows (an IK control driven as if it were in the chain, a helper, a mesh node with a foot's name),
//! and every measure of it would read 0, a perfect score for feet that never took a step.

use glam::Vec3;

use crate::walk::Error;
use crate::walk::character::Character;
use crate::walk::retarget::RetargetError;
use crate::walk::{Walk, node_tracks};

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
    let [l, r, hips] = node_tracks(walk, character, [walk.legs[0][2], walk.legs[1][2], hips_node(walk, character)]);
    ([ground_travel_m(&l), ground_travel_m(&r)], ground_travel_m(&hips))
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
    Err(RetargetError::FeetStill {
        what: character.path.display().to_string(),
        joints: names.join(" and "),
        foot_m,
        hips_m,
        which: if idle.len() == 2 { "either" } else { ["the left", "the right"][side] },
    }
    .into())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::walk::metrics::measure_walk;
    use glam::Mat4;

    /// Hips walking 5 m along x over 5 s; the left foot a child of the root that never moves (an IK control driven
    /// as if it were in the leg), the right one below its knee.
    fn standing_left_foot() -> (Character, Walk) {
        let names = ["Root", "FootL", "Hips", "UpperLegL", "LowerLegL", "UpperLegR", "LowerLegR", "FootR"];
        let parents = [None, Some(0), Some(0), Some(2), Some(3), Some(2), Some(5), Some(6)];
        let t = [
            Vec3::ZERO,
            Vec3::new(0.1, 0.05, 0.0),
            Vec3::new(0.0, 0.9, 0.0),
            Vec3::new(0.1, 0.0, 0.0),
            Vec3::new(0.0, -0.45, 0.0),
            Vec3::new(-0.1, 0.0, 0.0),
            Vec3::new(0.0, -0.45, 0.0),
            Vec3::new(0.0, -0.4, 0.0),
        ];
        let c = Character::from_joints(&names, &parents, &t, "standing.glb");
        let poses = (0..=300)
            .map(|k| {
                let mut pose = c.rest_pose();
                pose[2].translation.x = k as f32 / 60.0;
                pose
            })
            .collect();
        let walk = Walk {
            fps: 60.0,
            poses,
            world_from_model: Mat4::IDENTITY,
            seams: Vec::new(),
            planted: [vec![crate::motion::contact::Span { start: 0, end: 301 }], Vec::new()],
            legs: [[3, 4, 1], [5, 6, 7]],
            toes: [None, None],
            ankle_height_m: [0.05; 2],
            start_s: 0.0,
        };
        (c, walk)
    }

    #[test]
    fn a_foot_that_stays_while_the_hips_travel_is_refused_and_not_measured() {
        let (c, walk) = standing_left_foot();
        let ([left, right], hips) = feet_and_hips_travel_m(&walk, &c);
        assert!(left < 1e-6 && (right - 5.0).abs() < 1e-3 && (hips - 5.0).abs() < 1e-3, "{left} {right} {hips}");
        let err = check_feet_travel(&walk, &c).expect_err("the left foot never moves");
        assert!(
            matches!(&err, Error::Retarget(RetargetError::FeetStill { what, joints, foot_m, hips_m, which: "the left" })
                if what.ends_with("standing.glb") && joints == "'FootL'" && *foot_m < 1e-6 && (hips_m - 5.0).abs() < 1e-3),
            "{err}"
        );
        let path = crate::planning::path::PathFile::builtin("line").expect("line");
        let m = measure_walk(&walk, &c, &path);
        // Skating on the planted left ankle would read exactly 0: the foot is not what is seen, so it is not a score.
        assert!(m.foot_skate_mm_per_frame.is_nan() && m.feet_below_floor_mm.is_nan(), "{m:?}");
        assert_eq!(m.not_measured.len(), 1, "{:?}", m.not_measured);
        assert!(m.not_measured[0].contains("the left foot 'FootL' travels 0.00 m"), "{:?}", m.not_measured);
        assert!(serde_json::to_string(&m).expect("json").contains("\"foot_skate_mm_per_frame\":null"));
    }
}
