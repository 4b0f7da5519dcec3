//! BVH export of a stitched walk on the source skeleton: the plan's steps resampled at a fixed rate and placed in
//! the world, seams offset-blended as on the character, written in metres with ZXY rotation channels.

use std::fmt::Write as _;
use std::path::Path;

use glam::{EulerRot, Quat, Vec3};

use crate::core::Error;
use crate::core::fit::Adaptation;
use crate::core::ground::yaw_rotation;
use crate::core::library::{Library, write_atomically};
use crate::core::plan::Plan;
use crate::core::skeleton::Skeleton;

/// A walk on a BVH skeleton: per frame every joint's local rotation and the translating joints' local translations.
#[derive(Clone, Debug)]
pub struct SkeletonWalk {
    /// The skeleton, metres.
    pub skeleton: Skeleton,
    /// Joints with position channels (roots first).
    pub translating: Vec<usize>,
    /// Frames per second.
    pub fps: f32,
    /// Per frame, local rotations (`joints` each).
    pub rotations: Vec<Vec<Quat>>,
    /// Per frame, translations of the translating joints.
    pub translations: Vec<Vec<Vec3>>,
}

/// Stitches `plan` on its source skeleton; every step must come from captures with the same skeleton.
pub fn stitch_skeleton(library: &Library, plan: &Plan, fps: f32, blend_s: f32) -> Result<SkeletonWalk, Error> {
    let (Some(first), Some(last)) = (plan.steps.first(), plan.steps.last()) else {
        return Err(Error::input("plan", "the plan has no steps to export"));
    };
    let step_of = |i: usize| {
        library
            .steps
            .get(plan.steps[i].library_step)
            .ok_or_else(|| Error::input("plan", "a step is not in the library"))
    };
    let source = &library.sources[step_of(0)?.source];
    for (i, _) in plan.steps.iter().enumerate() {
        let other = &library.sources[step_of(i)?.source];
        if other.skeleton.names != source.skeleton.names || other.translating_joints != source.translating_joints {
            return Err(Error::input(
                &other.path,
                format!(
                    "its skeleton differs from {}'s; BVH export needs a plan from one skeleton (use one data set's \
                     library)",
                    source.path.display()
                ),
            ));
        }
    }
    let joints = source.skeleton.joint_count();
    let tj = source.translating_joints.len();
    let frames = ((last.end_s() - first.start_s) * fps).round().max(1.0) as usize;
    let (mut rotations, mut translations, mut step_index, mut owner) = (Vec::new(), Vec::new(), 0, Vec::new());
    for k in 0..frames {
        let t = first.start_s + k as f32 / fps;
        while step_index + 1 < plan.steps.len() && t >= plan.steps[step_index].end_s() {
            step_index += 1;
        }
        let planned = &plan.steps[step_index];
        let step = step_of(step_index)?;
        let n = step.frame_count();
        let f = ((t - planned.start_s) / planned.frame_time_s).clamp(0.0, (n - 1) as f32);
        let (f0, f1) = (f.floor() as usize, (f.floor() as usize + 1).min(n - 1));
        let u = f - f0 as f32;
        // A rigid skeleton cannot stretch its stride: the adaptation moves and turns the root, the limbs follow.
        let w = Adaptation::weight(step, f);
        let turn = yaw_rotation(planned.world_from_step.yaw + planned.adapt.at(w).1);
        let rot: Vec<Quat> = (0..joints)
            .map(|j| {
                let r = step.pose_rotations[f0 * joints + j].slerp(step.pose_rotations[f1 * joints + j], u);
                if source.skeleton.parents[j].is_none() { (turn * r).normalize() } else { r }
            })
            .collect();
        let tr: Vec<Vec3> = source
            .translating_joints
            .iter()
            .enumerate()
            .map(|(i, &j)| {
                let p = step.pose_translations[f0 * tj + i].lerp(step.pose_translations[f1 * tj + i], u);
                if source.skeleton.parents[j].is_none() {
                    planned.world_from_step.to_parent_3d(planned.adapt.point(p, w))
                } else {
                    p
                }
            })
            .collect();
        rotations.push(rot);
        translations.push(tr);
        owner.push(step_index);
    }
    let length = (blend_s * fps).round() as usize;
    for k0 in (1..frames).filter(|&k| owner[k] != owner[k - 1]) {
        let (dr, dt): (Vec<Quat>, Vec<Vec3>) = (
            (0..joints).map(|j| (rotations[k0 - 1][j] * rotations[k0][j].inverse()).normalize()).collect(),
            (0..tj).map(|i| translations[k0 - 1][i] - translations[k0][i]).collect(),
        );
        for i in 0..length.min(frames - k0) {
            let w = 1.0 - {
                let x = (i + 1) as f32 / (length + 1) as f32;
                x * x * (3.0 - 2.0 * x)
            };
            for j in 0..joints {
                rotations[k0 + i][j] = (Quat::IDENTITY.slerp(dr[j], w) * rotations[k0 + i][j]).normalize();
            }
            for (t, d) in translations[k0 + i].iter_mut().zip(&dt) {
                *t += *d * w;
            }
        }
    }
    Ok(SkeletonWalk {
        skeleton: source.skeleton.clone(),
        translating: source.translating_joints.clone(),
        fps,
        rotations,
        translations,
    })
}

