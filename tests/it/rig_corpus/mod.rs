//! Rig variants made from the bundled CC-licensed characters in code: the glTF JSON edited as `serde_json::Value`,
//! new accessors appended to the binary chunk, written back as GLB. Nothing is downloaded.
//!
//! The edits are the ones real exporters make: other joint names (Mixamo, Unreal, Rigify, VRM, `FootL`), an
//! armature node scaled and turned as FBX converters write it, other facings, A- and T-pose rests, extra parents,
//! ankles at other heights, several skins. Each keeps the mesh where it was at rest (inverse bind matrices are
//! rebuilt), so a variant is the same figure described another way.

#![allow(dead_code)]

mod parts;

use std::path::Path;

use glam::{Mat4, Quat, Vec3};
use serde_json::{Value, json};

/// The roles a variant names, in this order in every naming table.
pub const ROLES: [&str; 19] = [
    "hips", "spine", "chest", "neck", "head", "l_up", "l_low", "l_foot", "l_toe", "r_up", "r_low", "r_foot", "r_toe",
    "l_uarm", "l_farm", "l_hand", "r_uarm", "r_farm", "r_hand",
];

/// Index of a role in [`ROLES`].
pub fn role(name: &str) -> usize {
    ROLES.iter().position(|r| *r == name).unwrap_or_else(|| panic!("no role {name}"))
}

/// Joint names of a convention, in [`ROLES`] order.
pub fn names(convention: &str) -> [String; 19] {
    let n = |v: [&str; 19]| v.map(str::to_string);
    match convention {
        "mixamo" => n([
            "mixamorig:Hips",
            "mixamorig:Spine",
            "mixamorig:Spine1",
            "mixamorig:Neck",
            "mixamorig:Head",
            "mixamorig:LeftUpLeg",
            "mixamorig:LeftLeg",
            "mixamorig:LeftFoot",
            "mixamorig:LeftToeBase",
            "mixamorig:RightUpLeg",
            "mixamorig:RightLeg",
            "mixamorig:RightFoot",
            "mixamorig:RightToeBase",
            "mixamorig:LeftArm",
            "mixamorig:LeftForeArm",
            "mixamorig:LeftHand",
            "mixamorig:RightArm",
            "mixamorig:RightForeArm",
            "mixamorig:RightHand",
        ]),
        "mixamo-bare" => names("mixamo").map(|s| s.trim_start_matches("mixamorig:").to_string()),
        "unreal" => n([
            "pelvis",
            "spine_01",
            "spine_03",
            "neck_01",
            "head",
            "thigh_l",
            "calf_l",
            "foot_l",
            "ball_l",
            "thigh_r",
            "calf_r",
            "foot_r",
            "ball_r",
            "upperarm_l",
            "lowerarm_l",
            "hand_l",
            "upperarm_r",
            "lowerarm_r",
            "hand_r",
        ]),
        "rigify" => n([
            "DEF-spine",
            "DEF-spine.001",
            "DEF-spine.003",
            "DEF-spine.004",
            "DEF-spine.006",
            "DEF-thigh.L",
            "DEF-shin.L",
            "DEF-foot.L",
            "DEF-toe.L",
            "DEF-thigh.R",
            "DEF-shin.R",
            "DEF-foot.R",
            "DEF-toe.R",
            "DEF-upper_arm.L",
            "DEF-forearm.L",
            "DEF-hand.L",
            "DEF-upper_arm.R",
            "DEF-forearm.R",
            "DEF-hand.R",
        ]),
        "vrm" => n([
            "J_Bip_C_Hips",
            "J_Bip_C_Spine",
            "J_Bip_C_Chest",
            "J_Bip_C_Neck",
            "J_Bip_C_Head",
            "J_Bip_L_UpperLeg",
            "J_Bip_L_LowerLeg",
            "J_Bip_L_Foot",
            "J_Bip_L_ToeBase",
            "J_Bip_R_UpperLeg",
            "J_Bip_R_LowerLeg",
            "J_Bip_R_Foot",
            "J_Bip_R_ToeBase",
            "J_Bip_L_UpperArm",
            "J_Bip_L_LowerArm",
            "J_Bip_L_Hand",
            "J_Bip_R_UpperArm",
            "J_Bip_R_LowerArm",
            "J_Bip_R_Hand",
        ]),
        "footl" => n([
            "Hips",
            "Spine",
            "Chest",
            "Neck",
            "Head",
            "UpperLegL",
            "LowerLegL",
            "FootL",
            "ToeL",
            "UpperLegR",
            "LowerLegR",
            "FootR",
            "ToeR",
            "UpperArmL",
            "LowerArmL",
            "HandL",
            "UpperArmR",
            "LowerArmR",
            "HandR",
        ]),
        other => panic!("no convention {other}"),
    }
}

