//! Reading a glTF or GLB file into a [`Character`].

use std::path::Path;
use std::sync::Arc;

use glam::{Mat4, Quat, Vec3, Vec4};

use super::animation::{Animation, Channel, Interpolation, Property};
use super::{Character, CharacterError, Node, Transform};
use crate::core::scene::{MeshData, TextureData};

fn fail(path: &Path, message: impl Into<String>) -> CharacterError {
    CharacterError { path: path.into(), message: message.into() }
}

/// Converts a decoded glTF image to RGBA8; 16-bit and float images are reduced to 8 bits.
fn rgba8(image: &gltf::image::Data) -> Option<TextureData> {
    use gltf::image::Format;
    let n = (image.width * image.height) as usize;
    let px = &image.pixels;
    let rgba8: Vec<u8> = match image.format {
        Format::R8G8B8A8 => px.clone(),
        Format::R8G8B8 => px.chunks_exact(3).flat_map(|c| [c[0], c[1], c[2], 255]).collect(),
        Format::R8G8 => px.chunks_exact(2).flat_map(|c| [c[0], c[0], c[0], c[1]]).collect(),
        Format::R8 => px.iter().flat_map(|&c| [c, c, c, 255]).collect(),
        Format::R16G16B16A16 => px.chunks_exact(2).map(|c| c[1]).collect(),
        Format::R16G16B16 => px.chunks_exact(6).flat_map(|c| [c[1], c[3], c[5], 255]).collect(),
        _ => return None,
    };
    (rgba8.len() == n * 4).then_some(TextureData { width: image.width, height: image.height, rgba8 })
}

/// Runs the gltf crate's import, turning a panic inside it into an error: fuzzing found malformed files on which
/// its validation indexes out of bounds (gltf-json 1.4.1, mesh.rs). The panic message is kept off stderr so the
/// user sees one line.
fn without_panics<T>(path: &Path, import: impl FnOnce() -> T + std::panic::UnwindSafe) -> Result<T, CharacterError> {
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let result = std::panic::catch_unwind(import);
    std::panic::set_hook(hook);
    result.map_err(|_| fail(path, "is malformed (the glTF reader gave up on it); expected a valid glTF 2.0 file"))
}

impl Character {
    /// Loads a rigged character: its first skin, every primitive skinned by it, materials and animations.
    pub fn load(path: &Path) -> Result<Self, CharacterError> {
        let (doc, buffers, images) = without_panics(path, || gltf::import(path))?.map_err(|e| {
            let missing = missing_files(path);
            let hint = if missing.is_empty() { String::new() } else { format!(" (missing: {})", missing.join(", ")) };
            fail(path, format!("cannot read glTF: {e}{hint}"))
        })?;
        Self::from_document(path, doc, &buffers, &images)
    }

    /// Loads a self-contained character (a GLB, or glTF with embedded data) from bytes; `path` labels errors.
    pub fn from_slice(bytes: &[u8], path: &Path) -> Result<Self, CharacterError> {
        let (doc, buffers, images) = without_panics(path, || gltf::import_slice(bytes))?
            .map_err(|e| fail(path, format!("cannot read glTF: {e}")))?;
        Self::from_document(path, doc, &buffers, &images)
    }

