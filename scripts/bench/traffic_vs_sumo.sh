#!/usr/bin/env bash
# The lane-less scale case side by side on this machine: mast's simulator
# (LaneLessScaleCase in tests/benchmarks/bench_traffic.cpp) and SUMO's sublane model
# (scripts/bench/sumo_scale_case.py): a straight one-way road 20 km x 12 m, 10,000 vehicles
# (70 % cars 4.5 m x 1.8 m, 30 % motorcycles 2.0 m x 0.8 m), 60 s at 10 Hz. All run one after
# the other, unniced: mast on one thread and on every core (LaneLessScaleCase/threads:1 and
# /threads:N, N = nproc capped at 2), mast on 2 MPI ranks (the road cut into 2 segments, `mast
# traffic-scale` under mpirun, with each rank's halo traffic), then SUMO (single-threaded);
# prints the vehicle-updates per second of each and the ratios of the mast rows to SUMO.
#
# usage: bash scripts/bench/traffic_vs_sumo.sh [BUILD_DIR]     (default: build)
# Installs Debian's sumo (1.15) when it is missing; builds mast_bench when it is missing.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"
if ! command -v sumo >/dev/null 2>&1 || ! command -v netconvert >/dev/null 2>&1; then
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends sumo
fi
if [ ! -x "$build/tests/benchmarks/mast_bench" ]; then
  bash "$root/scripts/build.sh" "$build" -DMAST_BUILD_TESTS=ON -DMAST_BUILD_BENCHMARKS=ON
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# LaneLessScaleCase registers 1 and 2 threads: "every core" is 2 at most.
cores="$(nproc)"
if [ "$cores" -gt 2 ]; then cores=2; fi
declare -A mast_ups
for threads in 1 "$cores"; do
  echo "== mast: LaneLessScaleCase on $threads thread(s)"
  "$build/tests/benchmarks/mast_bench" --benchmark_filter="LaneLessScaleCase/threads:$threads/skin_cm:0/" \
    --benchmark_format=json > "$work/mast$threads.json"
  mast_ups[$threads]=$(/usr/bin/python3 -c "import json,sys; b=json.load(open(sys.argv[1]))['benchmarks'][0]; print(b['vehicle_updates_per_s'])" "$work/mast$threads.json")
  mast_s=$(/usr/bin/python3 -c "import json,sys; b=json.load(open(sys.argv[1]))['benchmarks'][0]; print(b['real_time'])" "$work/mast$threads.json")
  echo "mast, $threads thread(s): ${mast_s} s, ${mast_ups[$threads]} vehicle-updates/s"
done

# The same case with the road cut into 2 segments over 2 MPI ranks (`mast traffic-scale`, the
# scene and model of dynamics/traffic/scale_case.hpp, one thread per rank).
ranks_ups=""
if [ "$cores" -ge 2 ]; then
  echo "== mast: the same case on 2 MPI ranks, the road cut into 2 segments (mast traffic-scale)"
  OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun --oversubscribe -n 2 \
    "$build/experiments/mast" traffic-scale --out "$work/ranks" --quiet
  ranks_ups=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['outputs']['vehicle_updates_per_s'])" "$work/ranks/summary.json")
  /usr/bin/python3 - "$work/ranks/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))["outputs"]
print(f"mast, 2 ranks: {s['seconds']:.3g} s, {s['vehicle_updates_per_s']:.0f} vehicle-updates/s; halo {s['halo_m']:.1f} m")
for r in s["per_rank"]:
    print(f"  rank {r['rank']}: {r['vehicles_start']} -> {r['vehicles_end']} vehicles, {r['halo_vehicles_per_update']:.1f} halo vehicles "
          f"and {r['bytes_sent_per_update']:.0f} bytes sent per update, {r['messages'] / max(1, s['graph_updates']):.2f} exchanges "
          f"per update, {r['layer_rounds_per_update']:.2f} layer rounds per update, "
          f"{100 * r['seconds_in_exchanges'] / r['seconds']:.0f} % of {r['seconds']:.3g} s in the link")
PY
fi

echo "== SUMO: sublane model (SL2015, lateral resolution 0.8 m), 100 m edges"
NICE="" bash "$root/scripts/bench/run_sumo_scale_case.sh" "$work/sumo" > "$work/sumo.log" 2>&1 || {
  cat "$work/sumo.log"; exit 1; }
line=$(grep '^sumo_result' "$work/sumo.log")
echo "$line"
sumo_ups=$(echo "$line" | sed -n 's/.*updates_per_s=\([0-9.]*\).*/\1/p')
for threads in 1 "$cores"; do
  /usr/bin/python3 -c "import sys; m, s = float(sys.argv[1]), float(sys.argv[2]); print(f'ratio mast on {sys.argv[3]} thread(s) / SUMO = {m / s:.1f} (mast {m:.0f}, SUMO {s:.0f} vehicle-updates/s)')" "${mast_ups[$threads]}" "$sumo_ups" "$threads"
done
if [ -n "$ranks_ups" ]; then
  /usr/bin/python3 -c "import sys; m, s = float(sys.argv[1]), float(sys.argv[2]); print(f'ratio mast on 2 ranks / SUMO = {m / s:.1f} (mast {m:.0f}, SUMO {s:.0f} vehicle-updates/s)')" "$ranks_ups" "$sumo_ups"
fi
