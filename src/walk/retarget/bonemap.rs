//! Humanoid bone maps: which joint of a skeleton plays which role, found from names and structure, or given in JSON.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::motion::feet::{Side, name_words, side_of_name};

/// A humanoid role a joint can play.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// Pelvis: the joint both legs hang from.
    Hips,
    /// Lower spine.
    Spine,
    /// Upper spine: the joint both arms hang from.
    Chest,
    /// Neck.
    Neck,
    /// Head.
    Head,
    /// Left hip joint (thigh).
    LeftUpperLeg,
    /// Left knee (shin).
    LeftLowerLeg,
    /// Left ankle.
    LeftFoot,
    /// Left toes.
    LeftToe,
    /// Right hip joint (thigh).
    RightUpperLeg,
    /// Right knee.
    RightLowerLeg,
    /// Right ankle.
    RightFoot,
    /// Right toes.
    RightToe,
    /// Left clavicle.
    LeftShoulder,
    /// Left upper arm.
    LeftUpperArm,
    /// Left forearm.
    LeftLowerArm,
    /// Left hand.
    LeftHand,
    /// Right clavicle.
    RightShoulder,
    /// Right upper arm.
    RightUpperArm,
    /// Right forearm.
    RightLowerArm,
    /// Right hand.
    RightHand,
}

impl Role {
    /// Every role.
    pub const ALL: [Role; 21] = [
        Role::Hips,
        Role::Spine,
        Role::Chest,
        Role::Neck,
        Role::Head,
        Role::LeftUpperLeg,
        Role::LeftLowerLeg,
        Role::LeftFoot,
        Role::LeftToe,
        Role::RightUpperLeg,
        Role::RightLowerLeg,
        Role::RightFoot,
        Role::RightToe,
        Role::LeftShoulder,
        Role::LeftUpperArm,
        Role::LeftLowerArm,
        Role::LeftHand,
        Role::RightShoulder,
        Role::RightUpperArm,
        Role::RightLowerArm,
        Role::RightHand,
    ];

    /// The leg roles of a side: upper leg, lower leg, foot, toe.
    pub fn leg(side: Side) -> [Role; 4] {
        match side {
            Side::Left => [Role::LeftUpperLeg, Role::LeftLowerLeg, Role::LeftFoot, Role::LeftToe],
            Side::Right => [Role::RightUpperLeg, Role::RightLowerLeg, Role::RightFoot, Role::RightToe],
        }
    }

    /// The arm roles of a side: shoulder, upper arm, lower arm, hand.
    pub fn arm(side: Side) -> [Role; 4] {
        match side {
            Side::Left => [Role::LeftShoulder, Role::LeftUpperArm, Role::LeftLowerArm, Role::LeftHand],
            Side::Right => [Role::RightShoulder, Role::RightUpperArm, Role::RightLowerArm, Role::RightHand],
        }
    }

    /// The side of a limb role; `None` for the trunk.
    pub fn side(self) -> Option<Side> {
        [Side::Left, Side::Right].into_iter().find(|&s| Role::leg(s).contains(&self) || Role::arm(s).contains(&self))
    }

    /// The role's name as bone map files and `--print-bone-map` spell it (`left_foot`).
    pub fn name(self) -> String {
        serde_json::to_value(self).ok().and_then(|v| v.as_str().map(str::to_string)).unwrap_or_default()
    }

    /// The role a bone points at from this one, for finding its direction.
    pub fn child(self) -> Option<Role> {
        use Role::*;
        Some(match self {
            Hips => Spine,
            Spine => Chest,
            Chest => Neck,
            Neck => Head,
            LeftUpperLeg => LeftLowerLeg,
            LeftLowerLeg => LeftFoot,
            LeftFoot => LeftToe,
            RightUpperLeg => RightLowerLeg,
            RightLowerLeg => RightFoot,
            RightFoot => RightToe,
            LeftShoulder => LeftUpperArm,
            LeftUpperArm => LeftLowerArm,
            LeftLowerArm => LeftHand,
            RightShoulder => RightUpperArm,
            RightUpperArm => RightLowerArm,
            RightLowerArm => RightHand,
            Head | LeftToe | RightToe | LeftHand | RightHand => return None,
        })
    }
}

