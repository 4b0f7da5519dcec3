//! The exported GLB against ground truth, and the glTF files users bring.
//!
//! Every bundled data set × `line`, `spiral`, `zigzag` is planned, stitched onto CesiumMan and exported; a reader
//! that shares no code with footfall (PyPI pygltflib, with the forward kinematics in tests/tools/glb_fk.py) gives
//! the joints' world positions, which must be the walk's own within 1 mm, and Khronos' glTF-Validator must find no
//! error. Variants of CesiumMan made here stand for what gltfpack, Sketchfab and three.js pipelines write
//! (quantized attributes, texture transforms, compressed meshes, extras).

use std::path::{Path, PathBuf};
use std::process::Command;

use footfall::motion::library::Library;
use footfall::planning::path::PathFile;
use footfall::planning::{Method, fit};
use footfall::walk::Walk;
use footfall::walk::character::Character;
use footfall::walk::export::write_glb;
use footfall::walk::retarget::character_map;
use footfall::walk::stitch::{StitchOptions, stitch};
use glam::{Mat4, Vec3};
use rayon::prelude::*;
use serde_json::{Value, json};

const DATASETS: [&str; 4] = ["bandai", "cmu-03", "cmu-07", "cmu-131"];
const PATHS: [&str; 3] = ["line", "spiral", "zigzag"];
/// Frames compared per walk, spread evenly from the first to the last.
const SAMPLES: usize = 20;

use crate::common::root;
use crate::rig_corpus::Glb;

fn cesium_man_file() -> PathBuf {
    root().join("assets/characters/CesiumMan.glb")
}

/// One data set's library, as `walk --library assets/mocap/SET` uses it (mirrored steps for `best`).
fn library(dataset: &str) -> &'static Library {
    crate::common::prepared(dataset)
}

fn walk_on(character: &Character, dataset: &str, path: &str, method: Method) -> Result<Walk, String> {
    let lib = library(dataset);
    let path = PathFile::builtin(path).expect("built-in");
    let plan = fit(lib, &path, method).map_err(|e| e.to_string())?;
    let map = character_map(character, None).expect("map");
    stitch(lib, &plan, character, &map, &StitchOptions { lock_feet: true, ..Default::default() })
        .map_err(|e| e.to_string())
}

fn on_request(var: &str, what: &str) -> bool {
    let skip = std::env::var_os(var).is_some_and(|v| v == "1");
    if skip {
        eprintln!("{var}=1: {what} skipped on request");
    }
    skip
}

