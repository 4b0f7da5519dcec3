#!/usr/bin/env python3
"""Writes the built-in paths in assets/paths/ (run once; the JSON files are what ships).

Control points are one second apart, as in the report, so their spacing is the speed.
"""
import json
import math
import pathlib

OUT = pathlib.Path(__file__).resolve().parent.parent / "assets" / "paths"


def write(name, description, points):
    doc = {
        "name": name,
        "description": description,
        "control_points": [{"x": round(x, 4), "z": round(z, 4), "time_s": float(i)} for i, (x, z) in enumerate(points)],
    }
    # One control point per line, so a diff of a hand edit is readable.
    head = json.dumps({k: v for k, v in doc.items() if k != "control_points"})[:-1]
    rows = ",\n  ".join(json.dumps(p) for p in doc["control_points"])
    (OUT / f"{name}.json").write_text(f'{head},\n "control_points": [\n  {rows}\n ]\n}}\n')


def line():
    return [(float(i), 0.0) for i in range(11)]


def spiral():
    # Archimedean spiral r = r0 - b*theta walked at 0.5 m/s: starts at the origin heading +x, turning towards +z,
    # its radius shrinking from 2.2 m to about 0.8 m over 20 s.
    r0, b, speed = 2.2, 0.22, 0.5
    theta, points, travelled, target = 0.0, [], 0.0, 0.0
    centre = (0.0, r0)
    def at(th):
        r = r0 - b * th
        return (centre[0] + r * math.sin(th), centre[1] - r * math.cos(th))
    last = at(0.0)
    points.append(last)
    while len(points) < 21:
        theta += 1e-4
        p = at(theta)
        travelled += math.dist(p, last)
        last = p
        if travelled >= speed * len(points):
            points.append(p)
    return points


def turtle(program):
    """Points one second apart from (seconds, speed m/s, turn deg/s) legs."""
    x, z, heading = 0.0, 0.0, 0.0
    points = [(x, z)]
    for seconds, speed, turn in program:
        for _ in range(seconds):
            # Turn half before and half after each second's move, so a bend's points sit on an arc.
            heading += math.radians(turn) / 2
            x += speed * math.cos(heading)
            z -= speed * math.sin(heading)  # positive yaw turns +x towards -z
            heading += math.radians(turn) / 2
            points.append((x, z))
    return points


def zigzag():
    # Sharp turns: 90-degree corners taken within a second, alternately left and right, at 0.9 m/s.
    program = [(3, 0.9, 0.0), (1, 0.9, 90.0), (3, 0.9, 0.0), (1, 0.9, -90.0), (3, 0.9, 0.0), (1, 0.9, 90.0),
               (3, 0.9, 0.0), (1, 0.9, -90.0), (3, 0.9, 0.0), (1, 0.9, 60.0), (4, 0.9, 0.0)]
    assert sum(p[0] for p in program) == 24
    return turtle(program)


def stopgo():
    # Speed changes: brisk, slow, brisk, very slow and brisk again on a gently bending course.
    program = [(4, 1.2, 0.0), (4, 0.5, 10.0), (4, 1.3, 0.0), (4, 0.35, -15.0), (4, 1.1, 5.0), (4, 0.6, 0.0)]
    assert sum(p[0] for p in program) == 24
    return turtle(program)


def long():
    # A turtle walk, one control point a second: (seconds, speed m/s, turn deg/s); gentle bends, sharp corners,
    # an S-bend and speed changes, 60 s in all.
    program = [
        (8, 1.0, 0.0), (10, 1.0, 9.0), (5, 1.0, 0.0), (3, 0.8, -30.0), (7, 0.8, 0.0),
        (6, 1.0, -12.0), (6, 1.0, 12.0), (2, 0.7, 45.0), (6, 1.2, 0.0), (4, 0.9, -20.0), (3, 0.6, 0.0),
    ]
    assert sum(p[0] for p in program) == 60
    return turtle(program)


def jog():
    # A straight jog: 10 s at 2.5 m/s, past the 2 m/s where people break into a run (issue 31).
    return turtle([(10, 2.5, 0.0)])


def run():
    # A run round a corner: 3 s straight, a 90-degree left curve over 4 s (radius 8.9 m), 3 s straight, at 3.5 m/s.
    return turtle([(3, 3.5, 0.0), (4, 3.5, 22.5), (3, 3.5, 0.0)])


def walk_run_walk():
    # Changes of pace on a straight line: 4 s walking at 1.3 m/s, 6 s running at 3.5 m/s, 4 s walking again.
    return turtle([(4, 1.3, 0.0), (6, 3.5, 0.0), (4, 1.3, 0.0)])


def sprint():
    # A straight sprint: 8 s at 4.5 m/s, faster than the bundled runs go (their fastest steps make about 4 m/s).
    return turtle([(8, 4.5, 0.0)])


OUT.mkdir(parents=True, exist_ok=True)
write("line", "The report's straight line: 10 s at 1 m/s.", line())
write("spiral", "The report's slow spiral: 20 s at 0.5 m/s, radius tightening from 2.2 m to 0.8 m.", spiral())
write("long", "A winding 60 s walk at 0.6-1.2 m/s with gentle bends, two sharp corners and an S-bend.", long())
write("zigzag", "Sharp turns: 24 s at 0.9 m/s with 90-degree corners taken within a second, left and right.", zigzag())
write("stopgo", "Speed changes: 24 s alternating 1.1-1.3 m/s and 0.35-0.6 m/s on a gently bending course.", stopgo())
write("jog", "A straight jog: 10 s at 2.5 m/s.", jog())
write("run", "A run round a corner: 10 s at 3.5 m/s, turning 90 degrees left over the middle 4 s.", run())
write("walk-run-walk", "Changes of pace on a straight line: 4 s at 1.3 m/s, 6 s at 3.5 m/s, 4 s at 1.3 m/s.", walk_run_walk())
write("sprint", "A straight sprint: 8 s at 4.5 m/s.", sprint())
