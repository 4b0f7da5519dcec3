//! Reading a glTF or GLB file into a [`Character`].

use std::path::Path;
use std::sync::Arc;

use glam::{Mat4, Quat, Vec3, Vec4};

use super::animation::{Animation, Channel, Interpolation, Property};
use super::mesh::{MeshData, TextureData};
use super::rigid;
use super::warnings::Warnings;
use super::{Character, CharacterError, Node, Transform};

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
/// user sees one line. The hook is installed once and silenced per thread: swapping the process-wide hook around
/// each import raced between threads loading at once, and could leave every later panic silent.
fn without_panics<T>(path: &Path, import: impl FnOnce() -> T + std::panic::UnwindSafe) -> Result<T, CharacterError> {
    thread_local! {
        static QUIET: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
    }
    static INSTALL: std::sync::Once = std::sync::Once::new();
    INSTALL.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !QUIET.with(std::cell::Cell::get) {
                previous(info);
            }
        }));
    });
    QUIET.with(|q| q.set(true));
    let result = std::panic::catch_unwind(import);
    QUIET.with(|q| q.set(false));
    result.map_err(|_| fail(path, "is malformed (the glTF reader gave up on it); expected a valid glTF 2.0 file"))
}

/// Extensions whose compressed data footfall cannot decode; `gltf-transform` decodes them (every one of its
/// commands drops both compressions on reading, `copy` changes nothing else).
const COMPRESSED: [&str; 3] = ["KHR_draco_mesh_compression", "EXT_meshopt_compression", "KHR_meshopt_compression"];

/// What the glTF reader gives: the document, its buffers and its decoded images.
pub(crate) type Import = (gltf::Document, Vec<gltf::buffer::Data>, Vec<gltf::image::Data>);

/// Reads a glTF or GLB (`bytes`, else the file at `path`) with its buffers and, when `with_images`, its images.
///
/// gltf 1.4 has no feature for `KHR_mesh_quantization` and refuses any file that requires it, so the name is taken
/// off `extensionsRequired` before validation: the integer attributes it allows are decoded by [`read_floats`].
/// Compressed meshes are refused with the command that decompresses them.
pub(crate) fn read_gltf(path: &Path, bytes: Option<&[u8]>, with_images: bool) -> Result<Import, CharacterError> {
    match bytes {
        Some(b) => import_bytes(path, b, None, with_images),
        None => {
            let owned = std::fs::read(path).map_err(|e| fail(path, format!("cannot read glTF: {e}")))?;
            import_bytes(path, &owned, Some(path.parent().unwrap_or(Path::new("."))), with_images)
        }
    }
}

/// [`read_gltf`] on bytes; external files are looked for in `base` (none: they are an error).
fn import_bytes(path: &Path, bytes: &[u8], base: Option<&Path>, with_images: bool) -> Result<Import, CharacterError> {
    let read_error = |e: &dyn std::fmt::Display| fail(path, format!("cannot read glTF: {e}"));
    without_panics(path, || {
        let gltf::Gltf { document, blob } =
            gltf::Gltf::from_slice_without_validation(bytes).map_err(|e| read_error(&e))?;
        let mut json = document.into_json();
        if let Some(ext) = json.extensions_required.iter().find(|e| COMPRESSED.contains(&e.as_str())) {
            let name = path.file_name().map_or_else(|| "IN.glb".into(), |n| n.to_string_lossy().into_owned());
            return Err(fail(
                path,
                format!(
                    "its meshes are compressed ({ext} in extensionsRequired), which footfall cannot decode; \
                     decompress it first with glTF-Transform: npx @gltf-transform/cli copy {name} uncompressed.glb"
                ),
            ));
        }
        json.extensions_required.retain(|e| e != "KHR_mesh_quantization");
        let readable = gltf::json::extensions::ENABLED_EXTENSIONS;
        if let Some(ext) = json.extensions_required.iter().find(|e| !readable.contains(&e.as_str())) {
            return Err(fail(
                path,
                format!(
                    "requires the glTF extension {ext}, which footfall cannot read; expected none beyond \
                     KHR_mesh_quantization, {}",
                    readable.join(", ")
                ),
            ));
        }
        let document = gltf::Document::from_json(json).map_err(|e| read_error(&e))?;
        let buffers = gltf::import_buffers(&document, base, blob).map_err(|e| read_error(&e))?;
        let images = if with_images {
            gltf::import_images(&document, base, &buffers).map_err(|e| read_error(&e))?
        } else {
            Vec::new()
        };
        Ok((document, buffers, images))
    })?
}

