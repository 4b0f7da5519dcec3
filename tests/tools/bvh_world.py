"""World joint positions of BVH files, read by bvhio (PyPI), which shares no code with footfall.

For each FILE.bvh argument writes FILE.bvh.names (joint names in bvhio's layout order, one per line) and
FILE.bvh.world (little-endian float32, frames x joints x 3, in the file's own units), then prints
"FILE frames joints" so the caller can check the counts.
"""
import struct
import sys

import bvhio

for path in sys.argv[1:]:
    root = bvhio.readAsHierarchy(path)
    layout = [joint for joint, _, _ in root.layout()]
    frames = len(root.Keyframes)
    with open(path + ".names", "w") as names:
        names.write("\n".join(j.Name for j in layout) + "\n")
    with open(path + ".world", "wb") as world:
        for frame in range(frames):
            root.loadPose(frame)
            for joint in layout:
                p = joint.PositionWorld
                world.write(struct.pack("<3f", p.x, p.y, p.z))
    print(path, frames, len(layout))