/// The Python with pygltflib; panics with the fix when it is missing.
fn python() -> PathBuf {
    let python = crate::common::python();
    let out = Command::new(&python).args(["-c", "import pygltflib"]).output().expect("python runs");
    assert!(
        out.status.success(),
        "pygltflib missing in {}: run ./scripts/test.sh or `{} -m pip install pygltflib`\n{}",
        python.display(),
        python.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    python
}

/// Khronos' glTF-Validator on `file`: (errors, warnings, its report).
pub(crate) fn validate(file: &Path) -> (u64, u64, String) {
    let dir = std::env::var_os("FOOTFALL_GLTF_VALIDATOR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join("target/gltf-validator"));
    assert!(
        dir.join("node_modules/gltf-validator").exists(),
        "glTF-Validator not found in {}: run ./scripts/test.sh (npm install --prefix target/gltf-validator gltf-validator)",
        dir.display()
    );
    let out = Command::new("node")
        .arg(root().join("tests/tools/validate_gltf.js"))
        .arg(file)
        .env("NODE_PATH", dir.join("node_modules"))
        .output()
        .expect("node runs");
    let report = String::from_utf8_lossy(&out.stdout).into_owned();
    let v: Value = serde_json::from_str(&report).unwrap_or_else(|_| {
        panic!("validator gave no report on {}: {report}{}", file.display(), String::from_utf8_lossy(&out.stderr))
    });
    (v["errors"].as_u64().expect("errors"), v["warnings"].as_u64().expect("warnings"), report)
}

/// The walk's own joint world positions at `frame`, keyed by the joints' node indices in the glTF file.
fn joints_at(character: &Character, walk: &Walk, frame: usize) -> Vec<(usize, Vec3)> {
    let world = character.world_from_nodes(&walk.poses[frame], walk.world_from_model);
    character.joints.iter().map(|&j| (character.gltf_order[j], world[j].w_axis.truncate())).collect()
}

/// What glb_fk.py (pygltflib) finds: for each `(file, times)`, the world positions of the joints at the glTF node
/// indices `keys` at each time.
fn reader_positions(
    python: &Path,
    dir: &Path,
    requests: &[(PathBuf, Vec<f64>)],
    keys: &[Vec<usize>],
) -> Vec<Vec<Vec<[f64; 3]>>> {
    let body: Vec<Value> = requests.iter().map(|(file, times)| json!({"file": file, "times": times})).collect();
    let request_file = dir.join("requests.json");
    std::fs::write(&request_file, serde_json::to_vec(&body).expect("json")).expect("write");
    let out = Command::new(python)
        .arg(root().join("tests/tools/glb_fk.py"))
        .arg(&request_file)
        .output()
        .expect("python runs");
    assert!(out.status.success(), "glb_fk.py failed: {}", String::from_utf8_lossy(&out.stderr));
    let answers: Vec<Value> = serde_json::from_slice(&out.stdout).expect("glb_fk.py prints JSON");
    assert_eq!(answers.len(), requests.len());
    answers
        .iter()
        .zip(keys)
        .map(|(answer, keys)| {
            let joints: Vec<usize> = serde_json::from_value(answer["joints"].clone()).expect("joints");
            let positions: Vec<Vec<[f64; 3]>> = serde_json::from_value(answer["positions"].clone()).expect("positions");
            positions
                .iter()
                .map(|at_time| {
                    let by_node: std::collections::HashMap<usize, [f64; 3]> =
                        joints.iter().copied().zip(at_time.iter().copied()).collect();
                    keys.iter()
                        .map(|k| *by_node.get(k).unwrap_or_else(|| panic!("the reader has no joint at node {k}")))
                        .collect()
                })
                .collect()
        })
        .collect()
}

/// The largest distance, m, between footfall's joint positions and the reader's, over all times and joints.
fn worst_error(expected: &[Vec<(usize, Vec3)>], theirs: &[Vec<[f64; 3]>]) -> f64 {
    assert_eq!(expected.len(), theirs.len(), "one answer per time");
    let mut worst = 0.0f64;
    for (ours, got) in expected.iter().zip(theirs) {
        for ((_, p), q) in ours.iter().zip(got) {
            worst = worst.max((0..3).map(|i| (f64::from(p[i]) - q[i]).powi(2)).sum::<f64>().sqrt());
        }
    }
    worst
}

struct Case {
    dataset: &'static str,
    path: &'static str,
    file: PathBuf,
    frames: usize,
    times: Vec<f64>,
    expected: Vec<Vec<(usize, Vec3)>>,
}

#[test]
fn exported_glb_gives_the_walks_joints_in_an_independent_reader_and_validates() {
    let skip_python = on_request("FOOTFALL_SKIP_PYTHON_TESTS", "the pygltflib round trip");
    let skip_node = on_request("FOOTFALL_SKIP_NODE_TESTS", "glTF-Validator");
    let python = (!skip_python).then(python);
    let character = Character::load(&cesium_man_file()).expect("loads");
    let dir = tempfile::tempdir().expect("temp dir");
    // Built here, not inside the parallel jobs: a rayon worker waiting in one library's `OnceLock` may be handed
    // another job that waits on the same lock (a deadlock).
    for d in DATASETS {
        library(d);
    }
    let pairs: Vec<(&str, &str)> = DATASETS.iter().flat_map(|d| PATHS.iter().map(move |p| (*d, *p))).collect();
    let results: Vec<Result<Case, String>> = pairs
        .par_iter()
        .map(|&(dataset, path)| {
            let walk =
                walk_on(&character, dataset, path, Method::BEST).map_err(|e| format!("{dataset} × {path}: {e}"))?;
            let file = dir.path().join(format!("{dataset}-{path}.glb"));
            write_glb(&character, &walk, &file).expect("writes");
            let n = walk.poses.len();
            let frames: Vec<usize> = (0..SAMPLES).map(|i| i * (n - 1) / (SAMPLES - 1)).collect();
            // The exporter's key times, as f32, so the reader lands on keys rather than between them.
            let times = frames.iter().map(|&k| f64::from(k as f32 / walk.fps)).collect();
            let expected = frames.iter().map(|&k| joints_at(&character, &walk, k)).collect();
            Ok(Case { dataset, path, file, frames: n, times, expected })
        })
        .collect();
    // Every pair plans, subject 03 included: its two short box walks give 5 steps, 10 with their mirror images,
    // enough for `best` on all three paths (however badly it then follows them, which is not what is tested here).
    let cases: Vec<Case> = results.into_iter().map(|r| r.unwrap_or_else(|e| panic!("{e}"))).collect();
    let answers: Vec<Option<Vec<Vec<[f64; 3]>>>> = match &python {
        Some(python) => {
            let requests: Vec<(PathBuf, Vec<f64>)> = cases.iter().map(|c| (c.file.clone(), c.times.clone())).collect();
            let keys: Vec<Vec<usize>> =
                cases.iter().map(|c| c.expected[0].iter().map(|(node, _)| *node).collect()).collect();
            reader_positions(python, dir.path(), &requests, &keys).into_iter().map(Some).collect()
        }
        None => vec![None; cases.len()],
    };
    let mut table = String::from(
        "| data set | path | format | frames | frames checked | worst joint error (mm) | validator errors / warnings |\n|---|---|---|---|---|---|---|\n",
    );
    let mut failures = Vec::new();
    for (case, answer) in cases.iter().zip(&answers) {
        let worst = answer.as_ref().map(|theirs| worst_error(&case.expected, theirs));
        if let Some(w) = worst.filter(|&w| w >= 1e-3) {
            failures.push(format!("{} × {}: worst joint {:.3} mm", case.dataset, case.path, w * 1e3));
        }
        let validator = if skip_node {
            "skipped".to_string()
        } else {
            let (errors, warnings, report) = validate(&case.file);
            if errors > 0 {
                failures.push(format!("{} × {}: validator {report}", case.dataset, case.path));
            }
            format!("{errors} / {warnings}")
        };
        table.push_str(&format!(
            "| {} | {} | GLB | {} | {} | {} | {validator} |\n",
            case.dataset,
            case.path,
            case.frames,
            if worst.is_some() { case.times.len() } else { 0 },
            worst.map_or("skipped".to_string(), |w| format!("{:.4}", w * 1e3)),
        ));
    }
    println!("{table}");
    assert!(failures.is_empty(), "{}\n{table}", failures.join("\n"));
}

// ---- Variants of CesiumMan: what users' pipelines write. ----

/// A GLB's JSON and binary chunk, read by the rig corpus' GLB editor.
fn read_glb(bytes: &[u8]) -> (Value, Vec<u8>) {
    let Glb { json, bin } = Glb::read_glb(bytes);
    (json, bin)
}

/// `json` and `bin` as GLB bytes, `buffers[0]` sized to the (padded) binary chunk.
fn glb_bytes(json: &Value, bin: &[u8]) -> Vec<u8> {
    Glb { json: json.clone(), bin: bin.to_vec() }.to_glb()
}

/// CesiumMan's JSON and binary chunk, with `buffers[0]` its only buffer.
fn cesium_man_parts() -> (Value, Vec<u8>) {
    let (json, bin) = read_glb(&std::fs::read(cesium_man_file()).expect("reads"));
    assert_eq!(json["buffers"].as_array().map(Vec::len), Some(1));
    (json, bin)
}

/// A float accessor's values (tightly packed or strided), `width` per element.
fn floats(json: &Value, bin: &[u8], accessor: usize, width: usize) -> Vec<Vec<f32>> {
    let a = &json["accessors"][accessor];
    assert_eq!(a["componentType"], 5126, "accessor {accessor} is not float");
    assert!(a.get("sparse").is_none());
    let view = &json["bufferViews"][a["bufferView"].as_u64().expect("view") as usize];
    let start = view["byteOffset"].as_u64().unwrap_or(0) as usize + a["byteOffset"].as_u64().unwrap_or(0) as usize;
    let stride = view["byteStride"].as_u64().map_or(4 * width, |s| s as usize);
    (0..a["count"].as_u64().expect("count") as usize)
        .map(|i| {
            (0..width)
                .map(|c| {
                    let at = start + i * stride + 4 * c;
                    f32::from_le_bytes(bin[at..at + 4].try_into().expect("4 bytes"))
                })
                .collect()
        })
        .collect()
}

/// Appends `data` as a buffer view (4-byte aligned) and an accessor over it; returns the accessor's index.
fn push_accessor(json: &mut Value, bin: &mut Vec<u8>, data: &[u8], stride: Option<usize>, accessor: Value) -> usize {
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let mut view = json!({"buffer": 0, "byteOffset": bin.len(), "byteLength": data.len()});
    if let Some(s) = stride {
        view["byteStride"] = json!(s);
        view["target"] = json!(34962);
    }
    bin.extend_from_slice(data);
    let views = json["bufferViews"].as_array_mut().expect("views");
    views.push(view);
    let mut accessor = accessor;
    accessor["bufferView"] = json!(views.len() - 1);
    let accessors = json["accessors"].as_array_mut().expect("accessors");
    accessors.push(accessor);
    accessors.len() - 1
}

/// The skinned primitives' `(mesh, primitive)` indices.
fn skinned_primitives(json: &Value) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    for n in json["nodes"].as_array().expect("nodes") {
        if let (Some(m), Some(_)) = (n["mesh"].as_u64(), n.get("skin")) {
            let count = json["meshes"][m as usize]["primitives"].as_array().map_or(0, Vec::len);
            out.extend((0..count).map(|p| (m as usize, p)));
        }
    }
    out.sort_unstable();
    out.dedup();
    out
}

fn require(json: &mut Value, extension: &str) {
    for key in ["extensionsUsed", "extensionsRequired"] {
        let list = json[key].as_array_mut().map(std::mem::take).unwrap_or_default();
        let mut list: Vec<Value> = list.into_iter().filter(|e| e != extension).collect();
        list.push(json!(extension));
        json[key] = json!(list);
    }
}

/// CesiumMan as gltfpack writes it: positions as normalized u16 (the dequantization folded into the inverse bind
/// matrices, since glTF skinning ignores the skinned mesh node's own transform, where a static mesh would carry a
/// node scale), normals as normalized i8, weights as normalized u8, texture coordinates as normalized u16 undone by a
/// `KHR_texture_transform` on the base colour texture; both extensions required.
fn quantized_cesium_man() -> Vec<u8> {
    let (mut json, mut bin) = cesium_man_parts();
    let prims = skinned_primitives(&json);
    let attribute = |json: &Value, (m, p): (usize, usize), name: &str| {
        json["meshes"][m]["primitives"][p]["attributes"][name].as_u64().map(|a| a as usize)
    };
    // One box for every skinned position, a cube so the folded scale is uniform and normals stay unsheared.
    let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    let (mut uv_lo, mut uv_hi) = ([f32::INFINITY; 2], [f32::NEG_INFINITY; 2]);
    for &prim in &prims {
        for p in floats(&json, &bin, attribute(&json, prim, "POSITION").expect("POSITION"), 3) {
            lo = lo.min(Vec3::from_slice(&p));
            hi = hi.max(Vec3::from_slice(&p));
        }
        for uv in floats(&json, &bin, attribute(&json, prim, "TEXCOORD_0").expect("TEXCOORD_0"), 2) {
            for c in 0..2 {
                uv_lo[c] = uv_lo[c].min(uv[c]);
                uv_hi[c] = uv_hi[c].max(uv[c]);
            }
        }
    }
    let extent = (hi - lo).max_element();
    let uv_range = [uv_hi[0] - uv_lo[0], uv_hi[1] - uv_lo[1]];
    for &(m, p) in &prims {
        let prim = (m, p);
        let positions = floats(&json, &bin, attribute(&json, prim, "POSITION").expect("POSITION"), 3);
        let mut data = Vec::new();
        let (mut qmin, mut qmax) = ([u16::MAX; 3], [0u16; 3]);
        for v in &positions {
            for c in 0..3 {
                let q = (((v[c] - lo[c]) / extent) * 65535.0).round() as u16;
                qmin[c] = qmin[c].min(q);
                qmax[c] = qmax[c].max(q);
                data.extend_from_slice(&q.to_le_bytes());
            }
            data.extend_from_slice(&[0, 0]);
        }
        let a = json!({"componentType": 5123, "normalized": true, "count": positions.len(), "type": "VEC3",
                        "min": qmin, "max": qmax});
        let a = push_accessor(&mut json, &mut bin, &data, Some(8), a);
        json["meshes"][m]["primitives"][p]["attributes"]["POSITION"] = json!(a);
        let normals = floats(&json, &bin, attribute(&json, prim, "NORMAL").expect("NORMAL"), 3);
        let data: Vec<u8> = normals
            .iter()
            .flat_map(|n| {
                let n = Vec3::from_slice(n).normalize();
                [n.x, n.y, n.z, 0.0].map(|c| ((c * 127.0).round() as i8) as u8)
            })
            .collect();
        let a = json!({"componentType": 5120, "normalized": true, "count": normals.len(), "type": "VEC3"});
        let a = push_accessor(&mut json, &mut bin, &data, Some(4), a);
        json["meshes"][m]["primitives"][p]["attributes"]["NORMAL"] = json!(a);
        let uvs = floats(&json, &bin, attribute(&json, prim, "TEXCOORD_0").expect("TEXCOORD_0"), 2);
        let data: Vec<u8> = uvs
            .iter()
            .flat_map(|uv| {
                let q = |c: usize| ((((uv[c] - uv_lo[c]) / uv_range[c]) * 65535.0).round() as u16).to_le_bytes();
                [q(0), q(1)].concat()
            })
            .collect();
        let a = json!({"componentType": 5123, "normalized": true, "count": uvs.len(), "type": "VEC2"});
        let a = push_accessor(&mut json, &mut bin, &data, Some(4), a);
        json["meshes"][m]["primitives"][p]["attributes"]["TEXCOORD_0"] = json!(a);
        // Weights as normalized u8 (core glTF, but what gltfpack writes alongside).
        let weights = floats(&json, &bin, attribute(&json, prim, "WEIGHTS_0").expect("WEIGHTS_0"), 4);
        let data: Vec<u8> = weights
            .iter()
            .flat_map(|w| {
                let sum: f32 = w.iter().sum();
                let mut q = [0, 1, 2, 3].map(|c| (w[c] / sum * 255.0).round() as i32);
                // Rounded weights must still sum to exactly 255: the largest takes up the difference.
                let largest = (0..4).max_by_key(|&c| q[c]).unwrap_or(0);
                q[largest] += 255 - q.iter().sum::<i32>();
                q.map(|c| c as u8)
            })
            .collect();
        let a = json!({"componentType": 5121, "normalized": true, "count": weights.len(), "type": "VEC4"});
        let a = push_accessor(&mut json, &mut bin, &data, Some(4), a);
        json["meshes"][m]["primitives"][p]["attributes"]["WEIGHTS_0"] = json!(a);
        let material = json["meshes"][m]["primitives"][p]["material"].as_u64().expect("material") as usize;
        json["materials"][material]["pbrMetallicRoughness"]["baseColorTexture"]["extensions"] =
            json!({"KHR_texture_transform": {"offset": uv_lo, "scale": uv_range}});
    }
    // The mesh now spans the unit cube: each joint's inverse bind matrix takes it back to where it was bound.
    let ibm = json["skins"][0]["inverseBindMatrices"].as_u64().expect("inverse bind matrices") as usize;
    let dequantize = Mat4::from_translation(lo) * Mat4::from_scale(Vec3::splat(extent));
    let data: Vec<f32> = floats(&json, &bin, ibm, 16)
        .iter()
        .flat_map(|m| (Mat4::from_cols_slice(m) * dequantize).to_cols_array())
        .collect();
    let count = data.len() / 16;
    let a = json!({"componentType": 5126, "count": count, "type": "MAT4"});
    json["skins"][0]["inverseBindMatrices"] = json!(push_accessor(&mut json, &mut bin, bytemuck_f32(&data), None, a));
    require(&mut json, "KHR_mesh_quantization");
    require(&mut json, "KHR_texture_transform");
    glb_bytes(&json, &bin)
}

fn bytemuck_f32(v: &[f32]) -> &[u8] {
    bytemuck::cast_slice(v)
}

/// Skinned rest-pose vertex positions of every mesh, placed as the renderer places them.
fn rest_vertices(c: &Character) -> Vec<Vec<Vec3>> {
    c.instances(&c.rest_pose(), Mat4::IDENTITY)
        .iter()
        .map(|inst| {
            inst.mesh
                .positions
                .iter()
                .zip(inst.mesh.joints.iter().zip(&inst.mesh.weights))
                .map(|(p, (j, w))| {
                    (0..4)
                        .map(|k| inst.joint_matrices[j[k] as usize].transform_point3(Vec3::from(*p)) * w[k])
                        .sum::<Vec3>()
                })
                .collect()
        })
        .collect()
}

fn write_variant(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let file = dir.join(name);
    std::fs::write(&file, bytes).expect("write");
    file
}

#[test]
fn quantized_and_texture_transformed_files_load_and_decode_like_the_original() {
    let original = Character::load(&cesium_man_file()).expect("loads");
    let dir = tempfile::tempdir().expect("temp dir");
    let file = write_variant(dir.path(), "quantized.glb", &quantized_cesium_man());
    let quantized = Character::load(&file).unwrap_or_else(|e| panic!("a KHR_mesh_quantization file loads: {e}"));
    assert_eq!(quantized.meshes.len(), original.meshes.len());
    let (ours, theirs) = (rest_vertices(&original), rest_vertices(&quantized));
    let mut worst = 0.0f32;
    for (a, b) in ours.iter().zip(&theirs) {
        assert_eq!(a.len(), b.len());
        worst = a.iter().zip(b).map(|(p, q)| p.distance(*q)).fold(worst, f32::max);
    }
    // A u16 step over CesiumMan's 1.5 m is 23 µm.
    assert!(worst < 1e-4, "quantized positions decode {:.3} mm off", worst * 1e3);
    assert!((original.rest_floor_m() - quantized.rest_floor_m()).abs() < 1e-4);
    for (a, b) in original.meshes.iter().zip(&quantized.meshes) {
        let uv =
            a.uvs.iter().zip(&b.uvs).map(|(p, q)| (p[0] - q[0]).abs().max((p[1] - q[1]).abs())).fold(0.0, f32::max);
        assert!(uv < 1e-4, "texture coordinates through KHR_texture_transform are {uv} off");
        let dot = a.normals.iter().zip(&b.normals).map(|(p, q)| Vec3::from(*p).dot(Vec3::from(*q))).fold(1.0, f32::min);
        assert!(dot > 0.999, "normals decode up to {:.2}° off", dot.acos().to_degrees());
        let w =
            a.weights.iter().flatten().zip(b.weights.iter().flatten()).map(|(p, q)| (p - q).abs()).fold(0.0, f32::max);
        // Half a step (0.002) per weight, then renormalized to sum 1.
        assert!(w < 6e-3, "u8 weights decode {w} off");
        assert_eq!(a.joints, b.joints);
        assert_eq!(a.indices, b.indices);
    }
    // It walks and exports, and the export still declares the extensions its data needs.
    let walk = walk_on(&quantized, "cmu-07", "line", Method::GREEDY).expect("walks");
    let out = dir.path().join("quantized-walk.glb");
    write_glb(&quantized, &walk, &out).expect("exports");
    let (json, _) = read_glb(&std::fs::read(&out).expect("reads"));
    for ext in ["KHR_mesh_quantization", "KHR_texture_transform"] {
        assert!(json["extensionsRequired"].as_array().is_some_and(|l| l.contains(&json!(ext))), "{ext} kept");
    }
    Character::load(&out).expect("the export loads back");
    if !on_request("FOOTFALL_SKIP_NODE_TESTS", "glTF-Validator") {
        let (errors, _, report) = validate(&file);
        assert_eq!(errors, 0, "the variant itself is valid glTF: {report}");
        let (errors, _, report) = validate(&out);
        assert_eq!(errors, 0, "{report}");
    }

    // A texture transform alone, rotated: UVs as the extension's T·R·S gives them.
    let (mut json, bin) = cesium_man_parts();
    let (offset, rotation, scale) = ([0.1f32, 0.2], 0.3f32, [2.0f32, 0.5]);
    for (m, p) in skinned_primitives(&json) {
        let material = json["meshes"][m]["primitives"][p]["material"].as_u64().expect("material") as usize;
        json["materials"][material]["pbrMetallicRoughness"]["baseColorTexture"]["extensions"] =
            json!({"KHR_texture_transform": {"offset": offset, "rotation": rotation, "scale": scale}});
    }
    require(&mut json, "KHR_texture_transform");
    let file = write_variant(dir.path(), "texture-transform.glb", &glb_bytes(&json, &bin));
    let transformed = Character::load(&file).unwrap_or_else(|e| panic!("a KHR_texture_transform file loads: {e}"));
    let (s, c) = rotation.sin_cos();
    for (a, b) in original.meshes.iter().zip(&transformed.meshes) {
        for (uv, got) in a.uvs.iter().zip(&b.uvs) {
            let (u, v) = (uv[0] * scale[0], uv[1] * scale[1]);
            let want = [c * u + s * v + offset[0], -s * u + c * v + offset[1]];
            assert!((want[0] - got[0]).abs() < 1e-5 && (want[1] - got[1]).abs() < 1e-5, "{want:?} vs {got:?}");
        }
    }
}

#[test]
fn compressed_files_are_refused_with_the_command_that_decompresses_them() {
    let dir = tempfile::tempdir().expect("temp dir");
    for ext in ["KHR_draco_mesh_compression", "EXT_meshopt_compression"] {
        let (mut json, bin) = cesium_man_parts();
        require(&mut json, ext);
        let file = write_variant(dir.path(), &format!("{ext}.glb"), &glb_bytes(&json, &bin));
        let err = Character::load(&file).expect_err("compressed meshes are refused");
        let said = format!(
            "its meshes are compressed ({ext} in extensionsRequired), which footfall cannot decode; decompress it first \
             with glTF-Transform: npx @gltf-transform/cli copy {ext}.glb uncompressed.glb"
        );
        assert_eq!((&err.path, &err.message), (&file, &said), "names the file and the command");
        let bytes = std::fs::read(&file).expect("reads");
        let err = Character::from_slice(&bytes, &file).expect_err("from bytes too").to_string();
        assert!(err.contains(ext), "{err}");
    }
    let (mut json, bin) = cesium_man_parts();
    require(&mut json, "EXT_not_a_real_extension");
    let file = write_variant(dir.path(), "unknown.glb", &glb_bytes(&json, &bin));
    let err = Character::load(&file).expect_err("an unknown required extension");
    // The extensions it reads follow, as many as the glTF reader's features enable.
    let (said, readable) = err.message.split_once("; expected none beyond ").unwrap_or_default();
    assert_eq!(
        (&err.path, said),
        (&file, "requires the glTF extension EXT_not_a_real_extension, which footfall cannot read")
    );
    assert!(readable.starts_with("KHR_mesh_quantization, "), "{err}");
}

#[test]
fn the_export_keeps_the_inputs_extras_and_the_extensions_that_still_apply() {
    let (mut json, bin) = cesium_man_parts();
    json["asset"]["extras"] = json!({"pipeline": "studio 7", "take": 3});
    json["extras"] = json!({"root note": "kept"});
    let joint = json["skins"][0]["joints"][1].as_u64().expect("a joint") as usize;
    let joint_name = json["nodes"][joint]["name"].as_str().expect("named").to_string();
    json["nodes"][joint]["extras"] = json!({"bone tag": "spine"});
    json["meshes"][0]["extras"] = json!({"lod": 0});
    json["materials"][0]["extras"] = json!({"shader": "skin"});
    json["materials"][0]["extensions"] = json!({"KHR_materials_emissive_strength": {"emissiveStrength": 2.0}});
    json["extensionsUsed"] = json!(["KHR_materials_emissive_strength"]);
    // An extension only the input's animation used does not apply to the walk that replaces it.
    json["animations"][0]["extensions"] = json!({"EXT_only_on_the_animation": {}});
    json["extensionsUsed"].as_array_mut().expect("list").push(json!("EXT_only_on_the_animation"));
    let dir = tempfile::tempdir().expect("temp dir");
    let file = write_variant(dir.path(), "extras.glb", &glb_bytes(&json, &bin));
    let character = Character::load(&file).expect("loads");
    let walk = walk_on(&character, "cmu-07", "line", Method::GREEDY).expect("walks");
    let out = dir.path().join("extras-walk.glb");
    write_glb(&character, &walk, &out).expect("exports");
    let (back, _) = read_glb(&std::fs::read(&out).expect("reads"));
    assert_eq!(back["asset"]["extras"], json["asset"]["extras"]);
    assert_eq!(back["extras"], json["extras"]);
    let node =
        back["nodes"].as_array().expect("nodes").iter().find(|n| n["name"] == joint_name.as_str()).expect("node");
    assert_eq!(node["extras"], json!({"bone tag": "spine"}));
    assert_eq!(back["meshes"][0]["extras"], json!({"lod": 0}));
    assert_eq!(back["materials"][0]["extras"], json!({"shader": "skin"}));
    assert_eq!(back["materials"][0]["extensions"], json["materials"][0]["extensions"]);
    assert_eq!(back["extensionsUsed"], json!(["KHR_materials_emissive_strength"]), "{}", back["extensionsUsed"]);
    if !on_request("FOOTFALL_SKIP_NODE_TESTS", "glTF-Validator") {
        let (errors, _, report) = validate(&out);
        assert_eq!(errors, 0, "{report}");
    }
}

#[test]
fn footfalls_reader_and_pygltflib_agree_between_keys_with_linear_and_step_interpolation() {
    // The reader's interpolation is checked here, where the walk's checks land on keys: CesiumMan's own clip read
    // by both, sampled between its keys, as written (LINEAR) and with every sampler switched to STEP.
    if on_request("FOOTFALL_SKIP_PYTHON_TESTS", "the pygltflib check") {
        return;
    }
    let python = python();
    let dir = tempfile::tempdir().expect("temp dir");
    let (json, bin) = cesium_man_parts();
    let mut step = json.clone();
    for s in step["animations"][0]["samplers"].as_array_mut().expect("samplers") {
        s["interpolation"] = json!("STEP");
    }
    let mut requests = Vec::new();
    let (mut expected, mut keys) = (Vec::new(), Vec::new());
    for (name, doc) in [("linear.glb", &json), ("step.glb", &step)] {
        let file = write_variant(dir.path(), name, &glb_bytes(doc, &bin));
        let c = Character::load(&file).expect("loads");
        let duration = c.animations[0].duration_s;
        // Off the keys (about 24 a second) by an uneven fraction of the spacing.
        let times: Vec<f32> = (0..SAMPLES).map(|i| duration * (i as f32 + 0.37) / SAMPLES as f32).collect();
        let at: Vec<Vec<(usize, Vec3)>> = times
            .iter()
            .map(|&t| {
                let world = c.world_from_nodes(&c.animated_pose(0, t), Mat4::IDENTITY);
                c.joints.iter().map(|&j| (c.gltf_order[j], world[j].w_axis.truncate())).collect()
            })
            .collect();
        keys.push(at[0].iter().map(|(n, _)| *n).collect::<Vec<_>>());
        expected.push(at);
        requests.push((file, times.iter().map(|&t| f64::from(t)).collect::<Vec<_>>()));
    }
    let answers = reader_positions(&python, dir.path(), &requests, &keys);
    // Between keys the two interpolations must tell apart, or the check below proves nothing.
    let linear_as_f64: Vec<Vec<[f64; 3]>> =
        expected[0].iter().map(|at| at.iter().map(|(_, p)| p.to_array().map(f64::from)).collect()).collect();
    let apart = worst_error(&expected[1], &linear_as_f64);
    assert!(apart > 5e-3, "STEP and LINEAR differ by only {:.2} mm", apart * 1e3);
    for ((name, ours), theirs) in ["LINEAR", "STEP"].iter().zip(&expected).zip(&answers) {
        let w = worst_error(ours, theirs);
        assert!(w < 1e-3, "{name}: footfall and pygltflib differ by {:.3} mm between keys", w * 1e3);
    }
}
