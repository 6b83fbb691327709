#!/usr/bin/env bash
# Installs a mast build into a fresh prefix, moves the prefix elsewhere (a relocated install),
# then, from there only:
#   1. builds and runs the consumer project beside this script against the installed package;
#   2. runs the installed program: `mast list`, `mast run` of a shipped config with its figures,
#      `mast suite` on one config, and `mast certify --certificate` of the classic pair with
#      `mast check-certificate` of what it wrote;
#   3. imports the installed Python module (when it was built) and certifies the classic pair.
# Nothing may come from the source or build folders: no rpath or path into them is allowed.
#   tests/consumer/run_installed.sh BUILD_DIR [WORK_DIR]
set -euo pipefail
build="$(cd "$1" && pwd)"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
source_root="$(cd "$here/../.." && pwd)"
work="${2:-$(mktemp -d)}"
rm -rf "$work/prefix" "$work/moved" "$work/consumer-build" "$work/out"
mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
mv "$work/prefix" "$work/moved"
P="$work/moved"
unset MAST_EXPERIMENTS_DIR LD_LIBRARY_PATH

# No installed binary may point into the source or build tree.
for f in "$P"/bin/mast "$P"/lib*/libmast_*.so* $(find "$P" -name '_core*.so'); do
  [ -L "$f" ] && continue
  if readelf -d "$f" | grep -E 'R(UN)?PATH' | grep -qE "$build|$source_root"; then
    fail "$f has a run path into the build or source tree: $(readelf -d "$f" | grep -E 'R(UN)?PATH')"
  fi
done

echo "== consumer project against $P"
cmake -S "$here" -B "$work/consumer-build" -DCMAKE_PREFIX_PATH="$P" -DCMAKE_BUILD_TYPE=Release > "$work/consumer-configure.log" \
  || { cat "$work/consumer-configure.log"; fail "consumer configure"; }
cmake --build "$work/consumer-build" -j "${MAST_JOBS:-2}" > "$work/consumer-build.log" \
  || { cat "$work/consumer-build.log"; fail "consumer build"; }
"$work/consumer-build/mast_consumer" || fail "consumer checks"

echo "== relocated program $P/bin/mast"
cd "$work"
"$P/bin/mast" list > "$work/list.txt"
grep -q "time_optimal/tuning_grid.toml" "$work/list.txt" || fail "mast list does not list the shipped configs"
grep -q "invalid" "$work/list.txt" && fail "mast list shows invalid configs: $(grep invalid "$work/list.txt")"
config="$P/share/mast/experiments/time_optimal/tuning_grid.toml"
[ -f "$config" ] || fail "$config not installed"
"$P/bin/mast" run "$config" --out "$work/out/grid"
[ -f "$work/out/grid/summary.json" ] || fail "mast run wrote no summary.json"
ls "$work/out/grid"/*.png > /dev/null 2>&1 || fail "mast run drew no figure"
"$P/bin/mast" suite --out "$work/out/suite" --only time_optimal/tuning_grid > "$work/suite.txt"
[ -f "$work/out/suite/index.md" ] || fail "mast suite wrote no index.md"
"$P/bin/mast" run "$P/share/mast/experiments/traffic_fit/fcdata_follower.toml" --out "$work/out/fcdata" --no-plot \
  || fail "a shipped config with data beside it"
printf '[[modes]]\nA = [[0.0, 1.0], [-10.0, -1.0]]\n[[modes]]\nA = [[0.0, 1.0], [-0.1, -0.5]]\n' > "$work/pair.toml"
"$P/bin/mast" certify "$work/pair.toml" --certificate "$work/pair_certificate.json" > /dev/null || fail "mast certify --certificate"
"$P/bin/mast" check-certificate "$work/pair_certificate.json" > "$work/check_certificate.txt" \
  || fail "mast check-certificate of the pair's certificate: $(cat "$work/check_certificate.txt")"
grep -q "verified, smallest margin" "$work/check_certificate.txt" || fail "check-certificate printed no verdict"

if [ -n "$(find "$P" -name '_core*.so')" ]; then
  echo "== installed Python module"
  pydir="$(dirname "$(dirname "$(find "$P" -name '_core*.so' | head -n 1)")")"
  PYTHONPATH="$pydir" /usr/bin/python3 - "$P" <<'PY'
import sys, mast
prefix = sys.argv[1]
assert mast.__file__.startswith(prefix), mast.__file__
assert mast.experiments_dir().startswith(prefix), mast.experiments_dir()
c = mast.certify([[[0, 1], [-10, -1]], [[0, 1], [-0.1, -0.5]]])
assert abs(c["lmi"] - 2.75084) < 1e-4, c["lmi"]
print("mast", mast.__version__, "from", mast.__file__, "lmi", c["lmi"])
PY
fi
echo "installed and relocated mast: all checks passed"
