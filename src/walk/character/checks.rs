//! The numbers a walk reads from a character, checked on load. Before these checks a NaN in an inverse bind matrix
//! drew the character as scattered fragments while `walk --json` reported nothing wrong, and all-zero skin weights
//! bound the mesh to its first joint without a word. A failing check names the mesh, accessor, joint or node and the
//! first bad element; weights that sum to something other than 1 are renormalised (by the loader) with one warning.
//!
//! What is read: every node's transform; each skin's inverse bind matrices; and of each triangle primitive a skin
//! draws, POSITION, NORMAL, every TEXCOORD set, JOINTS_0 and WEIGHTS_0. Integer attributes are finite by nature and
//! so are only range-checked (joints); the character's own animations are not checked, as no walk plays them.

use std::collections::HashSet;
use std::path::Path;

use glam::{DMat3, Mat4};
use gltf::accessor::{Accessor, DataType, Item, Iter};

use super::CharacterError;
use super::warnings::{Warning, Warnings};

/// How far from 1 a vertex's weights may sum before the warning: exporters' float weights sum to 1 within 1e-6
/// (CesiumMan, RiggedSimple), and 8-bit normalised ones within 4 × 0.5 / 255 = 0.008.
const WEIGHT_SUM_TOLERANCE: f32 = 0.01;
/// A vertex whose weights sum to no more than this has none; the loader could only bind it to an arbitrary joint.
const NO_WEIGHT: f32 = 1e-6;
/// Least |det| of an inverse bind matrix's 3×3 part over the product of its column lengths: 1 for any rotation and
/// scale, 0 for a matrix that flattens space (its inverse is infinite), so the test does not depend on units.
const MIN_RELATIVE_DETERMINANT: f64 = 1e-6;

fn fail(path: &Path, message: String) -> CharacterError {
    CharacterError { path: path.into(), message }
}

/// Checks the numbers of `doc` a walk uses; pushes onto `warnings` what the loader will repair.
pub(super) fn check(
    path: &Path,
    doc: &gltf::Document,
    buffers: &[gltf::buffer::Data],
    warnings: &mut Warnings,
) -> Result<(), CharacterError> {
    for node in doc.nodes() {
        check_node(path, &node)?;
    }
    for skin in doc.skins() {
        check_skin(path, &skin, buffers)?;
    }
    let mut off = OffWeights::default();
    let mut seen = HashSet::new();
    for node in doc.nodes() {
        // A mesh on a node without a skin is a rigid part: its positions, normals and UVs are read all the same.
        let (Some(mesh), skin) = (node.mesh(), node.skin()) else { continue };
        if !seen.insert((mesh.index(), skin.as_ref().map(|s| s.index()))) {
            continue;
        }
        for (k, prim) in mesh.primitives().enumerate() {
            if prim.mode() == gltf::mesh::Mode::Triangles {
                let what = format!("mesh '{}' primitive {k}", mesh.name().unwrap_or(""));
                check_primitive(path, &what, &prim, skin.as_ref(), buffers, &mut off)?;
            }
        }
    }
    if let Some((first, value)) = off.first {
        warnings.repaired(Warning::WeightsRenormalised { off: off.count, vertices: off.vertices, first, sum: value });
    }
    Ok(())
}

fn check_node(path: &Path, node: &gltf::Node) -> Result<(), CharacterError> {
    let (t, r, s) = node.transform().decomposed();
    let finite = t.iter().chain(&r).chain(&s).all(|v| v.is_finite());
    let rotation_length = r.iter().map(|v| v * v).sum::<f32>().sqrt();
    if finite && rotation_length > 1e-6 {
        return Ok(());
    }
    let name = node.name().unwrap_or("");
    let problem = if finite { "its rotation has zero length" } else { "it has a number that is not finite" };
    Err(fail(
        path,
        format!(
            "node {} '{name}': {problem} (translation {t:?}, rotation {r:?}, scale {s:?}); expected finite numbers \
             and a unit quaternion",
            node.index()
        ),
    ))
}

fn buffer_data<'s>(buffers: &'s [gltf::buffer::Data]) -> impl Clone + Fn(gltf::Buffer) -> Option<&'s [u8]> {
    |b| buffers.get(b.index()).map(|d| &d.0[..])
}

