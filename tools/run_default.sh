#!/usr/bin/env bash
# Sets up and builds sagat (tools/setup.sh), then runs the main job on the shipped default: the
# paper's Algorithm 1 transferring the pour learnt on the training mug (blue_mug, library
# scenarios/libraries/blue_mug.json) to a novel object, the travel mug. 30 antipodal candidates
# are sampled, pruned to the travel mug's G*, ordered by their likeness to the library's best
# experiences and forward simulated (physics + camera) until one passes δ. The decision goes to
# out/decision.json. Extra arguments go to `sagat transfer` (e.g. --object glass, --exhaustive).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/tools/setup.sh"
build_dir=${SAGAT_BUILD_DIR:-$root/build}
mkdir -p "$root/out"
cd "$root"
"$build_dir/tools/sagat" transfer \
  --library scenarios/libraries/blue_mug.json --task pour --object travel_mug \
  --sample 30 --out out/decision.json "$@"
