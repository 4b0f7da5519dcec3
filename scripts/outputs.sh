#!/usr/bin/env bash
# Writes what a footfall binary outputs on the bundled data (JSON metrics, plans, exports, renders, tables) into
# one folder, with wall-clock timings taken out, so two builds can be compared byte for byte after a refactor:
#   scripts/outputs.sh target/release/footfall /tmp/before
#   scripts/outputs.sh target/release/footfall /tmp/after && diff -r /tmp/before /tmp/after
# Golden frames are compared the same way: FOOTFALL_FRAME_DUMP=DIR cargo test --test it -- render:: rigs:: writes each
# snapshot's exact pixels.
set -euo pipefail
bin=$(realpath "$1")
out=$2
mkdir -p "$out"
# runtime_ms and "planned in" are the planners' wall-clock time, different on every run.
untimed() { sed -E 's/"runtime_ms": [0-9.e+-]+/"runtime_ms": T/; s/planned in [0-9.]+ ms/planned in T ms/'; }

"$bin" extract --json >"$out/extract.json"
for path in line spiral long zigzag stopgo; do
  for method in greedy beam best; do
    "$bin" fit --path "$path" --method "$method" --json --out "$out/plan-$path-$method.json" | untimed >"$out/fit-$path-$method.json"
  done
  "$bin" walk --path "$path" --out "$out/walk-$path.glb" --bvh "$out/walk-$path.bvh" --json | untimed >"$out/walk-$path.json"
done
"$bin" walk --path spiral --bvh "$out/walk-spiral-character-cm.bvh" --bvh-skeleton character --bvh-units cm >/dev/null
"$bin" render --path line --out "$out/render-line.png" --gif "$out/render-line.gif" >/dev/null
"$bin" render --path spiral --time 4 --size 320x180 --out "$out/render-spiral.png" >/dev/null
"$bin" plot-steps --out "$out/steps.png" >/dev/null
"$bin" fit --path spiral --plot "$out/fit-spiral.png" >/dev/null
"$bin" experiment --out-dir "$out/experiment" >/dev/null
"$bin" evaluate --out-dir "$out/evaluation" >/dev/null
"$bin" resynth --json --out-dir "$out/resynth" | untimed >"$out/resynth.json" 2>/dev/null
# The tables' last column is the planner's runtime, and resynthesis prints its total time; blank those.
sed -i -E 's/\| [0-9.]+ \|$/| T |/' "$out"/experiment/table.md "$out"/evaluation/table.md
sed -i -E 's/[0-9]+\.[0-9]+ s in all/T s in all/' "$out"/resynth/resynth.md
echo "outputs in $out"
