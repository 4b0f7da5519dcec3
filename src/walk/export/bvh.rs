//! BVH export of a stitched walk. The walk is stitched and retargeted onto one skeleton (the one the user chose, by
//! default the source skeleton of the data set that gave the plan most of its steps) exactly as onto a glTF
//! character, so the BVH shows what the character does: the same plan sampling, seam blending, stride adaptation and
//! foot locking, whatever mix of skeletons the plan's steps came from. The skeleton's world transforms are then
//! written back as local channels.
//!
//! Why not write the source channels directly: captures whose root is not the hips (Bandai's `joint_Root`, a
//! reference joint at the capture origin with 6-channel joints below it) put the hips metres away from the root, so
//! blending the root's rotation at a seam swung the hips through the floor.

use std::fmt::Write as _;
use std::path::Path;
use std::str::FromStr;

use glam::{EulerRot, Mat4, Quat, Vec3};

use crate::files::write_atomically;
use crate::motion::feet::Side;
use crate::motion::library::Library;
use crate::motion::skeleton::Skeleton;
use crate::motion::steps::Gait;
use crate::motion::take::Take;
use crate::planning::plan::Plan;
use crate::walk::Walk;
use crate::walk::character::{Character, Transform};
use crate::walk::retarget::{BoneMap, Joints};
use crate::walk::stitch::{StitchOptions, stitch};
use crate::walk::{Error, PlanMismatch};

/// A walk on a BVH skeleton: per frame every joint's local rotation and the translating joints' local translations.
#[derive(Clone, Debug)]
pub struct SkeletonWalk {
    /// The skeleton, metres; its rest translations are the written OFFSETs.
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

/// Length unit of a written BVH file. Many tools (Blender's importer among them, by default) assume centimetres.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum BvhUnits {
    /// Metres.
    #[default]
    M,
    /// Centimetres.
    Cm,
}

impl BvhUnits {
    fn per_metre(self) -> f32 {
        match self {
            BvhUnits::M => 1.0,
            BvhUnits::Cm => 100.0,
        }
    }
}

impl FromStr for BvhUnits {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "m" => Ok(BvhUnits::M),
            "cm" => Ok(BvhUnits::Cm),
            _ => Err(format!("unknown BVH unit `{s}`: expected m or cm")),
        }
    }
}

/// The library source whose skeleton a BVH export uses by default: from the data set that gave the plan most of its
/// steps, its source with most steps in the plan.
pub fn most_used_source(library: &Library, plan: &Plan) -> Result<usize, Error> {
    let mut per_source = vec![0usize; library.sources.len()];
    for (index, planned) in plan.steps.iter().enumerate() {
        let step = library.steps.get(planned.library_step).ok_or(PlanMismatch::StepPastLibrary {
            planned: index,
            library_step: planned.library_step,
            steps: library.steps.len(),
        })?;
        per_source[step.source] += 1;
    }
    let per_dataset = |d: &str| {
        library.sources.iter().zip(&per_source).filter(|(s, _)| s.dataset == d).map(|(_, n)| *n).sum::<usize>()
    };
    // Ties go to the first source in library order, so the choice does not depend on hashing.
    let best = (0..library.sources.len())
        .filter(|&i| per_source[i] > 0)
        .max_by_key(|&i| (per_dataset(&library.sources[i].dataset), per_source[i], std::cmp::Reverse(i)))
        .ok_or(PlanMismatch::NoSteps("export"))?;
    Ok(best)
}

