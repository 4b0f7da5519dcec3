//! How good a stitched walk is: foot skating, seam smoothness, path following and floor penetration.

use glam::Vec3;
use serde::Serialize;

use crate::planning::path::Path;
use crate::walk::character::Character;
use crate::walk::stitch::{Walk, node_track};

/// Height above its rest height under which a foot counts as touching, for the height-weighted sliding measure, m.
const SLIDE_HEIGHT_M: f32 = 0.025;

/// A stitched walk's scores.
///
/// A score that cannot be measured on a walk is NaN (`null` in JSON, "not measured" in reports), never 0: skating
/// with no planted frame, a seam ratio with no seam. [`crate::walk::stitch::stitch`] refuses a walk whose feet are
/// never planted, so a skate of 0 always means feet held still.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WalkMetrics {
    /// Output frames.
    pub frames: usize,
    /// Duration, s.
    pub duration_s: f32,
    /// Mean horizontal ankle motion while planted, mm per output frame; NaN where no foot is ever planted.
    pub foot_skate_mm_per_frame: f32,
    /// Height-weighted sliding: horizontal foot speed weighted by `2 - 2^(h/H)` for heights `h` under `H` = 2.5 cm,
    /// averaged over frames and both feet, mm per frame (the measure of the motion-synthesis literature). The foot is
    /// its skin's lowest vertex (its own motion and height above the floor), or without a mesh the ankle (its motion
    /// and height above its standing height).
    pub foot_slide_mm_per_frame: f32,
    /// Largest joint jump at a seam over the median per-frame motion of the busiest joint; NaN for a walk of one step.
    pub max_seam_jump_ratio: f32,
    /// Mean ground distance of the hips to the path at the same time, m.
    pub mean_path_error_m: f32,
    /// Deepest an ankle or toe goes below its rest height above the floor, mm.
    pub feet_below_floor_mm: f32,
    /// Deepest the skin goes below the floor (the rest pose's lowest vertex), mm: what the joints do not show, a toe's
    /// or heel's mesh beyond its joint; NaN for a character without a mesh.
    pub skin_below_floor_mm: f32,
}

/// Scores `walk` on `character` against `path`.
pub fn measure_walk(walk: &Walk, character: &Character, path: &Path) -> WalkMetrics {
    let frames = walk.poses.len();
    let worlds: Vec<Vec<glam::Mat4>> =
        walk.poses.iter().map(|p| character.world_from_nodes(p, walk.world_from_model)).collect();
    let pos = |k: usize, node: usize| worlds[k][node].w_axis.truncate();
    let flat = |v: Vec3| Vec3::new(v.x, 0.0, v.z);
    // Skating inside planted spans.
    let (mut skate, mut skate_n) = (0.0f64, 0usize);
    let (mut slide, mut slide_n) = (0.0f64, 0usize);
    let skin = skin_floor(walk, character);
    let mut below = 0.0f32;
    for s in 0..2 {
        let ankle = walk.legs[s][2];
        for span in &walk.planted[s] {
            for k in span.start + 1..span.end {
                skate += flat(pos(k, ankle) - pos(k - 1, ankle)).length() as f64;
                skate_n += 1;
            }
        }
        let rest_ankle = walk.ankle_height_m[s];
        let toe_rest = walk.toes[s].map(|t| {
            let rest = character.world_from_nodes(&character.rest_pose(), walk.world_from_model);
            rest[t].w_axis.y
        });
        for k in 1..frames {
            let a = pos(k, ankle);
            // Where the foot has skin, its lowest vertex, how high and how far it moved (an ankle stands higher
            // where its foot is pitched on heel or ball, and swings on while the ball stays put); else the ankle over
            // its standing height.
            let (h, moved) =
                skin.as_ref().map_or((a.y - rest_ankle, flat(a - pos(k - 1, ankle)).length()), |skin| skin.soles[s][k]);
            let weight = (2.0 - 2f32.powf(h.max(0.0) / SLIDE_HEIGHT_M)).clamp(0.0, 1.0);
            slide += (moved * weight) as f64;
            slide_n += 1;
            below = below.max(rest_ankle - a.y);
            if let (Some(t), Some(tr)) = (walk.toes[s], toe_rest) {
                below = below.max(tr - pos(k, t).y);
            }
        }
    }
    // Seams: the biggest joint move at a seam frame against the median of each frame's biggest move.
    let moves: Vec<f32> = (1..frames)
        .map(|k| character.joints.iter().map(|&j| pos(k, j).distance(pos(k - 1, j))).fold(0.0, f32::max))
        .collect();
    let mut sorted = moves.clone();
    sorted.sort_by(f32::total_cmp);
    let median = sorted.get(sorted.len() / 2).copied().unwrap_or(0.0).max(1e-6);
    let seam_max = walk.seams.iter().filter_map(|&k| moves.get(k.wrapping_sub(1))).copied().fold(0.0, f32::max);
    let hips = hips_track(walk, character);
    // A walk that goes on past the path's end is measured up to it, as its plan is.
    let until_s = if path.constraints().ends_under_way { path.end_s() + 1e-4 } else { f32::INFINITY };
    let on_path: Vec<f32> = hips
        .iter()
        .enumerate()
        .map(|(k, h)| (walk.start_s + k as f32 / walk.fps, h))
        .take_while(|(t, _)| *t <= until_s)
        .map(|(t, h)| glam::Vec2::new(h.x, h.z).distance(path.at(t).position))
        .collect();
    let path_error = on_path.iter().sum::<f32>() / on_path.len().max(1) as f32;
    WalkMetrics {
        frames,
        duration_s: walk.duration_s(),
        foot_skate_mm_per_frame: if skate_n > 0 { (1e3 * skate / skate_n as f64) as f32 } else { f32::NAN },
        foot_slide_mm_per_frame: if slide_n > 0 { (1e3 * slide / slide_n as f64) as f32 } else { f32::NAN },
        max_seam_jump_ratio: if walk.seams.is_empty() { f32::NAN } else { seam_max / median },
        mean_path_error_m: path_error,
        feet_below_floor_mm: 1e3 * below.max(0.0),
        skin_below_floor_mm: skin
            .as_ref()
            .map_or(f32::NAN, |skin| 1e3 * (-skin.lowest.iter().copied().fold(f32::INFINITY, f32::min)).max(0.0)),
    }
}

