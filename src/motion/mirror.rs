//! Mirrored steps: every captured step reflected left↔right, which doubles a library and gives each turn its
//! opposite.
//!
//! A joint's mirror image is its partner's pose reflected: positions `p'_j = M_w p_partner(j)` with `M_w` the step
//! frame's reflection across the body. Rotations need care, because rigs do not share local axes between sides (the
//! Bandai rig's right leg bones point along −X where the left ones point along +X; the iClone rig's face bones hang
//! off rotated frames). So each joint gets a fixed improper correction `C_j` (an orthogonal matrix of determinant −1,
//! found once from the rest offsets) that maps its children's offsets onto its partner's children's, and the mirrored
//! world rotation is `W'_j = M_w W_partner(j) C_j`, a proper rotation again. Where the offsets leave `C_j`'s twist
//! about a bone free it follows the parent's, and a root's starts from the reflection across its hips' axis. World
//! positions then come out as the reflection of the partners' exactly, to within the rig's own asymmetry.

use glam::{Mat3, Quat, Vec2, Vec3};

use crate::motion::feet::{Side, name_words, side_of_word};
use crate::motion::library::{Library, Source};
use crate::motion::steps::{Footprint, Step};

/// What reflecting one source skeleton needs: each joint's partner and its correction.
#[derive(Clone, Debug, PartialEq)]
pub struct SkeletonMirror {
    /// The joint each joint's pose is taken from (itself for joints on the midline).
    pub partner: Vec<usize>,
    /// Per joint, `C_j`: maps its children's rest offsets onto its partner's children's (determinant −1).
    pub correction: Vec<Mat3>,
}

/// Why a skeleton cannot be mirrored.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MirrorError {
    /// A sided joint has no partner of the same name on the other side.
    #[error("joint '{0}' has no partner on the other side")]
    NoPartner(String),
    /// The hips are not apart along one of the rest pose's axes.
    #[error("the rest pose's hips are not apart along an axis (left-to-right {0:?}), so its mirror plane is unknown")]
    SkewedRest(Vec3),
}

/// A name's words with the side word taken out, and that side.
fn sided_key(name: &str) -> (Option<Side>, Vec<String>) {
    let mut side = None;
    let words = name_words(name)
        .into_iter()
        .map(|w| match side_of_word(&w) {
            Some(s) if side.is_none() => {
                side = Some(s);
                "*".to_string()
            }
            _ => w,
        })
        .collect();
    (side, words)
}

impl SkeletonMirror {
    /// Pairs the joints of `source` by name and finds each joint's correction from the rest offsets.
    pub fn of(source: &Source) -> Result<Self, MirrorError> {
        let skeleton = &source.skeleton;
        let names = &skeleton.names;
        let keys: Vec<(Option<Side>, Vec<String>)> = names.iter().map(|n| sided_key(n)).collect();
        let mut partner = Vec::with_capacity(names.len());
        for (j, (side, key)) in keys.iter().enumerate() {
            let p = match side {
                None => j,
                Some(s) => keys
                    .iter()
                    .position(|(os, ok)| *os == Some(s.other()) && ok == key)
                    .ok_or_else(|| MirrorError::NoPartner(names[j].clone()))?,
            };
            partner.push(p);
        }
        let rest = skeleton.rest_positions();
        let across = rest[source.feet.foot(Side::Left).hip] - rest[source.feet.foot(Side::Right).hip];
        let abs = across.abs();
        let axis = if abs.x >= abs.y && abs.x >= abs.z {
            0
        } else if abs.y >= abs.z {
            1
        } else {
            2
        };
        if abs[axis] < 0.9 * across.length() {
            return Err(MirrorError::SkewedRest(across));
        }
        let mut flip = Vec3::ONE;
        flip[axis] = -1.0;
        let root_reflection = Mat3::from_diagonal(flip);
        let offsets = &skeleton.rest_translations;
        let mut correction: Vec<Mat3> = Vec::with_capacity(names.len());
        for j in 0..names.len() {
            let inherited = skeleton.parents[j].map_or(root_reflection, |p| correction[p]);
            let pairs: Vec<(Vec3, Vec3)> = (0..names.len())
                .filter(|&c| skeleton.parents[c] == Some(j) && skeleton.parents[partner[c]] == Some(partner[j]))
                .map(|c| (offsets[c], offsets[partner[c]]))
                .filter(|(a, b)| a.length() > 1e-4 && b.length() > 1e-4)
                .collect();
            correction.push(fit_correction(&pairs, inherited));
        }
        Ok(Self { partner, correction })
    }
}