/// A library source's skeleton as a character standing on the floor: its bind pose is the captured frame of its
/// steps with both feet lowest (the support foot's floor at height 0). A capture's zero pose would not do:
/// CC_Base's has the legs pointing up, and Bandai's offsets are overwritten by its channels, so the ankle heights
/// that foot locking plants the feet at would be wrong.
pub fn standing_source(library: &Library, source: usize) -> Result<Character, Error> {
    let src = library
        .sources
        .get(source)
        .ok_or(PlanMismatch::SourcePastLibrary { index: source, sources: library.sources.len() })?;
    let skeleton = &src.skeleton;
    let mut character = Character::from_skeleton(skeleton, &src.path.display().to_string());
    let Some((step, f)) = lowest_stance(library, source) else { return Ok(character) };
    let translations = step.local_translations(skeleton, &src.translating_joints, f);
    let rotations = step.local_rotations(skeleton.joint_count(), f);
    // A runner never stands flat-footed: its lowest stance is on the balls of the feet, and that pose's ankle
    // heights, taken as where the feet stand, floated the BVH export's whole walk (its lowest foot 11-15 cm up on
    // jog and sprint, against a few millimetres on a walk). So a source that only runs takes its pose from a walking
    // source of the same skeleton, on its own bone lengths, its floor put at 0.
    let runs_only = library.steps_of(source).all(|s| s.gait == Gait::Run);
    let other = runs_only
        .then(|| {
            (0..library.sources.len())
                .filter(|&o| {
                    library.sources[o].skeleton.names == skeleton.names
                        && library.steps_of(o).any(|s| s.gait == Gait::Walk)
                })
                .find_map(|o| lowest_stance(library, o).map(|l| (o, l)))
        })
        .flatten();
    match other {
        Some((o, (other_step, other_f))) => {
            let rotations = other_step.local_rotations(library.sources[o].skeleton.joint_count(), other_f);
            let mut translations = translations;
            let mut positions = vec![Vec3::ZERO; skeleton.joint_count()];
            let mut world = vec![Quat::IDENTITY; skeleton.joint_count()];
            crate::motion::kinematics::pose_frame(skeleton, &translations, rotations, &mut positions, &mut world);
            let floor = src.feet.floor_joints().map(|j| positions[j].y).fold(f32::INFINITY, f32::min);
            for (j, t) in translations.iter_mut().enumerate() {
                if skeleton.parents[j].is_none() && floor.is_finite() {
                    t.y -= floor;
                }
            }
            set_rest(&mut character, &translations, rotations);
        }
        None => set_rest(&mut character, &translations, rotations),
    }
    Ok(character)
}

/// The frame of `source`'s steps with both feet lowest: the frame whose highest ankle or toe is lowest, among frames
/// with none under the support foot's floor (a step's first frame may have the heel of the foot about to swing
/// already up, and foot locking would then plant that foot high for the whole walk; subject 03 steps down from
/// boxes, so its other foot may stand on lower ground).
fn lowest_stance(library: &Library, source: usize) -> Option<(&crate::motion::steps::Step, usize)> {
    let src = library.sources.get(source)?;
    let feet: Vec<usize> = src.feet.floor_joints().collect();
    library
        .steps_of(source)
        .filter(|s| !s.mirrored)
        .flat_map(|s| (0..s.frame_count()).map(move |f| (s, f)))
        .filter_map(|(s, f)| {
            let p = s.joint_positions(&src.skeleton, &src.translating_joints, f);
            let heights = feet.iter().map(|&j| p[j].y);
            let lowest = heights.clone().fold(f32::INFINITY, f32::min);
            (lowest > -0.01).then(|| (s, f, heights.fold(f32::NEG_INFINITY, f32::max)))
        })
        .min_by(|a, b| a.2.total_cmp(&b.2))
        .map(|(s, f, _)| (s, f))
}

/// A BVH file's skeleton as a character standing on the floor: its bind pose is the first frame with both feet
/// planted (the first frame where contact detection finds none), lowered so the lowest foot joint touches the floor.
pub fn standing_take(take: &Take) -> Character {
    let planted = |side: Side, f: usize| take.contacts[side.index()].iter().any(|c| c.contains(f));
    let frame = (0..take.clip.frame_count()).find(|&f| planted(Side::Left, f) && planted(Side::Right, f)).unwrap_or(0);
    let skeleton = &take.clip.skeleton;
    let mut character = Character::from_skeleton(skeleton, &take.path.display().to_string());
    if take.clip.frame_count() == 0 {
        return character;
    }
    let floor = take.feet.floor_joints().map(|j| take.poses.position(frame, j).y).fold(f32::INFINITY, f32::min);
    let mut translations = take.clip.translations(frame).to_vec();
    for (j, t) in translations.iter_mut().enumerate() {
        if skeleton.parents[j].is_none() {
            t.y -= floor;
        }
    }
    set_rest(&mut character, &translations, take.clip.rotations(frame));
    character
}

fn set_rest(character: &mut Character, translations: &[Vec3], rotations: &[Quat]) {
    for ((node, t), r) in character.nodes.iter_mut().zip(translations).zip(rotations) {
        node.rest = Transform { translation: *t, rotation: *r, scale: Vec3::ONE };
    }
}

