//! The glTF character loader on small structure-aware inputs: the fuzzer's bytes are decoded (`arbitrary`) into a
//! GLB of a few nodes, skins, meshes, accessors, buffer views and animations over a buffer of at most 512 bytes,
//! with indices mostly in range, numbers that may be huge, and a few bytes of the result optionally overwritten. Any
//! input gives a character or an error. (On CesiumMan-sized inputs this target ran 190 a second; these run
//! thousands.)
#![no_main]

use std::path::Path;

use footfall::walk::character::Character;
use libfuzzer_sys::arbitrary::{self, Arbitrary};
use libfuzzer_sys::fuzz_target;
use serde_json::{Value, json};

#[derive(Arbitrary, Debug)]
struct Doc {
    nodes: Vec<Node>,
    skins: Vec<Skin>,
    meshes: Vec<Vec<Primitive>>,
    accessors: Vec<Accessor>,
    views: Vec<View>,
    animations: Vec<Vec<Channel>>,
    buffer: Vec<u8>,
    /// A byteLength other than the buffer's.
    stated_length: Option<u16>,
    /// Bytes of the finished GLB overwritten: (position, value).
    corrupt: Vec<(u16, u8)>,
}

#[derive(Arbitrary, Debug)]
struct Node {
    children: Vec<u8>,
    mesh: Option<u8>,
    skin: Option<u8>,
    transform: Transform,
}

#[derive(Arbitrary, Debug)]
enum Transform {
    None,
    Trs { translation: Option<[f32; 3]>, rotation: Option<[f32; 4]>, scale: Option<[f32; 3]> },
    Matrix([f32; 16]),
}

#[derive(Arbitrary, Debug)]
struct Skin {
    joints: Vec<u8>,
    inverse_bind_matrices: Option<u8>,
}

#[derive(Arbitrary, Debug)]
struct Primitive {
    position: Option<u8>,
    normal: Option<u8>,
    texcoord: Option<u8>,
    joints: Option<u8>,
    weights: Option<u8>,
    indices: Option<u8>,
    mode: Option<u8>,
}

#[derive(Arbitrary, Debug)]
struct Accessor {
    view: Option<u8>,
    offset: u8,
    component: u8,
    kind: u8,
    count: Count,
    normalized: bool,
    sparse: Option<Sparse>,
}

#[derive(Arbitrary, Debug)]
enum Count {
    Small(u8),
    Any(u32),
}

#[derive(Arbitrary, Debug)]
struct Sparse {
    count: u8,
    indices_view: u8,
    indices_component: u8,
    values_view: u8,
}

#[derive(Arbitrary, Debug)]
struct View {
    offset: u16,
    length: u16,
    stride: Option<u8>,
}

#[derive(Arbitrary, Debug)]
struct Channel {
    node: u8,
    path: u8,
    input: u8,
    output: u8,
    interpolation: u8,
}

/// `i` as an index into `len` things: in range but for one value in `len + 1`, which validation must refuse.
fn index(i: u8, len: usize) -> usize {
    i as usize % (len + 1)
}

/// A number JSON can hold: non-finite ones become 1e39, which reads back as an f32 infinity.
fn number(x: f32) -> Value {
    if x.is_finite() { json!(x) } else { json!(1e39) }
}

fn numbers(xs: &[f32]) -> Value {
    Value::Array(xs.iter().map(|&x| number(x)).collect())
}

