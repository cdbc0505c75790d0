#!/usr/bin/env bash
# Sets up and builds sagat (tools/setup.sh), then runs the main job on the shipped default
# scenario. Extra arguments are passed to that command.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/tools/setup.sh"
build_dir=${SAGAT_BUILD_DIR:-$root/build}
"$build_dir/tools/sagat" --help "$@"
