#!/usr/bin/env bash
# Learns the shipped task-affordance library, scenarios/libraries/blue_mug.json (pour, shake and
# handover on the training mug, seed 1), and its δ plots blue_mug_<task>.png, with `sagat learn`.
# Deterministic: the same build gives the same library bit for bit (about 2 min on two cores).
# tools/setup.sh runs it when the library is missing or a file its learning reads has changed
# (the stamp scenarios/libraries/.blue_mug.inputs); delete the library to learn it again.
#   learn_library.sh [BUILD_DIR]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${1:-${SAGAT_BUILD_DIR:-$root/build}}
sagat="$build_dir/tools/sagat"
libraries="$root/scenarios/libraries"
mkdir -p "$libraries"  # a fresh clone has no such folder
work=$(mktemp -d "$libraries/.learning.XXXXXX")
trap 'rm -rf "$work"' EXIT
"$sagat" learn --quiet --task pour --object blue_mug --max-replays 60 --friction-levels 0.8,0.3,0.2 \
  --out "$work/blue_mug.json"
# shake's camera segments the body the shake moves (a larger region than the opening's cap,
# whose outline the hand rarely covers), with each feature weighed by how little the
# training successes spread in it
"$sagat" learn --quiet --task shake --object blue_mug --region task_part \
  --feature-weights spread --out "$work/blue_mug.json"
# handover's camera segments the part the receiver takes (the handle, or the body below G*),
# and its gap to the gripper (x8) is what the clearance criterion judges; its features start
# from the object at rest before the grasp: its ground truth judges the end state (tilt,
# clearance), which the closing grasp already moves; its positions are in metres at the
# gripper's depth (the hand comes towards the camera, from 0.83 m to 0.47 m), and its rotation
# counts as much as the region's axis is defined (a round region's axis is noise); each feature
# weighs by how little the training successes spread in it (the gap to a handle spreads most);
# the gap is the depth camera's 3-D gap (the image's is only a lower bound: a hand in front of
# the part touches it in the image)
"$sagat" learn --quiet --task handover --object blue_mug --region task_part --clearance \
  --clearance-measure depth --reference rest --position-unit metric --orientation elongation_weighted \
  --feature-weights spread --out "$work/blue_mug.json"
# the plots first, the library last: a library in place means a finished learning
mv "$work"/blue_mug_*.png "$libraries/"
mv "$work/blue_mug.json" "$libraries/blue_mug.json"
