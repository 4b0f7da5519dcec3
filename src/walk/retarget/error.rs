//! Why two skeletons cannot be retargeted.

use crate::walk::retarget::bonemap::Role;

/// Why two skeletons cannot be retargeted; each case names the skeleton or file at fault (`what`).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RetargetError {
    /// Some of the [`crate::walk::retarget::REQUIRED`] roles have no joint.
    #[error(
        "{what}: no legs found: missing {} (joints: {})",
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
        "{what}: cannot be driven: {} moves no part of its mesh (no skin's joint, none below it)",
        idle_list(.idle)
    )]
    Undriven {
        /// Which file.
        what: String,
        /// Each such role with its node's name.
        idle: Vec<(Role, String)>,
    },
    /// A foot that is not below its lower leg (an IK control) cannot be hung on that leg's chain.
    #[error("{what}: its {side} foot cannot be driven: {reason}")]
    FootOffChain {
        /// Which file.
        what: String,
        /// Which side.
        side: &'static str,
        /// Which joints, and why (kept in one string: the error stays small).
        reason: String,
    },
    /// A foot that a walk of several steps never plants: it does not follow the captures (its leg is not the one the
    /// mesh hangs from, or it moves in other units).
    #[error(
        "{what}: cannot be driven: its {side} foot ('{ankle}') is never planted in the {steps} steps stitched onto \
         it{}",
        walked_mps.map_or(String::new(), |v| format!(
            ", and the plan walks at up to {v:.2} m/s, past where any walker's feet stay down: a run walked for want \
             of running steps (plan it with running captures: leave out --library, or add them to it)"
        ))
    )]
    NeverPlanted {
        /// Which file.
        what: String,
        /// Which side.
        side: &'static str,
        /// The foot's joint.
        ankle: String,
        /// Steps in the walk.
        steps: usize,
        /// The plan's fastest walking step, m/s, where it walks past [`crate::planning::gait::WALK_LIMIT_MPS`]:
        /// then the plan, not the rig, is why.
        walked_mps: Option<f32>,
    },
    /// Foot joints that stay behind while the hips travel: not the joints the feet's mesh follows.
    #[error(
        "{what}: cannot be driven: its foot joint {joints} travels {foot_m:.2} m while the hips travel {hips_m:.2} m \
         (a foot must go at least a tenth as far): it is not the joint {which} foot's mesh follows"
    )]
    FeetStill {
        /// Which file.
        what: String,
        /// The still joints, quoted (`'FootL' and 'FootR'`).
        joints: String,
        /// How far the first of them travels on the ground, m.
        foot_m: f32,
        /// How far the hips travel, m.
        hips_m: f32,
        /// Whose mesh: "either", "the left" or "the right".
        which: &'static str,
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