/// Where an accessor's elements reach past its buffer view (or the view past its buffer), what to say: the glTF
/// reader then finds no data, which the loader took for a missing attribute (or, for indices, for none).
fn overrun(accessor: &Accessor, buffers: &[gltf::buffer::Data]) -> Option<String> {
    // glTF asks at least one element, of an accessor and of a sparse patch; the gltf crate's reader takes one from
    // each count and multiplies it by the stride unchecked (fuzzing found both panicking with overflow checks on).
    let (count, size) = (accessor.count(), accessor.size());
    if count == 0 {
        return Some("has no elements (a count of 0)".into());
    }
    if let Some(sparse) = accessor.sparse() {
        let n = sparse.count();
        if n == 0 || n > count {
            return Some(format!("has a sparse patch of {n} elements, where a patch holds 1 to its {count}"));
        }
        let (indices, values) = (sparse.indices(), sparse.values());
        let patch = reach(&indices.view(), indices.offset(), indices.index_type().size(), n, buffers)
            .or_else(|| reach(&values.view(), values.offset(), size, n, buffers));
        if let Some(problem) = patch {
            return Some(format!("its sparse patch: {problem}"));
        }
        // Without a view of its own, the patch is over zeros.
        return accessor.view().and_then(|view| reach(&view, accessor.offset(), size, count, buffers));
    }
    let Some(view) = accessor.view() else { return Some("has no buffer view".into()) };
    reach(&view, accessor.offset(), size, count, buffers)
}

/// Where `count` elements of `size` bytes from `offset` in `view`, at its stride, reach past its end (or it past its
/// buffer's), what to say.
fn reach(
    view: &gltf::buffer::View,
    offset: usize,
    size: usize,
    count: usize,
    buffers: &[gltf::buffer::Data],
) -> Option<String> {
    let stride = view.stride().unwrap_or(size);
    let end = count
        .checked_sub(1)
        .and_then(|c| c.checked_mul(stride))
        .and_then(|b| b.checked_add(offset))
        .and_then(|b| b.checked_add(size));
    let buffer = buffers.get(view.buffer().index()).map_or(0, |d| d.0.len());
    if end.is_some_and(|e| e <= view.length()) && view.offset().checked_add(view.length()).is_some_and(|e| e <= buffer)
    {
        return None;
    }
    Some(format!(
        "its {count} elements reach past the end of buffer view {} ({} bytes from byte {} of a {buffer}-byte buffer)",
        view.index(),
        view.length(),
        view.offset()
    ))
}

/// The first element of a float accessor of `T` with a non-finite component, with its index; `None` for any other
/// accessor (integers are finite, and a mismatched type is the loader's to refuse).
fn first_non_finite<T: Item + Copy + AsRef<[f32]>>(
    accessor: &Accessor,
    buffers: &[gltf::buffer::Data],
    components: usize,
) -> Option<(usize, T)> {
    if accessor.data_type() != DataType::F32 || accessor.dimensions().multiplicity() != components {
        return None;
    }
    let mut items = Iter::<T>::new(accessor.clone(), buffer_data(buffers))?.enumerate();
    items.find(|(_, v)| v.as_ref().iter().any(|x| !x.is_finite()))
}

fn check_skin(path: &Path, skin: &gltf::Skin, buffers: &[gltf::buffer::Data]) -> Result<(), CharacterError> {
    if skin.joints().next().is_none() {
        return Err(fail(
            path,
            format!("skin {} has no joints; expected the joints its meshes are bound to", skin.index()),
        ));
    }
    let Some(accessor) = skin.inverse_bind_matrices() else { return Ok(()) };
    if let Some(problem) = overrun(&accessor, buffers) {
        let at = format!("skin {} inverse bind matrices (accessor {})", skin.index(), accessor.index());
        return Err(fail(path, format!("{at}: {problem}; expected one matrix per joint within it")));
    }
    if accessor.data_type() != DataType::F32 || accessor.dimensions() != gltf::accessor::Dimensions::Mat4 {
        return Ok(());
    }
    let Some(matrices) = Iter::<[[f32; 4]; 4]>::new(accessor.clone(), buffer_data(buffers)) else { return Ok(()) };
    let joints: Vec<gltf::Node> = skin.joints().collect();
    for (k, columns) in matrices.enumerate() {
        let joint = joints.get(k).map_or_else(
            || "no joint".to_string(),
            |j| format!("joint {k}, node {} '{}'", j.index(), j.name().unwrap_or("")),
        );
        let what = format!("skin {} inverse bind matrix {k} ({joint}; accessor {})", skin.index(), accessor.index());
        let values = columns.as_flattened();
        if let Some(e) = values.iter().position(|v| !v.is_finite()) {
            return Err(fail(
                path,
                format!(
                    "{what}: element {e} (column {}, row {}) is {}; expected finite numbers",
                    e / 4,
                    e % 4,
                    values[e]
                ),
            ));
        }
        let m = Mat4::from_cols_array_2d(&columns);
        let axes = [m.x_axis, m.y_axis, m.z_axis].map(|a| a.truncate().as_dvec3());
        let determinant = DMat3::from_cols(axes[0], axes[1], axes[2]).determinant();
        let lengths: f64 = axes.iter().map(|a| a.length()).product();
        // |det| never exceeds the product of the column lengths (Hadamard), so axes of no length fail this too, as
        // does a NaN.
        let invertible = determinant.abs() > MIN_RELATIVE_DETERMINANT * lengths;
        if !invertible {
            return Err(fail(
                path,
                format!(
                    "{what} is not invertible (the determinant of its 3×3 part is {determinant:.3e}); expected a joint's \
                     inverse bind transform"
                ),
            ));
        }
    }
    Ok(())
}

