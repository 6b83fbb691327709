#!/usr/bin/env bash
# Installs every dependency, builds mast, and runs all tests twice: a normal Release build, then
# a build with -fsanitize=address,undefined (any sanitizer report fails the run).
#   bash scripts/test.sh            # both builds
#   MAST_SKIP_SANITIZE=1 bash scripts/test.sh   # normal build only (quicker, for development)
#   MAST_SKIP_FUZZ=1 skips the libFuzzer run of the frame decoder (scripts/fuzz.sh)
# MAST_PROPERTY_CASES sets the number of random cases in property tests (default in the tests: 200).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/install-deps.sh"

echo "== Release build and tests"
bash "$root/scripts/build.sh" "$root/build" -DMAST_BUILD_TESTS=ON
# MAST_SUITE_TEST=full: the report test runs the whole shipped suite, not two configs.
MAST_SUITE_TEST=full ctest --test-dir "$root/build" --output-on-failure --no-tests=error -j "$(nproc)"

if [ "${MAST_SKIP_FUZZ:-0}" != "1" ]; then
  echo "== Fuzzing the XBee frame decoder (libFuzzer, a fixed number of runs from a fixed seed)"
  bash "$root/scripts/fuzz.sh" "$root/build-fuzz"
fi

if [ "${MAST_SKIP_SANITIZE:-0}" != "1" ]; then
  echo "== Sanitizer build (address, undefined; clang) and tests"
  # Debug keeps Eigen's own assertions on; -O1 -g1 keeps the build and the run fast enough.
  # clang, not g++: with -fsanitize=undefined at -O1, g++ 12 takes 2-2.5x as long per file
  # (68 s against 30 s for problems/traffic/lane_less_identification.cpp), and a second compiler
  # checks the code too. No Python module here: an ASan-built extension would need the
  # sanitizer runtime preloaded into python; no benchmarks (the Release leg builds them).
  bash "$root/scripts/build.sh" "$root/build-asan" -DCMAKE_CXX_COMPILER=clang++ -DMAST_SANITIZE=ON \
    -DMAST_BUILD_TESTS=ON -DMAST_BUILD_BENCHMARKS=OFF -DMAST_BUILD_PYTHON=OFF \
    -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g1"
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:max_malloc_fill_size=0"
  export LSAN_OPTIONS="suppressions=$root/tests/sanitizer/lsan.supp"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  # The sanitizer leg checks memory and UB, not statistics: fewer random cases than the Release leg.
  MAST_PROPERTY_CASES="${MAST_SANITIZE_PROPERTY_CASES:-200}" \
  MAST_COLLOCATION_CASES="${MAST_SANITIZE_COLLOCATION_CASES:-10}" \
  MAST_WORST_CASE_LINKS=30 MAST_WORST_CASE_TREES=5 MAST_K_THETA_SEEDS=5 MAST_K_THETA_FLIGHTS=1 MAST_DWELL_MODES=3 MAST_DWELL_FAMILIES=3 MAST_DWELL_FIFTY_LMI=0 MAST_LMI_CASES=10 MAST_GC_FAMILIES=2 MAST_TRAFFIC_CASES=5 MAST_TRAFFIC_FIT_SEEDS=3 MAST_TRAFFIC_BATCH_PAIRS=10 \
  MAST_EUCLIDEAN_CASES=4 MAST_FOLLOWER_SWITCH_CASES=4 MAST_K_THETA_LOG_SEEDS=5 \
    ctest --test-dir "$root/build-asan" --output-on-failure --no-tests=error -j "$(nproc)"
fi
echo "== all tests passed"
