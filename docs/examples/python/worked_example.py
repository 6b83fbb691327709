# A worked example of mast from Python, as a sequence of notebook cells: certify a switched
# family, fit a real follower, draw both with matplotlib. Run with Debian's python:
#   PYTHONPATH=build/python /usr/bin/python3 docs/examples/python/worked_example.py OUT_DIR
# (or without PYTHONPATH once mast is installed under /usr/local). tests/python runs it.
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import mast

out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "worked_example")
out.mkdir(parents=True, exist_ok=True)
print("mast", mast.__version__)

# %% 1. Dwell-time certificates of the classic pair: how slowly must the system switch?
A1 = np.array([[0.0, 1.0], [-10.0, -1.0]])
A2 = np.array([[0.0, 1.0], [-0.1, -0.5]])
c = mast.certify([A1, A2], names=["stiff", "soft"])
print(f"Morse {c['morse']:.4f} s, Geromel-Colaneri LMI {c['lmi']:.5f} s, "
      f"unstable switching at {c['lower_bound']:.5f} s ({c['status']})")
print("witness:", c["witness"]["modes"], np.round(c["witness"]["durations"], 4))

# %% 2. Switch at the certified dwell time, and at the witness's faster pace: norms of x(t).
def switched_norms(durations, modes, cycles):
    """|x(t)| from x(0) = (1, 0), each mode held for its duration; exp(A h) by eigenvectors."""
    x, t, ts, norms = np.array([1.0, 0.0]), 0.0, [0.0], [1.0]
    for _ in range(cycles):
        for d, a in zip(durations, modes):
            w, v = np.linalg.eig(a)
            for h in np.linspace(d / 20, d, 20):
                xh = (v @ np.diag(np.exp(w * h)) @ np.linalg.inv(v)).real @ x
                ts.append(t + h)
                norms.append(np.linalg.norm(xh))
            x = (v @ np.diag(np.exp(w * d)) @ np.linalg.inv(v)).real @ x
            t += d
    return np.array(ts), np.array(norms)

modes = {"stiff": A1, "soft": A2}
fig, ax = plt.subplots(figsize=(6, 3.2))
t, n = switched_norms([c["lmi"], c["lmi"]], [A1, A2], 6)
ax.semilogy(t, n, label=f"dwell {c['lmi']:.3f} s (certified)")
w = c["witness"]
t, n = switched_norms(w["durations"], [modes[m] for m in w["modes"]], 6)
ax.semilogy(t, n, label="witness (unstable)")
ax.set_xlabel("t (s)")
ax.set_ylabel("|x(t)|")
ax.legend()
fig.tight_layout()
fig.savefig(out / "dwell_time.png", dpi=130)

# %% 3. Fit the lane-less model's longitudinal gains to a real follower (Treiber's NGSIM data).
config = pathlib.Path(mast.experiments_dir()) / "traffic_fit" / "fcdata_follower.toml"
fit = mast.fit_traffic(config)
for name, e in fit["outputs"]["estimate"].items():
    # A parameter on a bound has no standard error; every flag is named (at_bound,
    # null_direction, relative_stderr).
    stderr = "n/a" if e["stderr"] is None else f"{e['stderr']:.4f}"
    flag = "" if e["flag"] == "none" else f" ({e['flag']})"
    print(f"{name:8s} = {e['value']:.4f} +- {stderr} {e['unit']}{flag}")

# %% 4. The fitted model against the data, beside the IDM and constant velocity.
p = fit["tables"]["predictions"]
fig, axes = plt.subplots(1, 2, figsize=(9, 3.2), sharey=True)
for ax, role, title in zip(axes, (0, 1), ("calibration", "validation")):
    rows = p["role"] == role
    follower = rows & (p["vehicle"] == 24)
    t = p["t_s"][follower]
    ax.plot(t, p["y_obs_m"][follower] - p["y_obs_m"][follower], "k-", label="data")
    ax.plot(t, p["y_model_m"][follower] - p["y_obs_m"][follower], label="lane-less model")
    ax.plot(t, p["y_idm_m"][follower] - p["y_obs_m"][follower], label="IDM")
    ax.plot(t, p["y_cv_m"][follower] - p["y_obs_m"][follower], ":", label="constant velocity")
    ax.set_title(title)
    ax.set_xlabel("t (s)")
axes[0].set_ylabel("position error along the road (m)")
axes[0].legend(fontsize=8)
fig.tight_layout()
fig.savefig(out / "follower_fit.png", dpi=130)

# %% 5. The closed form over a grid of starts: minimum time to the origin (s), 10^4 cases at once.
x0, v0 = np.meshgrid(np.linspace(-4, 4, 100), np.linspace(-3, 3, 100))
T = mast.time_optimal_transfer(x0, v0, 0.0, 0.0, 1.0)["duration_s"]
fig, ax = plt.subplots(figsize=(5, 3.6))
m = ax.contourf(x0, v0, T, levels=20)
fig.colorbar(m, label="minimum time (s)")
ax.set_xlabel("x0 (m)")
ax.set_ylabel("v0 (m/s)")
fig.tight_layout()
fig.savefig(out / "minimum_time.png", dpi=130)
print("figures in", out)
