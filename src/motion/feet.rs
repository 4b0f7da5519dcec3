//! Finding the feet, toes and pelvis of a skeleton by joint name, across the namings of common rigs.

use serde::{Deserialize, Serialize};

use crate::motion::skeleton::Skeleton;

/// Left or right.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Side {
    /// The character's left.
    Left,
    /// The character's right.
    Right,
}

impl Side {
    /// The other side.
    pub fn other(self) -> Self {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        }
    }

    /// "left" or "right".
    pub fn name(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
        }
    }

    /// 0 for left, 1 for right.
    pub fn index(self) -> usize {
        self as usize
    }
}

/// The joints of one foot.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Foot {
    /// Ankle (or foot) joint.
    pub ankle: usize,
    /// Toe joint below the ankle, if the rig has one.
    pub toe: Option<usize>,
    /// First joint of the leg below the pelvis that sits apart from it: the hip joint.
    pub hip: usize,
}

/// Both feet and the pelvis (the feet's lowest common ancestor, whose path is "the root" in footfall).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Feet {
    /// Left then right, indexed by [`Side::index`].
    pub feet: [Foot; 2],
    /// The lowest joint above both feet.
    pub pelvis: usize,
}

impl Foot {
    /// The joints that stand on the floor: the ankle, then the toe where there is one.
    pub fn floor_joints(&self) -> impl Iterator<Item = usize> + use<> {
        [Some(self.ankle), self.toe].into_iter().flatten()
    }
}

impl Feet {
    /// One side's foot.
    pub fn foot(&self, side: Side) -> &Foot {
        &self.feet[side.index()]
    }

    /// Both feet's [`Foot::floor_joints`], left foot first.
    pub fn floor_joints(&self) -> impl Iterator<Item = usize> + use<> {
        let [left, right] = self.feet;
        left.floor_joints().chain(right.floor_joints())
    }
}

/// Joint names given by the user in place of the automatic search.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct FeetOverride {
    /// Left ankle joint.
    pub left_foot: Option<String>,
    /// Left toe joint.
    pub left_toe: Option<String>,
    /// Right ankle joint.
    pub right_foot: Option<String>,
    /// Right toe joint.
    pub right_toe: Option<String>,
}

/// The feet could not be found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FeetError {
    /// No joint looked like this side's foot.
    #[error(
        "no {side} foot joint found (expected a name like LeftFoot, LeftAnkle, L_Foot, Foot_L or foot.L); \
         candidates: {candidates}"
    )]
    NotFound {
        /// "left" or "right".
        side: &'static str,
        /// Joints whose names hint at legs or feet (or the first joints, if none do).
        candidates: String,
    },
    /// An override names a joint the skeleton lacks.
    #[error("no joint named '{name}' (given for the {what}); joints that may be legs: {candidates}")]
    NoSuchJoint {
        /// The name given.
        name: String,
        /// What it was given for.
        what: &'static str,
        /// Some of the skeleton's joints.
        candidates: String,
    },
    /// The toe given is not below its foot.
    #[error("toe joint '{toe}' is not below foot joint '{foot}'")]
    ToeNotBelowFoot {
        /// The toe joint's name.
        toe: String,
        /// The foot joint's name.
        foot: String,
    },
    /// Both sides found or named the same joint.
    #[error("both feet resolve to the same joint '{0}'")]
    SameFoot(String),
    /// The two feet share no ancestor.
    #[error("feet '{left}' and '{right}' are in separate hierarchies")]
    SeparateHierarchies {
        /// The left foot joint's name.
        left: String,
        /// The right foot joint's name.
        right: String,
    },
    /// One foot hangs below the other, so there is no pelvis between them.
    #[error("one foot joint is above the other")]
    FootAboveFoot,
}

