"""World positions of a glTF/GLB's skin joints (every skin's) at given times of its first animation, read with pygltflib.

Ground truth for footfall's GLB export (tests/it/roundtrip_glb.rs): nothing here shares code with footfall. The
animation's channels are sampled (STEP, LINEAR with slerp for rotations, CUBICSPLINE) and node TRS (or matrices)
are composed from the scene roots down.

A request may also name "nodes" (node indices, skin joints or not: a file of rigid meshes has no skin) and ask for
the "lowest_vertex": the lowest vertex of every mesh on a node, skinned by linear blend (inverse bind matrices) or
moved with its node (a mesh on a node without a skin), morph targets left at rest; "lowest_every": k computes it at
every k-th time only (it skins every vertex in Python), null at the others.

Usage: python glb_fk.py REQUESTS.json > ANSWERS.json
REQUESTS.json: [{"file": "walk.glb", "times": [0.0, 0.5, ...], "nodes": [3, 7], "lowest_vertex": true,
                 "lowest_every": 4}, ...]
ANSWERS.json:  [{"joints": [node index, ...], "positions": [[[x, y, z] per joint] per time],
                 "nodes": [[[x, y, z] per node] per time], "lowest_vertex": [y or null per time]}, ...]
"""

import base64
import json
import math
import struct
import sys

import pygltflib

COMPONENTS = {5120: ("b", 1), 5121: ("B", 1), 5122: ("h", 2), 5123: ("H", 2), 5125: ("I", 4), 5126: ("f", 4)}
WIDTHS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
# The glTF specification's decoding of normalized integers.
NORMALIZED = {
    5120: lambda c: max(c / 127.0, -1.0),
    5121: lambda c: c / 255.0,
    5122: lambda c: max(c / 32767.0, -1.0),
    5123: lambda c: c / 65535.0,
}


def buffer_bytes(gltf, index):
    buffer = gltf.buffers[index]
    if buffer.uri is None:
        return gltf.binary_blob()
    if buffer.uri.startswith("data:"):
        return base64.b64decode(buffer.uri.split(",", 1)[1])
    raise ValueError(f"buffer {index} is an external file ({buffer.uri}); expected a self-contained GLB")


def read_accessor(gltf, index):
    """The accessor's elements as tuples of floats."""
    a = gltf.accessors[index]
    if a.sparse is not None:
        raise ValueError(f"accessor {index} is sparse, which this reader does not decode")
    fmt, size = COMPONENTS[a.componentType]
    width = WIDTHS[a.type]
    if a.bufferView is None:
        return [(0.0,) * width] * a.count
    view = gltf.bufferViews[a.bufferView]
    data = buffer_bytes(gltf, view.buffer)
    stride = view.byteStride or size * width
    start = (view.byteOffset or 0) + (a.byteOffset or 0)
    out = []
    for i in range(a.count):
        values = struct.unpack_from("<" + fmt * width, data, start + i * stride)
        if a.normalized:
            values = tuple(NORMALIZED[a.componentType](v) for v in values)
        out.append(tuple(float(v) for v in values))
    return out


def quat_normalize(q):
    n = math.sqrt(sum(c * c for c in q))
    return tuple(c / n for c in q) if n > 0 else (0.0, 0.0, 0.0, 1.0)


def slerp(a, b, u):
    dot = sum(x * y for x, y in zip(a, b))
    if dot < 0.0:
        b, dot = tuple(-c for c in b), -dot
    if dot > 0.9995:
        return quat_normalize(tuple(x + (y - x) * u for x, y in zip(a, b)))
    theta = math.acos(min(dot, 1.0))
    s = math.sin(theta)
    wa, wb = math.sin((1.0 - u) * theta) / s, math.sin(u * theta) / s
    return tuple(wa * x + wb * y for x, y in zip(a, b))


def sample(times, values, interpolation, path, t):
    """A channel's value at `t` (clamped to its keys)."""
    cubic = interpolation == "CUBICSPLINE"
    value = (lambda k: values[3 * k + 1]) if cubic else (lambda k: values[k])
    if t <= times[0]:
        return value(0)
    if t >= times[-1]:
        return value(len(times) - 1)
    lo, hi = 0, len(times) - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if times[mid] <= t:
            lo = mid
        else:
            hi = mid
    k = lo
    dt = times[k + 1] - times[k]
    u = (t - times[k]) / dt
    if interpolation == "STEP":
        return value(k)
    if cubic:
        v0, b0 = values[3 * k + 1], values[3 * k + 2]
        a1, v1 = values[3 * (k + 1)], values[3 * (k + 1) + 1]
        u2, u3 = u * u, u * u * u
        h = (2 * u3 - 3 * u2 + 1, u3 - 2 * u2 + u, -2 * u3 + 3 * u2, u3 - u2)
        out = tuple(h[0] * p + h[1] * dt * m + h[2] * q + h[3] * dt * n for p, m, q, n in zip(v0, b0, v1, a1))
        return quat_normalize(out) if path == "rotation" else out
    if path == "rotation":
        return slerp(values[k], values[k + 1], u)
    return tuple(x + (y - x) * u for x, y in zip(values[k], values[k + 1]))