/// Vertices whose weights sum to something other than 1, over every primitive.
#[derive(Default)]
struct OffWeights {
    vertices: usize,
    count: usize,
    first: Option<(String, f32)>,
}

fn check_primitive(
    path: &Path,
    what: &str,
    prim: &gltf::Primitive,
    skin: Option<&gltf::Skin>,
    buffers: &[gltf::buffer::Data],
    off: &mut OffWeights,
) -> Result<(), CharacterError> {
    use gltf::Semantic;
    let name = |accessor: &Accessor, semantic: &Semantic| {
        format!("{what} {} (accessor {})", semantic.to_string(), accessor.index())
    };
    let read = prim.attributes().filter(|(semantic, _)| {
        matches!(
            semantic,
            Semantic::Positions
                | Semantic::Normals
                | Semantic::TexCoords(_)
                | Semantic::Joints(0)
                | Semantic::Weights(0)
        )
    });
    for (semantic, accessor) in read.chain(prim.indices().map(|a| (Semantic::Extras("indices".into()), a))) {
        if let Some(problem) = overrun(&accessor, buffers) {
            let at = match semantic {
                Semantic::Extras(_) => format!("{what} indices (accessor {})", accessor.index()),
                _ => name(&accessor, &semantic),
            };
            return Err(fail(path, format!("{at}: {problem}; expected its data within it")));
        }
        let bad = match semantic {
            Semantic::Positions | Semantic::Normals => {
                first_non_finite::<[f32; 3]>(&accessor, buffers, 3).map(|(v, x)| (v, format!("{x:?}")))
            }
            Semantic::TexCoords(_) => {
                first_non_finite::<[f32; 2]>(&accessor, buffers, 2).map(|(v, x)| (v, format!("{x:?}")))
            }
            _ => None,
        };
        if let Some((vertex, value)) = bad {
            let at = name(&accessor, &semantic);
            return Err(fail(path, format!("{at}: vertex {vertex} is {value}; expected finite numbers")));
        }
    }
    // A rigid part's vertices all follow its node: JOINTS_0 and WEIGHTS_0, if it has them, are not read.
    let Some(skin) = skin else { return Ok(()) };
    let reader = prim.reader(buffer_data(buffers));
    let joint_count = skin.joints().count();
    if let (Some(joints), Some(accessor)) = (reader.read_joints(0), prim.get(&Semantic::Joints(0))) {
        for (vertex, j) in joints.into_u16().enumerate() {
            if let Some(bad) = j.iter().find(|&&j| usize::from(j) >= joint_count) {
                return Err(fail(
                    path,
                    format!(
                        "{}: vertex {vertex} refers to joint {bad} ({j:?}), but skin {} has {joint_count}; expected \
                         indices below {joint_count}",
                        name(&accessor, &Semantic::Joints(0)),
                        skin.index()
                    ),
                ));
            }
        }
    }
    let (Some(weights), Some(accessor)) = (reader.read_weights(0), prim.get(&Semantic::Weights(0))) else {
        return Ok(());
    };
    let at = name(&accessor, &Semantic::Weights(0));
    for (vertex, w) in weights.into_f32().enumerate() {
        let problem = if w.iter().any(|x| !x.is_finite()) {
            "has a weight that is not finite"
        } else if w.iter().any(|&x| x < 0.0) {
            "has a negative weight"
        } else if w.iter().sum::<f32>() <= NO_WEIGHT {
            "has no weight on any joint"
        } else {
            let sum: f32 = w.iter().sum();
            off.vertices += 1;
            if (sum - 1.0).abs() > WEIGHT_SUM_TOLERANCE {
                off.count += 1;
                off.first.get_or_insert_with(|| (format!("{at} vertex {vertex}"), sum));
            }
            continue;
        };
        return Err(fail(
            path,
            format!("{at}: vertex {vertex} {problem} ({w:?}); expected weights of 0 or more summing to 1"),
        ));
    }
    Ok(())
}

#[cfg(test)]
#[path = "checks_tests.rs"]
mod tests;
