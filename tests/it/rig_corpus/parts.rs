//! Characters as people ship them, made from the bundled rigs: meshes cut into rigid pieces hung on their joints (no
//! skin), feet moved out of the leg chains as IK controls with pole targets beside them, morph targets and animations
//! of the character's own. And the figure's mesh posed by this test's own arithmetic, skinned and rigid alike.

use std::collections::BTreeMap;

use glam::{Mat4, Quat, Vec3};
use serde_json::json;

use super::{Glb, u};

/// A mesh primitive's data as the test needs it: rest positions, and how each vertex is carried.
pub struct PosedMesh {
    /// Positions as the file stores them (bind space for a skin, the node's space for a rigid mesh).
    positions: Vec<Vec3>,
    carried: Carried,
}

enum Carried {
    /// Per vertex four (skin joint index, weight); the skin's joint nodes and inverse binds.
    Skin { weights: Vec<[(usize, f32); 4]>, joints: Vec<usize>, binds: Vec<Mat4> },
    /// The node it hangs on.
    Rigid(usize),
}

impl Glb {
    /// Every mesh primitive on a node, with what carries its vertices.
    pub fn posed_meshes(&self) -> Vec<PosedMesh> {
        let mut out = Vec::new();
        for i in 0..self.node_count() {
            let n = &self.json["nodes"][i];
            let Some(mesh) = n["mesh"].as_u64() else { continue };
            for p in self.json["meshes"][mesh as usize]["primitives"].as_array().expect("prims") {
                let pos = self.read_floats(u(&p["attributes"]["POSITION"]));
                let positions: Vec<Vec3> = pos.chunks_exact(3).map(Vec3::from_slice).collect();
                let carried = match n["skin"].as_u64() {
                    None => Carried::Rigid(i),
                    Some(skin) => {
                        let js = self.read_floats(u(&p["attributes"]["JOINTS_0"]));
                        let ws = self.read_floats(u(&p["attributes"]["WEIGHTS_0"]));
                        let weights = js
                            .chunks_exact(4)
                            .zip(ws.chunks_exact(4))
                            .map(|(j, w)| {
                                let sum: f32 = w.iter().sum::<f32>().max(1e-6);
                                std::array::from_fn(|k| (j[k] as usize, w[k] / sum))
                            })
                            .collect();
                        let (joints, binds) = (self.skin_joints(skin as usize), self.inverse_binds(skin as usize));
                        Carried::Skin { weights, joints, binds }
                    }
                };
                out.push(PosedMesh { positions, carried });
            }
        }
        out
    }

    /// [`Glb::posed_meshes`] with only the vertices lower than `height_m` at rest (world, m).
    pub fn posed_meshes_below(&self, height_m: f32) -> Vec<PosedMesh> {
        let world = self.world();
        self.posed_meshes()
            .into_iter()
            .map(|m| {
                let rest = Glb::posed_vertices(std::slice::from_ref(&m), &world);
                let keep: Vec<bool> = rest.iter().map(|p| p.y < height_m).collect();
                let positions = m.positions.iter().zip(&keep).filter(|(_, k)| **k).map(|(p, _)| *p).collect();
                let carried = match m.carried {
                    Carried::Skin { weights, joints, binds } => Carried::Skin {
                        weights: weights.into_iter().zip(&keep).filter(|(_, k)| **k).map(|(w, _)| w).collect(),
                        joints,
                        binds,
                    },
                    rigid => rigid,
                };
                PosedMesh { positions, carried }
            })
            .collect()
    }

    /// Every vertex of `meshes` where the nodes stand at `world` (per glTF node): skinned ones by linear blend, rigid
    /// ones by their node.
    pub fn posed_vertices(meshes: &[PosedMesh], world: &[Mat4]) -> Vec<Vec3> {
        let mut out = Vec::new();
        for m in meshes {
            match &m.carried {
                Carried::Rigid(node) => out.extend(m.positions.iter().map(|p| world[*node].transform_point3(*p))),
                Carried::Skin { weights, joints, binds } => {
                    let matrices: Vec<Mat4> = joints.iter().zip(binds).map(|(&j, b)| world[j] * *b).collect();
                    out.extend(
                        m.positions
                            .iter()
                            .zip(weights)
                            .map(|(p, v)| v.iter().map(|&(k, w)| matrices[k].transform_point3(*p) * w).sum::<Vec3>()),
                    );
                }
            }
        }
        out
    }