def mat_mul(a, b):
    """4x4 row-major product."""
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def trs_matrix(t, r, s):
    x, y, z, w = r
    rot = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ]
    return [[rot[i][0] * s[0], rot[i][1] * s[1], rot[i][2] * s[2], t[i]] for i in range(3)] + [[0, 0, 0, 1]]


def transform(m, p):
    """A 4x4 row-major matrix applied to a point."""
    return [sum(m[r][c] * p[c] for c in range(3)) + m[r][3] for r in range(3)]


def meshes_of(gltf):
    """Per mesh node: (node, skin or None, [(positions, joints, weights) per primitive])."""
    out = []
    for i, n in enumerate(gltf.nodes):
        if n.mesh is None:
            continue
        prims = []
        for p in gltf.meshes[n.mesh].primitives:
            a = p.attributes
            positions = read_accessor(gltf, a.POSITION)
            skinned = n.skin is not None
            joints = read_accessor(gltf, a.JOINTS_0) if skinned else None
            weights = read_accessor(gltf, a.WEIGHTS_0) if skinned else None
            prims.append((positions, joints, weights))
        out.append((i, n.skin, prims))
    return out


def lowest_vertex(gltf, meshes, world_of):
    lowest = math.inf
    for node, skin, prims in meshes:
        if skin is None:
            m = world_of(node)
            matrices = None
        else:
            s = gltf.skins[skin]
            binds = read_accessor(gltf, s.inverseBindMatrices) if s.inverseBindMatrices is not None else None
            matrices = []
            for k, j in enumerate(s.joints):
                b = binds[k] if binds else (1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1)
                bind = [[b[4 * c + r] for c in range(4)] for r in range(4)]  # column-major to rows
                matrices.append(mat_mul(world_of(j), bind))
        for positions, joints, weights in prims:
            for v, p in enumerate(positions):
                if matrices is None:
                    y = transform(m, p)[1]
                else:
                    total = sum(weights[v]) or 1.0
                    y = sum(w / total * transform(matrices[int(j)], p)[1] for j, w in zip(joints[v], weights[v]) if w)
                lowest = min(lowest, y)
    return lowest


def joint_positions(gltf, times, nodes_asked=(), want_lowest=False, lowest_every=1):
    joints = sorted({j for skin in gltf.skins for j in skin.joints})
    meshes = meshes_of(gltf) if want_lowest else []
    nodes = gltf.nodes
    channels = []
    if gltf.animations:
        animation = gltf.animations[0]
        for c in animation.channels:
            sampler = animation.samplers[c.sampler]
            keys = [k[0] for k in read_accessor(gltf, sampler.input)]
            values = read_accessor(gltf, sampler.output)
            channels.append((c.target.node, c.target.path, keys, values, sampler.interpolation or "LINEAR"))
    parent = {}
    for i, n in enumerate(nodes):
        for child in n.children or []:
            parent[child] = i
    out, asked, lowest = [], [], []
    for step, t in enumerate(times):
        trs = []
        for n in nodes:
            if n.matrix is not None:
                m = n.matrix  # column-major
                trs.append([[m[4 * j + i] for j in range(4)] for i in range(4)])
            else:
                trs.append((tuple(n.translation or (0, 0, 0)), tuple(n.rotation or (0, 0, 0, 1)), tuple(n.scale or (1, 1, 1))))
        for node, path, keys, values, interpolation in channels:
            if path not in ("translation", "rotation", "scale"):
                continue
            current = trs[node]
            if not isinstance(current, tuple):
                raise ValueError(f"node {node} is animated but has a matrix; glTF requires TRS")
            v = sample(keys, values, interpolation, path, t)
            index = {"translation": 0, "rotation": 1, "scale": 2}[path]
            trs[node] = tuple(v if k == index else current[k] for k in range(3))
        world = {}

        def world_of(i):
            if i not in world:
                local = trs[i] if isinstance(trs[i], list) else trs_matrix(*trs[i])
                world[i] = mat_mul(world_of(parent[i]), local) if i in parent else local
            return world[i]

        out.append([[world_of(j)[r][3] for r in range(3)] for j in joints])
        asked.append([[world_of(j)[r][3] for r in range(3)] for j in nodes_asked])
        if want_lowest:
            lowest.append(lowest_vertex(gltf, meshes, world_of) if step % lowest_every == 0 else None)
    return {"joints": joints, "positions": out, "nodes": asked, "lowest_vertex": lowest}


def main():
    with open(sys.argv[1]) as f:
        requests = json.load(f)
    answers = []
    for r in requests:
        gltf = pygltflib.GLTF2().load(r["file"])
        asked = (r.get("nodes", []), r.get("lowest_vertex", False), r.get("lowest_every", 1))
        answers.append(joint_positions(gltf, r["times"], *asked))
    json.dump(answers, sys.stdout)


if __name__ == "__main__":
    main()