/// Stitches `plan` onto `target` (a skeleton as a character, from [`standing_source`] or [`standing_take`]) and
/// returns it as a BVH walk on that skeleton, with the walk itself; `end_sites` are the skeleton's own (`None`: zero offsets).
pub fn stitch_onto_skeleton(
    library: &Library,
    plan: &Plan,
    target: &Character,
    end_sites: Option<&[Option<Vec3>]>,
    options: &StitchOptions,
) -> Result<(SkeletonWalk, Walk), Error> {
    let names: Vec<String> = target.nodes.iter().map(|n| n.name.clone()).collect();
    let parents: Vec<Option<usize>> = target.nodes.iter().map(|n| n.parent).collect();
    let map = BoneMap::find(&Joints { names: &names, parents: &parents });
    let walk = stitch(library, plan, target, &map, options)?;
    Ok((skeleton_walk(target, &walk, end_sites), walk))
}

/// The walk of `plan` as BVH on the skeleton of the data set that gave it most of its steps.
pub fn bvh_on_most_used_skeleton(
    library: &Library,
    plan: &Plan,
    options: &StitchOptions,
) -> Result<(SkeletonWalk, Walk), Error> {
    let source = most_used_source(library, plan)?;
    let target = standing_source(library, source)?;
    stitch_onto_skeleton(library, plan, &target, Some(&library.sources[source].skeleton.end_sites), options)
}

/// A character's walk as a BVH walk on its joints (the skeleton's bones and every node above them, not the nodes of
/// its rigid meshes, or every node of a skeleton-as-character). Written from world transforms with scale taken out, so an armature scaled ×100 or a
/// parent node turned −90° still gives joint positions in metres; a joint gets position channels where its local
/// offset changes over the walk by more than 0.01 mm.
pub fn skeleton_walk(character: &Character, walk: &Walk, end_sites: Option<&[Option<Vec3>]>) -> SkeletonWalk {
    let count = character.nodes.len();
    let keep = if character.joints.is_empty() { vec![true; count] } else { character.bones_and_above() };
    let kept: Vec<usize> = (0..count).filter(|&i| keep[i]).collect();
    let index_of = |node: usize| kept.iter().position(|&k| k == node);
    let parents: Vec<Option<usize>> = kept
        .iter()
        .map(|&i| {
            let mut p = character.nodes[i].parent;
            while let Some(q) = p {
                if keep[q] {
                    return index_of(q);
                }
                p = character.nodes[q].parent;
            }
            None
        })
        .collect();
    let local_of = |world: &[Mat4]| -> Vec<(Quat, Vec3)> {
        let rigid: Vec<(Quat, Vec3)> = kept
            .iter()
            .map(|&i| {
                let (_, r, t) = world[i].to_scale_rotation_translation();
                (r.normalize(), t)
            })
            .collect();
        rigid
            .iter()
            .zip(&parents)
            .map(|(&(r, t), p)| match p {
                Some(p) => {
                    let (pr, pt) = rigid[*p];
                    ((pr.inverse() * r).normalize(), pr.inverse() * (t - pt))
                }
                None => (r, t),
            })
            .collect()
    };
    let rest = local_of(&character.world_from_nodes(&character.rest_pose(), walk.world_from_model));
    let frames: Vec<Vec<(Quat, Vec3)>> =
        walk.poses.iter().map(|pose| local_of(&character.world_from_nodes(pose, walk.world_from_model))).collect();
    let translating: Vec<usize> = (0..kept.len())
        .filter(|&j| parents[j].is_none() || frames.iter().any(|f| f[j].1.distance(rest[j].1) > 1e-5))
        .collect();
    let mut used = std::collections::HashSet::new();
    let names: Vec<String> = kept
        .iter()
        .map(|&i| {
            let base = bvh_name(&character.nodes[i].name, i);
            let mut name = base.clone();
            let mut k = 1;
            while !used.insert(name.clone()) {
                k += 1;
                name = format!("{base}_{k}");
            }
            name
        })
        .collect();
    let skeleton = Skeleton {
        names,
        parents,
        rest_translations: rest.iter().map(|r| r.1).collect(),
        end_sites: match end_sites {
            Some(e) if e.len() == kept.len() => e.to_vec(),
            _ => vec![None; kept.len()],
        },
    };
    SkeletonWalk {
        skeleton,
        fps: walk.fps,
        rotations: frames.iter().map(|f| f.iter().map(|x| x.0).collect()).collect(),
        translations: frames.iter().map(|f| translating.iter().map(|&j| f[j].1).collect()).collect(),
        translating,
    }
}

