#!/usr/bin/env bash
# Runs every test: formatting and clippy (warnings are errors), the whole crate (GPU tests on Mesa lavapipe, software
# Vulkan), then clippy on the crate without the `render` feature. Installs the system packages the GPU tests need
# first, where they are missing.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(mesa-vulkan-drivers libvulkan1 libegl1 libegl-mesa0 libgl1-mesa-dri
  libx11-6 libx11-xcb1 libxcursor1 libxi6 libxrandr2 libxkbcommon0 libxkbcommon-x11-0 libwayland-client0 xvfb xauth)
missing=()
for p in "${packages[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing ${missing[*]} (software Vulkan and Xvfb for the GPU and window tests)"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Khronos' glTF-Validator (npm) checks the exported walk in tests/it/walk.rs.
if [ ! -d target/gltf-validator/node_modules/gltf-validator ]; then
  if ! command -v npm >/dev/null 2>&1; then
    echo "installing nodejs and npm (for Khronos' glTF-Validator)"
    sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends nodejs npm
  fi
  echo "installing gltf-validator (npm) into target/gltf-validator, once: it checks the exported GLB"
  mkdir -p target/gltf-validator
  npm install --silent --no-audit --no-fund --prefix target/gltf-validator gltf-validator >/dev/null
fi
export FOOTFALL_GLTF_VALIDATOR="$PWD/target/gltf-validator"

# Independent readers: PyPI bvhio reads the exported BVH (tests/it/walk.rs), pygltflib the GLB (tests/it/roundtrip_glb.rs),
# Pillow the animated PNG (tests/it/render_cli.rs).
if [ ! -x target/py/bin/python ] || ! target/py/bin/python -c "import bvhio, pygltflib, PIL" >/dev/null 2>&1; then
  echo "installing bvhio, pygltflib and pillow (PyPI) into target/py, once: they read the exported BVH, GLB and APNG"
  python3 -m venv target/py
  target/py/bin/pip install --quiet --disable-pip-version-check bvhio pygltflib pillow
fi
export FOOTFALL_PYTHON="$PWD/target/py/bin/python"

# Mesa's drivers warn on stderr without a runtime dir; snapshots pin the Vulkan backend.
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
chmod 700 "$XDG_RUNTIME_DIR"
export WGPU_BACKEND="${WGPU_BACKEND:-vulkan}"

# Formatting and lints first: they fail in seconds where the tests take minutes.
if ! cargo fmt --version >/dev/null 2>&1 || ! cargo clippy --version >/dev/null 2>&1; then
  rustup component add rustfmt clippy
fi
# Each step's wall time, to see where CI spends its minutes.
step() {
  local started=$SECONDS
  "$@"
  echo "== $* took $((SECONDS - started)) s"
}
step cargo fmt --check
step cargo clippy --all-targets -- -D warnings
# The library's documentation, private items and links included: a newcomer reads the core from it.
step env RUSTDOCFLAGS="-D warnings" cargo doc --no-deps --lib --document-private-items

# Examples and benches are type-checked by clippy above; building them too (criterion and its dependencies, and a
# binary each) would only time them, which `cargo bench` does. Nor is the binary's own test harness (`test = false`
# in Cargo.toml): it has no tests, and the integration tests build and run the binary itself.
step cargo test --lib --tests
# Without the renderer the motion core and the CLI (its export included) must still compile. The unit tests there
# are the ones run above (no test depends on the feature), so running them again would only rebuild the crate.
step cargo clippy --no-default-features --lib --bins -- -D warnings
