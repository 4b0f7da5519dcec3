"""Runs inside Blender: imports a BVH or glTF/GLB with Blender's own importer and writes every bone's head in world
space, on every frame, in footfall's axes (metres, Y up), for scripts/blender_check.sh to compare.

blender -b --factory-startup --python-exit-code 1 --python scripts/blender_read.py -- bvh|glb IN OUT.json
"""

import builtins
import json
import sys

import bpy

# Debian's Blender 3.4 runs Python 3.11, which removed the 'rU' mode its BVH importer opens files with.
_open = builtins.open
builtins.open = lambda file, mode="r", *a, **k: _open(file, mode.replace("U", ""), *a, **k)
# ... and NumPy 1.24, which removed the `np.bool` alias its glTF importer uses.
import numpy  # noqa: E402

if not hasattr(numpy, "bool"):
    numpy.bool = bool

kind, source, out = sys.argv[sys.argv.index("--") + 1 :]
bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
if kind == "bvh":
    # Blender's defaults for BVH (Y up, -Z forward) and the file's own frame rate.
    bpy.ops.import_anim.bvh(
        filepath=source, global_scale=1.0, frame_start=1, use_fps_scale=False, update_scene_fps=True,
        update_scene_duration=True, rotate_mode="NATIVE", axis_forward="-Z", axis_up="Y",
    )
else:
    scene.render.fps = 60
    bpy.ops.import_scene.gltf(filepath=source)
armatures = [o for o in scene.objects if o.type == "ARMATURE"]
if len(armatures) != 1:
    raise SystemExit(f"{source}: expected one armature, found {len(armatures)}")
armature = armatures[0]
action = armature.animation_data.action if armature.animation_data else None
if action is None:
    raise SystemExit(f"{source}: the armature has no action")
first, last = (int(round(f)) for f in action.frame_range)
bones = list(armature.pose.bones)
frames, positions = [], []
for frame in range(first, last + 1):
    scene.frame_set(frame)
    world = [armature.matrix_world @ b.head for b in bones]
    # Blender is Z up with -Y forward; footfall is Y up: (x, y, z) = (X, Z, -Y).
    positions.append([[p.x, p.z, -p.y] for p in world])
    frames.append(frame)
with open(out, "w") as f:
    json.dump({"fps": scene.render.fps / scene.render.fps_base, "names": [b.name for b in bones], "frames": frames,
               "positions": positions}, f)
print(f"{source}: {len(bones)} bones, frames {first}-{last}")