fn document(d: &Doc) -> Value {
    let (nodes, meshes, skins, accessors, views) =
        (d.nodes.len(), d.meshes.len(), d.skins.len(), d.accessors.len(), d.views.len());
    let nodes_json: Vec<Value> = d
        .nodes
        .iter()
        .map(|n| {
            let mut v = json!({});
            if !n.children.is_empty() {
                v["children"] = json!(n.children.iter().map(|&c| index(c, nodes)).collect::<Vec<_>>());
            }
            if let Some(m) = n.mesh {
                v["mesh"] = json!(index(m, meshes));
            }
            if let Some(s) = n.skin {
                v["skin"] = json!(index(s, skins));
            }
            match &n.transform {
                Transform::None => {}
                Transform::Trs { translation, rotation, scale } => {
                    if let Some(t) = translation {
                        v["translation"] = numbers(t);
                    }
                    if let Some(r) = rotation {
                        v["rotation"] = numbers(r);
                    }
                    if let Some(s) = scale {
                        v["scale"] = numbers(s);
                    }
                }
                Transform::Matrix(m) => v["matrix"] = numbers(m),
            }
            v
        })
        .collect();
    let skins_json: Vec<Value> = d
        .skins
        .iter()
        .map(|s| {
            let mut v = json!({"joints": s.joints.iter().map(|&j| index(j, nodes)).collect::<Vec<_>>()});
            if let Some(a) = s.inverse_bind_matrices {
                v["inverseBindMatrices"] = json!(index(a, accessors));
            }
            v
        })
        .collect();
    let meshes_json: Vec<Value> = d
        .meshes
        .iter()
        .map(|prims| {
            let prims: Vec<Value> = prims
                .iter()
                .map(|p| {
                    let mut attributes = json!({});
                    for (name, a) in [
                        ("POSITION", p.position),
                        ("NORMAL", p.normal),
                        ("TEXCOORD_0", p.texcoord),
                        ("JOINTS_0", p.joints),
                        ("WEIGHTS_0", p.weights),
                    ] {
                        if let Some(a) = a {
                            attributes[name] = json!(index(a, accessors));
                        }
                    }
                    let mut v = json!({"attributes": attributes});
                    if let Some(i) = p.indices {
                        v["indices"] = json!(index(i, accessors));
                    }
                    if let Some(m) = p.mode {
                        v["mode"] = json!(m % 8);
                    }
                    v
                })
                .collect();
            json!({"primitives": prims})
        })
        .collect();
    const COMPONENTS: [u32; 6] = [5120, 5121, 5122, 5123, 5125, 5126];
    const KINDS: [(&str, usize); 7] =
        [("SCALAR", 1), ("VEC2", 2), ("VEC3", 3), ("VEC4", 4), ("MAT2", 4), ("MAT3", 9), ("MAT4", 16)];
    let accessors_json: Vec<Value> = d
        .accessors
        .iter()
        .map(|a| {
            let (kind, n) = KINDS[a.kind as usize % KINDS.len()];
            let count = match a.count {
                Count::Small(c) => u64::from(c),
                Count::Any(c) => u64::from(c),
            };
            let mut v = json!({
                "componentType": COMPONENTS[a.component as usize % COMPONENTS.len()],
                "type": kind,
                "count": count,
                "byteOffset": a.offset,
                "min": vec![0.0; n],
                "max": vec![1.0; n],
            });
            if a.normalized {
                v["normalized"] = json!(true);
            }
            if let Some(view) = a.view {
                v["bufferView"] = json!(index(view, views));
            }
            if let Some(s) = &a.sparse {
                let indices_component = [5121, 5123, 5125][s.indices_component as usize % 3];
                v["sparse"] = json!({
                    "count": s.count,
                    "indices": {"bufferView": index(s.indices_view, views), "componentType": indices_component},
                    "values": {"bufferView": index(s.values_view, views)},
                });
            }
            v
        })
        .collect();
    let views_json: Vec<Value> = d
        .views
        .iter()
        .map(|w| {
            let mut v = json!({"buffer": 0, "byteOffset": w.offset, "byteLength": w.length});
            if let Some(s) = w.stride {
                v["byteStride"] = json!(s);
            }
            v
        })
        .collect();
    const PATHS: [&str; 4] = ["translation", "rotation", "scale", "weights"];
    const INTERPOLATIONS: [&str; 3] = ["LINEAR", "STEP", "CUBICSPLINE"];
    let animations_json: Vec<Value> = d
        .animations
        .iter()
        .map(|channels| {
            let samplers: Vec<Value> = channels
                .iter()
                .map(|c| {
                    json!({"input": index(c.input, accessors), "output": index(c.output, accessors),
                           "interpolation": INTERPOLATIONS[c.interpolation as usize % 3]})
                })
                .collect();
            let channels: Vec<Value> = channels
                .iter()
                .enumerate()
                .map(|(k, c)| {
                    json!({"sampler": k, "target": {"node": index(c.node, nodes), "path": PATHS[c.path as usize % 4]}})
                })
                .collect();
            json!({"samplers": samplers, "channels": channels})
        })
        .collect();
    let length = d.stated_length.map_or(d.buffer.len(), usize::from);
    json!({
        "asset": {"version": "2.0"},
        "nodes": nodes_json,
        "skins": skins_json,
        "meshes": meshes_json,
        "accessors": accessors_json,
        "bufferViews": views_json,
        "animations": animations_json,
        "buffers": [{"byteLength": length}],
    })
}

/// A GLB of `json` and `bin`.
fn glb(json: &[u8], bin: &[u8]) -> Vec<u8> {
    let pad = |n: usize| n.div_ceil(4) * 4;
    let total = 12 + 8 + pad(json.len()) + 8 + pad(bin.len());
    let mut out = Vec::with_capacity(total);
    out.extend(b"glTF");
    out.extend(2u32.to_le_bytes());
    out.extend((total as u32).to_le_bytes());
    out.extend((pad(json.len()) as u32).to_le_bytes());
    out.extend(b"JSON");
    out.extend(json);
    out.resize(20 + pad(json.len()), b' ');
    out.extend((pad(bin.len()) as u32).to_le_bytes());
    out.extend(b"BIN\0");
    out.extend(bin);
    out.resize(total, 0);
    out
}

fuzz_target!(|doc: Doc| {
    if doc.buffer.len() > 512 || doc.nodes.len() > 16 || doc.accessors.len() > 16 || doc.views.len() > 16 {
        return;
    }
    let json = document(&doc).to_string();
    let mut bytes = glb(json.as_bytes(), &doc.buffer);
    for &(at, value) in &doc.corrupt {
        let len = bytes.len();
        bytes[at as usize % len] = value;
    }
    if let Ok(c) = Character::from_slice(&bytes, Path::new("fuzz.glb")) {
        // Posing at rest and skinning walk every index the file gave.
        let _ = c.rest_floor_m();
        let _ = c.instances(&c.rest_pose(), glam::Mat4::IDENTITY);
    }
});