    fn from_document(
        path: &Path,
        doc: gltf::Document,
        buffers: &[gltf::buffer::Data],
        images: &[gltf::image::Data],
    ) -> Result<Self, CharacterError> {
        let mut warnings = Vec::new();
        let skin = doc.skins().next().ok_or_else(|| {
            fail(path, "has no skin: footfall needs a rigged character (a skinned mesh with JOINTS_0 and WEIGHTS_0)")
        })?;
        if doc.skins().count() > 1 {
            warnings.push(format!(
                "{} skins; only the first ('{}') is used",
                doc.skins().count(),
                skin.name().unwrap_or("")
            ));
        }
        // Parents, then a parents-first order (glTF lists nodes in any order).
        let count = doc.nodes().count();
        let mut parent = vec![None; count];
        for n in doc.nodes() {
            for c in n.children() {
                parent[c.index()] = Some(n.index());
            }
        }
        let mut order = Vec::with_capacity(count);
        let mut placed = vec![false; count];
        let mut stack: Vec<usize> = (0..count).filter(|&i| parent[i].is_none()).collect();
        stack.reverse();
        let children: Vec<Vec<usize>> = doc.nodes().map(|n| n.children().map(|c| c.index()).collect()).collect();
        while let Some(i) = stack.pop() {
            if placed[i] {
                return Err(fail(path, "its node hierarchy has a cycle; expected a tree"));
            }
            placed[i] = true;
            order.push(i);
            stack.extend(children[i].iter().rev());
        }
        if order.len() != count {
            return Err(fail(path, "its node hierarchy is not a tree (a node with two parents or a cycle)"));
        }
        let mut new_index = vec![0usize; count];
        for (k, &i) in order.iter().enumerate() {
            new_index[i] = k;
        }
        let gltf_nodes: Vec<gltf::Node> = doc.nodes().collect();
        let nodes: Vec<Node> = order
            .iter()
            .map(|&i| {
                let (t, r, s) = gltf_nodes[i].transform().decomposed();
                Node {
                    name: gltf_nodes[i].name().unwrap_or("").to_string(),
                    parent: parent[i].map(|p| new_index[p]),
                    rest: Transform {
                        translation: Vec3::from(t),
                        rotation: Quat::from_array(r).normalize(),
                        scale: Vec3::from(s),
                    },
                }
            })
            .collect();
        let joints: Vec<usize> = skin.joints().map(|j| new_index[j.index()]).collect();
        let reader = skin.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
        let inverse_bind: Vec<Mat4> = match reader.read_inverse_bind_matrices() {
            Some(m) => m.map(|c| Mat4::from_cols_array_2d(&c)).collect(),
            None => vec![Mat4::IDENTITY; joints.len()],
        };
        if inverse_bind.len() != joints.len() {
            return Err(fail(
                path,
                format!("skin has {} joints but {} inverse bind matrices", joints.len(), inverse_bind.len()),
            ));
        }
        let meshes = load_meshes(path, &doc, buffers, images, skin.index(), joints.len(), &mut warnings)?;
        if meshes.is_empty() {
            return Err(fail(path, "no mesh uses its skin with JOINTS_0 and WEIGHTS_0; expected a skinned mesh"));
        }
        let animations: Vec<Animation> = doc
            .animations()
            .enumerate()
            .map(|(k, a)| load_animation(&a, k, buffers, &new_index, &mut warnings))
            .collect();
        let animations = merge_split_animations(animations);
        Ok(Self { path: path.into(), nodes, joints, inverse_bind, meshes, animations, warnings, gltf_order: order })
    }
}

/// External buffers and images a .gltf names that are not beside it.
fn missing_files(path: &Path) -> Vec<String> {
    let Ok(gltf) = gltf::Gltf::open(path) else { return Vec::new() };
    let dir = path.parent().unwrap_or(Path::new("."));
    let buffers = gltf.buffers().filter_map(|b| match b.source() {
        gltf::buffer::Source::Uri(u) => Some(u.to_string()),
        gltf::buffer::Source::Bin => None,
    });
    let images = gltf.images().filter_map(|i| match i.source() {
        gltf::image::Source::Uri { uri, .. } => Some(uri.to_string()),
        gltf::image::Source::View { .. } => None,
    });
    buffers.chain(images).filter(|u| !u.starts_with("data:") && !dir.join(u).exists()).collect()
}

