//! How good a stitched walk is: foot skating, seam smoothness, path following and floor penetration.

use glam::Vec3;
use rayon::prelude::*;
use serde::Serialize;

use crate::planning::path::Path;
use crate::walk::character::Character;
use crate::walk::{Walk, node_track};

/// Height above its rest height under which a foot counts as touching, for the height-weighted sliding measure, m.
const SLIDE_HEIGHT_M: f32 = 0.025;

/// A stitched walk's scores.
///
/// A score that cannot be measured on a walk is NaN (`null` in JSON, "not measured" in reports), never 0: skating
/// with no planted frame, a seam ratio with no seam, the feet's scores where the foot joints are not what is seen
/// (`not_measured` says why). [`crate::walk::stitch::stitch`] refuses a walk whose feet are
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
    /// Deepest the feet's skin goes below the floor (the rest pose's lowest vertex), mm: what the joints do not show,
    /// a toe's or heel's mesh beyond its joint; NaN for a character without skin on its feet.
    pub skin_below_floor_mm: f32,
    /// Why the feet's scores (skate, sliding, below floor, skin below floor) are NaN where they are: a foot joint that
    /// travels less than a tenth as far as the hips (it is not the joint the foot's mesh follows), or one that carries
    /// none of the character's mesh. Empty where they were measured.
    pub not_measured: Vec<String>,
}

/// Scores `walk` on `character` against `path`.
pub fn measure_walk(walk: &Walk, character: &Character, path: &Path) -> WalkMetrics {
    let frames = walk.poses.len();
    let worlds: Vec<Vec<glam::Mat4>> =
        walk.poses.par_iter().map(|p| character.world_from_nodes(p, walk.world_from_model)).collect();
    let pos = |k: usize, node: usize| worlds[k][node].w_axis.truncate();
    let flat = |v: Vec3| Vec3::new(v.x, 0.0, v.z);
    // Skating inside planted spans.
    let (mut skate, mut skate_n) = (0.0f64, 0usize);
    let (mut slide, mut slide_n) = (0.0f64, 0usize);
    let soles = soles(walk, character, &worlds);
    let mut below = 0.0f32;
    for (s, sole) in soles.iter().enumerate() {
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
                sole.as_ref().map_or((a.y - rest_ankle, flat(a - pos(k - 1, ankle)).length()), |sole| sole[k]);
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
        .into_par_iter()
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
    let not_measured = unseen_feet(walk, character, &soles);
    let seen = |v: f32| if not_measured.is_empty() { v } else { f32::NAN };
    WalkMetrics {
        frames,
        duration_s: walk.duration_s(),
        foot_skate_mm_per_frame: seen(if skate_n > 0 { (1e3 * skate / skate_n as f64) as f32 } else { f32::NAN }),
        foot_slide_mm_per_frame: seen(if slide_n > 0 { (1e3 * slide / slide_n as f64) as f32 } else { f32::NAN }),
        max_seam_jump_ratio: if walk.seams.is_empty() { f32::NAN } else { seam_max / median },
        mean_path_error_m: path_error,
        feet_below_floor_mm: seen(1e3 * below.max(0.0)),
        skin_below_floor_mm: seen(if soles.iter().all(Option::is_none) {
            f32::NAN
        } else {
            1e3 * (-soles.iter().flatten().flatten().map(|(h, _)| *h).fold(f32::INFINITY, f32::min)).max(0.0)
        }),
        not_measured,
    }
}

/// Why the feet's scores would not measure what is seen: a foot joint that does not travel with the hips, or one that
/// carries none of the mesh of a character that has one.
fn unseen_feet(walk: &Walk, character: &Character, soles: &[Option<Vec<(f32, f32)>>; 2]) -> Vec<String> {
    let foot = |s: usize| format!("the {} foot '{}'", ["left", "right"][s], character.node_label(walk.legs[s][2]));
    let mut out: Vec<String> = crate::walk::travel::idle_feet(walk, character)
        .into_iter()
        .map(|(s, foot_m, hips_m)| format!("{} travels {foot_m:.2} m while the hips travel {hips_m:.2} m", foot(s)))
        .collect();
    if !character.meshes.is_empty() {
        out.extend((0..2).filter(|&s| soles[s].is_none()).map(|s| format!("{} carries none of the mesh", foot(s))));
    }
    out
}

/// What the feet's skin does, per frame and side: the foot's lowest vertex (of those carried at least half by the
/// foot and the joints below it), its height above the floor, m, and how far that same vertex moved on the ground
/// since the frame before, m. A foot rolling heel to toe touches the floor with one vertex after another, each still
/// while it touches, so the lowest vertex's own motion is the slide; the ankle's is not (it swings forward while the
/// ball stays put). Only the feet's vertices are skinned, the frames in parallel (each frame's lowest vertex skinned
/// again where it was a frame before); `worlds` are the walk's world matrices per frame. `None` for a side without
/// such vertices.
fn soles(walk: &Walk, character: &Character, worlds: &[Vec<glam::Mat4>]) -> [Option<Vec<(f32, f32)>>; 2] {
    let mut out = [None, None];
    for (s, slot) in out.iter_mut().enumerate() {
        let chain = character.node_and_below(walk.legs[s][2]);
        // Every mesh's vertices the foot carries, with their joints and weights.
        let carried: Vec<(Vec3, [u32; 4], [f32; 4])> = character
            .meshes
            .iter()
            .flat_map(|mesh| mesh.positions.iter().zip(mesh.joints.iter().zip(&mesh.weights)))
            .filter(|(_, (joints, weights))| character.weight_on(joints, weights, &chain) >= 0.5)
            .map(|(p, (j, w))| (Vec3::from(*p), *j, *w))
            .collect();
        if carried.is_empty() {
            continue;
        }
        // Joint `j`'s skinning matrix in frame `world`, and a vertex where such matrices put it, as the shader skins it.
        let skinning =
            |world: &[glam::Mat4], j: usize| Some(world[*character.joints.get(j)?] * *character.inverse_bind.get(j)?);
        fn skin(
            matrix: impl Fn(usize) -> Option<glam::Mat4>,
            (p, joints, weights): &(Vec3, [u32; 4], [f32; 4]),
        ) -> Vec3 {
            joints
                .iter()
                .zip(weights)
                .filter_map(|(&j, &w)| matrix(j as usize).map(|m| m.transform_point3(*p) * w))
                .sum()
        }
        let track = (0..walk.poses.len())
            .into_par_iter()
            .map(|k| {
                // Every joint's matrix once for the frame's many vertices; the frame before's only for its lowest.
                let now: Vec<glam::Mat4> = (0..character.joints.len()).map_while(|j| skinning(&worlds[k], j)).collect();
                let now = |j: usize| now.get(j).copied();
                let lowest = carried.iter().map(|v| skin(now, v)).enumerate().min_by(|a, b| a.1.y.total_cmp(&b.1.y));
                lowest.map_or((f32::INFINITY, 0.0), |(v, p): (usize, Vec3)| {
                    let moved = k.checked_sub(1).map_or(0.0, |before| {
                        let q = skin(|j| skinning(&worlds[before], j), &carried[v]);
                        glam::Vec2::new(p.x - q.x, p.z - q.z).length()
                    });
                    (p.y, moved)
                })
            })
            .collect();
        *slot = Some(track);
    }
    out
}

/// The hips (the legs' common parent) per frame.
fn hips_track(walk: &Walk, character: &Character) -> Vec<Vec3> {
    node_track(walk, character, crate::walk::travel::hips_node(walk, character))
}
