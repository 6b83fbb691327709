#!/usr/bin/env python3
"""The comparison table of docs/dwell_time.md: every bound of `mast certify --json` for each family
file given, with its gap to the witnessed lower bound (percent) and the time of each stage.

    scripts/dwell_time_table.py build/experiments/mast docs/examples/dwell_time/*.toml
"""
import json
import subprocess
import sys


def fmt(value):
    return "-" if value is None else f"{value:.6g}"


def gap(value, lower):
    if value is None or not lower:
        return ""
    return f" ({100 * (value / lower - 1):+.3g} %)"


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    binary, files = sys.argv[1], sys.argv[2:]
    print("| family | n | morse | lyapunov | lmi | polynomial (degree: bound) | common P | lower bound | times (s) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for path in files:
        run = subprocess.run([binary, "certify", path, "--json"], capture_output=True, text=True)
        if run.returncode != 0:
            sys.exit(f"{path}: mast certify failed ({run.returncode}): {run.stderr.strip()}")
        c = json.loads(run.stdout)
        lower = c.get("lower_bound")
        poly = ", ".join(f"{p['degree']}: {fmt(p['dwell_time'])}{gap(p['dwell_time'], lower)}" for p in c["polynomial"])
        common = c.get("common_lyapunov")
        common = "-" if common is None else ("feasible" if common["feasible"] else "infeasible")
        times = ", ".join(f"{k} {v:.2g}" for k, v in c["stage_seconds"].items())
        name = path.split("/")[-1]
        print(f"| `{name}` | {c['dimension']} | {fmt(c['morse'])}{gap(c['morse'], lower)} | "
              f"{fmt(c['lyapunov'])}{gap(c['lyapunov'], lower)} | {fmt(c['lmi'])}{gap(c['lmi'], lower)} | "
              f"{poly or '-'} | {common} | {fmt(lower)} | {times} |")


if __name__ == "__main__":
    main()
