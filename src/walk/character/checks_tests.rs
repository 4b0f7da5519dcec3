//! The checks on small glTF documents built here, one number changed at a time, so each check is seen to fail on
//! exactly what it names and to pass its boundary cases (the files in `tests/gltf_bad/` go through the whole loader).

use std::path::Path;

use serde_json::{Value, json};

use super::check;
use crate::walk::character::warnings::{Warning, Warnings};

/// A skinned triangle over two joints, its numbers in one buffer: accessor 0 POSITION, 1 JOINTS_0, 2 WEIGHTS_0,
/// 3 the inverse bind matrices, 4 the indices.
struct Doc {
    json: Value,
    buffer: Vec<u8>,
}

fn f32s(values: &[f32]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

fn u16s(values: &[u16]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

fn remove(object: &mut Value, key: &str) {
    if let Some(o) = object.as_object_mut() {
        o.remove(key);
    }
}

const IDENTITY: [f32; 16] = [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0];

impl Doc {
    fn new() -> Self {
        let mut doc = Doc {
            json: json!({
                "asset": {"version": "2.0"},
                "scene": 0,
                "scenes": [{"nodes": [0, 2]}],
                "nodes": [
                    {"name": "hips", "children": [1]},
                    {"name": "leg", "translation": [0.0, -0.5, 0.0]},
                    {"name": "body", "mesh": 0, "skin": 0}
                ],
                "skins": [{"joints": [0, 1], "inverseBindMatrices": 3}],
                "meshes": [{"name": "body", "primitives": [{
                    "attributes": {"POSITION": 0, "JOINTS_0": 1, "WEIGHTS_0": 2}, "indices": 4
                }]}],
                "accessors": [],
                "bufferViews": [],
                "buffers": [{"byteLength": 0}]
            }),
            buffer: Vec::new(),
        };
        let positions = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];
        doc.accessor(&f32s(&positions), 5126, "VEC3", 3);
        doc.json["accessors"][0]["min"] = json!([0.0, 0.0, 0.0]);
        doc.json["accessors"][0]["max"] = json!([1.0, 1.0, 0.0]);
        doc.accessor(&u16s(&[0, 1, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0]), 5123, "VEC4", 3);
        doc.accessor(&f32s(&[0.5, 0.5, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.25, 0.75, 0.0, 0.0]), 5126, "VEC4", 3);
        doc.accessor(&f32s(&[IDENTITY, IDENTITY].concat()), 5126, "MAT4", 2);
        doc.accessor(&u16s(&[0, 1, 2, 0]), 5123, "SCALAR", 3);
        doc
    }

    /// Appends `bytes` as a new buffer view and an accessor of `count` elements over it.
    fn accessor(&mut self, bytes: &[u8], component: u32, kind: &str, count: usize) {
        let offset = self.buffer.len();
        self.buffer.extend_from_slice(bytes);
        // Views start 4-byte aligned.
        while !self.buffer.len().is_multiple_of(4) {
            self.buffer.push(0);
        }
        let views = self.json["bufferViews"].as_array_mut().map_or(0, |v| v.len());
        if let Some(v) = self.json["bufferViews"].as_array_mut() {
            v.push(json!({"buffer": 0, "byteOffset": offset, "byteLength": bytes.len()}));
        }
        if let Some(a) = self.json["accessors"].as_array_mut() {
            a.push(json!({"bufferView": views, "componentType": component, "type": kind, "count": count}));
        }
        self.json["buffers"][0]["byteLength"] = json!(self.buffer.len());
    }

    /// Overwrites float `k` of accessor `a`'s data.
    fn set_f32(&mut self, a: usize, k: usize, value: f32) {
        let offset = self.json["bufferViews"][a]["byteOffset"].as_u64().unwrap_or(0) as usize + 4 * k;
        self.buffer[offset..offset + 4].copy_from_slice(&value.to_le_bytes());
    }

    /// Overwrites u16 `k` of accessor `a`'s data.
    fn set_u16(&mut self, a: usize, k: usize, value: u16) {
        let offset = self.json["bufferViews"][a]["byteOffset"].as_u64().unwrap_or(0) as usize + 2 * k;
        self.buffer[offset..offset + 2].copy_from_slice(&value.to_le_bytes());
    }

    /// The checks' verdict: their warnings, or their message.
    fn check(&self) -> Result<Vec<Warning>, String> {
        let bytes = serde_json::to_vec(&self.json).map_err(|e| e.to_string())?;
        let gltf = gltf::Gltf::from_slice(&bytes).map_err(|e| format!("not a valid test document: {e}"))?;
        let buffers = vec![gltf::buffer::Data(self.buffer.clone())];
        let mut warnings = Warnings::default();
        check(Path::new("t.gltf"), &gltf.document, &buffers, &mut warnings).map_err(|e| e.message)?;
        Ok(warnings.list())
    }

    fn refused(&self) -> String {
        match self.check() {
            Ok(w) => panic!("accepted, with warnings {w:?}"),
            Err(message) => message,
        }
    }
}

#[test]
fn a_sound_character_passes_without_a_word() {
    assert_eq!(Doc::new().check(), Ok(Vec::new()));
}

#[test]
fn a_node_with_a_number_that_is_not_finite_or_a_rotation_of_no_length_is_named() {
    let mut doc = Doc::new();
    doc.json["nodes"][1]["translation"] = json!([0.0, f32::MAX, 0.0]);
    assert_eq!(doc.check(), Ok(Vec::new()), "large is finite");
    doc.json["nodes"][1]["rotation"] = json!([0.0, 0.0, 0.0, 0.0]);
    let message = doc.refused();
    assert!(message.starts_with("node 1 'leg': its rotation has zero length"), "{message}");
    // Either side of the least length a rotation may have (1e-6).
    doc.json["nodes"][1]["rotation"] = json!([0.0, 0.0, 0.0, 2e-6]);
    assert_eq!(doc.check(), Ok(Vec::new()));
    doc.json["nodes"][1]["rotation"] = json!([0.0, 0.0, 0.0, 5e-7]);
    assert!(doc.refused().starts_with("node 1 'leg': its rotation has zero length"));
    // At exactly the least length (its square's root is the same f32) it is still too short.
    doc.json["nodes"][1]["rotation"] = json!([0.0, 0.0, 0.0, 1e-6f32]);
    assert!(doc.refused().starts_with("node 1 'leg': its rotation has zero length"));
    // JSON has no NaN, but a matrix of finite numbers can decompose into an infinite scale.
    let mut doc = Doc::new();
    remove(&mut doc.json["nodes"][1], "translation");
    doc.json["nodes"][1]["matrix"] = json!([f32::MAX, 0, 0, 0, 0, f32::MAX, 0, 0, 0, 0, f32::MAX, 0, 0, 0, 0, 1]);
    let message = doc.refused();
    assert!(message.starts_with("node 1 'leg': it has a number that is not finite"), "{message}");
}

#[test]
fn a_skin_without_joints_is_refused() {
    let mut doc = Doc::new();
    doc.json["skins"][0]["joints"] = json!([]);
    remove(&mut doc.json["skins"][0], "inverseBindMatrices");
    assert!(doc.refused().starts_with("skin 0 has no joints"), "{}", doc.refused());
}

#[test]
fn an_inverse_bind_matrix_that_is_not_finite_is_named_by_element_column_and_row() {
    let mut doc = Doc::new();
    // Matrix 1, element 6: column 1, row 2.
    doc.set_f32(3, 16 + 6, f32::NAN);
    let message = doc.refused();
    assert!(
        message.starts_with(
            "skin 0 inverse bind matrix 1 (joint 1, node 1 'leg'; accessor 3): element 6 (column 1, row 2) is NaN"
        ),
        "{message}"
    );
    let mut doc = Doc::new();
    doc.set_f32(3, 15, f32::INFINITY);
    assert!(doc.refused().contains("inverse bind matrix 0 (joint 0, node 0 'hips'; accessor 3): element 15"));
}

#[test]
fn an_inverse_bind_matrix_that_flattens_space_is_not_invertible_and_a_small_scale_is() {
    let mut doc = Doc::new();
    // A uniform scale of a millimetre is a matrix of another unit, invertible.
    for k in [0, 5, 10] {
        doc.set_f32(3, k, 1e-3);
    }
    assert_eq!(doc.check(), Ok(Vec::new()));
    // Two equal axes: determinant 0.
    doc.set_f32(3, 4, 1e-3);
    doc.set_f32(3, 5, 0.0);
    let message = doc.refused();
    assert!(message.starts_with("skin 0 inverse bind matrix 0 (joint 0, node 0 'hips'; accessor 3) is not invertible"));
    // Axes nearly parallel, just above and below the least relative determinant (1e-6).
    for (y, invertible) in [(2e-6, true), (5e-7, false)] {
        let mut doc = Doc::new();
        doc.set_f32(3, 4, 1.0);
        doc.set_f32(3, 5, y);
        assert_eq!(doc.check().is_ok(), invertible, "y = {y}: {:?}", doc.check());
    }
    // All zero: no axis has a length.
    let mut doc = Doc::new();
    for k in 0..16 {
        doc.set_f32(3, 16 + k, 0.0);
    }
    assert!(doc.refused().contains("inverse bind matrix 1"), "{}", doc.refused());
}

#[test]
fn inverse_bind_matrices_of_another_type_are_left_to_the_loader_to_refuse() {
    // Eight float VEC4s where two MAT4s belong, one of them NaN: not read as matrices here.
    let mut doc = Doc::new();
    doc.json["accessors"][3]["type"] = json!("VEC4");
    doc.json["accessors"][3]["count"] = json!(8);
    doc.set_f32(3, 0, f32::NAN);
    assert_eq!(doc.check(), Ok(Vec::new()));
}

#[test]
fn accessors_that_reach_past_their_view_or_have_no_elements_are_refused() {
    // Exactly as long as the view: fine. One more element: past its end.
    let mut doc = Doc::new();
    doc.json["accessors"][3]["count"] = json!(3);
    let message = doc.refused();
    assert!(
        message.starts_with(
            "skin 0 inverse bind matrices (accessor 3): its 3 elements reach past the end of buffer view 3"
        ),
        "{message}"
    );
    let mut doc = Doc::new();
    doc.json["accessors"][0]["count"] = json!(0);
    assert!(doc.refused().starts_with("mesh 'body' primitive 0 POSITION (accessor 0): has no elements"));
    // An offset into the view moves the end by as much.
    let mut doc = Doc::new();
    doc.json["accessors"][4]["byteOffset"] = json!(2);
    assert_eq!(doc.check(), Ok(Vec::new()), "3 indices from byte 2 end at byte 8, the view's length");
    doc.json["accessors"][4]["byteOffset"] = json!(4);
    assert!(doc.refused().starts_with("mesh 'body' primitive 0 indices (accessor 4): its 3 elements reach past"));
    // A view past its buffer.
    let mut doc = Doc::new();
    doc.json["bufferViews"][2]["byteOffset"] = json!(doc.buffer.len() - 40);
    let message = doc.refused();
    assert!(message.contains("WEIGHTS_0 (accessor 2)") && message.contains("buffer view 2"), "{message}");
}

#[test]
fn a_sparse_patch_holds_one_element_to_the_accessor_s_count_within_its_views() {
    let patch = |count: usize| {
        let mut doc = Doc::new();
        let indices = doc.json["bufferViews"].as_array().map_or(0, |v| v.len());
        doc.accessor(&u16s(&[1, 2]), 5123, "SCALAR", 2);
        doc.accessor(&f32s(&[0.0, 0.5, 0.0, 0.5, 0.0, 0.5]), 5126, "VEC3", 2);
        doc.json["accessors"][0]["sparse"] = json!({
            "count": count,
            "indices": {"bufferView": indices, "componentType": 5123},
            "values": {"bufferView": indices + 1}
        });
        doc
    };
    assert_eq!(patch(2).check(), Ok(Vec::new()));
    assert_eq!(patch(1).check(), Ok(Vec::new()));
    for count in [0, 4] {
        let message = patch(count).refused();
        assert!(
            message.starts_with(&format!(
                "mesh 'body' primitive 0 POSITION (accessor 0): has a sparse patch of {count} elements, where a patch \
                 holds 1 to its 3"
            )),
            "{message}"
        );
    }
    // Three patched elements where the views hold two: the indices' view is found short first, then the values'.
    let message = patch(3).refused();
    assert!(message.contains("its sparse patch: its 3 elements reach past the end of buffer view 5"), "{message}");
    let mut doc = patch(2);
    doc.json["bufferViews"][6]["byteLength"] = json!(12);
    let message = doc.refused();
    assert!(message.contains("its sparse patch: its 2 elements reach past the end of buffer view 6"), "{message}");
    // A patch over zeros, the accessor without a view of its own: only the patch's views are read.
    let mut doc = patch(2);
    remove(&mut doc.json["accessors"][0], "bufferView");
    assert_eq!(doc.check(), Ok(Vec::new()));
}

#[test]
fn a_position_normal_or_texture_coordinate_that_is_not_finite_is_named_by_vertex() {
    let mut doc = Doc::new();
    doc.set_f32(0, 7, f32::NAN);
    let message = doc.refused();
    assert!(
        message.starts_with("mesh 'body' primitive 0 POSITION (accessor 0): vertex 2 is [0.0, NaN, 0.0]"),
        "{message}"
    );
    let mut doc = Doc::new();
    doc.accessor(&f32s(&[0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, f32::NEG_INFINITY]), 5126, "VEC3", 3);
    doc.json["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = json!(5);
    assert!(doc.refused().starts_with("mesh 'body' primitive 0 NORMAL (accessor 5): vertex 2 is [0.0, 0.0, -inf]"));
    let mut doc = Doc::new();
    doc.accessor(&f32s(&[0.0, 0.0, f32::NAN, 1.0, 1.0, 1.0]), 5126, "VEC2", 3);
    doc.json["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_1"] = json!(5);
    assert!(doc.refused().starts_with("mesh 'body' primitive 0 TEXCOORD_1 (accessor 5): vertex 1 is [NaN, 1.0]"));
    // Texture coordinates stored as normalised integers are finite whatever their bits, and are not read as floats
    // (these bits, read as an f32, are a NaN).
    let mut doc = Doc::new();
    doc.accessor(&u16s(&[0xFFFF; 6]), 5123, "VEC2", 3);
    doc.json["accessors"][5]["normalized"] = json!(true);
    doc.json["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = json!(5);
    assert_eq!(doc.check(), Ok(Vec::new()));
    // Colours are not read: a NaN there is not the walk's business.
    let mut doc = Doc::new();
    doc.accessor(&f32s(&[f32::NAN; 9]), 5126, "VEC3", 3);
    doc.json["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = json!(5);
    assert_eq!(doc.check(), Ok(Vec::new()));
}

#[test]
fn joint_indices_stay_below_the_skin_s_joint_count() {
    let mut doc = Doc::new();
    doc.set_u16(1, 4 + 2, 1);
    assert_eq!(doc.check(), Ok(Vec::new()), "joint 1 of 2");
    doc.set_u16(1, 4 + 2, 2);
    let message = doc.refused();
    assert!(
        message.starts_with(
            "mesh 'body' primitive 0 JOINTS_0 (accessor 1): vertex 1 refers to joint 2 ([0, 1, 2, 0]), but skin 0 has 2"
        ),
        "{message}"
    );
}

#[test]
fn weights_are_finite_not_negative_and_not_all_zero_and_off_sums_are_warned_once() {
    let refused = |k: usize, value: f32| {
        let mut doc = Doc::new();
        doc.set_f32(2, k, value);
        doc.refused()
    };
    assert!(refused(1, f32::NAN).contains("vertex 0 has a weight that is not finite"));
    assert!(refused(5, -0.001).contains("WEIGHTS_0 (accessor 2): vertex 1 has a negative weight"));
    assert!(refused(4, 0.0).contains("vertex 1 has no weight on any joint"));
    // A vertex with weights summing to 1e-6 has none; to twice that, some, renormalised with the warning.
    assert!(refused(4, 1e-6).contains("vertex 1 has no weight on any joint"));
    let mut doc = Doc::new();
    doc.set_f32(2, 4, 2e-6);
    assert!(matches!(doc.check().as_deref(), Ok([Warning::WeightsRenormalised { off: 1, .. }])), "{:?}", doc.check());
    // Off by the tolerance (0.01) exactly: within it. By more: renormalised, with one warning naming the first.
    let mut doc = Doc::new();
    doc.set_f32(2, 4, 0.99);
    assert_eq!(doc.check(), Ok(Vec::new()));
    doc.set_f32(2, 4, 0.98);
    doc.set_f32(2, 9, 0.5);
    let warnings = doc.check();
    assert_eq!(
        warnings,
        Ok(vec![Warning::WeightsRenormalised {
            off: 2,
            vertices: 3,
            first: "mesh 'body' primitive 0 WEIGHTS_0 (accessor 2) vertex 1".into(),
            sum: 0.98
        }])
    );
}

#[test]
fn a_rigid_part_s_and_a_line_s_vertices_are_not_checked_as_a_skin_s() {
    // The same mesh on a node without a skin: its joints and weights are not read.
    let mut doc = Doc::new();
    doc.set_f32(2, 4, 0.0);
    doc.set_u16(1, 0, 9);
    remove(&mut doc.json["nodes"][2], "skin");
    assert_eq!(doc.check(), Ok(Vec::new()));
    // Lines are not drawn, so not read.
    let mut doc = Doc::new();
    doc.set_f32(0, 0, f32::NAN);
    doc.json["meshes"][0]["primitives"][0]["mode"] = json!(1);
    remove(&mut doc.json["meshes"][0]["primitives"][0], "indices");
    assert_eq!(doc.check(), Ok(Vec::new()));
}