impl Character {
    /// The file this character came from as written, for an export that keeps what footfall does not touch: its
    /// JSON (the glTF reader's types drop extras and the extensions they do not know) and its buffers.
    pub(crate) fn source_document(&self) -> Result<(serde_json::Value, Vec<gltf::buffer::Data>), CharacterError> {
        let path = &self.path;
        let bytes = match &self.source_bytes {
            Some(b) => b.to_vec(),
            None => std::fs::read(path).map_err(|e| fail(path, format!("cannot read glTF: {e}")))?,
        };
        let base = path.parent().unwrap_or(Path::new("."));
        let (_, buffers, _) = import_bytes(path, &bytes, Some(base), false)?;
        let parsed = if bytes.starts_with(b"glTF") {
            let glb = gltf::Glb::from_slice(&bytes).map_err(|e| fail(path, format!("cannot read GLB: {e}")))?;
            serde_json::from_slice(&glb.json)
        } else {
            serde_json::from_slice(&bytes)
        };
        let json = parsed.map_err(|e| fail(path, format!("cannot read its JSON: {e}")))?;
        Ok((json, buffers))
    }
}

/// One component type of a vertex attribute, as a float: `KHR_mesh_quantization` lets positions, normals and
/// texture coordinates be (normalized) integers.
trait Component: gltf::accessor::Item + Copy {
    fn value(self, normalized: bool) -> f32;
}

macro_rules! component {
    ($($t:ty => $max:expr),*) => {$(
        impl Component for $t {
            fn value(self, normalized: bool) -> f32 {
                // The glTF specification's decoding: signed values clamp at -1, so both -128 and -127 give -1.
                if normalized { (self as f32 / $max).max(-1.0) } else { self as f32 }
            }
        }
    )*};
}
component!(i8 => 127.0, u8 => 255.0, i16 => 32767.0, u16 => 65535.0);

impl Component for f32 {
    fn value(self, _: bool) -> f32 {
        self
    }
}

fn decode<T: Component, const N: usize>(
    accessor: gltf::Accessor,
    buffers: &[gltf::buffer::Data],
) -> Option<Vec<[f32; N]>>
where
    [T; N]: gltf::accessor::Item,
{
    let normalized = accessor.normalized();
    let iter = gltf::accessor::Iter::<[T; N]>::new(accessor, |b| buffers.get(b.index()).map(|d| &d.0[..]))?;
    Some(iter.map(|v| v.map(|c| c.value(normalized))).collect())
}

/// An attribute's values as floats, whatever its component type; `None` when the accessor's data is not there.
fn read_floats<const N: usize>(
    path: &Path,
    what: &str,
    accessor: gltf::Accessor,
    buffers: &[gltf::buffer::Data],
) -> Result<Option<Vec<[f32; N]>>, CharacterError>
where
    [f32; N]: gltf::accessor::Item,
    [i8; N]: gltf::accessor::Item,
    [u8; N]: gltf::accessor::Item,
    [i16; N]: gltf::accessor::Item,
    [u16; N]: gltf::accessor::Item,
{
    use gltf::accessor::DataType;
    if accessor.dimensions().multiplicity() != N {
        return Err(fail(path, format!("{what} has {:?} elements; expected {N} components", accessor.dimensions())));
    }
    Ok(match accessor.data_type() {
        DataType::F32 => decode::<f32, N>(accessor, buffers),
        DataType::I8 => decode::<i8, N>(accessor, buffers),
        DataType::U8 => decode::<u8, N>(accessor, buffers),
        DataType::I16 => decode::<i16, N>(accessor, buffers),
        DataType::U16 => decode::<u16, N>(accessor, buffers),
        DataType::U32 => {
            return Err(fail(path, format!("{what} is unsigned int; expected float or 8/16-bit integers")));
        }
    })
}

