"""Figures of the time-optimal tuning grid (thesis Fig. 3.4): paths in the plane and the phase
portrait of each axis with the switching curve (3.19)."""
from collections import defaultdict

from plot_common import folder_argument, plt, read_csv, save

RING_NAMES = {1: "A", 2: "B", 3: "C", 4: "D"}


def label(ring, index):
    return f"{RING_NAMES.get(int(ring), 'R%d' % ring)}{int(index)}"


def by_start(traj):
    runs = defaultdict(lambda: defaultdict(list))
    for i in range(len(traj["t_s"])):
        key = (int(traj["ring"][i]), int(traj["index"][i]))
        for col, values in traj.items():
            runs[key][col].append(values[i])
    return runs


def main():
    folder = folder_argument()
    grid = read_csv(folder, "grid.csv")
    runs = by_start(read_csv(folder, "trajectories.csv"))
    curve = read_csv(folder, "switching_curve.csv")

    fig, ax = plt.subplots(figsize=(6, 6))
    for (ring, index), run in sorted(runs.items(), reverse=True):  # inner ring drawn on top
        ax.plot(run["x_m"], run["y_m"], lw=2.5 if ring == 1 else 1.2, color=f"C{ring - 1}")
        ax.annotate(label(ring, index), (run["x_m"][0], run["y_m"][0]), fontsize=8,
                    xytext=(3, 3), textcoords="offset points")
    ax.plot(grid["x0_m"], grid["y0_m"], "ko", ms=4, label="start points")
    ax.plot([0], [0], "r*", ms=12, label="target")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8)
    ax.set_title("Time-optimal feedback from the tuning grid")
    save(fig, folder, "trajectories.png")

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), sharey=False)
    for ax, (pos, vel, curve_key, axis) in zip(
            axes, [("x_m", "vx_mps", "x_law_m", "x"), ("y_m", "vy_mps", "y_law_m", "y")]):
        for (ring, index), run in sorted(runs.items()):
            ax.plot(run[pos], run[vel], lw=1.0, color=f"C{ring - 1}")
        ax.plot(curve[curve_key], curve["v_mps"], "r--", lw=1.5, label="switching curve of the law")
        plant_key = curve_key.replace("_law_", "_plant_")
        if any(abs(a - b) > 1e-12 for a, b in zip(curve[curve_key], curve[plant_key])):
            ax.plot(curve[plant_key], curve["v_mps"], "g:", lw=1.5, label="true switching curve")
        ax.set_xlabel(f"{axis} (m)")
        ax.set_ylabel(f"v{axis} (m/s)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        ax.set_title(f"Phase portrait, {axis} axis")
    save(fig, folder, "phase_portrait.png")


if __name__ == "__main__":
    main()
