#!/usr/bin/env bash
# Installs every dependency, builds mast, and runs the shipped experiment suite with its figures.
#   bash scripts/main-job.sh [OUT_DIR]     (default OUT_DIR: results/)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/results}"
bash "$root/scripts/install-deps.sh"
# Only the `mast` program is needed; the test setting of an existing build folder is left alone.
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$root/build" --target mast -j "${MAST_JOBS:-$(nproc)}"
mast="$root/build/experiments/mast"
listing="$("$mast" list)"
mapfile -t configs < <(printf '%s\n' "$listing" | awk 'NF {print $1}')
if [ "${#configs[@]}" -eq 0 ]; then echo "mast list found no shipped configs" >&2; exit 1; fi
status=0
for config in "${configs[@]}"; do
  name="$(basename "$config" .toml)"
  echo "== mast run $config"
  "$mast" run "$root/$config" --out "$out/$name" || status=1
done
if [ "$status" -ne 0 ]; then echo "some experiments failed" >&2; fi
exit "$status"