    /// Cuts every skinned mesh into rigid pieces, as characters made of parts are built: each triangle goes to the
    /// joint that carries most of its three vertices' weight, each joint's triangles become a mesh in that joint's
    /// rest space on a new child node of the joint, and the skins go; the triangles of the joints in `skinned_on`
    /// (nodes) stay skinned, as a robot's hands are. The figure stands where it stood.
    pub fn rigid_pieces(&mut self, skinned_on: &[usize]) {
        let w = self.world();
        let skinned: Vec<(usize, usize, usize)> = (0..self.node_count())
            .filter_map(|i| {
                let n = &self.json["nodes"][i];
                Some((i, n["mesh"].as_u64()? as usize, n["skin"].as_u64()? as usize))
            })
            .collect();
        for &(node, mesh, skin) in &skinned {
            let joints = self.skin_joints(skin);
            let binds = self.inverse_binds(skin);
            let skinning: Vec<Mat4> = joints.iter().zip(&binds).map(|(&j, b)| w[j] * *b).collect();
            let prims = self.json["meshes"][mesh]["primitives"].as_array().expect("primitives").clone();
            for (pi, prim) in prims.into_iter().enumerate() {
                let attr = &prim["attributes"];
                let pos = self.read_floats(u(&attr["POSITION"]));
                let nrm = self.read_floats(u(&attr["NORMAL"]));
                let uv = self.read_floats(u(&attr["TEXCOORD_0"]));
                let js = self.read_floats(u(&attr["JOINTS_0"]));
                let ws = self.read_floats(u(&attr["WEIGHTS_0"]));
                let indices: Vec<usize> = self.read_floats(u(&prim["indices"])).iter().map(|&i| i as usize).collect();
                let vertex = |v: usize| {
                    let sum: f32 = ws[4 * v..4 * v + 4].iter().sum::<f32>().max(1e-6);
                    let m: Mat4 = (0..4).map(|k| skinning[js[4 * v + k] as usize] * (ws[4 * v + k] / sum)).sum();
                    let p = m.transform_point3(Vec3::from_slice(&pos[3 * v..3 * v + 3]));
                    let n = m.transform_vector3(Vec3::from_slice(&nrm[3 * v..3 * v + 3])).normalize_or(Vec3::Y);
                    (p, n)
                };
                let mut by_joint: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
                let mut kept: Vec<u16> = Vec::new();
                for tri in indices.chunks_exact(3) {
                    let mut weight = vec![0.0f32; joints.len()];
                    for &v in tri {
                        for k in 0..4 {
                            weight[js[4 * v + k] as usize] += ws[4 * v + k];
                        }
                    }
                    let most = (0..joints.len()).max_by(|&a, &b| weight[a].total_cmp(&weight[b])).expect("joints");
                    if skinned_on.contains(&joints[most]) {
                        kept.extend(tri.iter().map(|&v| v as u16));
                    } else {
                        by_joint.entry(most).or_default().extend_from_slice(tri);
                    }
                }
                let still_skinned = !kept.is_empty();
                if still_skinned {
                    let a = self.push_u16(&kept, "SCALAR");
                    self.json["meshes"][mesh]["primitives"][pi]["indices"] = json!(a);
                }
                for (k, tris) in by_joint {
                    let joint = joints[k];
                    let local = w[joint].inverse();
                    let mut remap: BTreeMap<usize, u16> = BTreeMap::new();
                    let (mut p, mut n, mut t, mut idx) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
                    for v in tris {
                        let next = remap.len() as u16;
                        let i = *remap.entry(v).or_insert_with(|| {
                            let (wp, wn) = vertex(v);
                            p.extend(local.transform_point3(wp).to_array());
                            n.extend(local.transform_vector3(wn).normalize_or(Vec3::Y).to_array());
                            t.extend_from_slice(&uv[2 * v..2 * v + 2]);
                            next
                        });
                        idx.push(i);
                    }
                    let (pa, na, ta) =
                        (self.push_floats(&p, "VEC3"), self.push_floats(&n, "VEC3"), self.push_floats(&t, "VEC2"));
                    let ia = self.push_u16(&idx, "SCALAR");
                    let name = self.json["nodes"][joint]["name"].as_str().unwrap_or("joint").to_string();
                    let meshes = self.json["meshes"].as_array_mut().expect("meshes");
                    meshes.push(json!({"name": format!("{name}.piece"), "primitives": [{
                        "attributes": {"POSITION": pa, "NORMAL": na, "TEXCOORD_0": ta},
                        "indices": ia,
                        "material": prim["material"],
                    }]}));
                    let mi = meshes.len() - 1;
                    let piece = self.add_node(&format!("{name}.piece"), Some(joint), Mat4::IDENTITY);
                    self.json["nodes"][piece]["mesh"] = json!(mi);
                }
            }
            if skinned_on.is_empty() {
                let o = self.json["nodes"][node].as_object_mut().expect("node");
                o.remove("mesh");
                o.remove("skin");
            }
        }
        if let Some(o) = self.json.as_object_mut().filter(|_| skinned_on.is_empty()) {
            o.remove("skins");
        }
    }

