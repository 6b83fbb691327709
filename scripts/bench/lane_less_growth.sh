#!/usr/bin/env bash
# Growth of the lane-less simulation from 10^3 to 10^6 vehicles: LaneLessGrowth of
# tests/benchmarks/bench_traffic.cpp (the scale case's density and model, 5 s at 10 Hz), each
# size and thread count in a process of its own so that its peak resident set is its own.
# Writes OUT.csv (vehicles, threads, seconds_per_step, vehicle_updates_per_s, peak_rss_mb,
# rss_per_vehicle_bytes) and OUT.png (time per step and memory per vehicle against n).
#
# usage: bash scripts/bench/lane_less_growth.sh [BUILD_DIR] [OUT]
#        (defaults: build, docs/figures/lane_less_growth); MAST_GROWTH_SIZES="1000 10000" to
#        run fewer sizes
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"
out="${2:-$root/docs/figures/lane_less_growth}"
sizes="${MAST_GROWTH_SIZES:-1000 10000 100000 1000000}"
if [ ! -x "$build/tests/benchmarks/mast_bench" ]; then
  bash "$root/scripts/build.sh" "$build" -DMAST_BUILD_TESTS=ON -DMAST_BUILD_BENCHMARKS=ON
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
echo "== load before: $(uptime)"
for n in $sizes; do
  for t in 1 2; do
    "$build/tests/benchmarks/mast_bench" --benchmark_filter="LaneLessGrowth/vehicles:$n/threads:$t/" \
      --benchmark_format=json > "$work/$n-$t.json"
    /usr/bin/python3 -c "import json,sys; b=json.load(open(sys.argv[1]))['benchmarks'][0]; print(f\"{int(b['vehicles'])} vehicles, {sys.argv[2]} thread(s): {b['seconds_per_step']:.4g} s/step, {b['vehicle_updates_per_s']:.4g} updates/s, peak {b['peak_rss_mb']:.1f} MB, {b['rss_per_vehicle_bytes']:.0f} B/vehicle\")" "$work/$n-$t.json" "$t"
  done
done
echo "== load after: $(uptime)"
/usr/bin/python3 - "$work" "$out" <<'PY'
import glob, json, os, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
work, out = sys.argv[1:]
rows = []
for f in glob.glob(os.path.join(work, "*.json")):
    b = json.load(open(f))["benchmarks"][0]
    threads = int(os.path.basename(f).split("-")[1].split(".")[0])
    rows.append((int(b["vehicles"]), threads, b["seconds_per_step"], b["vehicle_updates_per_s"], b["peak_rss_mb"], b["rss_per_vehicle_bytes"]))
rows.sort()
with open(out + ".csv", "w") as f:
    f.write("vehicles,threads,seconds_per_step,vehicle_updates_per_s,peak_rss_mb,rss_per_vehicle_bytes\n")
    for r in rows:
        f.write(",".join(str(v) for v in r) + "\n")
fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
for t, style in ((1, "o-"), (2, "s--")):
    rs = [r for r in rows if r[1] == t]
    a.loglog([r[0] for r in rs], [r[2] for r in rs], style, label=f"{t} thread(s)")
    b.semilogx([r[0] for r in rs], [r[5] for r in rs], style, label=f"{t} thread(s)")
n = [r[0] for r in rows if r[1] == 1]
if n:
    base = [r for r in rows if r[1] == 1][0]
    a.loglog(n, [base[2] * x / base[0] for x in n], ":", color="grey", label="linear in n")
a.set_xlabel("vehicles"); a.set_ylabel("wall time per step (s)"); a.legend(fontsize=8); a.grid(True, which="both", alpha=0.3)
b.set_xlabel("vehicles"); b.set_ylabel("peak resident memory per vehicle (bytes)"); b.legend(fontsize=8); b.grid(True, alpha=0.3)
fig.suptitle("Lane-less simulation, scale-case density (2 m of road per vehicle), 5 s at 10 Hz", fontsize=10)
fig.tight_layout()
fig.savefig(out + ".png", dpi=110)
print(f"wrote {out}.csv and {out}.png")
PY
