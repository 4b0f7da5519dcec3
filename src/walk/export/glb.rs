//! GLB export: the character's own glTF (meshes, skin, materials, textures) with its animations replaced by the
//! walk, every buffer and image packed into the one binary chunk.
//!
//! The document is the source file's own JSON (`serde_json::Value`), edited rather than rebuilt: everything footfall
//! does not touch (materials, samplers, extras, extensions) passes through unchanged.

use std::collections::HashSet;
use std::path::Path;

use serde_json::{Value, json};

use crate::files::write_atomically;
use crate::walk::Error;
use crate::walk::Walk;
use crate::walk::character::{Character, Transform};

fn fail(path: &Path, message: impl Into<String>) -> Error {
    Error::input(path, message)
}

fn pad4(bytes: &mut Vec<u8>, with: u8) {
    while !bytes.len().is_multiple_of(4) {
        bytes.push(with);
    }
}

/// Appends `data` as a new buffer view (4-byte aligned) and returns its index.
fn push_view(bin: &mut Vec<u8>, views: &mut Vec<Value>, data: &[u8]) -> usize {
    pad4(bin, 0);
    views.push(json!({"buffer": 0, "byteOffset": bin.len(), "byteLength": data.len()}));
    bin.extend_from_slice(data);
    views.len() - 1
}

/// Appends a float accessor over `values` (`width` floats per element) and returns its index.
fn push_floats(
    bin: &mut Vec<u8>,
    views: &mut Vec<Value>,
    accessors: &mut Vec<Value>,
    values: &[f32],
    width: usize,
    kind: &str,
    bounds: bool,
) -> usize {
    let view = push_view(bin, views, bytemuck::cast_slice(values));
    let mut accessor = json!({"bufferView": view, "componentType": 5126, "count": values.len() / width, "type": kind});
    if bounds {
        let mut min = vec![f32::INFINITY; width];
        let mut max = vec![f32::NEG_INFINITY; width];
        for chunk in values.chunks_exact(width) {
            for (c, v) in chunk.iter().enumerate() {
                min[c] = min[c].min(*v);
                max[c] = max[c].max(*v);
            }
        }
        accessor["min"] = json!(min);
        accessor["max"] = json!(max);
    }
    accessors.push(accessor);
    accessors.len() - 1
}

/// Extensions that leave no object in the document to find them by: kept whenever the input used them, since the
/// data they describe (quantized mesh attributes) passes through.
const MARKER_EXTENSIONS: [&str; 1] = ["KHR_mesh_quantization"];

/// Adds the name of every extension object under `value` to `found`.
fn extensions_in(value: &Value, found: &mut HashSet<String>) {
    match value {
        Value::Object(o) => {
            for (key, v) in o {
                if key == "extensions" {
                    found.extend(v.as_object().into_iter().flat_map(|e| e.keys().cloned()));
                }
                extensions_in(v, found);
            }
        }
        Value::Array(a) => a.iter().for_each(|v| extensions_in(v, found)),
        _ => {}
    }
}

/// Keeps in `extensionsUsed` and `extensionsRequired` the input's extensions that still apply: those used by
/// something the export kept (the input's animations, and what they used, are gone).
fn prune_extensions(root: &mut Value) {
    let mut found = HashSet::new();
    extensions_in(root, &mut found);
    let used: Vec<Value> = root["extensionsUsed"]
        .as_array()
        .into_iter()
        .flatten()
        .filter(|e| e.as_str().is_some_and(|e| found.contains(e) || MARKER_EXTENSIONS.contains(&e)))
        .cloned()
        .collect();
    let required: Vec<Value> =
        root["extensionsRequired"].as_array().into_iter().flatten().filter(|e| used.contains(e)).cloned().collect();
    if let Some(o) = root.as_object_mut() {
        for (key, list) in [("extensionsUsed", used), ("extensionsRequired", required)] {
            // The schema wants these lists absent rather than empty.
            if list.is_empty() {
                o.remove(key);
            } else {
                o.insert(key.into(), Value::Array(list));
            }
        }
    }
}