/// Name parts (words after dropping the side and rig prefixes, joined) that mean each sided limb role.
const SIDED: [(&[&str], usize); 8] = [
    (&["upleg", "upperleg", "thigh", "femur"], 0),
    (&["leg", "lowerleg", "calf", "shin", "knee", "loleg"], 1),
    (&["foot", "ankle"], 2),
    (&["toebase", "toe", "toes", "ball", "toe0"], 3),
    (&["shoulder", "clavicle", "collar"], 4),
    (&["arm", "upperarm", "uparm"], 5),
    (&["forearm", "lowerarm", "elbow", "loarm"], 6),
    (&["hand", "wrist"], 7),
];
/// Words that name the rig, not the bone: prefixes of CC, Mixamo (`mixamorig`, `mixamorig1` when the namespace
/// separator is lost), 3ds Max Biped, Rigify (`DEF-`) and VRM (`J_Bip_C_`, `J_Bip_L_`: `j` and the centre mark `c`).
const NOISE: &[&str] = &[
    "cc",
    "base",
    "skeleton",
    "joint",
    "mixamorig",
    "mixamorig1",
    "mixamorig2",
    "bip01",
    "bip",
    "def",
    "bone",
    "jnt",
    "j",
    "c",
];

/// A skeleton's joints by role.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BoneMap {
    /// Role to joint index.
    pub joints: BTreeMap<Role, usize>,
}

/// What a map-override file holds: role name to joint name, or to joint index for rigs without names.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoneMapFile {
    /// Role to joint name.
    #[serde(default)]
    pub names: BTreeMap<Role, String>,
    /// Role to joint index (the skin's joint order).
    #[serde(default)]
    pub indices: BTreeMap<Role, usize>,
}

/// Why a bone map file does not fit its skeleton.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum BoneMapError {
    /// A role is given a joint name the skeleton lacks.
    #[error("{}: no joint named '{name}' for {}", origin.display(), role.name())]
    NoSuchJoint {
        /// The bone map file.
        origin: PathBuf,
        /// The role it was given for.
        role: Role,
        /// The name given.
        name: String,
    },
    /// A role is given a joint index past the skeleton's joints.
    #[error("{}: joint index {index} for {} is past the {joints} joints", origin.display(), role.name())]
    PastTheJoints {
        /// The bone map file.
        origin: PathBuf,
        /// The role it was given for.
        role: Role,
        /// The index given.
        index: usize,
        /// How many joints the skeleton has.
        joints: usize,
    },
    /// A role is given a skin joint index past the skin's joints.
    #[error("{}: {}: skin joint {index} is past the skin's {joints} joints", origin.display(), role.name())]
    PastTheSkin {
        /// The bone map file.
        origin: PathBuf,
        /// The role it was given for.
        role: Role,
        /// The index given.
        index: usize,
        /// How many joints the skin has.
        joints: usize,
    },
}

/// A skeleton as the mapper sees it.
pub struct Joints<'a> {
    /// Names ("" where none).
    pub names: &'a [String],
    /// Parents.
    pub parents: &'a [Option<usize>],
}

impl Joints<'_> {
    fn depth(&self, mut j: usize) -> usize {
        let mut d = 0;
        while let Some(p) = self.parents[j] {
            d += 1;
            j = p;
        }
        d
    }

    fn ancestors(&self, j: usize) -> Vec<usize> {
        crate::motion::skeleton::ancestors(self.parents, j)
    }

    fn common_ancestor(&self, a: usize, b: usize) -> Option<usize> {
        crate::motion::skeleton::common_ancestor(self.parents, a, b)
    }
}

/// The limb part a name spells, without side and rig words: `CC_Base_L_Thigh` → `thigh`, `UpperLeg_L` → `upperleg`.
fn part_of(name: &str) -> String {
    name_words(name)
        .into_iter()
        .filter(|w| !NOISE.contains(&w.as_str()) && !matches!(w.as_str(), "l" | "r" | "left" | "right" | "lft" | "rgt"))
        .collect()
}

impl BoneMap {
    /// The joint playing `role`.
    pub fn get(&self, role: Role) -> Option<usize> {
        self.joints.get(&role).copied()
    }