/// What the skin says about the feet, per frame: the deepest vertex anywhere, and per side the foot's lowest vertex
/// (of those carried at least half by the foot and the joints below it), with its height above the floor, m, and how
/// far that same vertex moved on the ground since the frame before, m. A foot rolling heel to toe touches the floor
/// with one vertex after another, each still while it touches, so the lowest vertex's own motion is the slide; the
/// ankle's is not (it swings forward while the ball stays put). `None` without a mesh.
struct SkinFloor {
    lowest: Vec<f32>,
    soles: [Vec<(f32, f32)>; 2],
}

fn skin_floor(walk: &Walk, character: &Character) -> Option<SkinFloor> {
    if character.meshes.iter().all(|m| m.positions.is_empty()) {
        return None;
    }
    let below = |foot: usize| {
        let mut carried = vec![false; character.nodes.len()];
        carried[foot] = true;
        for (j, node) in character.nodes.iter().enumerate() {
            if node.parent.is_some_and(|p| carried[p]) {
                carried[j] = true;
            }
        }
        carried
    };
    let chains = [below(walk.legs[0][2]), below(walk.legs[1][2])];
    // Per mesh and vertex, the foot that carries it, if one does.
    let side_of: Vec<Vec<Option<usize>>> = character
        .meshes
        .iter()
        .map(|mesh| {
            mesh.joints
                .iter()
                .zip(&mesh.weights)
                .map(|(joints, weights)| {
                    (0..2).find(|&s| {
                        let on: f32 = joints
                            .iter()
                            .zip(weights)
                            .filter(|&(&j, _)| character.joints.get(j as usize).is_some_and(|&n| chains[s][n]))
                            .map(|(_, &w)| w)
                            .sum();
                        on >= 0.5
                    })
                })
                .collect()
        })
        .collect();
    let mut out = SkinFloor { lowest: Vec::new(), soles: [Vec::new(), Vec::new()] };
    let mut previous: Vec<Vec<Vec3>> = Vec::new();
    for pose in &walk.poses {
        let skinned: Vec<Vec<Vec3>> = character
            .instances(pose, walk.world_from_model)
            .iter()
            .map(|instance| instance.skinned_positions().collect())
            .collect();
        out.lowest.push(skinned.iter().flatten().map(|p| p.y).fold(f32::INFINITY, f32::min));
        for s in 0..2 {
            // (mesh, vertex) of the side's lowest vertex.
            let sole = skinned
                .iter()
                .zip(&side_of)
                .enumerate()
                .flat_map(|(m, (points, sides))| {
                    points
                        .iter()
                        .zip(sides)
                        .enumerate()
                        .filter(move |(_, (_, side))| **side == Some(s))
                        .map(move |(v, (p, _))| (m, v, *p))
                })
                .min_by(|a, b| a.2.y.total_cmp(&b.2.y));
            let entry = sole.map_or((f32::INFINITY, 0.0), |(m, v, p)| {
                let moved = previous
                    .get(m)
                    .and_then(|points| points.get(v))
                    .map_or(0.0, |q| glam::Vec2::new(p.x - q.x, p.z - q.z).length());
                (p.y, moved)
            });
            out.soles[s].push(entry);
        }
        previous = skinned;
    }
    Some(out)
}

/// The hips (the legs' common parent) per frame.
fn hips_track(walk: &Walk, character: &Character) -> Vec<Vec3> {
    let l = walk.legs[0][0];
    let hips = character.nodes[l].parent.unwrap_or(l);
    node_track(walk, character, hips)
}
