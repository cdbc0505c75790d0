#!/usr/bin/env bash
# The sanitizer and fuzzing jobs (the README's "Hardening" section; .ci/run runs them all after
# the default suite). Each builds in a folder of its own, beside the Release build, and only
# what it runs:
#   asan   build-asan (g++, the Release build's compiler, so that the physics follows the same
#          arithmetic): the default test suite under AddressSanitizer + UBSan (with
#          SAGAT_SANITIZE_QUICK=1, not the 8 tests labelled sanitizer_long: 14 min of the 16)
#   fuzz   build-fuzz (Debian's clang, for libFuzzer): every target of fuzz/ for
#          SAGAT_FUZZ_SECONDS (default 20) each, from its seed files, under ASan + UBSan; a table
#          of executions and crashes goes to build-fuzz/fuzz/summary.md
#   tsan   build-tsan (clang): the scoring and batch tests under ThreadSanitizer, on 2 threads
#   all    asan, fuzz and tsan
# Longer fuzzing: SAGAT_FUZZ_SECONDS=600 tools/run_sanitizers.sh fuzz (the corpus grows in
# build-fuzz/fuzz/corpus/ and is kept between runs). A crash leaves its input in
# build-fuzz/fuzz/crashes/; replay it with build-fuzz/fuzz/<name>_fuzzer <file>.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
job=${1:-all}
case "$job" in asan | fuzz | tsan | all) ;; *)
  echo "usage: tools/run_sanitizers.sh [asan|fuzz|tsan|all]" >&2
  exit 2
  ;;
esac

# the packages (with clang and its libFuzzer), the Release build, meshes and the shipped library
SAGAT_EXTRA_PACKAGES="clang libclang-rt-14-dev" "$root/tools/setup.sh"

jobs=$(nproc)
# -O1 with line tables: fast enough to run the suite, and reports name the line. A folder
# configured with another compiler (an older layout) is configured again from scratch.
configure() {  # configure DIR COMPILER SANITIZERS FUZZERS
  local dir=$1 cc=$2 cxx=${2/%gcc/g++}
  [ "$cc" = clang ] && cxx=clang++
  if [ -f "$dir/CMakeCache.txt" ]; then
    grep -q "^CMAKE_CXX_COMPILER:[A-Z]*=.*/$cxx\$" "$dir/CMakeCache.txt" &&
      grep -q "^SAGAT_SANITIZE:STRING=$3\$" "$dir/CMakeCache.txt" && return
    rm -rf "$dir"
  fi
  local debug=-gline-tables-only
  [ "$cc" = gcc ] && debug=-g1
  cmake -S "$root" -B "$dir" -G Ninja -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 $debug" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 $debug" \
    -DSAGAT_SANITIZE="$3" -DSAGAT_BUILD_FUZZERS="$4" -DSAGAT_WERROR=OFF \
    -DSAGAT_BUILD_BENCHMARKS=OFF -DSAGAT_BUILD_PYTHON=OFF >&2
}

# Reports stop the program; leaks of the uninstrumented system libraries (Mesa's llvmpipe,
# Open MPI) are not ours and are suppressed by library (tools/sanitizer_suppressions/).
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_stack_use_after_return=1:strict_string_checks=1:check_initialization_order=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/tools/sanitizer_suppressions/lsan.txt}
export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1:suppressions=$root/tools/sanitizer_suppressions/tsan.txt}

run_asan() {
  configure "$root/build-asan" gcc address,undefined OFF
  cmake --build "$root/build-asan" -j "$jobs" >&2
  # the format check and the install test compile nothing sanitized: the Release run has them
  local exclude='soak|format|install'
  [ "${SAGAT_SANITIZE_QUICK:-0}" = 1 ] && exclude='soak|format|install|sanitizer_long'
  (cd "$root/build-asan" && ctest --output-on-failure -j "$jobs" -LE "$exclude")
}

run_fuzz() {
  configure "$root/build-fuzz" clang address,undefined ON
  local fuzz="$root/build-fuzz/fuzz" seconds=${SAGAT_FUZZ_SECONDS:-20}
  mapfile -t names <"$fuzz/fuzzers.txt"
  cmake --build "$root/build-fuzz" -j "$jobs" --target "${names[@]/%/_fuzzer}" >&2
  mkdir -p "$fuzz/corpus" "$fuzz/crashes" "$fuzz/logs"
  local name
  for name in "${names[@]}"; do
    mkdir -p "$fuzz/corpus/$name"
    while IFS= read -r seed; do
      [ -n "$seed" ] && cp -n "$seed" "$fuzz/corpus/$name/"
    done <"$fuzz/$name.seeds"
  done
  # two at a time on two cores; each writes its log, summarised below, and its inputs in a
  # folder of its own under inputs/ (fuzz/fuzz_input.h), removed afterwards
  mkdir -p "$fuzz/inputs"
  printf '%s\n' "${names[@]}" | TMPDIR="$fuzz/inputs" xargs -P "$jobs" -I{} sh -c \
    '"$0/{}_fuzzer" -seed=1 -max_total_time="$1" -timeout=30 -rss_limit_mb=4096 \
       -artifact_prefix="$0/crashes/{}-" -print_final_stats=1 "$0/corpus/{}" \
       >"$0/logs/{}.log" 2>&1; echo $? >"$0/logs/{}.rc"' "$fuzz" "$seconds"
  rm -rf "$fuzz/inputs"
  local failed=0 summary="$fuzz/summary.md"
  {
    echo "| reader | fuzz target | seconds | executions | corpus | crashes |"
    echo "|---|---|---:|---:|---:|---:|"
    for name in "${names[@]}"; do
      local runs rc crashes
      runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$fuzz/logs/$name.log" | tail -1)
      rc=$(cat "$fuzz/logs/$name.rc")
      crashes=0
      [ "$rc" = 0 ] || { crashes=1; failed=1; }
      echo "| ${name/_/ } | ${name}_fuzzer | $seconds | ${runs:-?} |" \
        "$(find "$fuzz/corpus/$name" -type f | wc -l) | $crashes |"
    done
  } >"$summary"
  cat "$summary"
  if ((failed)); then
    for name in "${names[@]}"; do
      [ "$(cat "$fuzz/logs/$name.rc")" = 0 ] || { echo "--- $name" && tail -40 "$fuzz/logs/$name.log"; }
    done >&2
    echo "sagat fuzz: a target crashed; its input is in $fuzz/crashes/" >&2
    return 1
  fi
}

run_tsan() {
  configure "$root/build-tsan" clang thread OFF
  local tests=(assessment_scoring_test batch_pool_test batch_results_file_test tools_batch_cli_test)
  cmake --build "$root/build-tsan" -j "$jobs" --target "${tests[@]}" sagat >&2
  (cd "$root/build-tsan" && ctest --output-on-failure -j 1 \
    -R '^(assessment/scoring|batch/pool|batch/results_file|tools/batch_cli)$')
}

case "$job" in
asan) run_asan ;;
fuzz) run_fuzz ;;
tsan) run_tsan ;;
all)
  run_asan
  run_fuzz
  run_tsan
  ;;
esac