/// Splits a joint name into lower-case words: namespaces dropped, split at `_ . - :` spaces and camel case.
pub fn name_words(name: &str) -> Vec<String> {
    let name = name.rsplit([':', '|']).next().unwrap_or(name);
    let mut words = Vec::new();
    let mut current = String::new();
    let chars: Vec<char> = name.chars().collect();
    for (i, &c) in chars.iter().enumerate() {
        if !c.is_alphanumeric() {
            if !current.is_empty() {
                words.push(std::mem::take(&mut current));
            }
            continue;
        }
        let prev = i.checked_sub(1).map(|p| chars[p]);
        let next = chars.get(i + 1).copied();
        let boundary = c.is_uppercase()
            && prev.is_some_and(|p| p.is_lowercase() || (p.is_uppercase() && next.is_some_and(|n| n.is_lowercase())));
        if boundary && !current.is_empty() {
            words.push(std::mem::take(&mut current));
        }
        current.extend(c.to_lowercase());
    }
    if !current.is_empty() {
        words.push(current);
    }
    // All in one case (`leftfoot`, `RIGHTTOEBASE`) nothing marks where the side ends: a leading `left` or `right`
    // is split off.
    words
        .into_iter()
        .flat_map(|w| match ["left", "right"].into_iter().find(|side| w.len() > side.len() && w.starts_with(side)) {
            Some(side) => vec![side.to_string(), w[side.len()..].to_string()],
            None => vec![w],
        })
        .collect()
}

/// The side a joint name says it is on (`LeftArm`, `leg_joint_R_1`, `hand.L`), if any.
pub fn side_of_name(name: &str) -> Option<Side> {
    name_words(name).iter().find_map(|w| side_of_word(w))
}

/// The side a single name word stands for (`l`, `left`, `lft`; `r`, `right`, `rgt`).
pub(crate) fn side_of_word(word: &str) -> Option<Side> {
    match word {
        "l" | "left" | "lft" => Some(Side::Left),
        "r" | "right" | "rgt" => Some(Side::Right),
        _ => None,
    }
}

/// If `name` is `side` + one of `parts` (in any of the usual spellings), the index of the part matched and the
/// number of words in front of them (`ik_foot_l`: 1, `foot_l`: 0), so a helper that adds a word to a foot's name
/// (Unreal's IK bones) loses to the foot itself.
fn match_part_words(name: &str, side: Side, parts: &[&str]) -> Option<(usize, usize)> {
    let words = name_words(name);
    for (i, w) in words.iter().enumerate() {
        if side_of_word(w) != Some(side) {
            continue;
        }
        // Side first (LeftFoot, CC_Base_L_Foot, l_foot): the part is everything after the side word.
        let after: String = words[i + 1..].concat();
        for (k, part) in parts.iter().enumerate() {
            if after == *part {
                return Some((k, i));
            }
            // Side last (Foot_L, foot.L): the part is some trailing run of words before it.
            if i + 1 == words.len()
                && let Some(j) = (0..i).find(|&j| words[j..i].concat() == *part)
            {
                return Some((k, j));
            }
        }
    }
    None
}

const FOOT_PARTS: &[&str] = &["foot", "ankle"];
const TOE_PARTS: &[&str] = &["toebase", "toe", "toes", "ball", "toe0"];

fn best_match(skeleton: &Skeleton, side: Side, parts: &[&str], below: Option<usize>) -> Option<usize> {
    (0..skeleton.joint_count())
        .filter(|&j| below.is_none_or(|b| j != b && skeleton.is_ancestor(b, j)))
        .filter_map(|j| match_part_words(&skeleton.names[j], side, parts).map(|(k, extra)| (k, extra, j)))
        .min()
        .map(|(_, _, j)| j)
}

/// A joint below `below` named only one of `parts`, with no side (a `Toe` under `LeftFoot`).
fn unsided_match(skeleton: &Skeleton, parts: &[&str], below: usize) -> Option<usize> {
    (0..skeleton.joint_count())
        .filter(|&j| j != below && skeleton.is_ancestor(below, j))
        .filter_map(|j| {
            let words = name_words(&skeleton.names[j]);
            let name = words.concat();
            (words.iter().all(|w| side_of_word(w).is_none()))
                .then(|| parts.iter().position(|p| *p == name))
                .flatten()
                .map(|k| (k, j))
        })
        .min()
        .map(|(_, j)| j)
}

