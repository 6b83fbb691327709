#!/usr/bin/env bash
# Run the lane-less SUMO scale case and report vehicle updates per second.
#
# usage: bash scripts/bench/run_sumo_scale_case.sh OUTDIR [extra generator args]
#   e.g. bash scripts/bench/run_sumo_scale_case.sh /tmp/sumo_scale
#        bash scripts/bench/run_sumo_scale_case.sh /tmp/sumo_small \
#             --road-length 2000 --edge-length 2000 --vehicles 1000
#
# Environment: SUMO (default: sumo from PATH), NICE (default: 10; "" to disable).
#
# The final line is machine readable:
#   sumo_result vehicles_inserted=N steps=S wall_s=W vehicle_updates=U updates_per_s=R
# vehicle_updates = SUMO's "UPS" x SUMO's "Duration" (SUMO counts one update per
#                   running vehicle per step; its figure excludes network/route loading),
# updates_per_s   = SUMO's own reported "UPS" (vehicle updates / simulation-loop time),
# wall_s          = wall time of the whole sumo process (including loading), measured
#                   with date +%s.%N.  vehicle_updates / wall_s is printed on the
#                   sumo_detail line as ups_wall.
set -u -o pipefail

if [ $# -lt 1 ]; then
    echo "usage: bash $0 OUTDIR [extra generator args]" >&2
    exit 2
fi
OUT=$1
shift

SCRIPT_DIR=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
SUMO_BIN=${SUMO:-sumo}
NICE_LEVEL=${NICE-10}
PY=/usr/bin/python3

if ! command -v "$SUMO_BIN" >/dev/null 2>&1 || ! command -v netconvert >/dev/null 2>&1; then
    echo "error: SUMO is not installed (need 'sumo' and 'netconvert' on PATH)." >&2
    echo "       install it with: sudo apt-get install sumo   (Debian 12: SUMO 1.15)" >&2
    exit 3
fi

NICE_CMD=()
if [ -n "$NICE_LEVEL" ]; then NICE_CMD=(nice -n "$NICE_LEVEL"); fi

mkdir -p "$OUT" || exit 2
# read the requested vehicle count / duration / step from the generator args
REQ_VEH=10000; DURATION=60; STEP=0.1
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do
    case "${args[$i]}" in
        --vehicles) REQ_VEH=${args[$((i + 1))]} ;;
        --vehicles=*) REQ_VEH=${args[$i]#*=} ;;
        --duration) DURATION=${args[$((i + 1))]} ;;
        --duration=*) DURATION=${args[$i]#*=} ;;
        --step) STEP=${args[$((i + 1))]} ;;
        --step=*) STEP=${args[$i]#*=} ;;
    esac
done

echo "== generating case in $OUT"
"${NICE_CMD[@]}" "$PY" "$SCRIPT_DIR/sumo_scale_case.py" --out "$OUT" "$@" || {
    echo "error: generator failed" >&2; exit 4; }

LOG="$OUT/sumo.log"
SUMO_OPTS=(-c "$OUT/scale.sumocfg"
           --duration-log.statistics true
           --no-step-log true
           --statistic-output "$OUT/statistics.xml"
           --xml-validation never)
echo "== load before run: $(uptime)"
echo "== running: ${NICE_CMD[*]} $SUMO_BIN ${SUMO_OPTS[*]}"
t0=$(date +%s.%N)
"${NICE_CMD[@]}" "$SUMO_BIN" "${SUMO_OPTS[@]}" >"$LOG" 2>&1
rc=$?
t1=$(date +%s.%N)
echo "== load after run:  $(uptime)"
if [ $rc -ne 0 ]; then
    cat "$LOG" >&2
    echo "error: sumo exited with code $rc (log: $LOG)" >&2
    exit 5
fi
# print SUMO's own statistics block (warnings counted, not printed)
grep -v '^Warning' "$LOG"

"$PY" - "$LOG" "$t0" "$t1" "$REQ_VEH" "$DURATION" "$STEP" "$OUT/statistics.xml" <<'EOF'
import re, sys
import xml.etree.ElementTree as ET
log, t0, t1, req, dur, step, statf = sys.argv[1:]
text = open(log, errors="replace").read()
def num(pat, default=None):
    m = re.search(pat, text)
    return float(m.group(1)) if m else default
wall = float(t1) - float(t0)
inserted = num(r"Inserted:\s*(\d+)", 0)
ups = num(r"UPS:\s*([0-9.eE+-]+)", 0.0)
d = re.search(r"Duration:\s*([0-9.]+)\s*(ms|s)", text)
sim_s = (float(d.group(1)) / (1000.0 if d.group(2) == "ms" else 1.0)) if d else float("nan")
steps = int(round(float(dur) / float(step)))
updates = int(round(ups * sim_s))
warnings = [l for l in text.splitlines() if l.startswith("Warning")]
coll = sum(1 for l in warnings if "collision" in l.lower())
tele = sum(1 for l in warnings if "teleport" in l.lower())
# SUMO's own end-of-run counters (statistic-output)
st = {"collisions": -1, "emergencyStops": -1, "teleports": -1, "loaded": -1}
try:
    root = ET.parse(statf).getroot()
    st["collisions"] = int(root.find("safety").get("collisions"))
    st["emergencyStops"] = int(root.find("safety").get("emergencyStops"))
    st["teleports"] = int(root.find("teleports").get("total"))
    st["loaded"] = int(root.find("vehicles").get("loaded"))
except Exception as exc:
    sys.stderr.write("warning: could not read %s: %s\n" % (statf, exc))
print("sumo_detail sumo_duration_s=%.3f ups_wall=%.1f load_and_teardown_s=%.3f loaded=%d "
      "collisions=%d emergency_stops=%d teleports=%d warnings=%d collision_warnings=%d "
      "teleport_warnings=%d"
      % (sim_s, updates / wall if wall > 0 else 0.0, wall - sim_s, st["loaded"], st["collisions"],
         st["emergencyStops"], st["teleports"], len(warnings), coll, tele))
print("sumo_result vehicles_inserted=%d steps=%d wall_s=%.3f vehicle_updates=%d updates_per_s=%.1f"
      % (inserted, steps, wall, updates, ups))
if inserted < int(req):
    sys.stderr.write("error: only %d of %d vehicles were inserted at t=0 (max-depart-delay=0 "
                     "discards the rest; see %s)\n" % (inserted, int(req), log))
    sys.exit(6)
EOF
