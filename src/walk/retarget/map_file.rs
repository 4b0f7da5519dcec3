//! A character's bone map: found by name and structure among its joints, then a bone-map file's overrides applied
//! (`X.bonemap.json` beside `X.gltf`, or the one given).

use crate::walk::character::Character;
use crate::walk::retarget::bonemap::{BoneMap, BoneMapError, BoneMapFile, Joints};

/// The bone map of a character's nodes: found by name and structure, then `override_file` applied (its `indices`
/// count the skin's joints, as a file of names cannot for a rig without names).
pub fn character_map(
    character: &Character,
    override_file: Option<&std::path::Path>,
) -> Result<BoneMap, crate::walk::Error> {
    let names: Vec<String> = character.nodes.iter().map(|n| n.name.clone()).collect();
    let parents: Vec<Option<usize>> = character.nodes.iter().map(|n| n.parent).collect();
    let joints = Joints { names: &names, parents: &parents };
    // Roles are found among the skins' joints only: a mesh node called FootL (a shoe), an IK target or a helper
    // shares a limb's name but moves nothing, and sits higher in the tree than the real joint, so it would win.
    // Structure still runs through every node (an armature above the hips).
    // Rigid meshes' nodes are parts, not bones; the bones they hang from count (a file without skins has only those).
    let is_bone = character.bone_nodes();
    let joint_names: Vec<String> = names
        .iter()
        .zip(&is_bone)
        .map(|(n, &j)| if j || character.joints.is_empty() { n.clone() } else { String::new() })
        .collect();
    let found = BoneMap::find(&Joints { names: &joint_names, parents: &parents });
    // A map shipped beside the character (`X.bonemap.json` next to `X.gltf`) is used unless another is given.
    let beside = character.path.with_extension("bonemap.json");
    let Some(file) = override_file.or(beside.exists().then_some(beside.as_path())) else { return Ok(found) };
    let text = std::fs::read_to_string(file).map_err(|e| crate::walk::Error::read(file, &e))?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let mut parsed: BoneMapFile = serde_json::from_str(text).map_err(|e| {
        crate::walk::Error::input(
            file,
            format!(
                "{}; expected a bone map {{\"names\": {{role: joint}}, \"indices\": {{role: skin joint index}}}}",
                crate::files::json_problem(&e)
            ),
        )
    })?;
    for (role, index) in parsed.indices.iter_mut() {
        *index = *character.joints.get(*index).ok_or_else(|| BoneMapError::PastTheSkin {
            origin: file.to_path_buf(),
            role: *role,
            index: *index,
            joints: character.joints.len(),
        })?;
    }
    found.with_overrides(&parsed, &joints, file).map_err(crate::walk::Error::from)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::walk::Error;
    use crate::walk::retarget::Role;
    use glam::Vec3;

    /// A rig whose legs are found by name, and one extra joint `Spare` below the hips, written as `legs.glb` in a
    /// fresh folder so a bone map can sit beside it.
    fn rig(dir: &std::path::Path) -> Character {
        let names = ["Hips", "UpperLegL", "LowerLegL", "FootL", "UpperLegR", "LowerLegR", "FootR", "Spare"];
        let down = Vec3::new(0.0, -0.45, 0.0);
        let t = [Vec3::Y * 0.9, Vec3::X * 0.1, down, down, Vec3::X * -0.1, down, down, down];
        let parents = [None, Some(0), Some(1), Some(2), Some(0), Some(4), Some(5), Some(0)];
        let label = dir.join("legs.glb");
        Character::from_joints(&names, &parents, &t, &label.display().to_string())
    }

    #[test]
    fn a_bone_map_beside_the_character_overrides_what_names_find() {
        let dir = tempfile::tempdir().expect("temp dir");
        let c = rig(dir.path());
        assert_eq!(character_map(&c, None).expect("found").get(Role::LeftFoot), Some(3));
        std::fs::write(dir.path().join("legs.bonemap.json"), "\u{feff}{\"names\": {\"left_foot\": \"Spare\"}}")
            .expect("write");
        assert_eq!(character_map(&c, None).expect("beside").get(Role::LeftFoot), Some(7), "read beside, BOM and all");
        // Indices count the skin's joints (here every node).
        let given = dir.path().join("other.json");
        std::fs::write(&given, "{\"indices\": {\"right_foot\": 7}}").expect("write");
        let map = character_map(&c, Some(&given)).expect("given");
        assert_eq!((map.get(Role::RightFoot), map.get(Role::LeftFoot)), (Some(7), Some(3)), "the given file wins");
    }

    #[test]
    fn a_bad_bone_map_file_is_named_with_what_was_expected() {
        let dir = tempfile::tempdir().expect("temp dir");
        let c = rig(dir.path());
        let file = dir.path().join("bad.json");
        std::fs::write(&file, "{\"names\": [1]}").expect("write");
        let err = character_map(&c, Some(&file)).expect_err("not a map").to_string();
        assert!(err.contains("bad.json") && err.contains("expected a bone map"), "{err}");
        std::fs::write(&file, "{\"indices\": {\"hips\": 99}}").expect("write");
        let err = character_map(&c, Some(&file)).expect_err("past the joints");
        assert!(
            matches!(err, Error::BoneMap(BoneMapError::PastTheSkin { role: Role::Hips, index: 99, joints: 8, .. })),
            "{err}"
        );
        let err = character_map(&c, Some(&dir.path().join("none.json"))).expect_err("missing").to_string();
        assert!(err.contains("none.json"), "{err}");
    }
}
