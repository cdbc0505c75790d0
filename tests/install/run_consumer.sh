#!/usr/bin/env bash
# Installs the build into a temporary prefix, builds tests/install/consumer against it with
# find_package(sagat), runs it, and runs the installed `sagat` command, which must find the
# installed scenarios beside its prefix (not the source tree's).
#   run_consumer.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build=$1 source=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
cmake -S "$source/tests/install/consumer" -B "$work/consumer" -G Ninja \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log"
cmake --build "$work/consumer" > "$work/build.log"
"$work/consumer/score_two"
# the installed command, its scenarios found beside its prefix
env -u SAGAT_SCENARIOS_DIR "$work/prefix/bin/sagat" objects > "$work/objects.txt"
grep -q "in $work/prefix/share/sagat/scenarios/objects" "$work/objects.txt"
grep -q travel_mug "$work/objects.txt"
env -u SAGAT_SCENARIOS_DIR "$work/prefix/bin/sagat" --version
