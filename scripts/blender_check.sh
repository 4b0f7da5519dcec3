#!/usr/bin/env bash
# Reads footfall's BVH and GLB exports with Blender's own importers (Debian's Blender 3.4) and compares every joint on
# every frame with PyPI bvhio (BVH) and pygltflib with its own forward kinematics (GLB); prints the table in
# docs/walk.md. Not part of CI (Blender is some 190 packages): `apt-get install blender python3-numpy`, then this, after
# ./scripts/test.sh has made target/py (bvhio, pygltflib) and `cargo build --release`.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-target/blender-check}"
mkdir -p "$out"
for dataset in bandai cmu-07 cmu-131; do
  for path in line spiral; do
    name="$out/$dataset-$path"
    target/release/footfall walk --library "assets/mocap/$dataset" --path "$path" --bvh "$name.bvh" \
      --out "$name.glb" >/dev/null
    for kind in bvh glb; do
      blender -b --factory-startup --python-exit-code 1 --python scripts/blender_read.py -- \
        "$kind" "$name.$kind" "$name.$kind.blender.json" >"$name.$kind.blender.log" 2>&1 \
        || { tail -20 "$name.$kind.blender.log"; exit 1; }
    done
  done
done
target/py/bin/python scripts/blender_compare.py "$out"
