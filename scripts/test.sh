#!/usr/bin/env bash
# Installs every dependency, builds mast, and runs all tests twice: a normal Release build, then
# a build with -fsanitize=address,undefined (any sanitizer report fails the run).
#   bash scripts/test.sh            # both builds
#   MAST_SKIP_SANITIZE=1 bash scripts/test.sh   # normal build only (quicker, for development)
# MAST_PROPERTY_CASES sets the number of random cases in property tests (default in the tests: 200).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/install-deps.sh"

echo "== Release build and tests"
bash "$root/scripts/build.sh" "$root/build"
ctest --test-dir "$root/build" --output-on-failure -j "$(nproc)"

if [ "${MAST_SKIP_SANITIZE:-0}" != "1" ]; then
  echo "== Sanitizer build (address, undefined) and tests"
  bash "$root/scripts/build.sh" "$root/build-asan" -DMAST_SANITIZE=ON -DMAST_BUILD_BENCHMARKS=OFF \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:suppressions=$root/tests/sanitizer/lsan.supp"
  export LSAN_OPTIONS="suppressions=$root/tests/sanitizer/lsan.supp"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  MAST_PROPERTY_CASES="${MAST_SANITIZE_PROPERTY_CASES:-200}" \
    ctest --test-dir "$root/build-asan" --output-on-failure -j "$(nproc)"
fi
echo "== all tests passed"
