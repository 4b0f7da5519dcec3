//! Prints what footfall reads from a glTF character: nodes, joints, meshes, animations and warnings.
//!
//! `cargo run --example character -- assets/characters/CesiumMan.glb`

use std::path::PathBuf;

use footfall::walk::character::Character;

fn main() -> anyhow::Result<()> {
    let path: PathBuf = std::env::args().nth(1).unwrap_or_else(|| "assets/characters/CesiumMan.glb".into()).into();
    let c = Character::load(&path)?;
    println!("{}: {} nodes, {} joints, {} meshes", path.display(), c.nodes.len(), c.joints.len(), c.meshes.len());
    for m in &c.meshes {
        println!(
            "  mesh {}: {} vertices, {} triangles, colour {:?}, texture {:?}",
            m.id,
            m.positions.len(),
            m.indices.len() / 3,
            m.base_color,
            m.texture.as_ref().map(|t| (t.width, t.height))
        );
    }
    for a in &c.animations {
        println!("  animation '{}': {:.2} s, {} channels", a.name, a.duration_s, a.channels.len());
    }
    let names: Vec<&str> = c.joints.iter().map(|&j| c.nodes[j].name.as_str()).collect();
    println!("  joints: {}", names.join(", "));
    println!("  rest floor {:.3} m, faces yaw {:.0} deg", c.rest_floor_m(), c.rest_facing_yaw().to_degrees());
    let pose = c.animated_pose(0, 0.5);
    let world = c.world_from_nodes(&pose, glam::Mat4::IDENTITY);
    let ys: Vec<f32> = c.joints.iter().map(|&j| world[j].w_axis.y).collect();
    println!(
        "  joint heights at 0.5 s: {:.2}..{:.2} m",
        ys.iter().cloned().fold(f32::INFINITY, f32::min),
        ys.iter().cloned().fold(f32::NEG_INFINITY, f32::max)
    );
    for w in &c.warnings {
        println!("  warning: {w}");
    }
    Ok(())
}
