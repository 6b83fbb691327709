"""Figures of a traffic_fit run (thesis 8.4): observed against predicted trajectories of every
modelled vehicle, window by window (lane-less model solid, constant velocity dotted, IDM dashed),
and the RMS errors over time along X and Y (cf. Figs. 8.7-8.8) for the model and the baselines."""
import math

from plot_common import folder_argument, plt, read_csv, save


def main():
    folder = folder_argument()
    p = read_csv(folder, "predictions.csv")
    r = read_csv(folder, "rms_over_time.csv")
    windows = sorted(set(int(w) for w in p["window"]))
    role = {int(p["window"][i]): p["role"][i] for i in range(len(p["window"]))}

    fig, axes = plt.subplots(2, len(windows), figsize=(6 * len(windows), 7), squeeze=False)
    for c, w in enumerate(windows):
        rows = [i for i, v in enumerate(p["window"]) if int(v) == w]
        vehicles = sorted(set(int(p["vehicle"][i]) for i in rows))
        for k, veh in enumerate(vehicles):
            idx = [i for i in rows if int(p["vehicle"][i]) == veh]
            t = [p["t_s"][i] for i in idx]
            col = f"C{k % 10}"
            for a, axis in ((0, "y"), (1, "x")):
                ax = axes[a][c]
                ax.plot(t, [p[f"{axis}_obs_m"][i] for i in idx], "o", ms=2, color=col, alpha=0.5)
                ax.plot(t, [p[f"{axis}_model_m"][i] for i in idx], "-", color=col, label=f"vehicle {veh}")
                ax.plot(t, [p[f"{axis}_cv_m"][i] for i in idx], ":", color=col, lw=0.8)
                if axis == "y" and not all(math.isnan(p["y_idm_m"][i]) for i in idx):
                    ax.plot(t, [p["y_idm_m"][i] for i in idx], "--", color=col, lw=0.8)
        axes[0][c].set_title(f"window {w} ({role[w]}): dots observed, - model, : CV, -- IDM", fontsize=9)
        axes[0][c].set_ylabel("y along the road (m)")
        axes[1][c].set_ylabel("x across the road (m)")
        axes[1][c].set_xlabel("t (s)")
        axes[0][c].legend(fontsize=7)
    save(fig, folder, "trajectories.png")

    fig, axes = plt.subplots(2, len(windows), figsize=(6 * len(windows), 6), squeeze=False)
    for c, w in enumerate(windows):
        idx = [i for i, v in enumerate(r["window"]) if int(v) == w]
        t = [r["t_s"][i] for i in idx]
        for a, axis in ((0, "x"), (1, "y")):
            ax = axes[a][c]
            ax.plot(t, [r[f"rms_{axis}_model_m"][i] for i in idx], ".", label="lane-less model")
            ax.plot(t, [r[f"rms_{axis}_cv_m"][i] for i in idx], ".", label="constant velocity")
            if axis == "y" and not all(math.isnan(r["rms_y_idm_m"][i]) for i in idx):
                ax.plot(t, [r["rms_y_idm_m"][i] for i in idx], ".", label="IDM")
            ax.set_ylabel(f"RMS error along {axis.upper()} (m)")
            ax.legend(fontsize=7)
        axes[0][c].set_title(f"window {w} ({role[w]})", fontsize=9)
        axes[1][c].set_xlabel("t (s)")
    save(fig, folder, "rms_over_time.png")


if __name__ == "__main__":
    main()
