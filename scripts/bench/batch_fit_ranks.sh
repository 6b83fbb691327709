#!/usr/bin/env bash
# The batch identification's throughput through the command line: the 1,000-pair synthetic
# recording of BM_BatchFitOneThenTwoThreads (tests/benchmarks/bench_traffic_fit_batch.cpp),
# fitted by `mast fit traffic --all-vehicles` on 1 thread, on 2 threads and on 2 MPI ranks of
# 1 thread each, one after the other; prints the fits per second of each, wall time of the whole
# command (start-up, reading, the fits, the tables; --no-plot) and their ratios to 1 thread. The
# three per-vehicle tables must be equal.
#
# usage: bash scripts/bench/batch_fit_ranks.sh [BUILD_DIR]      (default: build)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"
if [ ! -x "$build/tests/benchmarks/mast_bench" ]; then
  bash "$root/scripts/build.sh" "$build" -DMAST_BUILD_TESTS=ON -DMAST_BUILD_BENCHMARKS=ON
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/data"
echo "== writing the recording (and the in-process benchmark for comparison)"
MAST_BENCH_KEEP_RECORDING="$work/data" "$build/tests/benchmarks/mast_bench" --benchmark_filter=BatchFit \
  --benchmark_counters_tabular=true
mast="$build/experiments/mast"
run() {  # name, then the command's prefix and options
  local name=$1; shift
  local t0 t1
  t0=$(date +%s.%N)
  "$@" > "$work/$name.log" 2>&1 || { cat "$work/$name.log"; exit 1; }
  t1=$(date +%s.%N)
  local fits
  fits=$(/usr/bin/python3 -c "import json,sys; c=json.load(open(sys.argv[1]))['outputs']['counts']; print(c['solved'] + c['failed'])" "$work/$name/summary.json")
  /usr/bin/python3 -c "import sys; n, a, b = int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]); print(f'{sys.argv[1]}: {n} fits in {b - a:.2f} s = {n / (b - a):.1f} fits/s')" \
    "$name" "$fits" "$t0" "$t1" | tee -a "$work/rates.txt"
}
echo "== load before: $(uptime)"
run one_thread "$mast" fit traffic --all-vehicles --config "$work/data/batch.toml" --out "$work/one_thread" --threads 1 --no-plot
run two_threads "$mast" fit traffic --all-vehicles --config "$work/data/batch.toml" --out "$work/two_threads" --threads 2 --no-plot
run two_ranks env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun --oversubscribe -n 2 \
  "$mast" fit traffic --all-vehicles --config "$work/data/batch.toml" --out "$work/two_ranks" --threads 1 --no-plot
echo "== load after: $(uptime)"
for other in two_threads two_ranks; do
  cmp -s "$work/one_thread/vehicles.csv" "$work/$other/vehicles.csv" || { echo "error: $other's vehicles.csv differs"; exit 1; }
done
/usr/bin/python3 - "$work/rates.txt" <<'PY'
import re, sys
rates = {l.split(":")[0]: float(re.search(r"= ([0-9.]+) fits/s", l).group(1)) for l in open(sys.argv[1])}
for name, r in rates.items():
    print(f"ratio {name} / one_thread = {r / rates['one_thread']:.2f}")
PY