/// Texture coordinates as the material's base color texture samples them: `KHR_texture_transform` (offset,
/// rotation, scale; what gltfpack writes to undo its quantization of UVs) applied, in the extension's order.
fn transform_uvs(uvs: &mut [[f32; 2]], transform: &gltf::texture::TextureTransform) {
    let ([ox, oy], [sx, sy], r) = (transform.offset(), transform.scale(), transform.rotation());
    let (sin, cos) = r.sin_cos();
    for uv in uvs {
        let (u, v) = (uv[0] * sx, uv[1] * sy);
        *uv = [cos * u + sin * v + ox, -sin * u + cos * v + oy];
    }
}

impl Character {
    /// Loads a rigged character: its skins, every primitive they skin, materials and animations.
    pub fn load(path: &Path) -> Result<Self, CharacterError> {
        let (doc, buffers, images) = read_gltf(path, None, true).map_err(|mut e| {
            // Only a read error can be a missing file; a malformed file is not opened again (its reader panics).
            let missing = if e.message.starts_with("cannot read glTF") { missing_files(path) } else { Vec::new() };
            if !missing.is_empty() {
                e.message.push_str(&format!(" (missing: {})", missing.join(", ")));
            }
            e
        })?;
        Self::from_document(path, doc, &buffers, &images)
    }

    /// Loads a self-contained character (a GLB, or glTF with embedded data) from bytes; `path` labels errors.
    pub fn from_slice(bytes: &[u8], path: &Path) -> Result<Self, CharacterError> {
        let (doc, buffers, images) = read_gltf(path, Some(bytes), true)?;
        let mut character = Self::from_document(path, doc, &buffers, &images)?;
        character.source_bytes = Some(Arc::from(bytes));
        Ok(character)
    }

