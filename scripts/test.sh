#!/usr/bin/env bash
# Runs every test: the whole crate, then the motion core alone without the `render` feature.
# Installs the system packages the tests need first (none yet for the motion core; lavapipe joins with the renderer).
set -euo pipefail
cd "$(dirname "$0")/.."

cargo test --all-targets
cargo test --no-default-features --lib --tests