/// A joint name BVH readers accept: one word (glTF names may hold spaces or be empty).
fn bvh_name(name: &str, node: usize) -> String {
    let word: String = name.chars().map(|c| if c.is_whitespace() || c == '{' || c == '}' { '_' } else { c }).collect();
    if word.is_empty() { format!("node{node}") } else { word }
}

/// The six orders a joint's three rotation channels may be written in (BVH allows any, per joint; glam's
/// intrinsic `ABC` is BVH's `Arotation Brotation Crotation`, R = Ra Rb Rc).
pub const ROTATION_ORDERS: [EulerRot; 6] =
    [EulerRot::ZXY, EulerRot::ZYX, EulerRot::YXZ, EulerRot::YZX, EulerRot::XYZ, EulerRot::XZY];

/// The middle angle past which a joint leaves Z X Y: 30° short of that order's gimbal lock, where the outer two
/// angles turn twice as fast as the joint does.
const LOCK_MARGIN_RAD: f64 = std::f64::consts::FRAC_PI_3;

/// The order each joint's rotation channels are written in. Z X Y (the most common) unless the joint comes within
/// 30° of its gimbal lock on some frame; then the order whose middle angle stays smallest over the walk. Near the
/// lock the outer two angles swing through tens of degrees a frame for a small turn of the joint, which tools that
/// blend or resample channels (and an animator editing curves) turn into a spin: CC_Base's calves and feet stand at
/// X ≈ −89° in Z X Y.
pub fn rotation_orders(walk: &SkeletonWalk) -> Vec<EulerRot> {
    let worst_middle = |j: usize, order: EulerRot| {
        walk.rotations.iter().map(|r| r[j].as_dquat().normalize().to_euler(order).1.abs()).fold(0.0, f64::max)
    };
    (0..walk.skeleton.joint_count())
        .map(|j| {
            if worst_middle(j, EulerRot::ZXY) <= LOCK_MARGIN_RAD {
                return EulerRot::ZXY;
            }
            ROTATION_ORDERS
                .into_iter()
                .map(|order| (order, worst_middle(j, order)))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map_or(EulerRot::ZXY, |(order, _)| order)
        })
        .collect()
}

/// BVH's names of the channels of `order`, e.g. `Zrotation Xrotation Yrotation`.
/// `None` for a glam order BVH cannot write (extrinsic, or turning about one axis twice).
pub fn rotation_channels(order: EulerRot) -> Option<&'static str> {
    match order {
        EulerRot::ZXY => Some("Zrotation Xrotation Yrotation"),
        EulerRot::ZYX => Some("Zrotation Yrotation Xrotation"),
        EulerRot::YXZ => Some("Yrotation Xrotation Zrotation"),
        EulerRot::YZX => Some("Yrotation Zrotation Xrotation"),
        EulerRot::XYZ => Some("Xrotation Yrotation Zrotation"),
        EulerRot::XZY => Some("Xrotation Zrotation Yrotation"),
        _ => None,
    }
}

/// Euler angles of `q` in `order` (one of [`ROTATION_ORDERS`]), radians in the order the channels are written,
/// chosen of the two equivalent triples and their 2π shifts as the one nearest `previous`, so a track never jumps by
/// 360° (or flips to the other solution) between frames. In f64: near the middle angle's ±90° (rigs with a bone
/// turned a quarter about X, like CC_Base's facial bones in Z X Y) an f32 decomposition is off by a few milliradians.
pub fn euler_near(q: Quat, order: EulerRot, previous: Option<[f64; 3]>) -> [f64; 3] {
    use std::f64::consts::{PI, TAU};
    let (a, b, c) = q.as_dquat().normalize().to_euler(order);
    let Some(prev) = previous else { return [a, b, c] };
    let near = |a: f64, p: f64| a + ((p - a) / TAU).round() * TAU;
    // For any three distinct axes, (a + π, π − b, c + π) is the same rotation.
    [[a, b, c], [a + PI, PI - b, c + PI]]
        .into_iter()
        .map(|e| [near(e[0], prev[0]), near(e[1], prev[1]), near(e[2], prev[2])])
        .min_by(|x, y| {
            let d = |e: &[f64; 3]| (0..3).map(|i| (e[i] - prev[i]).abs()).sum::<f64>();
            d(x).total_cmp(&d(y))
        })
        .unwrap_or([a, b, c])
}

