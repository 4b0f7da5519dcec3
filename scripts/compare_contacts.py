#!/usr/bin/env python3
"""Compares footfall's foot contacts (examples/gaits.rs JSON lines) with the reference's (contacts_reference.py).

Usage: compare_contacts.py REFERENCE.jsonl FOOTFALL.jsonl [--per-file]
A reference contact is found where a footfall contact of the same foot overlaps it; counts are of the contacts that
lie wholly inside the clip (neither touching frame 0 nor the last), times are of the matched ones' first and last
frames, footfall's minus the reference's, in frames (30 fps: 33 ms each).
"""
import json
import statistics
import sys


def load(path):
    return {d["file"]: d for d in map(json.loads, open(path))}


def main():
    ref, ours = load(sys.argv[1]), load(sys.argv[2])
    per_file = "--per-file" in sys.argv
    totals = dict(ref=0, found=0, extra=0, files=0, exact_files=0)
    starts, ends, steps, runs = [], [], [], []
    for name, r in sorted(ref.items()):
        o = ours.get(name)
        if o is None:
            continue
        totals["files"] += 1
        n = r["frames"]
        inside = lambda c: c[0] > 0 and c[1] < n
        found = extra = count = 0
        for side in ("left", "right"):
            rs = [c for c in r[side] if inside(c)]
            os_ = o[side]
            count += len(rs)
            for c in rs:
                hit = [d for d in os_ if d[0] < c[1] and c[0] < d[1]]
                if hit:
                    found += 1
                    starts.append(hit[0][0] - c[0])
                    ends.append(hit[-1][1] - c[1])
            extra += sum(1 for d in os_ if inside(d) and not any(d[0] < c[1] and c[0] < d[1] for c in r[side]))
        totals["ref"] += count
        totals["found"] += found
        totals["extra"] += extra
        totals["exact_files"] += found == count and extra == 0
        steps.append(o["steps"])
        runs.append(o["run"])
        if per_file:
            print(f"{name}: reference {count} contacts, found {found}, extra {extra}; steps {o['steps']} "
                  f"(run {o['run']}, walk {o['walk']}), speeds {o['step_speeds']}")
    q = lambda v: statistics.quantiles(v, n=20) if len(v) > 1 else v
    print(json.dumps({
        "files": totals["files"], "reference_contacts": totals["ref"], "found": totals["found"],
        "extra": totals["extra"], "files_all_found_none_extra": totals["exact_files"],
        "start_diff_frames_median": statistics.median(starts) if starts else None,
        "start_diff_frames_p5_p95": [q(starts)[0], q(starts)[-1]] if starts else None,
        "end_diff_frames_median": statistics.median(ends) if ends else None,
        "end_diff_frames_p5_p95": [q(ends)[0], q(ends)[-1]] if ends else None,
        "steps_total": sum(steps), "run_steps_total": sum(runs),
        "steps_per_file_min_median_max": [min(steps), statistics.median(steps), max(steps)] if steps else None,
    }))


if __name__ == "__main__":
    main()
