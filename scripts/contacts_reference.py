#!/usr/bin/env python3
"""Independent reference for foot contacts on Bandai BVH captures (issue 31).

Reads each file with bvhio (not footfall's parser) and calls a foot down where its heel (Foot_*) or toe (Toes_*) is
within 3 cm of that joint's own floor (its 5th-percentile height over the clip) while moving under 1 m/s over the
ground (a running foot swings at twice the body's speed). Runs shorter than 2 frames are dropped, gaps of 1 frame
filled. Prints, per file, the contacts per foot as `start-end` frame ranges (half open) as JSON lines:
{"file", "fps", "frames", "speed_mps", "left": [[s, e], ...], "right": [...]}.
Usage: contacts_reference.py FILE.bvh... (target/py/bin/python has bvhio and numpy).
"""
import json
import sys

import bvhio
import numpy as np

HEIGHT_TOL_M = 0.03
SPEED_MAX_MPS = 1.0


def tracks(path):
    root = bvhio.readAsHierarchy(path)
    names = ["Hips", "Foot_L", "Toes_L", "Foot_R", "Toes_R"]
    joints = {j.Name: j for j, _, _ in root.layout()}
    frames = len(root.Keyframes)
    out = {n: np.zeros((frames, 3)) for n in names}
    for f in range(frames):
        root.loadPose(f)
        for n in names:
            p = joints[n].PositionWorld
            out[n][f] = (p.x / 100.0, p.y / 100.0, p.z / 100.0)
    return out, frames


def ground_speed(track, dt):
    g = track[:, [0, 2]]
    v = np.zeros(len(g))
    if len(g) > 2:
        v[1:-1] = np.linalg.norm(g[2:] - g[:-2], axis=1) / (2 * dt)
        v[0], v[-1] = v[1], v[-2]
    return v


def runs(mask):
    spans, start = [], None
    for i, m in enumerate(list(mask) + [False]):
        if m and start is None:
            start = i
        elif not m and start is not None:
            spans.append([start, i])
            start = None
    return spans


def foot(heel, toe, dt):
    down = np.zeros(len(heel), dtype=bool)
    for j in (heel, toe):
        floor = np.percentile(j[:, 1], 5)
        down |= (j[:, 1] <= floor + HEIGHT_TOL_M) & (ground_speed(j, dt) < SPEED_MAX_MPS)
    for s, e in runs(~down):
        if e - s == 1 and s > 0 and e < len(down):
            down[s:e] = True
    return [s for s in runs(down) if s[1] - s[0] >= 2]


def main():
    for path in sys.argv[1:]:
        with open(path) as f:
            text = f.read()
        dt = float(text.split("Frame Time:")[1].split()[0])
        t, frames = tracks(path)
        hips = t["Hips"][:, [0, 2]]
        speed = float(np.linalg.norm(hips[-1] - hips[0]) / max((frames - 1) * dt, dt))
        print(json.dumps({
            "file": path.split("/")[-1], "fps": round(1 / dt, 3), "frames": frames, "speed_mps": round(speed, 3),
            "left": foot(t["Foot_L"], t["Toes_L"], dt), "right": foot(t["Foot_R"], t["Toes_R"], dt),
        }))


if __name__ == "__main__":
    main()
