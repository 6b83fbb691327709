"""Figures of Experiment 1 (thesis Figs. 5.3-5.4): the leader-follower difference trajectory in
the (e, e') plane over the switching curve S^0 of (5.5), ideal and sampled, with the PID region;
and e, e', u against time."""
import json
import os

from plot_common import folder_argument, plt, read_csv, save

RUN_LABELS = {0: "ideal (T_s -> 0)", 1: "sampled"}


def split_runs(traj):
    runs = {}
    for i, run in enumerate(traj["run"]):
        r = runs.setdefault(int(run), {k: [] for k in traj})
        for k in traj:
            r[k].append(traj[k][i])
    return runs


def main():
    folder = folder_argument()
    runs = split_runs(read_csv(folder, "trajectories.csv"))
    curve = read_csv(folder, "switching_curve.csv")
    points = read_csv(folder, "points.csv")
    with open(os.path.join(folder, "plot_parameters.json")) as f:
        params = json.load(f)
    radius = params["handoff_radius_m"]
    RUN_LABELS[0] = f"ideal (T_s = {params['ideal_sample_period_s'] * 1e3:g} ms)"
    RUN_LABELS[1] = f"sampled (T_s = {params['sample_period_s'] * 1e3:g} ms)"

    fig, ax = plt.subplots(figsize=(7, 5))
    for branch, style, name in [(-1, "r-", "$S^{0,-}$"), (1, "r:", "$S^{0,+}$")]:
        idx = [i for i, b in enumerate(curve["branch"]) if int(b) == branch]
        ax.plot([curve["e_m"][i] for i in idx], [curve["e_rate_mps"][i] for i in idx], style,
                lw=1.5, label=name)
    ax.axvspan(-radius, radius, color="g", alpha=0.15, label="PID region")
    for run, style in [(0, "k--"), (1, "C0-")]:
        r = runs[run]
        ax.plot(r["e_m"], r["e_rate_mps"], style, lw=1.2, label=RUN_LABELS[run])
    names = {0: "A", 1: "B", 2: "B'"}
    for i, p in enumerate(points["point"]):
        e, v = points["e_m"][i], points["e_rate_mps"][i]
        if e == e:  # NaN when a run never switched
            ax.plot([e], [v], "ko", ms=4)
            ax.annotate(names[int(p)], (e, v), xytext=(4, 4), textcoords="offset points")
    ax.set_xlabel("e = x_1 - x_0 - offset (m)")
    ax.set_ylabel("e' (m/s)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("Experiment 1: difference trajectory over the switching curve")
    save(fig, folder, "phase_plane.png")

    fig, axes = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
    for run, style in [(0, "k--"), (1, "C0-")]:
        r = runs[run]
        for ax, key, label in zip(axes, ["e_m", "e_rate_mps", "u_mps2"],
                                  ["e (m)", "e' (m/s)", "u_1 (m/s^2)"]):
            ax.plot(r["t_s"], r[key], style, lw=1.0, label=RUN_LABELS[run])
            ax.set_ylabel(label)
            ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[-1].set_xlabel("t (s)")
    axes[0].set_title("Experiment 1: follower error, error rate and input (cf. Fig. 5.4)")
    save(fig, folder, "time_series.png")


if __name__ == "__main__":
    main()
