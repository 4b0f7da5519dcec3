#!/usr/bin/env python3
"""Turns `cargo bench --bench plan_scaling`'s results into a markdown table with fitted slopes.

Reads target/plan_scaling.tsv (quality and memory, written by the bench) and criterion's medians under
target/criterion/plan_scaling/*/new/ (matched by the benchmark's title), prints the table and, per method and
variant, the least-squares slope of log(time) against log(library steps) for each path and against log(path
seconds) for each library. Usage: scripts/plan_scaling_table.py [--out docs/planning-scaling-table.md]
"""

import glob
import json
import math
import os
import sys
from collections import defaultdict

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def medians_ms():
    out = {}
    for bench in glob.glob(os.path.join(ROOT, "target/criterion/plan_scaling/*/new/benchmark.json")):
        with open(bench) as f:
            title = json.load(f)["title"]
        with open(os.path.join(os.path.dirname(bench), "estimates.json")) as f:
            out[title.split("/", 1)[-1]] = json.load(f)["median"]["point_estimate"] / 1e6
    return out


def slope(points):
    """Least-squares slope of log y against log x, or None with fewer than two distinct x."""
    points = [(math.log(x), math.log(y)) for x, y in points if x > 0 and y > 0]
    if len({x for x, _ in points}) < 2:
        return None
    mx = sum(x for x, _ in points) / len(points)
    my = sum(y for _, y in points) / len(points)
    sxx = sum((x - mx) ** 2 for x, _ in points)
    return sum((x - mx) * (y - my) for x, y in points) / sxx


def main():
    out_file = sys.argv[sys.argv.index("--out") + 1] if "--out" in sys.argv else None
    times = medians_ms()
    rows = {}
    with open(os.path.join(ROOT, "target/plan_scaling.tsv")) as f:
        header = f.readline().rstrip("\n").split("\t")
        for line in f:
            row = dict(zip(header, line.rstrip("\n").split("\t")))
            row["ms"] = times.get(row["id"])
            if row["method"] == "greedy":
                row["variant"] = "every step"
            # A later run's line for the same row replaces an earlier one, in its place.
            rows[row["id"]] = row
    rows = list(rows.values())
    lines = [
        "| method | candidates | library steps | planned over | path | median (ms) | path error mean / max (m) "
        "| library (MB) | planner tables (MB) |",
        "|---|---|---:|---:|---|---:|---:|---:|---:|",
    ]
    for r in rows:
        ms = "–" if r["ms"] is None else (f"{r['ms']:.1f}" if r["ms"] < 100 else f"{r['ms']:.0f}")
        lines.append(
            f"| {r['method']} | {r['variant']} | {r['library_steps']} | {r['planned_steps']} | {r['path']} "
            f"({r['path_s']} s) | {ms} | {float(r['mean_m']):.3f} / {float(r['max_m']):.3f} | {r['library_mb']} "
            f"| {r['tables_mb'] if r['method'] != 'greedy' else '–'} |"
        )
    lines += ["", "| method | candidates | fitted over | slope |", "|---|---|---|---:|"]
    by_path = defaultdict(list)
    by_library = defaultdict(list)
    for r in rows:
        if r["ms"] is None:
            continue
        by_path[(r["method"], r["variant"], r["path"])].append((int(r["library_steps"]), r["ms"]))
        by_library[(r["method"], r["variant"], r["library_steps"])].append((float(r["path_s"]), r["ms"]))
    for (method, variant, path), points in sorted(by_path.items()):
        s = slope(points)
        if s is not None:
            sizes = ", ".join(str(n) for n, _ in sorted(points))
            lines.append(f"| {method} | {variant} | library size on {path} ({sizes} steps) | {s:.2f} |")
    for (method, variant, size), points in sorted(by_library.items(), key=lambda kv: (kv[0][0], kv[0][1], int(kv[0][2]))):
        s = slope(points)
        if s is not None:
            lines.append(f"| {method} | {variant} | path length with {size} steps | {s:.2f} |")
    text = "\n".join(lines) + "\n"
    if out_file:
        tmp = out_file + ".tmp"
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, out_file)
    print(text, end="")


if __name__ == "__main__":
    main()