    /// Finds roles from names, then from structure: sided limbs by name (`LeftUpLeg`, `CC_Base_L_Thigh`, `Foot_L`),
    /// numbered chains (`leg_joint_L_1` … `_5`) by depth; hips as the joint both upper legs hang from, chest as the
    /// one both arms hang from, spine between them, neck and head by name or as the chest's chain.
    pub fn find(joints: &Joints) -> Self {
        // Each name's side and part, read once: reading them again for every role and rule was most of stitching's
        // set-up (half a millisecond a capture, and a walk plays tens of captures).
        let side: Vec<Option<Side>> = joints.names.iter().map(|n| side_of_name(n)).collect();
        let part: Vec<String> = joints.names.iter().map(|n| part_of(n)).collect();
        let mut map = BoneMap::default();
        for limb_side in [Side::Left, Side::Right] {
            let roles = [Role::leg(limb_side), Role::arm(limb_side)].concat();
            let sided: Vec<usize> = (0..joints.names.len()).filter(|&j| side[j] == Some(limb_side)).collect();
            for &(parts, slot) in &SIDED {
                let found = sided.iter().copied().filter(|&j| parts.contains(&part[j].as_str()));
                if let Some(j) = found.min_by_key(|&j| joints.depth(j)) {
                    map.joints.insert(roles[slot], j);
                }
            }
            // Numbered chains: the sided joints whose part starts with leg/arm, in depth order.
            for (chain, limb) in [("leg", Role::leg(limb_side)), ("arm", Role::arm(limb_side))] {
                if map.joints.contains_key(&limb[2]) && map.joints.contains_key(&limb[1]) {
                    continue;
                }
                let mut members: Vec<usize> = sided.iter().copied().filter(|&j| part[j].starts_with(chain)).collect();
                members.sort_by_key(|&j| joints.depth(j));
                let roles: &[Role] = match (chain, members.len()) {
                    ("leg", _) => &limb,
                    (_, n) if n >= 4 => &limb,
                    _ => &limb[1..],
                };
                for (role, j) in roles.iter().zip(members) {
                    map.joints.insert(*role, j);
                }
            }
        }
        map.fix_by_structure(joints);
        map.find_trunk(joints, &side, &part);
        map
    }

    /// Names disagree on the joint above a knee or an elbow (CMU's `LeftHip` under `LHipJoint`, its `LeftShoulder`
    /// being the upper arm under `LeftCollar`): the parent of the knee is the upper leg and the parent of the elbow
    /// the upper arm, whatever they are called.
    /// An upper limb named as such two or three joints above the knee or elbow keeps its role: the joints between
    /// are twist or deform segments (Rigify's `DEF-thigh.L.001`, `upperarm_twist`), not the thigh.
    fn fix_by_structure(&mut self, joints: &Joints) {
        let segmented = |map: &Self, upper: Role, lower: usize| {
            map.get(upper)
                .filter(|&u| joints.ancestors(lower).iter().position(|&a| a == u).is_some_and(|k| (2..=3).contains(&k)))
        };
        for side in [Side::Left, Side::Right] {
            let [upper_leg, lower_leg, _, _] = Role::leg(side);
            if let Some(lower) = self.get(lower_leg)
                && let Some(parent) = joints.parents[lower]
            {
                let upper = segmented(self, upper_leg, lower).unwrap_or(parent);
                self.joints.insert(upper_leg, upper);
            }
            let [shoulder, upper_arm, lower_arm, _] = Role::arm(side);
            if let Some(lower) = self.get(lower_arm)
                && let Some(found) = joints.parents[lower]
            {
                let parent = segmented(self, upper_arm, lower).unwrap_or(found);
                self.joints.insert(upper_arm, parent);
                // A clavicle is a sided joint above the upper arm; a trunk joint there means there is none.
                match joints.parents[parent] {
                    Some(p) if side_of_name(&joints.names[p]) == Some(side) => self.joints.insert(shoulder, p),
                    _ => self.joints.remove(&shoulder),
                };
            }
        }
    }

