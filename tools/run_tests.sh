#!/usr/bin/env bash
# Sets up and builds sagat (tools/setup.sh), then runs the whole default test suite with CTest.
# Extra arguments go to ctest, e.g. `tools/run_tests.sh -L physics` or `-R rollout`.
# Long soak runs are labelled `soak` and excluded unless SAGAT_SOAK=1.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/tools/setup.sh"
build_dir=${SAGAT_BUILD_DIR:-$root/build}
exclude=(-LE soak)
[ "${SAGAT_SOAK:-0}" = 1 ] && exclude=()
cd "$build_dir"
ctest --output-on-failure -j "$(nproc)" "${exclude[@]}" "$@"