    fn from_document(
        path: &Path,
        doc: gltf::Document,
        buffers: &[gltf::buffer::Data],
        images: &[gltf::image::Data],
    ) -> Result<Self, CharacterError> {
        let mut warnings = Warnings::default();
        super::checks::check(path, &doc, buffers, &mut warnings)?;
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
        // Every skin's meshes are drawn: a character exported in parts (body, head, clothes) has one skin per part,
        // and the first may be the smallest. Their joint lists are concatenated (a joint in two skins appears twice,
        // with each skin's inverse bind), each mesh's joint indices shifted to its skin's place in the list.
        let (mut joints, mut inverse_bind, mut meshes) = (Vec::new(), Vec::new(), Vec::new());
        let mut reader =
            MeshReader { path, buffers, images, textures: vec![None; images.len()], warnings: &mut warnings };
        for skin in doc.skins() {
            let these: Vec<usize> = skin.joints().map(|j| new_index[j.index()]).collect();
            let skin_data = skin.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
            let binds: Vec<Mat4> = match skin_data.read_inverse_bind_matrices() {
                Some(m) => m.map(|c| Mat4::from_cols_array_2d(&c)).collect(),
                None => vec![Mat4::IDENTITY; these.len()],
            };
            if binds.len() != these.len() {
                return Err(fail(
                    path,
                    format!(
                        "skin {} has {} joints but {} inverse bind matrices",
                        skin.index(),
                        these.len(),
                        binds.len()
                    ),
                ));
            }
            let offset = joints.len() as u32;
            meshes.extend(load_meshes(&mut reader, &doc, &skin, offset)?);
            joints.extend(these);
            inverse_bind.extend(binds);
        }
        let skin_joint_count = joints.len();
        // Meshes hung rigidly on the skeleton's nodes, each as a skin of one joint: its node.
        let skin_nodes: Vec<usize> = joints.iter().map(|&j| order[j]).collect();
        for (node, mesh) in rigid::parts(path, &doc, &parent, &skin_nodes, reader.warnings)? {
            let joint = joints.len() as u32;
            joints.push(new_index[node]);
            inverse_bind.push(Mat4::IDENTITY);
            meshes.extend(reader.read_mesh(&mesh, Skinning::Rigid { joint })?);
        }
        if meshes.is_empty() {
            return Err(fail(path, "no mesh uses its skin with JOINTS_0 and WEIGHTS_0; expected a skinned mesh"));
        }
        let animations: Vec<Animation> = doc
            .animations()
            .enumerate()
            .map(|(k, a)| load_animation(&a, k, buffers, &new_index, &mut warnings))
            .collect();
        let animations = merge_split_animations(animations);
        Ok(Self {
            path: path.into(),
            nodes,
            joints,
            skin_joint_count,
            inverse_bind,
            meshes,
            animations,
            warnings: warnings.list(),
            gltf_order: order,
            source_bytes: None,
        })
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

/// Where a primitive's vertices take their joints from.
#[derive(Clone, Copy, Debug)]
pub(super) enum Skinning {
    /// Its own JOINTS_0/WEIGHTS_0, indexing a skin of `joint_count` joints that starts at `offset` in the
    /// character's joint list.
    Skin { joint_count: usize, offset: u32 },
    /// None: the whole primitive moves with the character's joint `joint` (a mesh hung rigidly on a node).
    Rigid { joint: u32 },
}

/// What reading meshes shares: the file, its data, decoded textures (each image converted once) and the warnings.
pub(super) struct MeshReader<'a> {
    pub path: &'a Path,
    pub buffers: &'a [gltf::buffer::Data],
    pub images: &'a [gltf::image::Data],
    pub textures: Vec<Option<Arc<TextureData>>>,
    pub warnings: &'a mut Warnings,
}

fn load_meshes(
    reader: &mut MeshReader,
    doc: &gltf::Document,
    skin: &gltf::Skin,
    joint_offset: u32,
) -> Result<Vec<Arc<MeshData>>, CharacterError> {
    let skinning = Skinning::Skin { joint_count: skin.joints().count(), offset: joint_offset };
    let skin = skin.index();
    let mut out = Vec::new();
    for node in doc.nodes().filter(|n| n.skin().is_some_and(|s| s.index() == skin)) {
        let Some(mesh) = node.mesh() else { continue };
        out.extend(reader.read_mesh(&mesh, skinning)?);
    }
    Ok(out)
}

impl MeshReader<'_> {
    /// Every triangle primitive of `mesh`, its vertices skinned as `skinning` says.
    pub(super) fn read_mesh(
        &mut self,
        mesh: &gltf::Mesh,
        skinning: Skinning,
    ) -> Result<Vec<Arc<MeshData>>, CharacterError> {
        let path = self.path;
        let buffers = self.buffers;
        let mut out = Vec::new();
        for (k, prim) in mesh.primitives().enumerate() {
            let what = format!("mesh '{}' primitive {k}", mesh.name().unwrap_or(""));
            if prim.mode() != gltf::mesh::Mode::Triangles {
                self.warnings.not_drawn(&format!("{:?}", prim.mode()));
                continue;
            }
            if prim.morph_targets().next().is_some() {
                self.warnings.morph_targets(mesh.index());
            }
            let r = prim.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
            let attribute = |semantic: gltf::Semantic| prim.get(&semantic);
            let positions: Vec<[f32; 3]> = attribute(gltf::Semantic::Positions)
                .map(|a| read_floats(path, &format!("{what} POSITION"), a, buffers))
                .transpose()?
                .flatten()
                .ok_or_else(|| fail(path, format!("{what} has no POSITION")))?;
            let n = positions.len();
            let (joints, weights) = match skinning {
                Skinning::Rigid { joint } => (vec![[joint, 0, 0, 0]; n], vec![[1.0, 0.0, 0.0, 0.0]; n]),
                Skinning::Skin { joint_count, offset } => {
                    let (Some(joints), Some(weights)) = (r.read_joints(0), r.read_weights(0)) else {
                        return Err(fail(
                            path,
                            format!("{what} has no JOINTS_0/WEIGHTS_0; expected skinning attributes"),
                        ));
                    };
                    let joints: Vec<[u32; 4]> = joints.into_u16().map(|j| j.map(u32::from)).collect();
                    if let Some(bad) = joints.iter().flatten().find(|&&j| j as usize >= joint_count) {
                        return Err(fail(
                            path,
                            format!("{what} refers to joint {bad}, but the skin has {joint_count}"),
                        ));
                    }
                    let joints: Vec<[u32; 4]> = joints.into_iter().map(|j| j.map(|i| i + offset)).collect();
                    let weights: Vec<[f32; 4]> = weights
                        .into_f32()
                        .map(|w| {
                            let sum: f32 = w.iter().sum();
                            if sum > 1e-6 { w.map(|x| x / sum) } else { [1.0, 0.0, 0.0, 0.0] }
                        })
                        .collect();
                    (joints, weights)
                }
            };
            let normals = attribute(gltf::Semantic::Normals)
                .map(|a| read_floats::<3>(path, &format!("{what} NORMAL"), a, buffers))
                .transpose()?
                .flatten();
            let normals: Vec<[f32; 3]> = match normals {
                // Quantized normals are unit length only to within their precision.
                Some(v) => v.into_iter().map(|v| Vec3::from(v).normalize_or(Vec3::Y).to_array()).collect(),
                None => {
                    self.warnings.no_normals();
                    vec![[0.0, 1.0, 0.0]; n]
                }
            };
            let pbr = prim.material().pbr_metallic_roughness();
            let gloss = prim.material().pbr_specular_glossiness();
            // A specular-glossiness material's diffuse is its base color.
            let base_texture = pbr.base_color_texture().or_else(|| gloss.as_ref().and_then(|g| g.diffuse_texture()));
            let transform = base_texture.as_ref().and_then(|info| info.texture_transform());
            let set = transform.as_ref().and_then(|t| t.tex_coord()).or(base_texture.as_ref().map(|i| i.tex_coord()));
            let mut uvs: Vec<[f32; 2]> = attribute(gltf::Semantic::TexCoords(set.unwrap_or(0)))
                .map(|a| read_floats(path, &format!("{what} TEXCOORD"), a, buffers))
                .transpose()?
                .flatten()
                .unwrap_or_else(|| vec![[0.0, 0.0]; n]);
            if let Some(t) = &transform {
                transform_uvs(&mut uvs, t);
            }
            let indices: Vec<u32> =
                r.read_indices().map_or_else(|| (0..n as u32).collect(), |i| i.into_u32().collect());
            if [normals.len(), uvs.len(), joints.len(), weights.len()].iter().any(|&l| l != n)
                || indices.iter().any(|&i| i as usize >= n)
            {
                return Err(fail(path, format!("{what}: attribute counts or indices do not match its {n} vertices")));
            }
            let texture = base_texture.and_then(|info| {
                let image = info.texture().source().index();
                if self.textures.get(image).is_some_and(|t| t.is_none()) {
                    self.textures[image] = self.images.get(image).and_then(rgba8).map(Arc::new);
                }
                self.textures.get(image).cloned().flatten()
            });
            out.push(Arc::new(MeshData {
                id: MeshData::next_id(),
                positions,
                normals,
                uvs,
                joints,
                weights,
                indices,
                base_color: match (&gloss, pbr.base_color_texture()) {
                    (Some(g), None) if pbr.base_color_factor() == [1.0; 4] => g.diffuse_factor(),
                    _ => pbr.base_color_factor(),
                },
                texture,
            }));
        }
        Ok(out)
    }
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
    warnings: &mut Warnings,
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
                warnings.morph_weights(a.index());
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
            warnings.bad_keys(a.index());
            continue;
        }
        channels.push(Channel { node: new_index[c.target().node().index()], property, interpolation, times, values });
    }
    let duration_s = channels.iter().filter_map(|c| c.times.last().copied()).fold(0.0, f32::max);
    Animation { name, duration_s, channels }
}