    /// Hips, spine, chest, neck and head, from each joint's `side` and `part` (as [`side_of_name`] and `part_of` read
    /// its name).
    fn find_trunk(&mut self, joints: &Joints, side: &[Option<Side>], part: &[String]) {
        let named = |parts: &[&str]| {
            (0..joints.names.len())
                .filter(|&j| side[j].is_none())
                .filter(|&j| parts.iter().any(|p| part[j].contains(p)))
                .min_by_key(|&j| joints.depth(j))
        };
        if let (Some(l), Some(r)) = (self.get(Role::LeftUpperLeg), self.get(Role::RightUpperLeg))
            && let Some(h) = joints.common_ancestor(l, r)
        {
            self.joints.insert(Role::Hips, h);
        }
        let arms = (
            self.get(Role::LeftUpperArm).or(self.get(Role::LeftShoulder)),
            self.get(Role::RightUpperArm).or(self.get(Role::RightShoulder)),
        );
        if let (Some(l), Some(r)) = arms
            && let Some(c) = joints.common_ancestor(l, r)
            && Some(c) != self.get(Role::Hips)
        {
            self.joints.insert(Role::Chest, c);
            // Spine: the hips' child on the way up to the chest.
            if let Some(h) = self.get(Role::Hips) {
                let chain = joints.ancestors(c);
                if let Some(k) = chain.iter().position(|&j| j == h).filter(|&k| k >= 2) {
                    self.joints.insert(Role::Spine, chain[k - 1]);
                }
            }
        }
        let mut neck = named(&["neck"]);
        let mut head = named(&["head"]);
        if neck.is_none()
            && head.is_none()
            && let Some(chest) = self.get(Role::Chest)
        {
            // Nothing named neck or head (Rigify's DEF-spine.004 … .006): the chest's branch that leads to no arm
            // and holds the most joints is the neck, and its chain down to the first fork or end is the head.
            let limbs: Vec<usize> =
                Role::ALL.iter().filter(|r| r.side().is_some()).filter_map(|r| self.get(*r)).collect();
            let children = |j: usize| (0..joints.parents.len()).filter(move |&c| joints.parents[c] == Some(j));
            let size = |j: usize| (0..joints.parents.len()).filter(|&d| joints.ancestors(d).contains(&j)).count();
            neck = children(chest)
                .filter(|&c| !limbs.iter().any(|&l| joints.ancestors(l).contains(&c)))
                .max_by_key(|&c| size(c));
            if let Some(mut h) = neck {
                while let [only] = children(h).collect::<Vec<_>>()[..] {
                    h = only;
                }
                head = Some(h).filter(|&h| Some(h) != neck);
            }
        }
        if let Some(n) = neck {
            self.joints.insert(Role::Neck, n);
        }
        match head {
            Some(h) => {
                self.joints.insert(Role::Head, h);
            }
            None => {
                // A neck chain without a head joint: its deepest member is the head.
                let below = |j: usize| neck.is_some_and(|n| j != n && joints.ancestors(j).contains(&n));
                if let Some(h) = (0..joints.names.len()).filter(|&j| below(j)).max_by_key(|&j| joints.depth(j)) {
                    self.joints.insert(Role::Head, h);
                }
            }
        }
    }

    /// Applies an override file: `names` resolved against `joints`, `indices` taken as they are; `origin` (the
    /// file) labels errors.
    pub fn with_overrides(mut self, file: &BoneMapFile, joints: &Joints, origin: &Path) -> Result<Self, BoneMapError> {
        for (role, name) in &file.names {
            let j = joints.names.iter().position(|n| n == name).ok_or_else(|| BoneMapError::NoSuchJoint {
                origin: origin.into(),
                role: *role,
                name: name.clone(),
            })?;
            self.joints.insert(*role, j);
        }
        for (role, &j) in &file.indices {
            if j >= joints.names.len() {
                return Err(BoneMapError::PastTheJoints {
                    origin: origin.into(),
                    role: *role,
                    index: j,
                    joints: joints.names.len(),
                });
            }
            self.joints.insert(*role, j);
        }
        Ok(self)
    }

    /// The map as text, one role a line (`left_foot      → mixamorig:LeftFoot`), then the roles left unmapped;
    /// `names` are the skeleton's joint names (a joint without one is shown by index).
    pub fn describe(&self, names: &[String]) -> String {
        let mut out = String::new();
        for (role, &j) in &self.joints {
            let name = names.get(j).filter(|n| !n.is_empty()).map_or_else(|| format!("#{j} (unnamed)"), |n| n.clone());
            out.push_str(&format!("  {:<16} → {name}\n", role.name()));
        }
        let missing: Vec<String> = self.missing().iter().map(|r| r.name()).collect();
        if missing.is_empty() {
            out.push_str("  every role mapped\n");
        } else {
            out.push_str(&format!("  unmapped (keep their bind pose): {}\n", missing.join(", ")));
        }
        out
    }

