"""Figure of thesis 6.3.2 Experiment 2 (Figs. 6.9-6.11): trajectories per case, with the
predicted consensus point (Theorem 4, errata 6 of docs/errata.md) and the thesis's final
positions."""
import json
import os

from plot_common import folder_argument, plt, read_csv, save


def main():
    folder = folder_argument()
    traj = read_csv(folder, "trajectories.csv")
    pts = read_csv(folder, "points.csv")
    with open(os.path.join(folder, "plot_parameters.json")) as f:
        titles = json.load(f)["titles"]
    fig, axes = plt.subplots(1, len(titles), figsize=(6 * len(titles), 5.5), squeeze=False)
    for c, (ax, title) in enumerate(zip(axes[0], titles)):
        agents = sorted({a for a, k in zip(traj["agent"], traj["case"]) if k == c})
        for a in agents:
            rows = [i for i in range(len(traj["t_s"])) if traj["case"][i] == c and traj["agent"][i] == a]
            ax.plot([traj["x_m"][i] for i in rows], [traj["y_m"][i] for i in rows], "-", color=f"C{int(a)}",
                    label=f"node {int(a) + 1}")
            ax.plot(traj["x_m"][rows[0]], traj["y_m"][rows[0]], "o", color=f"C{int(a)}")
        rows = [i for i in range(len(pts["case"])) if pts["case"][i] == c]
        ax.plot(pts["predicted_x_m"][rows[0]], pts["predicted_y_m"][rows[0]], "k*", ms=14,
                label="predicted (Thm 4, errata 6)")
        tx = [pts["thesis_final_x_m"][i] for i in rows]
        ty = [pts["thesis_final_y_m"][i] for i in rows]
        ax.plot(tx, ty, "rx", ms=9, label="thesis final positions")
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("Experiment 2: static graphs (cf. Figs. 6.9-6.11)")
    save(fig, folder, "trajectories.png")


if __name__ == "__main__":
    main()
