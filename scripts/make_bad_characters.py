#!/usr/bin/env python3
"""Writes the broken characters of tests/gltf_bad/ from assets/characters/CesiumMan.glb, one change each.

The base, tests/gltf_bad/cesium/CesiumMan.gltf with its CesiumMan.bin, is CesiumMan without its texture and its own
clip (a walk uses neither), and loads cleanly. Each variant is the base's JSON, reading the same .bin, with one thing
changed: an accessor's data replaced by a small embedded buffer, or a few elements overridden with a sparse accessor
(glTF's own way of patching a few values), or one node or skin edited. Standard library only; run from anywhere:

    python3 scripts/make_bad_characters.py
"""

import base64
import copy
import json
import math
import os
import struct

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "tests", "gltf_bad")
NAN, INF = math.nan, math.inf

# Accessors kept from CesiumMan (indices, joints, normals, positions, UVs, weights, inverse binds), renumbered 0..6.
KEPT = [0, 1, 2, 3, 4, 5, 82]
INDICES, JOINTS, NORMAL, POSITION, TEXCOORD, WEIGHTS, IBM = range(7)
FORMATS = {  # (struct code per component, components) by accessor
    JOINTS: ("H", 4), NORMAL: ("f", 3), POSITION: ("f", 3), TEXCOORD: ("f", 2), WEIGHTS: ("f", 4), IBM: ("f", 16),
}


def read_glb(path):
    data = open(path, "rb").read()
    json_len = struct.unpack_from("<I", data, 12)[0]
    doc = json.loads(data[20 : 20 + json_len])
    bin_at = 20 + json_len
    bin_len = struct.unpack_from("<I", data, bin_at)[0]
    return doc, data[bin_at + 8 : bin_at + 8 + bin_len]


def base():
    """CesiumMan's JSON and binary without texture and animation: (doc, bin)."""
    doc, blob = read_glb(os.path.join(ROOT, "assets", "characters", "CesiumMan.glb"))
    views = sorted({doc["accessors"][a]["bufferView"] for a in KEPT})
    out, new_view = bytearray(), {}
    for v in views:
        view = dict(doc["bufferViews"][v])
        start = view.get("byteOffset", 0)
        chunk = blob[start : start + view["byteLength"]]
        while len(out) % 4:
            out.append(0)
        view["byteOffset"] = len(out)
        out += chunk
        new_view[v] = len(new_view)
        doc["bufferViews"][v] = view
    doc["bufferViews"] = [doc["bufferViews"][v] for v in views]
    doc["accessors"] = [dict(doc["accessors"][a], bufferView=new_view[doc["accessors"][a]["bufferView"]]) for a in KEPT]
    doc["skins"][0]["inverseBindMatrices"] = IBM
    for key in ("animations", "textures", "images", "samplers"):
        doc.pop(key, None)
    doc["materials"][0]["pbrMetallicRoughness"].pop("baseColorTexture")
    doc["buffers"] = [{"uri": "CesiumMan.bin", "byteLength": len(out)}]
    doc["asset"]["generator"] = "footfall scripts/make_bad_characters.py from CesiumMan (COLLADA2GLTF)"
    return doc, bytes(out)


def items(doc, blob, accessor):
    """Every element of an accessor of the base, as tuples."""
    a = doc["accessors"][accessor]
    view = doc["bufferViews"][a["bufferView"]]
    code, n = FORMATS[accessor]
    size = struct.calcsize("<" + code * n)
    stride = view.get("byteStride", size)
    start = view["byteOffset"] + a.get("byteOffset", 0)
    return [struct.unpack_from("<" + code * n, blob, start + i * stride) for i in range(a["count"])]


class Variant:
    """The base's JSON with its binary one folder down, and an embedded buffer for what a change adds."""

    def __init__(self, doc):
        self.doc = copy.deepcopy(doc)
        self.doc["buffers"][0]["uri"] = "cesium/CesiumMan.bin"
        self.extra = bytearray()

    def view(self, data):
        """A buffer view of `data` in the embedded buffer; its index."""
        while len(self.extra) % 4:
            self.extra.append(0)
        self.doc["bufferViews"].append({"buffer": 1, "byteOffset": len(self.extra), "byteLength": len(data)})
        self.extra += data
        return len(self.doc["bufferViews"]) - 1

    def replace(self, accessor, values):
        """The whole of an accessor's data replaced by `values`."""
        code, n = FORMATS[accessor]
        data = b"".join(struct.pack("<" + code * n, *v) for v in values)
        self.doc["accessors"][accessor].update(bufferView=self.view(data), byteOffset=0)

    def patch(self, accessor, changes):
        """Elements of an accessor overridden: {index: values}, as a sparse accessor."""
        code, n = FORMATS[accessor]
        keys = sorted(changes)
        indices = self.view(b"".join(struct.pack("<I", k) for k in keys))
        values = self.view(b"".join(struct.pack("<" + code * n, *changes[k]) for k in keys))
        self.doc["accessors"][accessor]["sparse"] = {
            "count": len(keys),
            "indices": {"bufferView": indices, "componentType": 5125},
            "values": {"bufferView": values},
        }

    def write(self, name):
        if self.extra:
            uri = "data:application/octet-stream;base64," + base64.b64encode(bytes(self.extra)).decode()
            self.doc["buffers"].append({"uri": uri, "byteLength": len(self.extra)})
        with open(os.path.join(OUT, name), "w") as f:
            json.dump(self.doc, f, indent=1, allow_nan=False)
            f.write("\n")


