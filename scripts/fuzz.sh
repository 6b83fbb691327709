#!/usr/bin/env bash
# Fuzzes the XBee frame decoder with libFuzzer (clang, AddressSanitizer and UBSan) for a fixed
# number of runs from a fixed seed, so a run is reproducible: scripts/fuzz.sh [BUILD_DIR].
# MAST_FUZZ_RUNS (default 300000) sets the count. Exits non-zero on any crash or report.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/build-fuzz}"
mkdir -p "$out/corpus" "$out/include"
# Sources include "mast/<folder>/...": a mast/ folder that points at the source tree.
ln -sfn "$root" "$out/include/mast"
clang++ -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
  -I"$out/include" -I"$root" "$root/tests/fuzz/fuzz_xbee_frame.cpp" "$root/dynamics/protocol/xbee_frame.cpp" \
  -o "$out/fuzz_xbee_frame"
"$out/fuzz_xbee_frame" -seed=1 -runs="${MAST_FUZZ_RUNS:-300000}" -max_len=128 "$out/corpus" 2>&1 | tail -n 3
