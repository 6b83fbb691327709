"""Figure of the quadrotor sampling-limit study: the difference trajectory z(t) per sampling time."""
from collections import defaultdict

from plot_common import folder_argument, plt, read_csv, save


def main():
    folder = folder_argument()
    series = read_csv(folder, "difference_trajectories.csv")
    runs = defaultdict(lambda: ([], []))
    for ts, t, z in zip(series["sampling_time_ms"], series["t_s"], series["z_m"]):
        runs[ts][0].append(t)
        runs[ts][1].append(z)
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for ts, (t, z) in sorted(runs.items()):
        ax.plot(t, z, lw=1.1, label=f"T_s = {ts:g} ms")
    ax.axhspan(-0.1, 0.1, color="g", alpha=0.15, label="hand-off region")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("z = x_i - x_p (m)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    save(fig, folder, "difference_trajectories.png")


if __name__ == "__main__":
    main()
