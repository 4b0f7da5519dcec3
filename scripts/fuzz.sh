#!/usr/bin/env bash
# Runs each fuzz target (fuzz/fuzz_targets/) for SECONDS (default 300) with libFuzzer, seeded from the bundled
# assets and the malformed corpora; crashes land in fuzz/artifacts/TARGET/. Needs a nightly toolchain and cargo-fuzz
# (`cargo install cargo-fuzz`). Usage: [FUZZ_RUNS=N] [FUZZ_SANITIZER=none] scripts/fuzz.sh [SECONDS] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-300}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(bvh gltf path_json library)
corpus=target/fuzz-corpus
mkdir -p "$corpus"/{bvh,gltf,path_json,library}
# Seeds: libFuzzer keeps the first -max_len bytes of each, so a capture seeds its hierarchy and first frames.
cp tests/bvh_bad/*.bvh "$corpus/bvh/"
for d in assets/mocap/*/; do
  first=$(ls "$d"*.bvh | head -1)
  head -c 65536 "$first" > "$corpus/bvh/$(basename "$d").bvh"
done
# The gltf target decodes its bytes into a small glTF document (structure-aware, `arbitrary`): files are no seeds
# for it, and libFuzzer starts it from nothing.
cp assets/paths/*.json "$corpus/path_json/"
cp tests/paths_bad/* "$corpus/path_json/" 2>/dev/null || true
# Written afresh each time, so the seed is in the library format of the build being fuzzed (one of an older format
# is refused at its version, and fuzzing from it tests little else).
cargo run --release --quiet -- extract assets/mocap/bandai/dataset-2_walk-turn-right_normal_001.bvh \
  --out "$corpus/library/bandai-one.fflib" >/dev/null
declare -A max_len=([bvh]=65536 [gltf]=4096 [path_json]=8192 [library]=262144)
# FUZZ_RUNS=N runs each target N times instead of for SECONDS; FUZZ_SANITIZER=none builds without AddressSanitizer
# (safe Rust: about 3 times the executions a second, for runs of 10^7).
limit=(-max_total_time="$seconds")
[ -n "${FUZZ_RUNS:-}" ] && limit=(-runs="$FUZZ_RUNS")
sanitizer=()
[ -n "${FUZZ_SANITIZER:-}" ] && sanitizer=(-s "$FUZZ_SANITIZER")
for t in "${targets[@]}"; do
  echo "== $t: ${limit[*]}"
  (cd fuzz && cargo +nightly fuzz run "${sanitizer[@]}" "$t" "../$corpus/$t" -- "${limit[@]}" \
    -max_len="${max_len[$t]}" -print_final_stats=1 2>&1 | tail -20) || echo "== $t: stopped on a finding, see fuzz/artifacts/$t/"
done