/// The BVH text of a walk: hierarchy with the skeleton's offsets and end sites, rotation channels on every joint in
/// the order [`rotation_orders`] picks, positions on the translating ones, lengths in `units`.
pub fn bvh_text(walk: &SkeletonWalk, units: BvhUnits) -> String {
    let s = &walk.skeleton;
    let k = units.per_metre();
    let kids: Vec<Vec<usize>> =
        (0..s.joint_count()).map(|j| (0..s.joint_count()).filter(|&c| s.parents[c] == Some(j)).collect()).collect();
    let mut out = String::from("HIERARCHY\n");
    // Channel values follow the hierarchy's depth-first order, as written.
    let mut order = Vec::new();
    let orders = rotation_orders(walk);
    struct Writer<'a> {
        walk: &'a SkeletonWalk,
        kids: &'a [Vec<usize>],
        orders: &'a [EulerRot],
        per_metre: f32,
    }
    fn write_joint(out: &mut String, w: &Writer, j: usize, depth: usize) {
        let (walk, k) = (w.walk, w.per_metre);
        let s = &walk.skeleton;
        let pad = "  ".repeat(depth);
        let kind = if s.parents[j].is_none() { "ROOT" } else { "JOINT" };
        // A root's position channels add to its OFFSET when read, so the root's whole translation goes in them.
        let o = if s.parents[j].is_none() { Vec3::ZERO } else { s.rest_translations[j] * k };
        let _ = writeln!(out, "{pad}{kind} {}\n{pad}{{\n{pad}  OFFSET {:.6} {:.6} {:.6}", s.names[j], o.x, o.y, o.z);
        // Every order rotation_orders picks is one of ROTATION_ORDERS, which BVH can write.
        let rotation = rotation_channels(w.orders[j]).unwrap_or("Zrotation Xrotation Yrotation");
        let channels = if walk.translating.contains(&j) {
            format!("6 Xposition Yposition Zposition {rotation}")
        } else {
            format!("3 {rotation}")
        };
        let _ = writeln!(out, "{pad}  CHANNELS {channels}");
        for &c in &w.kids[j] {
            write_joint(out, w, c, depth + 1);
        }
        if w.kids[j].is_empty() {
            let e = s.end_sites[j].unwrap_or(Vec3::ZERO) * k;
            let _ = writeln!(
                out,
                "{pad}  End Site\n{pad}  {{\n{pad}    OFFSET {:.6} {:.6} {:.6}\n{pad}  }}",
                e.x, e.y, e.z
            );
        }
        let _ = writeln!(out, "{pad}}}");
    }
    fn visit(j: usize, kids: &[Vec<usize>], order: &mut Vec<usize>) {
        order.push(j);
        for &c in &kids[j] {
            visit(c, kids, order);
        }
    }
    let writer = Writer { walk, kids: &kids, orders: &orders, per_metre: k };
    for root in (0..s.joint_count()).filter(|&j| s.parents[j].is_none()) {
        write_joint(&mut out, &writer, root, 0);
        visit(root, &kids, &mut order);
    }
    let _ = writeln!(out, "MOTION\nFrames: {}\nFrame Time: {:.8}", walk.rotations.len(), 1.0 / walk.fps);
    let slot: Vec<Option<usize>> =
        (0..s.joint_count()).map(|j| walk.translating.iter().position(|&t| t == j)).collect();
    let mut previous: Vec<Option<[f64; 3]>> = vec![None; s.joint_count()];
    for (rot, tr) in walk.rotations.iter().zip(&walk.translations) {
        let mut line = String::new();
        for &j in &order {
            if let Some(i) = slot[j] {
                let p = tr[i] * k;
                let _ = write!(line, "{:.6} {:.6} {:.6} ", p.x, p.y, p.z);
            }
            let e = euler_near(rot[j], orders[j], previous[j]);
            previous[j] = Some(e);
            let _ = write!(line, "{:.5} {:.5} {:.5} ", e[0].to_degrees(), e[1].to_degrees(), e[2].to_degrees());
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}

/// Writes the walk as BVH (atomically).
pub fn write_bvh(walk: &SkeletonWalk, units: BvhUnits, file: &Path) -> Result<(), Error> {
    Ok(write_atomically(file, bvh_text(walk, units).as_bytes())?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn euler_triples_are_the_rotation_and_stay_near_the_previous_frame() {
        for order in ROTATION_ORDERS {
            let mut previous = None;
            let mut last = [0.0f64; 3];
            // A full turn and a half about a tilted axis: the raw decomposition wraps and flips along the way. A wrap
            // or a flip jumps by well over 20°; orders whose middle axis is Y pass within a few degrees of their lock
            // and turn up to 6° in a frame there.
            for i in 0..=540 {
                let q = Quat::from_axis_angle(Vec3::new(0.3, 1.0, 0.2).normalize(), (i as f32).to_radians());
                let e = euler_near(q, order, previous);
                let back = Quat::from_euler(order, e[0] as f32, e[1] as f32, e[2] as f32);
                assert!(back.dot(q).abs() > 1.0 - 1e-5, "{order:?} frame {i}: {e:?} is not the rotation");
                if previous.is_some() {
                    let jump = (0..3).map(|k| (e[k] - last[k]).abs()).fold(0.0, f64::max);
                    assert!(jump < 20f64.to_radians(), "{order:?} frame {i}: jump of {:.1}°", jump.to_degrees());
                }
                previous = Some(e);
                last = e;
            }
            assert!(last.iter().any(|a| a.abs() > 3.0), "{order:?}: unwrapped past ±180°");
        }
    }

    #[test]
    fn a_joint_near_gimbal_lock_in_z_x_y_is_written_in_an_order_away_from_it() {
        // Joint 0 swings about Y while bent 89° about X (a CC_Base calf: Z X Y's middle angle at −89°); joint 1 bends
        // a little and stays in Z X Y.
        let frames: Vec<Vec<Quat>> = (0..60)
            .map(|f| {
                let swing = (f as f32 * 0.1).sin() * 0.3;
                vec![
                    Quat::from_rotation_x(-89f32.to_radians()) * Quat::from_rotation_z(swing),
                    Quat::from_rotation_y(swing) * Quat::from_rotation_x(0.4),
                ]
            })
            .collect();
        let walk = SkeletonWalk {
            skeleton: Skeleton {
                names: vec!["a".into(), "b".into()],
                parents: vec![None, Some(0)],
                rest_translations: vec![Vec3::ZERO, Vec3::Y],
                end_sites: vec![None, None],
            },
            translating: vec![0],
            fps: 30.0,
            translations: vec![vec![Vec3::ZERO]; frames.len()],
            rotations: frames,
        };
        let orders = rotation_orders(&walk);
        assert_eq!(orders[1], EulerRot::ZXY);
        assert_ne!(orders[0], EulerRot::ZXY);
        let text = bvh_text(&walk, BvhUnits::M);
        assert!(text.contains(&format!(
            "CHANNELS 6 Xposition Yposition Zposition {}",
            rotation_channels(orders[0]).expect("a BVH order")
        )));
        assert!(text.contains("CHANNELS 3 Zrotation Xrotation Yrotation"));
        // In its order the joint's channels move as smoothly as the joint (under 2° a frame); in Z X Y they would not.
        let steepest = |order: EulerRot| {
            let mut previous = None;
            let mut steepest = 0.0f64;
            for r in &walk.rotations {
                let e = euler_near(r[0], order, previous);
                if let Some(p) = previous {
                    steepest = steepest.max((0..3).map(|k| (e[k] - p[k]).abs()).fold(0.0, f64::max));
                }
                previous = Some(e);
            }
            steepest.to_degrees()
        };
        assert!(steepest(orders[0]) < 2.0, "{:.1}° a frame in {:?}", steepest(orders[0]), orders[0]);
        assert!(steepest(EulerRot::ZXY) > 10.0, "Z X Y: {:.1}° a frame", steepest(EulerRot::ZXY));
    }

    #[test]
    fn every_order_picked_is_one_bvh_writes() {
        assert!(ROTATION_ORDERS.iter().all(|&o| rotation_channels(o).is_some()));
        assert_eq!(rotation_channels(EulerRot::ZXYEx), None);
    }

    #[test]
    fn units_parse() {
        assert_eq!("cm".parse::<BvhUnits>(), Ok(BvhUnits::Cm));
        assert!("inch".parse::<BvhUnits>().unwrap_err().contains("expected m or cm"));
    }
}
