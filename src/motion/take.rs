//! One capture file, read end to end: parsed, in metres, posed, cleaned, with foot contacts.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::motion::Error;
use crate::motion::bvh::Bvh;
use crate::motion::clip::{Clip, clip_from_bvh, file_skeleton};
use crate::motion::contact::{ContactParams, Span, body_pace, foot_contacts_paced};
use crate::motion::feet::{Feet, FeetOverride, Side, find_feet};
use crate::motion::kinematics::{Poses, forward_kinematics};
use crate::motion::units::{HUMAN_LEG_LENGTH_M, TYPICAL_LEG_LENGTH_M, Units, UpAxis};
use crate::motion::warning::Warning;

/// How to read a capture.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LoadOptions {
    /// Length unit of the file; inferred from the skeleton when `None`.
    pub units: Option<Units>,
    /// Which axis is up in the file; inferred from where the legs point when `None`.
    pub up: Option<UpAxis>,
    /// Foot joint names, where the automatic search fails.
    pub feet: FeetOverride,
    /// Contact detection.
    pub contact: ContactParams,
    /// Frame cleaning.
    pub cleaning: CleaningParams,
}

/// Parameters for dropping frames that cannot be real motion.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CleaningParams {
    /// The pelvis moving faster than this between two frames is a jump, not motion, m/s.
    pub max_root_speed_mps: f32,
    /// Continuous pieces shorter than this after splitting at jumps are dropped, s.
    pub min_segment_s: f32,
}

impl Default for CleaningParams {
    /// A sprinter's pelvis peaks near 10 m/s; 15 m/s only flags teleports such as the T-pose frames of CMU 07.
    fn default() -> Self {
        Self { max_root_speed_mps: 15.0, min_segment_s: 0.5 }
    }
}

/// A capture ready for step extraction.
#[derive(Clone, Debug)]
pub struct Take {
    /// The file it came from.
    pub path: PathBuf,
    /// Local transforms, metres.
    pub clip: Clip,
    /// World transforms.
    pub poses: Poses,
    /// Feet and pelvis joints.
    pub feet: Feet,
    /// Unit the file was read in.
    pub units: Units,
    /// True if the unit was inferred rather than given.
    pub units_inferred: bool,
    /// Up axis the file was read with.
    pub up: UpAxis,
    /// Continuous pieces of motion, after dropping jumps.
    pub segments: Vec<Span>,
    /// Frames that belong to no segment.
    pub dropped_frames: Vec<usize>,
    /// Contact spans per foot (left, right), in file frames, each inside one segment.
    pub contacts: [Vec<Span>; 2],
    /// Joints whose local translation is animated: every root, and any joint whose translation changes over the
    /// file (Bandai's `Hips` carries the travel below a static `joint_Root`). Steps store these per frame.
    pub translating_joints: Vec<usize>,
    /// Things the user should know (dropped frames, missing toes).
    pub warnings: Vec<Warning>,
}

impl Take {
    /// Reads a file.
    pub fn load(path: &Path, options: &LoadOptions) -> Result<Self, Error> {
        // Streamed: memory for the frames' numbers, not the file's text.
        let bvh = Bvh::from_path(path).map_err(|e| match e.kind {
            crate::motion::bvh::BvhErrorKind::Io(message) => Error::File(crate::files::FileError::Io {
                path: path.into(),
                message: format!("cannot read: {message}"),
                is_input: true,
            }),
            _ => e.into(),
        })?;
        Self::from_bvh(&bvh, path, options)
    }

    /// Reads file contents; `path` labels errors and the result.
    pub fn from_bytes(bytes: &[u8], path: &Path, options: &LoadOptions) -> Result<Self, Error> {
        let bvh = Bvh::parse_bytes(bytes, path)?;
        Self::from_bvh(&bvh, path, options)
    }