    /// Roles not found, for reports.
    pub fn missing(&self) -> Vec<Role> {
        Role::ALL.iter().copied().filter(|r| !self.joints.contains_key(r)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map(names: &[&str], parents: &[Option<usize>]) -> BoneMap {
        let names: Vec<String> = names.iter().map(|s| s.to_string()).collect();
        BoneMap::find(&Joints { names: &names, parents })
    }

    #[test]
    fn names_of_three_conventions_map_the_legs() {
        for (l_up, l_low, l_foot, r_up) in [
            ("LeftUpLeg", "LeftLeg", "LeftFoot", "RightUpLeg"),
            ("CC_Base_L_Thigh", "CC_Base_L_Calf", "CC_Base_L_Foot", "CC_Base_R_Thigh"),
            ("UpperLeg_L", "LowerLeg_L", "Foot_L", "UpperLeg_R"),
        ] {
            let m = map(&["Hips", l_up, l_low, l_foot, r_up], &[None, Some(0), Some(1), Some(2), Some(0)]);
            assert_eq!(m.get(Role::LeftUpperLeg), Some(1), "{l_up}");
            assert_eq!(m.get(Role::LeftLowerLeg), Some(2), "{l_low}");
            assert_eq!(m.get(Role::LeftFoot), Some(3), "{l_foot}");
            assert_eq!(m.get(Role::RightUpperLeg), Some(4));
            assert_eq!(m.get(Role::Hips), Some(0));
        }
    }

    #[test]
    fn vrm_unreal_rigify_and_suffix_names_map_the_legs() {
        for names in [
            [
                "J_Bip_C_Hips",
                "J_Bip_L_UpperLeg",
                "J_Bip_L_LowerLeg",
                "J_Bip_L_Foot",
                "J_Bip_L_ToeBase",
                "J_Bip_R_UpperLeg",
            ],
            ["pelvis", "thigh_l", "calf_l", "foot_l", "ball_l", "thigh_r"],
            ["DEF-spine", "DEF-thigh.L", "DEF-shin.L", "DEF-foot.L", "DEF-toe.L", "DEF-thigh.R"],
            ["Hips", "UpperLegL", "LowerLegL", "FootL", "ToeL", "UpperLegR"],
            [
                "mixamorig1:Hips",
                "mixamorig1:LeftUpLeg",
                "mixamorig1:LeftLeg",
                "mixamorig1:LeftFoot",
                "mixamorig1:LeftToeBase",
                "mixamorig1:RightUpLeg",
            ],
            [
                "mixamorig_Hips",
                "mixamorig_LeftUpLeg",
                "mixamorig_LeftLeg",
                "mixamorig_LeftFoot",
                "mixamorig_LeftToeBase",
                "mixamorig_RightUpLeg",
            ],
        ] {
            let m = map(&names, &[None, Some(0), Some(1), Some(2), Some(3), Some(0)]);
            let got = [
                Role::Hips,
                Role::LeftUpperLeg,
                Role::LeftLowerLeg,
                Role::LeftFoot,
                Role::LeftToe,
                Role::RightUpperLeg,
            ]
            .map(|r| m.get(r));
            assert_eq!(got, [Some(0), Some(1), Some(2), Some(3), Some(4), Some(5)], "{names:?}");
        }
    }

    #[test]
    fn twist_segments_do_not_take_the_thigh_and_an_unnamed_neck_is_found() {
        // Rigify: DEF-thigh.L → DEF-thigh.L.001 → DEF-shin.L; the neck and head are DEF-spine.004 … .006.
        let names = [
            "DEF-spine",
            "DEF-thigh.L",
            "DEF-thigh.L.001",
            "DEF-shin.L",
            "DEF-foot.L",
            "DEF-thigh.R",
            "DEF-shin.R",
            "DEF-foot.R",
            "DEF-spine.003",
            "DEF-upper_arm.L",
            "DEF-forearm.L",
            "DEF-upper_arm.R",
            "DEF-forearm.R",
            "DEF-spine.004",
            "DEF-spine.005",
            "DEF-spine.006",
            "DEF-breast.L",
        ];
        let parents = [
            None,
            Some(0),
            Some(1),
            Some(2),
            Some(3),
            Some(0),
            Some(5),
            Some(6),
            Some(0),
            Some(8),
            Some(9),
            Some(8),
            Some(11),
            Some(8),
            Some(13),
            Some(14),
            Some(8),
        ];
        let m = map(&names, &parents);
        assert_eq!(m.get(Role::LeftUpperLeg), Some(1));
        assert_eq!(m.get(Role::LeftLowerLeg), Some(3));
        assert_eq!(m.get(Role::RightUpperLeg), Some(5));
        assert_eq!(m.get(Role::Chest), Some(8));
        assert_eq!((m.get(Role::Neck), m.get(Role::Head)), (Some(13), Some(15)));
        let text = m.describe(&names.map(String::from));
        assert!(text.contains("left_upper_leg") && text.contains("DEF-thigh.L\n"), "{text}");
        assert!(text.contains("unmapped") && text.contains("left_toe"), "{text}");
    }

    #[test]
    fn numbered_chains_map_by_depth() {
        let names = ["torso_1", "leg_joint_L_1", "leg_joint_L_2", "leg_joint_L_3", "leg_joint_L_5", "leg_joint_R_1"];
        let m = map(&names, &[None, Some(0), Some(1), Some(2), Some(3), Some(0)]);
        assert_eq!(
            [Role::LeftUpperLeg, Role::LeftLowerLeg, Role::LeftFoot, Role::LeftToe].map(|r| m.get(r)),
            [Some(1), Some(2), Some(3), Some(4)]
        );
        assert_eq!(m.get(Role::Hips), Some(0));
    }
}