    /// Moves a node under `parent`, keeping where it stands.
    pub fn reparent(&mut self, node: usize, parent: usize) {
        let w = self.world();
        if let Some(old) = self.parents()[node] {
            self.json["nodes"][old]["children"].as_array_mut().expect("children").retain(|c| u(c) != node);
        }
        let n = self.json["nodes"][parent].as_object_mut().expect("node");
        n.entry("children").or_insert(json!([])).as_array_mut().expect("children").push(json!(node));
        self.set_local(node, w[parent].inverse() * w[node]);
    }

    /// Adds `node` to every skin's joints (with its rest inverse as inverse bind), as Blender lists every bone of an
    /// armature, deforming or not.
    pub fn add_joint(&mut self, node: usize) {
        let w = self.world();
        for skin in 0..self.skin_count() {
            let mut binds = self.inverse_binds(skin);
            binds.push(w[node].inverse());
            self.json["skins"][skin]["joints"].as_array_mut().expect("joints").push(json!(node));
            self.set_inverse_binds(skin, &binds);
        }
    }

    /// The feet as IK controls, the way rigs for hand animation are built: a new root bone `Root` above the hips, each
    /// foot (with its toe and its mesh) moved to be a child of it beside the body, each shin's chain ending in a new
    /// `<shin>_end` joint where the ankle was, and a pole target half a metre before each knee. `legs` are
    /// (lower leg, foot, side letter) per side. Every new node is a joint of the skins; the mesh does not move.
    pub fn ik_feet(&mut self, hips: usize, legs: [(usize, usize, &str); 2], forward: Vec3) -> usize {
        let root = self.insert_parent(hips, "Root", Mat4::IDENTITY, true);
        self.add_joint(root);
        // The skins' common root is now the new root bone.
        for skin in 0..self.skin_count() {
            if self.json["skins"][skin]["skeleton"].as_u64() == Some(hips as u64) {
                self.json["skins"][skin]["skeleton"] = json!(root);
            }
        }
        for (lower, foot, side) in legs {
            let w = self.world();
            let shin = self.json["nodes"][lower]["name"].as_str().expect("named").to_string();
            let end = self.add_node(&format!("{shin}_end"), Some(lower), w[lower].inverse() * w[foot]);
            self.reparent(foot, root);
            let knee = w[lower].w_axis.truncate() + 0.5 * forward;
            let pole = self.add_node(
                &format!("PoleTarget{side}"),
                Some(root),
                w[root].inverse() * Mat4::from_translation(knee),
            );
            for n in [end, pole] {
                self.add_joint(n);
            }
        }
        root
    }

    /// Gives the meshes on `morphed` (nodes) a morph target each (every vertex 1 cm up, weight 0), and adds
    /// animations of the character's own, one per name: each nods `joint` and animates every morphed mesh's weight,
    /// as a robot's Dance, Idle and Wave do.
    pub fn own_animations(&mut self, morphed: &[usize], joint: usize, names: &[&str]) {
        for &node in morphed {
            let mesh = u(&self.json["nodes"][node]["mesh"]);
            let prims = self.json["meshes"][mesh]["primitives"].as_array().expect("prims").len();
            for p in 0..prims {
                let count =
                    u(&self.json["accessors"]
                        [u(&self.json["meshes"][mesh]["primitives"][p]["attributes"]["POSITION"])]["count"]);
                let up: Vec<f32> = (0..count).flat_map(|_| [0.0, 0.01, 0.0]).collect();
                let a = self.push_floats(&up, "VEC3");
                self.json["meshes"][mesh]["primitives"][p]["targets"] = json!([{"POSITION": a}]);
            }
            self.json["meshes"][mesh]["weights"] = json!([0.0]);
        }
        let rest = self.local(joint).to_scale_rotation_translation().1;
        let times = self.push_floats(&[0.0, 0.5, 1.0], "SCALAR");
        let turns: Vec<f32> =
            [0.0f32, 0.3, 0.0].iter().flat_map(|&a| (rest * Quat::from_rotation_x(a)).normalize().to_array()).collect();
        let rotation = self.push_floats(&turns, "VEC4");
        let weights = self.push_floats(&[0.0, 1.0, 0.0], "SCALAR");
        let animations: Vec<serde_json::Value> = names
            .iter()
            .map(|name| {
                let mut samplers = vec![json!({"input": times, "output": rotation})];
                let mut channels = vec![json!({"sampler": 0, "target": {"node": joint, "path": "rotation"}})];
                for &node in morphed {
                    samplers.push(json!({"input": times, "output": weights}));
                    channels.push(json!({"sampler": samplers.len() - 1, "target": {"node": node, "path": "weights"}}));
                }
                json!({"name": name, "samplers": samplers, "channels": channels})
            })
            .collect();
        self.json["animations"] = json!(animations);
    }
}
