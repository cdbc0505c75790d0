#!/usr/bin/env bash
# Prepares a Debian 12 machine for sagat and builds it: installs the Debian packages that are
# missing (only those), configures CMake once and builds incrementally. Idempotent; quick when
# everything is already there. Used by tools/run_default.sh and tools/run_tests.sh.
#   SAGAT_BUILD_DIR   build folder (default: build)
#   SAGAT_BUILD_TYPE  CMake build type (default: Release)
#   SAGAT_EXTRA_PACKAGES  more Debian packages to install the same way (tools/run_sanitizers.sh)
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${SAGAT_BUILD_DIR:-$root/build}
build_type=${SAGAT_BUILD_TYPE:-Release}

packages=(
  cmake ninja-build g++ pkg-config git
  libeigen3-dev libbullet-dev libsundials-dev libosmesa6-dev libopencv-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev libopenmpi-dev openmpi-bin libssl-dev
  libmujoco-samples fonts-dejavu-core liborocos-kdl-dev clang-format
  libzip-dev libassimp-dev python3-dev pybind11-dev python3-numpy python3-pytest
)
# shellcheck disable=SC2206  # a list of package names, split on spaces
packages+=(${SAGAT_EXTRA_PACKAGES:-})

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done
if ((${#missing[@]})); then
  echo "sagat setup: installing ${missing[*]}" >&2
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo=sudo
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

if [ ! -f "$build_dir/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE="$build_type" >&2
fi
cmake --build "$build_dir" -j "$(nproc)" >&2

# the real kitchenware meshes of scenarios/objects/real come from Debian's archive, unpacked
# without installing their packages (tools/fetch_meshes.sh; a few seconds, once)
"$root/tools/fetch_meshes.sh" >&2

# the shipped library is learnt, not tracked (6.8 MB): when it is missing, or when a file its
# learning reads (the tasks, their cameras, arm, demonstrations and grasps, the training mug,
# the learning script with its options) has changed since, as the stamp beside it records
library="$root/scenarios/libraries/blue_mug.json"
stamp="$root/scenarios/libraries/.blue_mug.inputs"
inputs=$(cd "$root" && find scenarios/tasks scenarios/cameras scenarios/robots scenarios/demos \
  scenarios/grasps scenarios/objects/blue_mug.yaml tools/learn_library.sh -type f | LC_ALL=C sort | xargs sha256sum |
  sha256sum | cut -d' ' -f1)
if [ ! -f "$library" ] || [ "$(cat "$stamp" 2>/dev/null)" != "$inputs" ]; then
  echo "sagat setup: learning scenarios/libraries/blue_mug.json (tools/learn_library.sh, ~2 min)" >&2
  rm -f "$stamp"
  "$root/tools/learn_library.sh" "$build_dir" >&2
  echo "$inputs" >"$stamp"
fi