/// A glTF document and its one binary buffer.
#[derive(Clone)]
pub struct Glb {
    /// The JSON.
    pub json: Value,
    /// Buffer 0.
    pub bin: Vec<u8>,
}

fn components(kind: &str) -> usize {
    match kind {
        "SCALAR" => 1,
        "VEC2" => 2,
        "VEC3" => 3,
        "VEC4" => 4,
        "MAT4" => 16,
        other => panic!("accessor type {other}"),
    }
}

pub(crate) fn u(v: &Value) -> usize {
    v.as_u64().map_or(0, |x| x as usize)
}

impl Glb {
    /// Reads a GLB.
    pub fn read_glb(bytes: &[u8]) -> Self {
        assert_eq!(&bytes[..4], b"glTF");
        let word = |at: usize| u32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]) as usize;
        let json_len = word(12);
        let json: Value = serde_json::from_slice(&bytes[20..20 + json_len]).expect("GLB JSON");
        let bin_at = 20 + json_len;
        let bin =
            if bin_at + 8 <= bytes.len() { bytes[bin_at + 8..bin_at + 8 + word(bin_at)].to_vec() } else { vec![] };
        Self { json, bin }
    }

    /// Reads a .gltf with one external buffer.
    pub fn read_gltf(path: &Path) -> Self {
        let mut json: Value = serde_json::from_slice(&std::fs::read(path).expect("gltf")).expect("JSON");
        let uri = json["buffers"][0]["uri"].as_str().expect("buffer uri").to_string();
        let bin = std::fs::read(path.with_file_name(uri)).expect("bin");
        json["buffers"] = json!([{"byteLength": bin.len()}]);
        Self { json, bin }
    }

    /// The GLB bytes.
    pub fn to_glb(&self) -> Vec<u8> {
        let mut json = self.json.clone();
        let mut bin = self.bin.clone();
        while !bin.len().is_multiple_of(4) {
            bin.push(0);
        }
        json["buffers"] = json!([{"byteLength": bin.len()}]);
        footfall::walk::export::glb_container(serde_json::to_vec(&json).expect("JSON"), bin)
    }

    /// Writes the GLB to `path`.
    pub fn write(&self, path: &Path) {
        std::fs::write(path, self.to_glb()).expect("write GLB");
    }

    /// An accessor's values as floats (integers converted, normalised ones scaled to 0..1).
    pub fn read_floats(&self, accessor: usize) -> Vec<f32> {
        let a = &self.json["accessors"][accessor];
        let view = &self.json["bufferViews"][u(&a["bufferView"])];
        let width = components(a["type"].as_str().expect("type"));
        let ctype = u(&a["componentType"]);
        let size = match ctype {
            5120 | 5121 => 1,
            5122 | 5123 => 2,
            _ => 4,
        };
        let stride = view["byteStride"].as_u64().map_or(width * size, |s| s as usize);
        let start = u(&view["byteOffset"]) + u(&a["byteOffset"]);
        let normalized = a["normalized"].as_bool().unwrap_or(false);
        let mut out = Vec::with_capacity(u(&a["count"]) * width);
        for i in 0..u(&a["count"]) {
            for c in 0..width {
                let at = start + i * stride + c * size;
                let b = &self.bin[at..at + size];
                let v = match ctype {
                    5126 => f32::from_le_bytes([b[0], b[1], b[2], b[3]]),
                    5121 => b[0] as f32 / if normalized { 255.0 } else { 1.0 },
                    5123 => u16::from_le_bytes([b[0], b[1]]) as f32 / if normalized { 65535.0 } else { 1.0 },
                    5125 => u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f32,
                    other => panic!("component type {other}"),
                };
                out.push(v);
            }
        }
        out
    }

    /// Appends `bytes` as a buffer view (4-byte aligned) and returns its index.
    fn push_view(&mut self, bytes: Vec<u8>) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let offset = self.bin.len();
        self.bin.extend_from_slice(&bytes);
        let views = self.json["bufferViews"].as_array_mut().expect("views");
        views.push(json!({"buffer": 0, "byteOffset": offset, "byteLength": bytes.len()}));
        views.len() - 1
    }

    /// Appends a float accessor (with bounds) and returns its index.
    pub fn push_floats(&mut self, values: &[f32], kind: &str) -> usize {
        let width = components(kind);
        let view = self.push_view(values.iter().flat_map(|v| v.to_le_bytes()).collect());
        let mut min = vec![f32::INFINITY; width];
        let mut max = vec![f32::NEG_INFINITY; width];
        for chunk in values.chunks_exact(width) {
            for (c, v) in chunk.iter().enumerate() {
                min[c] = min[c].min(*v);
                max[c] = max[c].max(*v);
            }
        }
        let mut accessor =
            json!({"bufferView": view, "componentType": 5126, "count": values.len() / width, "type": kind});
        if kind != "MAT4" {
            accessor["min"] = json!(min);
            accessor["max"] = json!(max);
        }
        let accessors = self.json["accessors"].as_array_mut().expect("accessors");
        accessors.push(accessor);
        accessors.len() - 1
    }

    /// Appends an unsigned-short accessor and returns its index.
    pub fn push_u16(&mut self, values: &[u16], kind: &str) -> usize {
        let view = self.push_view(values.iter().flat_map(|v| v.to_le_bytes()).collect());
        let count = values.len() / components(kind);
        let accessors = self.json["accessors"].as_array_mut().expect("accessors");
        accessors.push(json!({"bufferView": view, "componentType": 5123, "count": count, "type": kind}));
        accessors.len() - 1
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.json["nodes"].as_array().map_or(0, Vec::len)
    }

    /// The node named `name`.
    pub fn node(&self, name: &str) -> usize {
        (0..self.node_count())
            .find(|&i| self.json["nodes"][i]["name"].as_str() == Some(name))
            .unwrap_or_else(|| panic!("no node {name}"))
    }

    /// The skin's joint nodes.
    pub fn skin_joints(&self, skin: usize) -> Vec<usize> {
        self.json["skins"][skin]["joints"].as_array().expect("joints").iter().map(u).collect()
    }

    /// Each node's parent.
    pub fn parents(&self) -> Vec<Option<usize>> {
        let mut parent = vec![None; self.node_count()];
        for i in 0..self.node_count() {
            for c in self.json["nodes"][i]["children"].as_array().into_iter().flatten() {
                parent[u(c)] = Some(i);
            }
        }
        parent
    }

    /// Children of a node.
    pub fn children(&self, node: usize) -> Vec<usize> {
        self.json["nodes"][node]["children"].as_array().into_iter().flatten().map(u).collect()
    }

    /// A node's local matrix.
    pub fn local(&self, node: usize) -> Mat4 {
        let n = &self.json["nodes"][node];
        let f = |v: &Value| -> Vec<f32> {
            v.as_array().into_iter().flatten().filter_map(|x| x.as_f64()).map(|x| x as f32).collect()
        };
        if n.get("matrix").is_some() {
            let m = f(&n["matrix"]);
            return Mat4::from_cols_slice(&m);
        }
        let t = f(&n["translation"]);
        let r = f(&n["rotation"]);
        let s = f(&n["scale"]);
        let t = if t.len() == 3 { Vec3::from_slice(&t) } else { Vec3::ZERO };
        let r = if r.len() == 4 { Quat::from_slice(&r).normalize() } else { Quat::IDENTITY };
        let s = if s.len() == 3 { Vec3::from_slice(&s) } else { Vec3::ONE };
        Mat4::from_scale_rotation_translation(s, r, t)
    }

    /// Sets a node's local transform (as TRS).
    pub fn set_local(&mut self, node: usize, m: Mat4) {
        let (s, r, t) = m.to_scale_rotation_translation();
        let n = self.json["nodes"][node].as_object_mut().expect("node");
        n.remove("matrix");
        n.insert("translation".into(), json!(t.to_array()));
        n.insert("rotation".into(), json!(r.normalize().to_array()));
        n.insert("scale".into(), json!(s.to_array()));
    }

    /// Every node's world matrix.
    pub fn world(&self) -> Vec<Mat4> {
        let parents = self.parents();
        let mut out: Vec<Option<Mat4>> = vec![None; self.node_count()];
        fn get(g: &Glb, parents: &[Option<usize>], out: &mut Vec<Option<Mat4>>, i: usize) -> Mat4 {
            if let Some(m) = out[i] {
                return m;
            }
            let m = match parents[i] {
                Some(p) => get(g, parents, out, p) * g.local(i),
                None => g.local(i),
            };
            out[i] = Some(m);
            m
        }
        (0..self.node_count()).map(|i| get(self, &parents, &mut out, i)).collect()
    }

    /// Renames a node.
    pub fn rename(&mut self, node: usize, name: &str) {
        self.json["nodes"][node]["name"] = json!(name);
    }

    /// Appends a node under `parent` (or as a scene root) and returns it.
    pub fn add_node(&mut self, name: &str, parent: Option<usize>, local: Mat4) -> usize {
        let nodes = self.json["nodes"].as_array_mut().expect("nodes");
        nodes.push(json!({"name": name}));
        let i = nodes.len() - 1;
        self.set_local(i, local);
        match parent {
            Some(p) => {
                let n = self.json["nodes"][p].as_object_mut().expect("node");
                let children = n.entry("children").or_insert(json!([]));
                children.as_array_mut().expect("children").push(json!(i));
            }
            None => self.json["scenes"][0]["nodes"].as_array_mut().expect("scene").push(json!(i)),
        }
        i
    }

    /// Puts a new node between `node` and its parent (or the scene); `compensate` keeps `node`'s world place.
    pub fn insert_parent(&mut self, node: usize, name: &str, local: Mat4, compensate: bool) -> usize {
        let parent = self.parents()[node];
        let world_before = self.world()[node];
        let new = self.add_node(name, parent, local);
        let list = match parent {
            Some(p) => &mut self.json["nodes"][p]["children"],
            None => &mut self.json["scenes"][0]["nodes"],
        };
        let list = list.as_array_mut().expect("list");
        list.retain(|c| u(c) != node);
        self.json["nodes"][new]["children"] = json!([node]);
        if compensate {
            let m = self.world()[new].inverse() * world_before;
            self.set_local(node, m);
        }
        new
    }

    /// Inverse bind matrices of a skin (identity where the file gives none).
    pub fn inverse_binds(&self, skin: usize) -> Vec<Mat4> {
        let joints = self.skin_joints(skin);
        match self.json["skins"][skin]["inverseBindMatrices"].as_u64() {
            Some(a) => self.read_floats(a as usize).chunks_exact(16).map(Mat4::from_cols_slice).collect(),
            None => vec![Mat4::IDENTITY; joints.len()],
        }
    }

    fn set_inverse_binds(&mut self, skin: usize, binds: &[Mat4]) {
        // Affine exactly, as glTF requires (products of rest matrices leave 0.99999994 where a 1 belongs).
        let affine = |m: &Mat4| {
            let mut m = *m;
            (m.x_axis.w, m.y_axis.w, m.z_axis.w, m.w_axis.w) = (0.0, 0.0, 0.0, 1.0);
            m
        };
        let flat: Vec<f32> = binds.iter().flat_map(|m| affine(m).to_cols_array()).collect();
        let a = self.push_floats(&flat, "MAT4");
        self.json["skins"][skin]["inverseBindMatrices"] = json!(a);
    }

    fn skin_count(&self) -> usize {
        self.json["skins"].as_array().map_or(0, Vec::len)
    }

    /// Runs `edit` (which may change node transforms and append nodes), then rebinds every skin so the mesh stays
    /// where it was at rest: `W'⁻¹ W B` for each joint.
    pub fn keep_mesh(&mut self, edit: impl FnOnce(&mut Glb)) {
        let before = self.world();
        edit(self);
        let after = self.world();
        for skin in 0..self.skin_count() {
            let binds: Vec<Mat4> = self
                .skin_joints(skin)
                .iter()
                .zip(self.inverse_binds(skin))
                .map(|(&j, b)| after[j].inverse() * before[j] * b)
                .collect();
            self.set_inverse_binds(skin, &binds);
        }
    }

    /// Runs `edit` (new rest transforms), then bakes the mesh into the new rest pose: vertices and normals skinned
    /// by the new pose become the bind mesh and the inverse binds the new joints' inverses. A-pose and T-pose rests.
    pub fn bake_pose(&mut self, edit: impl FnOnce(&mut Glb)) {
        edit(self);
        let after = self.world();
        let skinned: Vec<(usize, usize)> = (0..self.node_count())
            .filter_map(|i| {
                let n = &self.json["nodes"][i];
                Some((n["mesh"].as_u64()? as usize, n["skin"].as_u64()? as usize))
            })
            .collect();
        for &(mesh, skin) in &skinned {
            let joints = self.skin_joints(skin);
            let binds = self.inverse_binds(skin);
            let skinning: Vec<Mat4> = joints.iter().zip(&binds).map(|(&j, b)| after[j] * *b).collect();
            let prims = self.json["meshes"][mesh]["primitives"].as_array().expect("primitives").len();
            for p in 0..prims {
                let attr = self.json["meshes"][mesh]["primitives"][p]["attributes"].clone();
                let pos = self.read_floats(u(&attr["POSITION"]));
                let js = self.read_floats(u(&attr["JOINTS_0"]));
                let ws = self.read_floats(u(&attr["WEIGHTS_0"]));
                let normals = attr.get("NORMAL").map(|a| self.read_floats(u(a)));
                let mut new_pos = Vec::with_capacity(pos.len());
                let mut new_nrm = Vec::with_capacity(pos.len());
                for v in 0..pos.len() / 3 {
                    let sum: f32 = ws[4 * v..4 * v + 4].iter().sum::<f32>().max(1e-6);
                    let mut m = Mat4::ZERO;
                    for k in 0..4 {
                        m += skinning[js[4 * v + k] as usize] * (ws[4 * v + k] / sum);
                    }
                    new_pos.extend(m.transform_point3(Vec3::from_slice(&pos[3 * v..3 * v + 3])).to_array());
                    if let Some(n) = &normals {
                        let n = m.transform_vector3(Vec3::from_slice(&n[3 * v..3 * v + 3])).normalize_or(Vec3::Y);
                        new_nrm.extend(n.to_array());
                    }
                }
                let a = self.push_floats(&new_pos, "VEC3");
                self.json["meshes"][mesh]["primitives"][p]["attributes"]["POSITION"] = json!(a);
                if normals.is_some() {
                    let a = self.push_floats(&new_nrm, "VEC3");
                    self.json["meshes"][mesh]["primitives"][p]["attributes"]["NORMAL"] = json!(a);
                }
            }
            let binds: Vec<Mat4> = joints.iter().map(|&j| after[j].inverse()).collect();
            self.set_inverse_binds(skin, &binds);
        }
        // The mesh is now in scene space whatever nodes sit above it; glTF ignores a skinned mesh node's transform.
    }

    /// Scales and turns the armature node as FBX converters do: `armature` gets `· R · S(s)`, the joints below
    /// have their translations divided by `s`, so the figure keeps its size while the joints count in other units.
    pub fn scale_armature(&mut self, armature: usize, s: f32, turn: Quat) {
        self.keep_mesh(|g| {
            let a = g.local(armature);
            g.set_local(armature, a * Mat4::from_quat(turn) * Mat4::from_scale(Vec3::splat(s)));
            let unscale = Mat4::from_scale(Vec3::splat(1.0 / s));
            let scale = Mat4::from_scale(Vec3::splat(s));
            let mut stack: Vec<(usize, bool)> = g.children(armature).into_iter().map(|c| (c, true)).collect();
            while let Some((n, direct)) = stack.pop() {
                let l = g.local(n);
                let turned = if direct { Mat4::from_quat(turn.inverse()) * l } else { l };
                // A rigid mesh's node keeps its vertices' size: its parent's world now carries the scale.
                let rigid = g.json["nodes"][n].get("mesh").is_some() && g.json["nodes"][n].get("skin").is_none();
                assert!(!rigid || g.children(n).is_empty(), "a rigid mesh's node with children");
                g.set_local(n, if rigid { unscale * turned } else { unscale * turned * scale });
                stack.extend(g.children(n).into_iter().map(|c| (c, false)));
            }
        });
    }

    /// Turns a node's rest rotation so the bone from it to `child` points along `dir` (world), keeping the mesh
    /// bound to it: the bind pose is baked anew.
    pub fn aim(&mut self, node: usize, child: usize, dir: Vec3) {
        let w = self.world();
        let from = (w[child].w_axis - w[node].w_axis).truncate().normalize();
        let delta = Quat::from_rotation_arc(from, dir.normalize());
        let parent_rot = match self.parents()[node] {
            Some(p) => w[p].to_scale_rotation_translation().1,
            None => Quat::IDENTITY,
        };
        let (s, r, t) = self.local(node).to_scale_rotation_translation();
        let r = (parent_rot.inverse() * delta * parent_rot * r).normalize();
        self.set_local(node, Mat4::from_scale_rotation_translation(s, r, t));
    }

    /// Moves a node up by `dy` m (world) keeping its children's world places; use inside [`Glb::keep_mesh`].
    pub fn raise(&mut self, node: usize, dy: f32) {
        let w = self.world();
        let parent = self.parents()[node].map_or(Mat4::IDENTITY, |p| w[p]);
        let target = w[node].w_axis.truncate() + Vec3::new(0.0, dy, 0.0);
        let (s, r, _) = self.local(node).to_scale_rotation_translation();
        let t = parent.inverse().transform_point3(target);
        self.set_local(node, Mat4::from_scale_rotation_translation(s, r, t));
        let moved = self.world()[node];
        for c in self.children(node) {
            self.set_local(c, moved.inverse() * w[c]);
        }
    }

    /// Splits the first skinned mesh into `n` meshes, each on its own node with its own skin, as FBX exports of
    /// characters in parts write them: skin `k` lists the joints in another order (rotated by `k`), with its inverse
    /// binds and its part's joint indices to match.
    pub fn split_skins(&mut self, parts: &[&str]) {
        let n = parts.len();
        let node = (0..self.node_count()).find(|&i| self.json["nodes"][i].get("skin").is_some()).expect("skinned");
        let mesh = u(&self.json["nodes"][node]["mesh"]);
        let prim = self.json["meshes"][mesh]["primitives"][0].clone();
        let indices = u(&prim["indices"]);
        let acc = self.json["accessors"][indices].clone();
        let count = u(&acc["count"]);
        let size = match u(&acc["componentType"]) {
            5121 => 1,
            5123 => 2,
            _ => 4,
        };
        let per = (count / 3 / n) * 3;
        let skin = self.json["skins"][0].clone();
        let parent = self.parents()[node];
        for (k, part) in parts.iter().enumerate() {
            let (first, len) = (k * per, if k + 1 == n { count - k * per } else { per });
            let mut a = acc.clone();
            a["byteOffset"] = json!(u(&acc["byteOffset"]) + first * size);
            a["count"] = json!(len);
            a.as_object_mut().expect("accessor").remove("min");
            a.as_object_mut().expect("accessor").remove("max");
            let accessors = self.json["accessors"].as_array_mut().expect("accessors");
            accessors.push(a);
            let ai = accessors.len() - 1;
            let mut p = prim.clone();
            p["indices"] = json!(ai);
            let joints = self.skin_joints(0);
            let count = joints.len();
            if k > 0 {
                let old = self.read_floats(u(&prim["attributes"]["JOINTS_0"]));
                // Old joint i sits at (i + count - k) % count in the rotated list.
                let new: Vec<u16> = old.iter().map(|&i| ((i as usize + count - k % count) % count) as u16).collect();
                let ja = self.push_u16(&new, "VEC4");
                p["attributes"]["JOINTS_0"] = json!(ja);
            }
            let meshes = self.json["meshes"].as_array_mut().expect("meshes");
            meshes.push(json!({"name": part, "primitives": [p]}));
            let mi = meshes.len() - 1;
            let si = if k == 0 {
                0
            } else {
                let mut joints = self.skin_joints(0);
                let mut binds = self.inverse_binds(0);
                joints.rotate_left(k % count);
                binds.rotate_left(k % count);
                let flat: Vec<f32> = binds.iter().flat_map(|m| m.to_cols_array()).collect();
                let ibm = self.push_floats(&flat, "MAT4");
                let skins = self.json["skins"].as_array_mut().expect("skins");
                let mut s = skin.clone();
                s["name"] = json!(format!("skin{k}"));
                s["joints"] = json!(joints);
                s["inverseBindMatrices"] = json!(ibm);
                skins.push(s);
                skins.len() - 1
            };
            let i = self.add_node(part, parent, Mat4::IDENTITY);
            self.json["nodes"][i]["mesh"] = json!(mi);
            self.json["nodes"][i]["skin"] = json!(si);
        }
        // The original whole-mesh node goes: its parts replace it.
        let list = match parent {
            Some(p) => &mut self.json["nodes"][p]["children"],
            None => &mut self.json["scenes"][0]["nodes"],
        };
        list.as_array_mut().expect("list").retain(|c| u(c) != node);
        let o = self.json["nodes"][node].as_object_mut().expect("node");
        o.remove("mesh");
        o.remove("skin");
    }

    /// Lowest vertex at rest, skinned or rigid, m (world).
    pub fn rest_floor(&self) -> f32 {
        Glb::posed_vertices(&self.posed_meshes(), &self.world()).iter().map(|p| p.y).fold(f32::INFINITY, f32::min)
    }
}
