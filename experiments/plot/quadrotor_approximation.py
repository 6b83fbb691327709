"""Figures of the double-integrator approximation study (thesis 3.3.2): the position difference
between the quadrotor and the double integrator fed the same commands, over time, per angle
limit, and its maximum against the angle limit."""
from collections import defaultdict

from plot_common import folder_argument, plt, read_csv, save

NAMES = {0: "PD position loop (3.15)-(3.16)", 1: "time-optimal loop (3.19)-(3.20)"}


def main():
    folder = folder_argument()
    series = read_csv(folder, "approximation.csv")
    summary = read_csv(folder, "approximation_summary.csv")
    runs = defaultdict(lambda: defaultdict(list))
    for i in range(len(series["t_s"])):
        key = (int(series["manoeuvre"][i]), series["angle_limit_deg"][i])
        runs[key]["t"].append(series["t_s"][i])
        runs[key]["d"].append(series["difference_m"][i])

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    for manoeuvre, ax in enumerate(axes):
        for (m, beta), run in sorted(runs.items()):
            if m == manoeuvre:
                ax.plot(run["t"], run["d"], lw=1.2, label=f"beta = {beta:g} deg")
        ax.set_title(NAMES[manoeuvre], fontsize=10)
        ax.set_xlabel("t (s)")
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("x quadrotor - x double integrator (m)")
    axes[1].legend(fontsize=8)
    save(fig, folder, "approximation_difference.png")

    fig, ax = plt.subplots(figsize=(6, 4.2))
    for manoeuvre in (0, 1):
        rows = [i for i in range(len(summary["manoeuvre"])) if int(summary["manoeuvre"][i]) == manoeuvre]
        ax.plot([summary["angle_limit_deg"][i] for i in rows],
                [summary["max_abs_difference_m"][i] for i in rows], "o-", label=NAMES[manoeuvre])
    ax.set_xlabel("angle limit beta (deg)")
    ax.set_ylabel("max |dx| (m)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, folder, "approximation_vs_angle.png")


if __name__ == "__main__":
    main()
