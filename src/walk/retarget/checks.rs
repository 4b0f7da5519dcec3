//! What a skeleton or character must have before it is retargeted: legs and hips mapped, bones that move its mesh,
//! legs of a person's size in metres.

use glam::{Mat4, Vec3};

use crate::motion::feet::Side;
use crate::walk::character::Character;
use crate::walk::retarget::bonemap::{BoneMap, Role};
use crate::walk::retarget::error::RetargetError;

/// Legs shorter or longer than this (m) are a unit mistake, not a small or a tall figure: a tenth and ten times a
/// person's (about 0.9 m). A character in centimetres read as metres has legs of 90 m, one in inches 35 m.
pub const PERSON_LEG_RANGE_M: (f32, f32) = (0.09, 9.0);

/// Joint names shown in [`RetargetError::NoLegs`].
const SHOWN_JOINTS: usize = 30;

/// Roles both skeletons must have: the legs and the hips.
pub const REQUIRED: [Role; 7] = [
    Role::Hips,
    Role::LeftUpperLeg,
    Role::LeftLowerLeg,
    Role::LeftFoot,
    Role::RightUpperLeg,
    Role::RightLowerLeg,
    Role::RightFoot,
];

/// Checks that `map` has every required role.
pub fn require_legs(map: &BoneMap, what: &str, names: &[String]) -> Result<(), RetargetError> {
    let missing: Vec<Role> = REQUIRED.iter().copied().filter(|r| map.get(*r).is_none()).collect();
    if missing.is_empty() {
        return Ok(());
    }
    Err(RetargetError::NoLegs {
        what: what.into(),
        missing,
        joints: names.iter().take(SHOWN_JOINTS).cloned().collect(),
    })
}

/// Checks that a character can be driven through `map`: every required role mapped, each moving some of its mesh,
/// and legs of a person's size in metres.
pub fn check_target(target: &Character, map: &BoneMap) -> Result<(), RetargetError> {
    let names: Vec<String> = target.nodes.iter().map(|n| n.name.clone()).collect();
    require_legs(map, &target.path.display().to_string(), &names)?;
    drives_mesh(target, map)?;
    let world: Vec<Vec3> =
        target.world_from_nodes(&target.rest_pose(), Mat4::IDENTITY).iter().map(|m| m.w_axis.truncate()).collect();
    let leg_m = leg_length(&world, map);
    if (PERSON_LEG_RANGE_M.0..=PERSON_LEG_RANGE_M.1).contains(&leg_m) {
        Ok(())
    } else {
        Err(RetargetError::NotPersonSized { what: target.path.display().to_string(), leg_m })
    }
}

/// Checks that every required role of a character moves some of its mesh: a node that is no skin's joint and has
/// none below it (an IK target, a helper, a mesh node with a limb's name) could be turned while the figure stands.
fn drives_mesh(target: &Character, map: &BoneMap) -> Result<(), RetargetError> {
    if target.meshes.is_empty() {
        return Ok(());
    }
    let moves = target.joints_and_above();
    let idle: Vec<(Role, String)> = REQUIRED
        .iter()
        .filter_map(|&r| map.get(r).filter(|&j| !moves[j]).map(|j| (r, target.nodes[j].name.clone())))
        .collect();
    if idle.is_empty() {
        return Ok(());
    }
    Err(RetargetError::Undriven { what: target.path.display().to_string(), idle })
}

/// Hip-knee-ankle length of both legs averaged, from positions `p`.
pub fn leg_length(p: &[Vec3], map: &BoneMap) -> f32 {
    let one = |side| {
        let [u, l, f, _] = Role::leg(side).map(|r| map.get(r));
        match (u, l, f) {
            (Some(u), Some(l), Some(f)) => p[u].distance(p[l]) + p[l].distance(p[f]),
            _ => 0.0,
        }
    };
    0.5 * (one(Side::Left) + one(Side::Right))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::walk::retarget::character_map;

    /// Hips, and per side upper leg, lower leg and foot, each segment `segment_m` long.
    fn legs(segment_m: f32, names: [&str; 7]) -> Character {
        let down = Vec3::new(0.0, -segment_m, 0.0);
        let t = [Vec3::new(0.0, 2.0 * segment_m, 0.0), Vec3::X * 0.1, down, down, Vec3::X * -0.1, down, down];
        let parents = [None, Some(0), Some(1), Some(2), Some(0), Some(4), Some(5)];
        Character::from_joints(&names, &parents, &t, "legs.glb")
    }

    const NAMED: [&str; 7] = ["Hips", "UpperLegL", "LowerLegL", "FootL", "UpperLegR", "LowerLegR", "FootR"];

    #[test]
    fn legs_of_a_person_pass_and_legs_in_centimetres_are_named_with_their_length() {
        let person = legs(0.45, NAMED);
        let map = character_map(&person, None).expect("maps");
        assert_eq!(check_target(&person, &map), Ok(()));
        assert!((leg_length(&[Vec3::ZERO, Vec3::Y, Vec3::Y * 2.5], &BoneMap::default()) - 0.0).abs() < 1e-6);
        let giant = legs(45.0, NAMED);
        let map = character_map(&giant, None).expect("maps");
        let err = check_target(&giant, &map).expect_err("90 m legs");
        assert!(matches!(err, RetargetError::NotPersonSized { leg_m, .. } if (leg_m - 90.0).abs() < 1e-3), "{err}");
    }

    #[test]
    fn a_skeleton_without_legs_is_refused_naming_the_missing_roles_and_its_joints() {
        let c = legs(0.45, ["Hips", "A", "B", "C", "D", "E", "F"]);
        let map = character_map(&c, None).expect("maps");
        let names: Vec<String> = c.nodes.iter().map(|n| n.name.clone()).collect();
        let Err(RetargetError::NoLegs { missing, joints, .. }) = require_legs(&map, "x", &names) else {
            panic!("no legs in {map:?}")
        };
        assert!(missing.contains(&Role::LeftFoot) && missing.contains(&Role::RightUpperLeg), "{missing:?}");
        assert_eq!(joints, names);
        let long: Vec<String> = (0..40).map(|i| format!("j{i}")).collect();
        let Err(RetargetError::NoLegs { joints, .. }) = require_legs(&BoneMap::default(), "x", &long) else {
            panic!("no roles at all")
        };
        assert_eq!(joints.len(), SHOWN_JOINTS, "only the first joints are shown");
    }
}