fn load_meshes(
    path: &Path,
    doc: &gltf::Document,
    buffers: &[gltf::buffer::Data],
    images: &[gltf::image::Data],
    skin: usize,
    joint_count: usize,
    warnings: &mut Vec<String>,
) -> Result<Vec<Arc<MeshData>>, CharacterError> {
    let mut textures: Vec<Option<Arc<TextureData>>> = vec![None; images.len()];
    let mut out = Vec::new();
    for node in doc.nodes().filter(|n| n.skin().is_some_and(|s| s.index() == skin)) {
        let Some(mesh) = node.mesh() else { continue };
        for (k, prim) in mesh.primitives().enumerate() {
            let what = format!("mesh '{}' primitive {k}", mesh.name().unwrap_or(""));
            if prim.mode() != gltf::mesh::Mode::Triangles {
                warnings.push(format!("{what}: {:?} primitives are not drawn (triangles only)", prim.mode()));
                continue;
            }
            if prim.morph_targets().next().is_some() {
                warnings.push(format!("{what}: morph targets are ignored"));
            }
            let r = prim.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
            let positions: Vec<[f32; 3]> =
                r.read_positions().ok_or_else(|| fail(path, format!("{what} has no POSITION")))?.collect();
            let n = positions.len();
            let (Some(joints), Some(weights)) = (r.read_joints(0), r.read_weights(0)) else {
                return Err(fail(path, format!("{what} has no JOINTS_0/WEIGHTS_0; expected skinning attributes")));
            };
            let joints: Vec<[u32; 4]> = joints.into_u16().map(|j| j.map(u32::from)).collect();
            if let Some(bad) = joints.iter().flatten().find(|&&j| j as usize >= joint_count) {
                return Err(fail(path, format!("{what} refers to joint {bad}, but the skin has {joint_count}")));
            }
            let weights: Vec<[f32; 4]> = weights
                .into_f32()
                .map(|w| {
                    let sum: f32 = w.iter().sum();
                    if sum > 1e-6 { w.map(|x| x / sum) } else { [1.0, 0.0, 0.0, 0.0] }
                })
                .collect();
            let normals: Vec<[f32; 3]> = match r.read_normals() {
                Some(v) => v.collect(),
                None => {
                    warnings.push(format!("{what}: no normals; lit as flat"));
                    vec![[0.0, 1.0, 0.0]; n]
                }
            };
            let uvs: Vec<[f32; 2]> =
                r.read_tex_coords(0).map_or_else(|| vec![[0.0, 0.0]; n], |t| t.into_f32().collect());
            let indices: Vec<u32> =
                r.read_indices().map_or_else(|| (0..n as u32).collect(), |i| i.into_u32().collect());
            if [normals.len(), uvs.len(), joints.len(), weights.len()].iter().any(|&l| l != n)
                || indices.iter().any(|&i| i as usize >= n)
            {
                return Err(fail(path, format!("{what}: attribute counts or indices do not match its {n} vertices")));
            }
            let pbr = prim.material().pbr_metallic_roughness();
            let texture = pbr.base_color_texture().and_then(|info| {
                let image = info.texture().source().index();
                if textures.get(image).is_some_and(|t| t.is_none()) {
                    textures[image] = images.get(image).and_then(rgba8).map(Arc::new);
                }
                textures.get(image).cloned().flatten()
            });
            out.push(Arc::new(MeshData {
                id: MeshData::next_id(),
                positions,
                normals,
                uvs,
                joints,
                weights,
                indices,
                base_color: pbr.base_color_factor(),
                texture,
            }));
        }
    }
    Ok(out)
}

/// Some exporters write one clip as many animations, one per node (RiggedFigure has 19): when no two animate the
/// same property of the same node, they are one clip and are merged so it plays whole.
fn merge_split_animations(animations: Vec<Animation>) -> Vec<Animation> {
    if animations.len() < 2 {
        return animations;
    }
    let mut targets = std::collections::HashSet::new();
    let disjoint = animations.iter().flat_map(|a| &a.channels).all(|c| targets.insert((c.node, c.property as u8)));
    if !disjoint {
        return animations;
    }
    let name = format!("{} animations merged", animations.len());
    let duration_s = animations.iter().map(|a| a.duration_s).fold(0.0, f32::max);
    let channels = animations.into_iter().flat_map(|a| a.channels).collect();
    vec![Animation { name, duration_s, channels }]
}

fn load_animation(
    a: &gltf::Animation,
    k: usize,
    buffers: &[gltf::buffer::Data],
    new_index: &[usize],
    warnings: &mut Vec<String>,
) -> Animation {
    use gltf::animation::util::ReadOutputs;
    let name = a.name().map_or_else(|| format!("animation {k}"), str::to_string);
    let mut channels = Vec::new();
    for c in a.channels() {
        let r = c.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
        let Some(times) = r.read_inputs().map(|t| t.collect::<Vec<f32>>()) else { continue };
        let (property, values): (Property, Vec<Vec4>) = match r.read_outputs() {
            Some(ReadOutputs::Translations(v)) => {
                (Property::Translation, v.map(|x| Vec3::from(x).extend(0.0)).collect())
            }
            Some(ReadOutputs::Rotations(v)) => (Property::Rotation, v.into_f32().map(Vec4::from).collect()),
            Some(ReadOutputs::Scales(v)) => (Property::Scale, v.map(|x| Vec3::from(x).extend(0.0)).collect()),
            Some(ReadOutputs::MorphTargetWeights(_)) => {
                warnings.push(format!("{name}: morph target weights are not animated"));
                continue;
            }
            None => continue,
        };
        let interpolation = match c.sampler().interpolation() {
            gltf::animation::Interpolation::Linear => Interpolation::Linear,
            gltf::animation::Interpolation::Step => Interpolation::Step,
            gltf::animation::Interpolation::CubicSpline => Interpolation::CubicSpline,
        };
        let per_key = if interpolation == Interpolation::CubicSpline { 3 } else { 1 };
        if values.len() != times.len() * per_key || times.windows(2).any(|w| w[1] < w[0]) {
            warnings.push(format!("{name}: a channel with mismatched or unordered keys is skipped"));
            continue;
        }
        channels.push(Channel { node: new_index[c.target().node().index()], property, interpolation, times, values });
    }
    let duration_s = channels.iter().filter_map(|c| c.times.last().copied()).fold(0.0, f32::max);
    Animation { name, duration_s, channels }
}
