#!/usr/bin/env bash
# Set up (install missing Debian packages, build everything) and run the whole test suite through
# ctest, each test compiled and run once:
#   1. the Release build (gcc) of the command, every plugin, the benchmarks and the long `system`
#      tests, which run there;
#   2. a second build with clang at -O1 (line tables only) under AddressSanitizer +
#      UndefinedBehaviorSanitizer, of every other test and the libraries they load: those tests
#      run there (any sanitizer report fails its test);
#   3. in that same build, every parser's libFuzzer target (the libraries they call are
#      instrumented for the fuzzer's coverage too), run for a short fixed budget
#      (tests/fuzz/README.md).
# STRATA_SKIP_SANITIZERS=1 skips 2 and runs every test in the Release build instead (the fuzz
# targets then get a build folder of their own); STRATA_SKIP_FUZZ=1 skips 3; STRATA_FUZZ_SECONDS
# (default 4) is each fuzz target's budget; STRATA_SKIP_BENCH=1 leaves the benchmarks out of
# the Release build (CI does: .ci/run). Each step prints its wall time: the whole run must
# stay under 30 minutes on 2 cores.
set -euo pipefail
source "$(dirname "$0")/common.sh"
step_start=$SECONDS
step_done() {
  echo "== run_tests: $1 took $((SECONDS - step_start)) s (total $SECONDS s)"
  step_start=$SECONDS
}
sanitize=1 fuzz=1
[ "${STRATA_SKIP_SANITIZERS:-0}" = "1" ] && sanitize=0
[ "${STRATA_SKIP_FUZZ:-0}" = "1" ] && fuzz=0
fuzz_seconds="${STRATA_FUZZ_SECONDS:-4}"
bench=ON
[ "${STRATA_SKIP_BENCH:-0}" = "1" ] && bench=OFF
fuzz_plugins="carmen_source;rawlog_source;scan_import;sim_world;ros1;mcap"

strata_install_dependencies
step_done "installing dependencies"
release_tests=system
[ $sanitize = 0 ] && release_tests=all
strata_build -DSTRATA_BUILD_TESTS=ON -DSTRATA_BUILD_BENCH=$bench -DSTRATA_TESTS=$release_tests
step_done "the Release build"
ctest --test-dir "$STRATA_BUILD_DIR" -j "$STRATA_JOBS" --output-on-failure --timeout 900
step_done "the Release tests ($release_tests)"

if [ $sanitize = 1 ]; then
  asan_dir="${STRATA_BUILD_DIR}-sanitize"
  fuzz_flag=OFF targets=(strata_sanitized_tests)
  [ $fuzz = 1 ] && fuzz_flag=ON targets+=(strata_fuzz)
  cmake -S "$STRATA_ROOT" -B "$asan_dir" -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -DNDEBUG" -DSTRATA_SANITIZE=ON \
    -DSTRATA_BUILD_BENCH=OFF -DSTRATA_TESTS=all -DSTRATA_BUILD_FUZZ=$fuzz_flag \
    "-DSTRATA_FUZZ_SECONDS=$fuzz_seconds" >/dev/null
  cmake --build "$asan_dir" -j "$STRATA_JOBS" --target "${targets[@]}"
  step_done "the sanitizer build"
  # The simulated recordings are the Release step's (datasets/worlds/generated): their
  # generation is a system test, not run again under the sanitizers (-FS).
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir "$asan_dir" -LE 'system|fuzz' -FS generated_rawlogs -j "$STRATA_JOBS" \
    --output-on-failure --timeout 900
  step_done "the sanitizer tests"
  fuzz_dir=$asan_dir
elif [ $fuzz = 1 ]; then
  fuzz_dir="${STRATA_BUILD_DIR}-fuzz"
  cmake -S "$STRATA_ROOT" -B "$fuzz_dir" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Release \
    -DSTRATA_BUILD_FUZZ=ON -DSTRATA_BUILD_TESTS=OFF -DSTRATA_BUILD_BENCH=OFF \
    "-DSTRATA_PLUGINS=$fuzz_plugins" "-DSTRATA_FUZZ_SECONDS=$fuzz_seconds" >/dev/null
  cmake --build "$fuzz_dir" -j "$STRATA_JOBS" --target strata_fuzz
  step_done "the fuzz build"
fi

if [ $fuzz = 1 ]; then
  ctest --test-dir "$fuzz_dir" -L fuzz -j "$STRATA_JOBS" --output-on-failure
  step_done "the fuzz runs"
fi