def main():
    doc, blob = base()
    os.makedirs(os.path.join(OUT, "cesium"), exist_ok=True)
    with open(os.path.join(OUT, "cesium", "CesiumMan.gltf"), "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")
    with open(os.path.join(OUT, "cesium", "CesiumMan.bin"), "wb") as f:
        f.write(blob)
    ibm, weights, joints = items(doc, blob, IBM), items(doc, blob, WEIGHTS), items(doc, blob, JOINTS)
    positions, normals, uvs = items(doc, blob, POSITION), items(doc, blob, NORMAL), items(doc, blob, TEXCOORD)

    def variant(name, change):
        v = Variant(doc)
        change(v)
        v.write(name)

    # Numbers the checks on load refuse.
    variant("ibm_nan.gltf", lambda v: v.replace(IBM, [(NAN,) * 16] + ibm[1:]))
    flat = (0.0, 0.0, 0.0, ibm[3][3]) + ibm[3][4:]  # joint 3's matrix with its first column zero: space flattened
    variant("ibm_singular.gltf", lambda v: v.patch(IBM, {3: flat}))
    variant("weights_all_zero.gltf", lambda v: v.replace(WEIGHTS, [(0.0,) * 4] * len(weights)))
    variant("weight_zero_vertex.gltf", lambda v: v.patch(WEIGHTS, {1000: (0.0,) * 4}))
    variant("weight_negative.gltf", lambda v: v.patch(WEIGHTS, {7: (1.25, -0.25, 0.0, 0.0)}))
    variant("weight_nan.gltf", lambda v: v.patch(WEIGHTS, {12: (NAN, 0.0, 0.0, 0.0)}))
    variant("joint_out_of_range.gltf", lambda v: v.patch(JOINTS, {42: (19,) + joints[42][1:]}))
    variant("position_nan.gltf", lambda v: v.patch(POSITION, {17: (NAN,) + positions[17][1:]}))
    variant("normal_inf.gltf", lambda v: v.patch(NORMAL, {3: (INF,) + normals[3][1:]}))
    variant("texcoord_nan.gltf", lambda v: v.patch(TEXCOORD, {5: uvs[5][:1] + (NAN,)}))

    def zero_rotation(v):
        v.doc["nodes"][9]["rotation"] = [0, 0, 0, 0]

    def huge_translation(v):
        v.doc["nodes"][9]["translation"] = [1e39, 0, 0]

    def rigid_position_nan(v):
        # The mesh unskinned and hung on the torso joint, a rigid part as Blender's "parent to bone" writes it: its
        # positions are read all the same, so a NaN among them is refused.
        mesh_node = v.doc["nodes"][2]
        mesh_node.pop("skin")
        v.doc["nodes"][1]["children"] = [3]
        v.doc["nodes"][3]["children"].append(2)
        v.patch(POSITION, {17: (NAN,) + positions[17][1:]})

    variant("rigid_position_nan.gltf", rigid_position_nan)
    variant("node_rotation_zero.gltf", zero_rotation)
    variant("node_translation_huge.gltf", huge_translation)
    # Accepted with a warning: every vertex's weights scaled to sum to 0.7 (as where influences past the fourth
    # were dropped), renormalised on load.
    variant("weights_sum_0_7.gltf", lambda v: v.replace(WEIGHTS, [tuple(0.7 * x for x in w) for w in weights]))

    # Structure the loader already refuses, kept here so its messages stay pinned.
    def cycle(v):
        v.doc["nodes"][7]["children"] = [3]  # leg_joint_R_5 becomes the parent of the torso above it

    def short_ibm(v):
        v.doc["accessors"][IBM]["count"] = 18

    def overrun(v):
        v.doc["accessors"][POSITION]["count"] = 4000

    def no_joints(v):
        v.doc["skins"][0]["joints"] = []

    def sparse_empty(v):
        # A sparse patch on an accessor of no elements: the gltf crate's reader subtracts one from the count (fuzzing
        # found it: an overflow panic with overflow checks on, a wrapped slice without).
        v.patch(POSITION, {0: positions[0]})
        v.doc["accessors"][POSITION]["count"] = 0

    def sparse_patch_empty(v):
        # A sparse patch of no elements on the inverse bind matrices: the reader takes one from its count too.
        v.patch(IBM, {3: ibm[3]})
        v.doc["accessors"][IBM]["sparse"]["count"] = 0

    variant("node_cycle.gltf", cycle)
    variant("sparse_patch_empty.gltf", sparse_patch_empty)
    variant("sparse_count_zero.gltf", sparse_empty)
    variant("ibm_count_short.gltf", short_ibm)
    variant("accessor_overrun.gltf", overrun)
    variant("skin_without_joints.gltf", no_joints)


if __name__ == "__main__":
    main()
