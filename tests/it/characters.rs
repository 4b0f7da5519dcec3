//! The bundled glTF rigs load with their skins, meshes and animations; skinning the rest pose gives a standing
//! figure (broken files: tests/it/bad_characters.rs).

use std::path::PathBuf;

use footfall::walk::character::{Character, Warning};
use glam::{Mat4, Vec3};

fn asset(rel: &str) -> PathBuf {
    crate::common::character_file(rel)
}

/// Height range of the skinned mesh in `pose`, m.
fn skinned_heights(c: &Character, time_s: Option<f32>) -> (f32, f32) {
    let pose = match time_s {
        Some(t) => c.animated_pose(0, t),
        None => c.rest_pose(),
    };
    let mut range = (f32::INFINITY, f32::NEG_INFINITY);
    for inst in c.instances(&pose, Mat4::IDENTITY) {
        for ((p, j), w) in inst.mesh.positions.iter().zip(&inst.mesh.joints).zip(&inst.mesh.weights) {
            let v: Vec3 =
                (0..4).map(|k| inst.joint_matrices[j[k] as usize].transform_point3(Vec3::from(*p)) * w[k]).sum();
            range = (range.0.min(v.y), range.1.max(v.y));
        }
    }
    range
}

#[test]
fn cesium_man_loads_whole() {
    let c = Character::load(&asset("CesiumMan.glb")).expect("loads");
    assert_eq!(c.joints.len(), 19);
    assert_eq!(c.meshes.len(), 1);
    let mesh = &c.meshes[0];
    assert_eq!(mesh.positions.len(), 3273);
    assert_eq!(mesh.indices.len(), 3 * 4672);
    let texture = mesh.texture.as_ref().expect("base colour texture");
    assert_eq!((texture.width, texture.height), (1024, 1024));
    assert_eq!(c.animations.len(), 1);
    assert!((c.animations[0].duration_s - 2.0).abs() < 0.05);
    // Weights were normalised on load.
    assert!(mesh.weights.iter().all(|w| (w.iter().sum::<f32>() - 1.0).abs() < 1e-4));
    // Skinned at rest it stands on the floor, about 1.5 m tall, and walking keeps it within a hand of that.
    let (low, high) = skinned_heights(&c, None);
    assert!(low.abs() < 0.01 && (1.3..1.8).contains(&high), "rest {low}..{high}");
    let (low, high) = skinned_heights(&c, Some(0.7));
    assert!(low > -0.05 && low < 0.1 && (1.3..1.9).contains(&high), "walking {low}..{high}");
    // Left-named joints are on its +x side, so it faces +z, glTF's forward.
    assert!((c.rest_facing_yaw() - (-std::f32::consts::FRAC_PI_2)).abs() < 0.1, "{}", c.rest_facing_yaw());
}

#[test]
fn rigged_figure_plays_its_split_clip_as_one() {
    let c = Character::load(&asset("RiggedFigure/RiggedFigure.gltf")).expect("loads");
    assert_eq!(c.joints.len(), 19);
    assert_eq!(c.animations.len(), 1, "19 one-node animations merged");
    assert_eq!(c.animations[0].channels.len(), 57);
    let rest = c.world_from_nodes(&c.rest_pose(), Mat4::IDENTITY);
    let moved = c.world_from_nodes(&c.animated_pose(0, 0.6), Mat4::IDENTITY);
    let most = c.joints.iter().map(|&j| rest[j].w_axis.distance(moved[j].w_axis)).fold(0.0, f32::max);
    assert!(most > 0.05, "the clip moves its joints ({most} m)");
    // 31 of its vertices have lost influences (weights summing to as little as 0.2): renormalised, said once.
    assert_eq!(c.warnings.len(), 1, "{:?}", c.warnings);
    assert!(
        matches!(&c.warnings[..], [Warning::WeightsRenormalised { off: 31, vertices: 370, .. }]),
        "{:?}",
        c.warnings
    );
}

#[test]
fn rigged_simple_loads() {
    let c = Character::load(&asset("RiggedSimple/RiggedSimple.gltf")).expect("loads");
    assert_eq!(c.joints.len(), 2);
    assert_eq!(c.meshes[0].texture, None);
}