fn candidates(skeleton: &Skeleton) -> String {
    const HINTS: &[&str] = &["foot", "ankle", "toe", "leg", "knee", "calf", "shin", "thigh", "hip"];
    // Names that hint at legs, and the ends of chains (a foot is usually at or next to one).
    let is_leaf = |j: usize| !skeleton.parents.contains(&Some(j));
    let hinted: Vec<&str> = (0..skeleton.joint_count())
        .filter(|&j| {
            let lower = skeleton.names[j].to_lowercase();
            is_leaf(j) || HINTS.iter().any(|h| lower.contains(h))
        })
        .map(|j| skeleton.names[j].as_str())
        .collect();
    let list: Vec<&str> = if hinted.is_empty() { skeleton.names.iter().map(String::as_str).collect() } else { hinted };
    let shown: Vec<&str> = list.iter().take(24).copied().collect();
    let more = list.len().saturating_sub(shown.len());
    if more > 0 { format!("{} and {more} more", shown.join(", ")) } else { shown.join(", ") }
}

fn named(skeleton: &Skeleton, name: &str, what: &'static str) -> Result<usize, FeetError> {
    skeleton.find(name).ok_or_else(|| FeetError::NoSuchJoint {
        name: name.into(),
        what,
        candidates: candidates(skeleton),
    })
}

