//! Retargeting: a source skeleton's pose (any bundled BVH) onto a glTF character, by humanoid roles.
//!
//! The BVH files' zero poses are not usable rest poses (CC_Base's has the legs pointing up, Bandai's offsets are
//! overwritten by its channels), so bones are matched by what they do, not by their rest rotations: each mapped
//! target bone is turned so that a frame built from two of its world vectors in the bind pose (the bone's direction,
//! and a second axis: the knee's hinge for legs, the body's left for the trunk and feet, the elbow's hinge for arms)
//! lands on the same frame built from the source's animated joint positions. Rest-pose differences (T-pose against
//! A-pose, other bone axes, another facing) never enter. Unmapped joints, hands and toes keep their bind pose
//! relative to their parent. One rest difference does matter: how steeply the foot→toe bone points down when the
//! foot is flat depends on ankle height and foot length, so a foot's pitch is mapped from the source's flat pitch to
//! the target's bind pitch ([`Retargeter::match_foot_pitch`]) rather than copied.
//!
//! Roles are looked for among the skins' joints only (a mesh node named FootL is a shoe, not a foot), and a
//! character whose required roles move none of its mesh is refused with the joints named.

mod bonemap;
mod checks;
mod error;
mod ik_feet;
mod map_file;
mod solver;

pub use bonemap::{BoneMap, BoneMapError, BoneMapFile, Joints, Role};
pub use checks::{PERSON_LEG_RANGE_M, REQUIRED, check_target, leg_length, require_legs};
pub use error::RetargetError;
pub use ik_feet::{IkFoot, Rechained, describe_feet, ik_feet};
pub use map_file::character_map;
pub use solver::{Retargeter, pitch_of};
