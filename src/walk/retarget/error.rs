//! Why two skeletons cannot be retargeted.

use crate::walk::retarget::bonemap::Role;

/// Why two skeletons cannot be retargeted; each case names the skeleton or file at fault (`what`).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RetargetError {
    /// Some of the [`crate::walk::retarget::REQUIRED`] roles have no joint.
    #[error(
        "{what}: no legs found: missing {} (joints: {}); give a bone map with --bone-map",
        role_list(.missing),
        joint_list(.joints)
    )]
    NoLegs {
        /// Which skeleton or file.
        what: String,
        /// The required roles not mapped.
        missing: Vec<Role>,
        /// The skeleton's first joint names, to show what it has.
        joints: Vec<String>,
    },
    /// Required roles sit on nodes that move none of the character's mesh.
    #[error(
        "{what}: cannot be driven: {} moves no part of its mesh (no skin's joint, none below it); give a bone map \
         with --bone-map",
        idle_list(.idle)
    )]
    Undriven {
        /// Which file.
        what: String,
        /// Each such role with its node's name.
        idle: Vec<(Role, String)>,
    },
    /// A foot that is not below its lower leg (an IK control) cannot be hung on that leg's chain.
    #[error(
        "{what}: its {side} foot cannot be driven: {reason}; give a bone map with --bone-map whose feet are in the \
         legs' chains"
    )]
    FootOffChain {
        /// Which file.
        what: String,
        /// Which side.
        side: &'static str,
        /// Which joints, and why (kept in one string: the error stays small).
        reason: String,
    },
    /// The legs, in the rest pose and in the world, are no person's length: a file in other units.
    #[error(
        "{what}: its legs are {leg_m:.2} m long (hip to ankle in its rest pose), where a person's are about 0.9 m: \
         written in centimetres or millimetres with no scale to metres at its root? Export it in metres, or with \
         that scale on its root node"
    )]
    NotPersonSized {
        /// Which file.
        what: String,
        /// The legs' length, m.
        leg_m: f32,
    },
}

fn role_list(roles: &[Role]) -> String {
    roles.iter().map(|r| format!("{r:?}")).collect::<Vec<_>>().join(", ")
}

fn joint_list(names: &[String]) -> String {
    if names.iter().all(|s| s.is_empty()) { "unnamed".to_string() } else { names.join(", ") }
}

fn idle_list(idle: &[(Role, String)]) -> String {
    idle.iter().map(|(r, node)| format!("{} → '{node}'", r.name())).collect::<Vec<_>>().join(", ")
}