/// Finds both feet, their toes and the pelvis, by name or by the override.
pub fn find_feet(skeleton: &Skeleton, overrides: &FeetOverride) -> Result<Feet, FeetError> {
    let mut found = [(0usize, None::<usize>); 2];
    for side in [Side::Left, Side::Right] {
        let (foot_name, toe_name, what_foot, what_toe) = match side {
            Side::Left => (&overrides.left_foot, &overrides.left_toe, "left foot", "left toe"),
            Side::Right => (&overrides.right_foot, &overrides.right_toe, "right foot", "right toe"),
        };
        let (ankle, foot_below) = match foot_name {
            Some(name) => (named(skeleton, name, what_foot)?, None),
            None => {
                let foot = best_match(skeleton, side, FOOT_PARTS, None)
                    .ok_or_else(|| FeetError::NotFound { side: side.name(), candidates: candidates(skeleton) })?;
                // An ankle above the joint named foot (SMPL's L_Ankle over L_Foot): the ankle is the ankle, and the
                // foot below it the ball of the foot, where a toe would be.
                match best_match(skeleton, side, &["ankle"], None)
                    .filter(|&a| a != foot && skeleton.is_ancestor(a, foot))
                {
                    Some(upper) => (upper, Some(foot)),
                    None => (foot, None),
                }
            }
        };
        let toe = match toe_name {
            Some(name) => {
                let toe = named(skeleton, name, what_toe)?;
                if !skeleton.is_ancestor(ankle, toe) || toe == ankle {
                    return Err(FeetError::ToeNotBelowFoot { toe: name.clone(), foot: skeleton.names[ankle].clone() });
                }
                Some(toe)
            }
            // Below the ankle a toe is that foot's, whatever side its name says (an ankle given by name may be
            // either side's) or none.
            None => best_match(skeleton, side, TOE_PARTS, Some(ankle))
                .or_else(|| best_match(skeleton, side.other(), TOE_PARTS, Some(ankle)))
                .or_else(|| unsided_match(skeleton, TOE_PARTS, ankle))
                .or(foot_below),
        };
        found[side.index()] = (ankle, toe);
    }
    let (left, right) = (found[0].0, found[1].0);
    if left == right {
        return Err(FeetError::SameFoot(skeleton.names[left].clone()));
    }
    let pelvis = skeleton.common_ancestor(left, right).ok_or_else(|| FeetError::SeparateHierarchies {
        left: skeleton.names[left].clone(),
        right: skeleton.names[right].clone(),
    })?;
    if pelvis == left || pelvis == right {
        return Err(FeetError::FootAboveFoot);
    }
    let rest = skeleton.rest_positions();
    let hip = |ankle: usize| {
        // Walk down from the pelvis; rigs often put a zero-length joint first (CMU's LHipJoint).
        let mut chain = skeleton.ancestors(ankle);
        chain.reverse();
        let below: Vec<usize> = chain.into_iter().skip_while(|&j| j != pelvis).skip(1).collect();
        let pelvis_at = rest[pelvis];
        below
            .iter()
            .copied()
            .find(|&j| rest[j].distance(pelvis_at) > 1e-3 * skeleton.chain_length(pelvis, ankle))
            .unwrap_or(ankle)
    };
    let foot = |(ankle, toe): (usize, Option<usize>)| Foot { ankle, toe, hip: hip(ankle) };
    Ok(Feet { feet: [foot(found[0]), foot(found[1])], pelvis })
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn match_part(name: &str, side: Side, parts: &[&str]) -> Option<usize> {
        match_part_words(name, side, parts).map(|(k, _)| k)
    }

    #[test]
    fn splits_names() {
        assert_eq!(name_words("CC_Base_L_ToeBase"), ["cc", "base", "l", "toe", "base"]);
        assert_eq!(name_words("mixamorig:LeftToeBase"), ["left", "toe", "base"]);
        assert_eq!(name_words("leftfoot"), ["left", "foot"]);
        assert_eq!(name_words("RIGHTTOEBASE"), ["right", "toebase"]);
        assert_eq!(name_words("LHipJoint"), ["l", "hip", "joint"]);
        assert_eq!(name_words("foot.L"), ["foot", "l"]);
    }

    #[test]
    fn matches_common_namings() {
        for (name, side, part) in [
            ("LeftFoot", Side::Left, Some(0)),
            ("LeftAnkle", Side::Left, Some(1)),
            ("CC_Base_R_Foot", Side::Right, Some(0)),
            ("Foot_L", Side::Left, Some(0)),
            ("foot.R", Side::Right, Some(0)),
            ("l_foot", Side::Left, Some(0)),
            ("L_Foot", Side::Left, Some(0)),
            ("foot_l", Side::Left, Some(0)),
            ("Bip01 L Foot", Side::Left, Some(0)),
            ("LeftFoot", Side::Right, None),
            ("LeftFootIndex1", Side::Left, None),
            ("LeftUpLeg", Side::Left, None),
        ] {
            assert_eq!(match_part(name, side, FOOT_PARTS), part, "{name}");
        }
        assert_eq!(match_part("CC_Base_L_ToeBase", Side::Left, TOE_PARTS), Some(0));
        assert_eq!(match_part("CC_Base_L_ToeBaseShareBone", Side::Left, TOE_PARTS), None);
        assert_eq!(match_part("CC_Base_L_BigToe1", Side::Left, TOE_PARTS), None);
        assert_eq!(match_part("Toes_R", Side::Right, TOE_PARTS), Some(2));
        assert_eq!(match_part("LeftToe", Side::Left, TOE_PARTS), Some(1));
        for (name, side) in [
            ("J_Bip_L_Foot", Side::Left),
            ("DEF-foot.R", Side::Right),
            ("mixamorig:LeftFoot", Side::Left),
            ("FootL", Side::Left),
        ] {
            assert_eq!(match_part(name, side, FOOT_PARTS), Some(0), "{name}");
        }
    }

    #[test]
    fn a_helper_named_after_the_foot_loses_to_the_foot() {
        // Unreal: ik_foot_l hangs from the root, before foot_l in the file.
        let s = rig(
            &["root", "ik_foot_l", "pelvis", "thigh_l", "calf_l", "foot_l", "thigh_r", "calf_r", "foot_r"],
            &[None, Some(0), Some(0), Some(2), Some(3), Some(4), Some(2), Some(6), Some(7)],
        );
        let feet = find_feet(&s, &FeetOverride::default()).unwrap();
        assert_eq!((feet.foot(Side::Left).ankle, feet.pelvis), (5, 2));
    }

    fn rig(names: &[&str], parents: &[Option<usize>]) -> Skeleton {
        let n = names.len();
        Skeleton {
            names: names.iter().map(|s| s.to_string()).collect(),
            parents: parents.to_vec(),
            rest_translations: (0..n).map(|i| Vec3::new(i as f32 * 0.1, -0.2, 0.0)).collect(),
            end_sites: vec![None; n],
        }
    }

    #[test]
    fn finds_feet_toes_and_pelvis() {
        let s = rig(
            &["Hips", "LHipJoint", "LeftHip", "LeftKnee", "LeftAnkle", "LeftToe", "RightHip", "RightAnkle"],
            &[None, Some(0), Some(1), Some(2), Some(3), Some(4), Some(0), Some(6)],
        );
        let feet = find_feet(&s, &FeetOverride::default()).unwrap();
        assert_eq!(feet.pelvis, 0);
        assert_eq!(feet.foot(Side::Left).ankle, 4);
        assert_eq!(feet.foot(Side::Left).toe, Some(5));
        assert_eq!(feet.foot(Side::Right).toe, None);
        assert_eq!(feet.foot(Side::Left).hip, 1);
    }

    #[test]
    fn smpl_s_ankle_is_the_ankle_and_its_foot_the_toe() {
        // SMPL and AMASS: L_Ankle above L_Foot, which is the ball of the foot.
        let s = rig(
            &["Pelvis", "L_Hip", "L_Knee", "L_Ankle", "L_Foot", "R_Hip", "R_Knee", "R_Ankle", "R_Foot"],
            &[None, Some(0), Some(1), Some(2), Some(3), Some(0), Some(5), Some(6), Some(7)],
        );
        let feet = find_feet(&s, &FeetOverride::default()).unwrap();
        assert_eq!((feet.foot(Side::Left).ankle, feet.foot(Side::Left).toe), (3, Some(4)));
        assert_eq!((feet.foot(Side::Right).ankle, feet.foot(Side::Right).toe), (7, Some(8)));
    }

    #[test]
    fn a_foot_given_by_name_still_gets_the_toe_below_it() {
        // Named by hand, each ankle keeps the toe under it, whatever side the toe's name or none says.
        let s = rig(
            &["Hips", "UpLeg_L", "Leg_L", "Foot_L", "Toes_L", "UpLeg_R", "Leg_R", "Foot_R", "Toe"],
            &[None, Some(0), Some(1), Some(2), Some(3), Some(0), Some(5), Some(6), Some(7)],
        );
        let o =
            FeetOverride { left_foot: Some("Foot_R".into()), right_foot: Some("Foot_L".into()), ..Default::default() };
        let feet = find_feet(&s, &o).unwrap();
        assert_eq!((feet.foot(Side::Left).ankle, feet.foot(Side::Left).toe), (7, Some(8)));
        assert_eq!((feet.foot(Side::Right).ankle, feet.foot(Side::Right).toe), (3, Some(4)));
    }

    #[test]
    fn missing_feet_list_candidates_and_overrides_work() {
        let s = rig(&["pelvis", "thigh_a", "shin_a", "thigh_b", "shin_b"], &[None, Some(0), Some(1), Some(0), Some(3)]);
        let e = find_feet(&s, &FeetOverride::default()).unwrap_err();
        assert!(matches!(&e, FeetError::NotFound { side: "left", candidates } if candidates.contains("shin_a")), "{e}");
        let o =
            FeetOverride { left_foot: Some("shin_a".into()), right_foot: Some("shin_b".into()), ..Default::default() };
        let feet = find_feet(&s, &o).unwrap();
        assert_eq!((feet.foot(Side::Left).ankle, feet.foot(Side::Right).ankle, feet.pelvis), (2, 4, 0));
        let o = FeetOverride { left_foot: Some("nope".into()), ..Default::default() };
        assert!(matches!(find_feet(&s, &o), Err(FeetError::NoSuchJoint { .. })));
    }
}
