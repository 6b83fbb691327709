"""Figures of Experiment 2 (thesis Figs. 5.6-5.9): the agents' paths in the plane per case
(start: circle, end: star), and each follower's errors against time."""
import json
import os

from plot_common import folder_argument, plt, read_csv, save


def main():
    folder = folder_argument()
    traj = read_csv(folder, "trajectories.csv")
    with open(os.path.join(folder, "cases.json")) as f:
        cases = json.load(f)
    for case in cases:
        ci = case["case"]
        rows = [i for i, c in enumerate(traj["case"]) if int(c) == ci]
        agents = sorted({int(traj["agent"][i]) for i in rows})
        fig, (ax, ae) = plt.subplots(1, 2, figsize=(12, 5))
        for a in agents:
            idx = [i for i in rows if int(traj["agent"][i]) == a]
            x = [traj["x_m"][i] for i in idx]
            y = [traj["y_m"][i] for i in idx]
            color = f"C{a}"
            ax.plot(x, y, "-", color=color, lw=1.5, label=f"a_{a}" + (" (leader)" if a == 0 else ""))
            ax.plot(x[:1], y[:1], "o", color=color, mfc="none", ms=8)
            ax.plot(x[-1:], y[-1:], "*", color=color, ms=12)
            if a > 0:
                t = [traj["t_s"][i] for i in idx]
                ae.plot(t, [traj["ex_m"][i] for i in idx], "-", color=color, lw=1, label=f"a_{a} x")
                ae.plot(t, [traj["ey_m"][i] for i in idx], "--", color=color, lw=1, label=f"a_{a} y")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_aspect("equal")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        ax.set_title(case["title"])
        ae.set_xlabel("t (s)")
        ae.set_ylabel("error to the formation point behind the parent (m)")
        ae.grid(True, alpha=0.3)
        ae.legend(fontsize=7, ncol=2)
        save(fig, folder, f"{case['name']}.png")


if __name__ == "__main__":
    main()