    /// Builds a take from a parsed BVH.
    pub fn from_bvh(bvh: &Bvh, path: &Path, options: &LoadOptions) -> Result<Self, Error> {
        let mut warnings = Vec::new();
        let raw = file_skeleton(bvh);
        let feet = find_feet(&raw, &options.feet).map_err(|problem| Error::Feet { path: path.into(), problem })?;
        let leg = 0.5
            * (raw.chain_length(feet.pelvis, feet.foot(Side::Left).ankle)
                + raw.chain_length(feet.pelvis, feet.foot(Side::Right).ankle));
        let inferred = Units::infer_from_leg(leg);
        let (units, units_inferred) = match (options.units, inferred) {
            (Some(u), _) => (u, false),
            (None, Some(u)) => (u, true),
            (None, None) => {
                return Err(Error::UnknownUnits { path: path.into(), leg });
            }
        };
        // A unit that makes no human leg reads every step at the wrong scale; the steps alone would not say why.
        let leg_m = leg * units.metres();
        if !(HUMAN_LEG_LENGTH_M.0..=HUMAN_LEG_LENGTH_M.1).contains(&leg_m) {
            warnings.push(Warning::UnlikelyLegs {
                units,
                inferred: units_inferred,
                leg_m,
                typical_m: TYPICAL_LEG_LENGTH_M,
                other: inferred.filter(|&u| u != units).map(|u| (u, leg * u.metres())),
            });
        }
        for side in [Side::Left, Side::Right] {
            if feet.foot(side).toe.is_none() {
                warnings.push(Warning::NoToe(side));
            }
        }
        let read = |up: UpAxis| {
            let clip = clip_from_bvh(bvh, units.metres(), up);
            let poses = forward_kinematics(&clip);
            (clip, poses)
        };
        let (mut clip, mut poses) = read(options.up.unwrap_or_default());
        let legs = leg_direction(&poses, &feet);
        let up = match options.up {
            Some(up) => {
                if legs.normalize_or_zero().y > -0.5 {
                    warnings.push(Warning::LegsNotDown { up, legs });
                }
                up
            }
            // Read as Y up, the file's own axes: its legs say which way is down.
            None => match UpAxis::infer_from_legs(legs) {
                Some(UpAxis::Y) => UpAxis::Y,
                Some(UpAxis::Z) => {
                    (clip, poses) = read(UpAxis::Z);
                    warnings.push(Warning::ReadAsZUp);
                    UpAxis::Z
                }
                None => {
                    // Lying down or sitting: read as Y up, as most files are, and said. Refused, one such capture
                    // would stop a whole library build.
                    warnings.push(Warning::UpUnclear { legs });
                    UpAxis::Y
                }
            },
        };
        let root = poses.track(feet.pelvis);
        let (segments, dropped_frames) = continuous_segments(&root, clip.frame_time_s, &options.cleaning);
        let jumps =
            root.windows(2).filter(|w| w[1].distance(w[0]) > options.cleaning.max_root_speed_mps * clip.frame_time_s);
        if !dropped_frames.is_empty() && jumps.count() == 0 {
            // Nothing jumps: the whole file is one piece, too short to keep.
            warnings.push(Warning::TooShort {
                duration_s: clip.frame_count() as f32 * clip.frame_time_s,
                min_s: options.cleaning.min_segment_s,
            });
        } else if !dropped_frames.is_empty() {
            warnings.push(Warning::DroppedFrames { count: dropped_frames.len(), first: dropped_frames[0] });
        }
        let contacts = [Side::Left, Side::Right].map(|side| {
            let foot = feet.foot(side);
            let ankle = poses.track(foot.ankle);
            let toe = foot.toe.map(|t| poses.track(t));
            segments
                .iter()
                .flat_map(|s| {
                    let toe = toe.as_ref().map(|t| &t[s.start..s.end]);
                    let pace = body_pace(&root[s.start..s.end], clip.frame_time_s, &options.contact);
                    foot_contacts_paced(&ankle[s.start..s.end], toe, &pace, clip.frame_time_s, &options.contact)
                        .into_iter()
                        .map(move |c| Span { start: c.start + s.start, end: c.end + s.start })
                })
                .collect()
        });
        let translating_joints = translating_joints(&clip);
        Ok(Self {
            path: path.into(),
            clip,
            poses,
            feet,
            units,
            units_inferred,
            up,
            segments,
            dropped_frames,
            contacts,
            translating_joints,
            warnings,
        })
    }

    /// Duration of the whole file, s.
    pub fn duration_s(&self) -> f32 {
        self.clip.frame_count() as f32 * self.clip.frame_time_s
    }
}

/// From the pelvis to the ankles, both legs, averaged over every frame, m.
fn leg_direction(poses: &Poses, feet: &Feet) -> glam::Vec3 {
    let pelvis = poses.track(feet.pelvis);
    let frames = pelvis.len().max(1) as f32;
    [Side::Left, Side::Right]
        .iter()
        .map(|&side| {
            let ankle = poses.track(feet.foot(side).ankle);
            ankle.iter().zip(&pelvis).map(|(a, p)| *a - *p).sum::<glam::Vec3>() / frames
        })
        .sum::<glam::Vec3>()
        / 2.0
}

/// Roots, then joints whose local translation moves by more than 0.1 mm from the rest pose in some frame.
pub fn translating_joints(clip: &Clip) -> Vec<usize> {
    let skeleton = &clip.skeleton;
    let roots = (0..skeleton.joint_count()).filter(|&j| skeleton.parents[j].is_none());
    let moving = (0..skeleton.joint_count()).filter(|&j| {
        skeleton.parents[j].is_some()
            && (0..clip.frame_count()).any(|f| clip.translations(f)[j].distance(skeleton.rest_translations[j]) > 1e-4)
    });
    roots.chain(moving).collect()
}

/// Splits a pelvis track where it jumps faster than a body can move; returns the pieces kept and the frames dropped.
pub fn continuous_segments(root: &[glam::Vec3], dt: f32, params: &CleaningParams) -> (Vec<Span>, Vec<usize>) {
    let max_step = params.max_root_speed_mps * dt;
    let mut pieces = Vec::new();
    let mut start = 0;
    for i in 1..=root.len() {
        if i == root.len() || root[i].distance(root[i - 1]) > max_step {
            pieces.push(Span { start, end: i });
            start = i;
        }
    }
    let min_len = (params.min_segment_s / dt).ceil() as usize;
    let (kept, short): (Vec<Span>, Vec<Span>) = pieces.into_iter().partition(|s| s.len() >= min_len.max(1));
    let dropped = short.iter().flat_map(|s| s.start..s.end).collect();
    (kept, dropped)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn drops_a_teleported_first_frame() {
        let mut root: Vec<Vec3> = (0..100).map(|i| Vec3::new(i as f32 * 0.02, 1.0, 0.0)).collect();
        root[0] = Vec3::new(5.0, 1.0, 3.0);
        let (segments, dropped) = continuous_segments(&root, 1.0 / 60.0, &CleaningParams::default());
        assert_eq!(segments, vec![Span { start: 1, end: 100 }]);
        assert_eq!(dropped, vec![0]);
    }

    #[test]
    fn a_jump_in_the_middle_splits() {
        let root: Vec<Vec3> =
            (0..200).map(|i| Vec3::new(i as f32 * 0.02 + if i >= 120 { 3.0 } else { 0.0 }, 1.0, 0.0)).collect();
        let (segments, dropped) = continuous_segments(&root, 1.0 / 60.0, &CleaningParams::default());
        assert_eq!(segments, vec![Span { start: 0, end: 120 }, Span { start: 120, end: 200 }]);
        assert!(dropped.is_empty());
    }
}
