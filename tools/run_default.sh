#!/usr/bin/env bash
# Sets up and builds sagat (tools/setup.sh), then runs the main job on the shipped default
# scenario: a pour from the handle of the training mug (blue_mug) along the synthetic
# demonstration, written to out/pour_record.json. Extra arguments go to `sagat rollout`.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/tools/setup.sh"
build_dir=${SAGAT_BUILD_DIR:-$root/build}
mkdir -p "$root/out"
cd "$root"
"$build_dir/tools/sagat" rollout \
  --object scenarios/objects/blue_mug.yaml \
  --grasp scenarios/grasps/blue_mug_handle.yaml \
  --trajectory scenarios/demos/pour.csv \
  --out out/pour_record.json "$@"
