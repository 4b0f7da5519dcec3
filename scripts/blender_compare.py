"""Compares Blender's reading of footfall's exports (scripts/blender_read.py) with PyPI bvhio's (BVH) and pygltflib's
forward kinematics (tests/tools/glb_fk.py, GLB), joint by joint on every frame, and prints a Markdown table.

python scripts/blender_compare.py DIR   (DIR holds NAME.bvh, NAME.glb and their .blender.json)
"""

import json
import math
import pathlib
import subprocess
import sys

import bvhio
import pygltflib

here = pathlib.Path(__file__).resolve().parent
folder = pathlib.Path(sys.argv[1])
rows = []


def distance(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))


for blender_file in sorted(folder.glob("*.blender.json")):
    export = pathlib.Path(str(blender_file)[: -len(".blender.json")])
    blender = json.loads(blender_file.read_text())
    names = blender["names"]
    if export.suffix == ".bvh":
        root = bvhio.readAsHierarchy(str(export))
        joints = {j.Name: j for j, _, _ in root.layout()}
        reference = []
        # Blender's BVH importer starts at frame 1 whatever it is asked: its first frame is the file's frame 0.
        for frame in blender["frames"]:
            root.loadPose(frame - blender["frames"][0])
            reference.append([list(joints[n].PositionWorld) for n in names])
    else:
        gltf = pygltflib.GLTF2().load(str(export))
        request = folder / (export.name + ".times.json")
        times = [f / blender["fps"] for f in blender["frames"]]
        request.write_text(json.dumps([{"file": str(export), "times": times}]))
        answer = subprocess.run([sys.executable, str(here.parent / "tests/tools/glb_fk.py"), str(request)],
                                check=True, capture_output=True, text=True)
        fk = json.loads(answer.stdout)[0]
        index = {gltf.nodes[j].name: k for k, j in enumerate(fk["joints"])}
        missing = [n for n in names if n not in index]
        if missing:
            raise SystemExit(f"{export}: Blender bones {missing[:5]} are not skin joints")
        reference = [[at[index[n]] for n in names] for at in fk["positions"]]
    worst = max(distance(p, q) for bf, rf in zip(blender["positions"], reference) for p, q in zip(bf, rf))
    hips = next((k for k, n in enumerate(names) if "hip" in n.lower() or "pelvis" in n.lower()), 0)
    lowest_hips = min(f[hips][1] for f in blender["positions"])
    lowest = min(p[1] for f in blender["positions"] for p in f)
    rows.append((export.name, len(blender["frames"]), len(names), worst * 1e3, names[hips], lowest_hips, lowest))

print("| export | frames | bones | worst joint, Blender vs independent reader | hips joint | lowest hips | lowest joint |")
print("|---|---|---|---|---|---|---|")
for r in rows:
    print(f"| {r[0]} | {r[1]} | {r[2]} | {r[3]:.3f} mm | {r[4]} | {r[5]:.3f} m | {r[6]:.3f} m |")