/// The improper orthogonal map taking each `a` onto its `b`: fixed by two directions apart, else by one and the
/// twist of `inherited`, else `inherited` itself.
fn fit_correction(pairs: &[(Vec3, Vec3)], inherited: Mat3) -> Mat3 {
    let Some(&(a1, b1)) = pairs.iter().max_by(|x, y| x.0.length().total_cmp(&y.0.length())) else {
        return inherited;
    };
    let apart = pairs.iter().find(|(a, _)| a.normalize().cross(a1.normalize()).length() > 0.2);
    match apart {
        Some(&(a2, b2)) => {
            let frame = |u: Vec3, v: Vec3| {
                let e1 = u.normalize();
                let e2 = (v - e1 * v.dot(e1)).normalize();
                (e1, e2, e1.cross(e2))
            };
            let (a_1, a_2, a_3) = frame(a1, a2);
            let (b_1, b_2, b_3) = frame(b1, b2);
            Mat3::from_cols(b_1, b_2, -b_3) * Mat3::from_cols(a_1, a_2, a_3).transpose()
        }
        None => Mat3::from_quat(Quat::from_rotation_arc((inherited * a1).normalize(), b1.normalize())) * inherited,
    }
}

/// The step frame's reflection: across its X-Y plane (the support foot faces +X, so Z is across the body).
const WORLD_MIRROR: Mat3 = Mat3::from_cols(Vec3::X, Vec3::Y, Vec3::NEG_Z);

fn mirror_ground(p: Vec2) -> Vec2 {
    Vec2::new(p.x, -p.y)
}

fn mirror_print(f: Footprint) -> Footprint {
    Footprint { position: mirror_ground(f.position), yaw: -f.yaw }
}

/// The left-right mirror image of `step`, whose source skeleton is described by `mirror` and `source`.
pub fn mirror_step(step: &Step, source: &Source, mirror: &SkeletonMirror) -> Step {
    let parents = &source.skeleton.parents;
    let joints = parents.len();
    let translating = &source.translating_joints;
    let tj = translating.len();
    let slot_of = |j: usize| translating.iter().position(|&t| t == j);
    let frames = step.root.len();
    let mut rotations = Vec::with_capacity(step.pose_rotations.len());
    let mut translations = Vec::with_capacity(step.pose_translations.len());
    let mut world = vec![Mat3::IDENTITY; joints];
    let mut mirrored = vec![Mat3::IDENTITY; joints];
    for f in 0..frames {
        let pose = &step.pose_rotations[f * joints..(f + 1) * joints];
        for j in 0..joints {
            world[j] = parents[j].map_or(Mat3::IDENTITY, |p| world[p]) * Mat3::from_quat(pose[j]);
        }
        for j in 0..joints {
            mirrored[j] = WORLD_MIRROR * world[mirror.partner[j]] * mirror.correction[j];
            let local = parents[j].map_or(mirrored[j], |p| mirrored[p].transpose() * mirrored[j]);
            rotations.push(Quat::from_mat3(&local).normalize());
        }
        let moved = &step.pose_translations[f * tj..(f + 1) * tj];
        for (i, &j) in translating.iter().enumerate() {
            translations.push(match parents[j] {
                None => WORLD_MIRROR * moved[i],
                Some(p) => {
                    let from = slot_of(mirror.partner[j]).map_or(moved[i], |k| moved[k]);
                    mirror.correction[p].transpose() * from
                }
            });
        }
    }
    Step {
        swing: step.swing.other(),
        swing_start: mirror_print(step.swing_start),
        swing_end: mirror_print(step.swing_end),
        root: step.root.iter().map(|&p| mirror_ground(p)).collect(),
        root_heading: step.root_heading.iter().map(|h| -h).collect(),
        pose_rotations: rotations,
        pose_translations: translations,
        mirrored: !step.mirrored,
        ..step.clone()
    }
}

/// `library` with the mirror image of every step of every source that can be mirrored appended after the captured
/// ones; the notes say which sources could not be, and why. A function of this module rather than a method of
/// [`Library`], so the library knows nothing of mirroring and the two modules do not import each other.
pub fn with_mirrored(library: &Library) -> (Library, Vec<String>) {
    let mut out = library.clone();
    let mut notes = Vec::new();
    let mirrors: Vec<Option<SkeletonMirror>> = library
        .sources
        .iter()
        .map(|s| SkeletonMirror::of(s).map_err(|e| notes.push(format!("{}: not mirrored: {e}", s.path.display()))).ok())
        .collect();
    for step in library.steps.iter().filter(|s| !s.mirrored) {
        if let (Some(Some(mirror)), Some(source)) = (mirrors.get(step.source), library.sources.get(step.source)) {
            out.steps.push(mirror_step(step, source, mirror));
        }
    }
    (out, notes)
}
