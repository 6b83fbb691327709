"""Python module benchmarks, in one process: the vectorised closed form over 10^6 cases against
the same C++ loop timed inside the module, and the per-call cost of small functions.
    PYTHONPATH=build/python /usr/bin/python3 tests/benchmarks/bench_python.py
Prints ratios against baselines measured in the same run (medians of repeats)."""
import statistics
import time

import numpy as np

import mast
from mast import _core

N = 1_000_000
REPEATS = 7


def median_seconds(f, repeats=REPEATS):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


rng = np.random.default_rng(1)
x0, v0, xf, vf = (rng.uniform(-10, 10, N) for _ in range(4))
a = rng.uniform(0.5, 2.0, N)

python_s = median_seconds(lambda: mast.time_optimal_transfer(x0, v0, xf, vf, a))
buffers = mast.transfer_outputs(N)
mast.time_optimal_transfer(x0, v0, xf, vf, a, out=buffers)  # touch them once
into_s = median_seconds(lambda: mast.time_optimal_transfer(x0, v0, xf, vf, a, out=buffers))
loops = [_core._time_optimal_transfer_loop_seconds(x0, v0, xf, vf, a) for _ in range(REPEATS)]
fresh_s = statistics.median(r["fresh_outputs_s"] for r in loops)
warm_s = statistics.median(r["warm_outputs_s"] for r in loops)
print(f"closed form, {N} cases, ns per case: mast.time_optimal_transfer {python_s / N * 1e9:.1f}; "
      f"C++ loop into new arrays {fresh_s / N * 1e9:.1f} (ratio {python_s / fresh_s:.2f}); "
      f"C++ loop into touched arrays {warm_s / N * 1e9:.1f} (ratio {python_s / warm_s:.2f}); "
      f"mast.time_optimal_transfer(out=...) {into_s / N * 1e9:.1f} (ratio {into_s / warm_s:.2f})")

calls = 100_000


def per_call(f):
    return median_seconds(lambda: [f() for _ in range(calls)], repeats=5) / calls


base = per_call(lambda: abs(-1.0))
link = per_call(lambda: mast.pursuit_link_time(1.0, 0.5, 2.0, 1.0))
scalar = per_call(lambda: mast.time_optimal_transfer(1.0, 0.5, 0.0, 0.0, 1.0))
radius = per_call(lambda: mast.sampled_consensus_spectral_radius(np.array([[1.0, -1.0], [-1.0, 1.0]]), 1.0, 0.5))
print(f"per call: abs() {base * 1e9:.0f} ns, pursuit_link_time {link * 1e9:.0f} ns, "
      f"time_optimal_transfer (scalar, through NumPy) {scalar * 1e9:.0f} ns, "
      f"sampled_consensus_spectral_radius (2 agents) {radius * 1e9:.0f} ns")