/// The BVH text of a walk: hierarchy with the skeleton's offsets and end sites, metres, `Zrotation Xrotation
/// Yrotation` on every joint, positions on the translating ones.
pub fn bvh_text(walk: &SkeletonWalk) -> String {
    let s = &walk.skeleton;
    let mut out = String::from("HIERARCHY\n");
    let children = |j: usize| (0..s.joint_count()).filter(move |&c| s.parents[c] == Some(j));
    fn write_joint(
        out: &mut String,
        walk: &SkeletonWalk,
        j: usize,
        depth: usize,
        children: &dyn Fn(usize) -> Vec<usize>,
    ) {
        let s = &walk.skeleton;
        let pad = "  ".repeat(depth);
        let kind = if s.parents[j].is_none() { "ROOT" } else { "JOINT" };
        // A root's position channels add to its OFFSET when read, so the root's whole translation goes in them.
        let o =
            if s.parents[j].is_none() && walk.translating.contains(&j) { Vec3::ZERO } else { s.rest_translations[j] };
        let _ = writeln!(out, "{pad}{kind} {}\n{pad}{{\n{pad}  OFFSET {:.6} {:.6} {:.6}", s.names[j], o.x, o.y, o.z);
        let channels = if walk.translating.contains(&j) {
            "6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"
        } else {
            "3 Zrotation Xrotation Yrotation"
        };
        let _ = writeln!(out, "{pad}  CHANNELS {channels}");
        let kids = children(j);
        for c in &kids {
            write_joint(out, walk, *c, depth + 1, children);
        }
        if kids.is_empty() {
            let e = s.end_sites[j].unwrap_or(Vec3::ZERO);
            let _ = writeln!(
                out,
                "{pad}  End Site\n{pad}  {{\n{pad}    OFFSET {:.6} {:.6} {:.6}\n{pad}  }}",
                e.x, e.y, e.z
            );
        }
        let _ = writeln!(out, "{pad}}}");
    }
    let kids = |j: usize| children(j).collect::<Vec<_>>();
    for root in (0..s.joint_count()).filter(|&j| s.parents[j].is_none()) {
        write_joint(&mut out, walk, root, 0, &kids);
    }
    let _ = writeln!(out, "MOTION\nFrames: {}\nFrame Time: {:.8}", walk.rotations.len(), 1.0 / walk.fps);
    // Channel values follow the hierarchy's depth-first order, as written above.
    let mut order = Vec::new();
    fn visit(j: usize, kids: &dyn Fn(usize) -> Vec<usize>, order: &mut Vec<usize>) {
        order.push(j);
        for c in kids(j) {
            visit(c, kids, order);
        }
    }
    for root in (0..s.joint_count()).filter(|&j| s.parents[j].is_none()) {
        visit(root, &kids, &mut order);
    }
    for (rot, tr) in walk.rotations.iter().zip(&walk.translations) {
        let mut line = String::new();
        for &j in &order {
            if let Some(i) = walk.translating.iter().position(|&t| t == j) {
                let p = tr[i];
                let _ = write!(line, "{:.6} {:.6} {:.6} ", p.x, p.y, p.z);
            }
            let (z, x, y) = rot[j].to_euler(EulerRot::ZXY);
            let _ = write!(line, "{:.5} {:.5} {:.5} ", z.to_degrees(), x.to_degrees(), y.to_degrees());
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}

/// Writes the walk as BVH (atomically).
pub fn write_bvh(walk: &SkeletonWalk, file: &Path) -> Result<(), Error> {
    write_atomically(file, bvh_text(walk).as_bytes())
}