/// Writes `walk` on `character` as a binary glTF at `out` (atomically).
pub fn write_glb(character: &Character, walk: &Walk, out: &Path) -> Result<(), Error> {
    let src = &character.path;
    let (mut root, buffers) = character.source_document()?;
    // One binary chunk: the original buffers one after another.
    let mut bin: Vec<u8> = Vec::new();
    let mut starts = Vec::new();
    for b in &buffers {
        pad4(&mut bin, 0);
        starts.push(bin.len());
        bin.extend_from_slice(&b.0);
    }
    let mut views: Vec<Value> = root["bufferViews"].as_array().cloned().unwrap_or_default();
    for v in &mut views {
        let buffer = v["buffer"].as_u64().unwrap_or(0) as usize;
        let offset = v["byteOffset"].as_u64().unwrap_or(0) as usize + starts.get(buffer).copied().unwrap_or(0);
        v["buffer"] = json!(0);
        v["byteOffset"] = json!(offset);
    }
    // Images referenced by file are embedded.
    let dir = src.parent().unwrap_or(Path::new("."));
    if let Some(images) = root["images"].as_array_mut() {
        for image in images {
            let Some(uri) = image["uri"].as_str().map(str::to_string) else { continue };
            let bytes = if uri.starts_with("data:") {
                continue;
            } else {
                std::fs::read(dir.join(&uri)).map_err(|e| Error::read(dir.join(&uri), &e))?
            };
            // By content, not by name: a texture saved as .jpg that is a PNG (or the other way round) is common.
            let mime = if bytes.starts_with(b"\x89PNG") {
                "image/png"
            } else if bytes.starts_with(&[0xff, 0xd8]) {
                "image/jpeg"
            } else if uri.to_lowercase().ends_with(".png") {
                "image/png"
            } else {
                "image/jpeg"
            };
            let view = push_view(&mut bin, &mut views, &bytes);
            *image = json!({"bufferView": view, "mimeType": mime});
        }
    }
    let mut accessors: Vec<Value> = root["accessors"].as_array().cloned().unwrap_or_default();
    let frames = walk.poses.len();
    let times: Vec<f32> = (0..frames).map(|k| k as f32 / walk.fps).collect();
    let input = push_floats(&mut bin, &mut views, &mut accessors, &times, 1, "SCALAR", true);
    // Root nodes carry the walk's placement in the world.
    let placed = |node: usize, t: &Transform| -> Transform {
        if character.nodes[node].parent.is_some() {
            return *t;
        }
        let (scale, rotation, translation) = (walk.world_from_model * t.matrix()).to_scale_rotation_translation();
        Transform { translation, rotation, scale }
    };
    let (mut samplers, mut channels) = (Vec::new(), Vec::new());
    // Nodes are kept parents first; `gltf_order` gives each one's index in the file.
    for (node, gltf_index) in character.gltf_order.iter().enumerate() {
        let mut track: Vec<Transform> = walk.poses.iter().map(|p| placed(node, &p[node])).collect();
        // One hemisphere for the whole track: q and -q are one rotation, but importers that interpolate
        // quaternions component by component (Blender's) turn a flip between keys into a spin.
        let mut previous = character.nodes[node].rest.rotation;
        for t in &mut track {
            t.rotation = t.rotation.normalize();
            if t.rotation.dot(previous) < 0.0 {
                t.rotation = -t.rotation;
            }
            previous = t.rotation;
        }
        // A property needs a channel when it moves, and also when it holds still at another value than the
        // file's own (a retargeted joint held at a fixed angle): without one, readers show the file's value.
        let rest = character.nodes[node].rest;
        let differs = |a: [f32; 4], b: [f32; 4]| a.iter().zip(&b).any(|(x, y)| (x - y).abs() > 1e-6);
        let needed = |f: &dyn Fn(&Transform) -> [f32; 4]| {
            let first = f(&track[0]);
            differs(first, f(&rest)) || track.iter().any(|t| differs(f(t), first))
        };
        let t_moves = needed(&|t| t.translation.extend(0.0).to_array());
        let r_moves = needed(&|t| t.rotation.to_array());
        let s_moves = needed(&|t| t.scale.extend(0.0).to_array());
        let mut add = |path: &str, values: Vec<f32>, width: usize, kind: &str| {
            let output = push_floats(&mut bin, &mut views, &mut accessors, &values, width, kind, false);
            samplers.push(json!({"input": input, "output": output, "interpolation": "LINEAR"}));
            channels.push(json!({"sampler": samplers.len() - 1, "target": {"node": gltf_index, "path": path}}));
        };
        if t_moves || character.nodes[node].parent.is_none() {
            add("translation", track.iter().flat_map(|t| t.translation.to_array()).collect(), 3, "VEC3");
        }
        if r_moves || character.nodes[node].parent.is_none() {
            add("rotation", track.iter().flat_map(|t| t.rotation.to_array()).collect(), 4, "VEC4");
        }
        if s_moves {
            add("scale", track.iter().flat_map(|t| t.scale.to_array()).collect(), 3, "VEC3");
        }
    }
    // Animated nodes must be given as TRS, not a matrix: each gets its first frame's transform.
    if let Some(nodes) = root["nodes"].as_array_mut() {
        let animated: std::collections::HashSet<u64> =
            channels.iter().filter_map(|c| c["target"]["node"].as_u64()).collect();
        for (node, &gltf_index) in character.gltf_order.iter().enumerate() {
            let Some(n) = nodes.get_mut(gltf_index) else { continue };
            if !animated.contains(&(gltf_index as u64)) || n.get("matrix").is_none() {
                continue;
            }
            let t = placed(node, &walk.poses[0][node]);
            if let Some(o) = n.as_object_mut() {
                o.remove("matrix");
                o.insert("translation".into(), json!(t.translation.to_array()));
                o.insert("rotation".into(), json!(t.rotation.normalize().to_array()));
                o.insert("scale".into(), json!(t.scale.to_array()));
            }
        }
    }
    if let Some(o) = root.as_object_mut() {
        o.retain(|_, v| !v.is_null());
    }
    root["animations"] = json!([{"name": "footfall walk", "samplers": samplers, "channels": channels}]);
    prune_extensions(&mut root);
    root["accessors"] = json!(accessors);
    root["bufferViews"] = json!(views);
    pad4(&mut bin, 0);
    root["buffers"] = json!([{"byteLength": bin.len()}]);
    root["asset"]["generator"] = json!(format!("footfall {}", env!("CARGO_PKG_VERSION")));
    let text = serde_json::to_vec(&root).map_err(|e| fail(out, format!("cannot encode: {e}")))?;
    Ok(write_atomically(out, &glb_container(text, bin))?)
}

/// A GLB file from its JSON text and binary chunk (each padded to 4 bytes: the JSON with spaces, the binary with
/// zeros); the JSON's `buffers[0].byteLength` must already be the binary's padded length.
pub fn glb_container(mut json: Vec<u8>, mut bin: Vec<u8>) -> Vec<u8> {
    pad4(&mut json, b' ');
    pad4(&mut bin, 0);
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut glb = Vec::with_capacity(total);
    glb.extend_from_slice(b"glTF");
    glb.extend_from_slice(&2u32.to_le_bytes());
    glb.extend_from_slice(&(total as u32).to_le_bytes());
    glb.extend_from_slice(&(json.len() as u32).to_le_bytes());
    glb.extend_from_slice(b"JSON");
    glb.extend_from_slice(&json);
    glb.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    glb.extend_from_slice(b"BIN\0");
    glb.extend_from_slice(&bin);
    glb
}
