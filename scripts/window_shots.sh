#!/usr/bin/env bash
# Screenshots of the real viewer window under Xvfb (lavapipe), for docs/figures: an empty start, a drawn path, the
# character mid-walk, and the library panel. Each shot is an X capture of the window (ImageMagick's `import`),
# taken once the viewer has written its own screenshot through the headless path (the same pixels, checked with
# `compare`); without ImageMagick the viewer's own screenshot is kept.
# Usage: scripts/window_shots.sh [OUT_DIR]   (default docs/figures)
set -euo pipefail
self="$(cd "$(dirname "$0")" && pwd)/$(basename "$0")"
cd "$(dirname "$0")/.."
bin=target/release/footfall
# Inside Xvfb: start the viewer, wait for its own screenshot, capture the window, close the viewer.
capture() { # OWN_PNG OUT_PNG LOG ARGS...
    local own=$1 png=$2 log=$3; shift 3
    WGPU_BACKEND=vulkan "$bin" view "$@" 2> "$log" &
    local viewer=$!
    for _ in $(seq 600); do [[ -s $own ]] && break; sleep 0.1; done
    sleep 0.5
    if command -v import >/dev/null; then import -window root "$png"; else cp "$own" "$png"; fi
    kill "$viewer" 2>/dev/null || true
    wait "$viewer" 2>/dev/null || true
}

if [[ ${1:-} == --capture ]]; then
    shift
    capture "$@"
    exit 0
fi
out="${1:-docs/figures}"
mkdir -p "$out"
cargo build --release --quiet
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

shot() { # NAME SCRIPT ARGS...
    local name=$1 script=$2; shift 2
    local own="$tmp/$name.png"
    xvfb-run -a -s "-screen 0 1280x720x24" bash "$self" --capture "$own" "$out/window-$name.png" \
        "$tmp/$name.log" "$@" --script "$script; screenshot $own; wait 300; quit"
    grep -h "first frame" "$tmp/$name.log" || true
    echo "wrote $out/window-$name.png"
}

shot empty "wait 5" --empty
shot drawn "add 0,0; add 1.5,0.3; add 3,1.2; add 4,2.8; add 4.2,4.5; frame; wait 3" --empty --library assets/mocap/bandai
shot walk "numbers; hover 6; time 6; wait 3" --path spiral
shot library "only library; wait 5" --path zigzag
