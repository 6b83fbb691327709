#!/usr/bin/env bash
# Installs every dependency, builds mast, and runs the shipped experiment suite with its figures.
#   bash scripts/main-job.sh [OUT_DIR]     (default OUT_DIR: results/)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/results}"
bash "$root/scripts/install-deps.sh"
bash "$root/scripts/build.sh" "$root/build" -DMAST_BUILD_TESTS=OFF
mast="$root/build/experiments/mast"
status=0
while IFS= read -r config; do
  name="$(basename "$config" .toml)"
  echo "== mast run $config"
  "$mast" run "$root/$config" --out "$out/$name" || status=1
done < <("$mast" list | awk '{print $1}')
if [ "$status" -ne 0 ]; then echo "some experiments failed" >&2; fi
exit "$status"
