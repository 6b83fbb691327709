#!/usr/bin/env bash
# The lane-less scale case on one rank and with the road cut into segments over MPI ranks
# (`mast traffic-scale`, dynamics/traffic/lane_less_segments.hpp): for each size, one rank on
# 1 thread, then `mpirun -n 2` (one thread per rank), each in processes of their own, with
# every rank's peak resident set (GNU time), its halo and its traffic from summary.json. The
# trajectories of both runs are compared (they must be the same file).
#
# usage: bash scripts/bench/traffic_ranks.sh [BUILD_DIR]      (default: build)
#        MAST_RANKS_CASES="10000:60 1000000:5" (vehicles:seconds, the default)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"
cases="${MAST_RANKS_CASES:-10000:60 1000000:5}"
mast="$build/experiments/mast"
[ -x "$mast" ] || bash "$root/scripts/build.sh" "$build"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
echo "== load before: $(uptime)"
for c in $cases; do
  n="${c%%:*}" d="${c##*:}"
  echo "== $n vehicles, $d s"
  /usr/bin/time -f "one rank: peak resident set %M KB" "$mast" traffic-scale --vehicles "$n" --duration "$d" \
    --threads 1 --out "$work/one-$n" --quiet 2> "$work/one-$n.time"
  cat "$work/one-$n.time"
  mpirun --oversubscribe -n 2 /usr/bin/time -f "a rank: peak resident set %M KB" "$mast" traffic-scale \
    --vehicles "$n" --duration "$d" --out "$work/two-$n" --quiet 2> "$work/two-$n.time"
  cat "$work/two-$n.time"
  cmp -s "$work/one-$n/trajectories.csv" "$work/two-$n/trajectories.csv" \
    && echo "trajectories: the same on 1 and 2 ranks" || { echo "trajectories differ"; exit 1; }
  /usr/bin/python3 - "$work/one-$n/summary.json" "$work/two-$n/summary.json" <<'PY'
import json, sys
one, two = (json.load(open(f))["outputs"] for f in sys.argv[1:])
for name, s in (("1 rank", one), ("2 ranks", two)):
    print(f"{name}: {s['seconds']:.3g} s, {s['seconds_per_update']:.4g} s per update (setup and the two samples included), "
          f"{s['vehicle_updates_per_s']:.0f} vehicle-updates/s")
print(f"ratio 2 ranks / 1 rank = {one['seconds'] / two['seconds']:.2f}; halo {two['halo_m']:.1f} m")
for r in two["per_rank"]:
    u = max(1, two["graph_updates"])
    print(f"  rank {r['rank']}: {r['vehicles_start']} -> {r['vehicles_end']} vehicles, migrated in {r['migrated_in']}, "
          f"{r['halo_vehicles_per_update']:.1f} halo vehicles and {r['bytes_sent_per_update']:.0f} bytes sent per update, "
          f"{r['messages'] / u:.2f} exchanges per update, {r['layer_rounds_per_update']:.2f} layer rounds per update, "
          f"{r['seconds_in_exchanges']:.3g} s of {r['seconds']:.3g} s in the link")
PY
done
echo "== load after: $(uptime)"
