//! Meshes hung rigidly on a skeleton's nodes: a node with a mesh and no skin, below a joint, moves with that node's
//! world transform. That is how Blender exports "parent to bone", and how many low-poly, mechanical and kit-bashed
//! characters are built (a robot's 15 limb and head meshes, each a child of its bone, beside four skinned hands).
//! Each is loaded as a skin of one joint, its own node, with an identity inverse bind (its vertices are in that
//! node's space), so drawing, framing, the CPU skinning the metrics and foot locks use, and the export all treat
//! rigid and skinned meshes alike.

use std::collections::HashSet;
use std::path::Path;

use super::CharacterError;
use super::warnings::Warnings;

/// The rigid parts of a glTF document: each mesh node without a skin that hangs on the skeleton (is a skin's joint or
/// below one; in a file without skins, any mesh node with a parent), with its mesh, as (glTF node index, mesh).
/// Mesh nodes off the skeleton (a prop or a ground plane at the scene's root) are not drawn, and said so.
/// `parent` is each glTF node's parent and `skin_joints` the skins' joints, both as glTF node indices.
pub(super) fn parts<'a>(
    path: &Path,
    doc: &'a gltf::Document,
    parent: &[Option<usize>],
    skin_joints: &[usize],
    warnings: &mut Warnings,
) -> Result<Vec<(usize, gltf::Mesh<'a>)>, CharacterError> {
    let joints: HashSet<usize> = skin_joints.iter().copied().collect();
    let skinned = doc.skins().next().is_some();
    let on_skeleton = |node: usize| {
        if !skinned {
            return parent[node].is_some();
        }
        let mut at = Some(node);
        while let Some(n) = at {
            if joints.contains(&n) {
                return true;
            }
            at = parent[n];
        }
        false
    };
    let mut parts = Vec::new();
    for node in doc.nodes().filter(|n| n.skin().is_none()) {
        let Some(mesh) = node.mesh() else { continue };
        if on_skeleton(node.index()) {
            parts.push((node.index(), mesh));
        } else {
            warnings.off_skeleton(node.name().map_or_else(|| format!("node {}", node.index()), str::to_string));
        }
    }
    // Without a skin, meshes on a single node are a statue, not a figure whose limbs move.
    let carriers: HashSet<Option<usize>> = parts.iter().map(|(n, _)| parent[*n]).collect();
    if !skinned && carriers.len() < 2 {
        return Err(CharacterError {
            path: path.into(),
            message: "has no skin: footfall needs a rigged character (a skinned mesh with JOINTS_0 and WEIGHTS_0, \
                      or meshes hung on the bones of a skeleton)"
                .into(),
        });
    }
    Ok(parts)
}
