"""Figures of a batch identification (traffic_fit_batch, `mast fit traffic --all-vehicles`):
the distributions by vehicle class of the lane-less model's estimates (parameters.png), of the
IDM baseline's (idm_parameters.png), and of the RMS errors along the road of the model, the IDM
and constant velocity on the calibration and validation windows, with the held-out vehicles
predicted by the population's parameters (errors.png). Only solved fits are drawn."""
import math

from plot_common import folder_argument, plt, read_csv, save


def finite(values):
    return [v for v in values if isinstance(v, float) and not math.isnan(v)]


def boxes(ax, t, rows_of, column, title):
    classes = sorted(rows_of)
    data = [finite([t[column][i] for i in rows_of[c]]) for c in classes]
    shown = [(c, d) for c, d in zip(classes, data) if d]
    if shown:
        ax.boxplot([d for _, d in shown], labels=[f"{c}\n(n={len(d)})" for c, d in shown], showfliers=True)
    else:
        ax.text(0.5, 0.5, "no solved fit", ha="center", va="center", transform=ax.transAxes)
    ax.set_title(title, fontsize=9)


def grid(n):
    cols = min(n, 3)
    return max(1, math.ceil(n / cols)), max(1, cols)


def main():
    folder = folder_argument()
    t = read_csv(folder, "vehicles.csv")
    columns = list(t)
    status = t.get("status", [])
    rows_of = {}
    for i, s in enumerate(status):
        if s == "solved":
            rows_of.setdefault(t["class"][i], []).append(i)

    params = [c for c in columns if c + "_stderr" in t and not c.startswith("idm_")]
    idm = [c for c in columns if c.startswith("idm_") and c + "_stderr" in t]
    for names, file, what in ((params, "parameters.png", "lane-less model"), (idm, "idm_parameters.png", "IDM")):
        if not names:
            continue
        r, c = grid(len(names))
        fig, axes = plt.subplots(r, c, figsize=(4.5 * c, 4.2 * r), squeeze=False)
        for k, name in enumerate(names):
            boxes(axes[k // c][k % c], t, rows_of, name, f"{what}: {name}")
        for k in range(len(names), r * c):
            axes[k // c][k % c].axis("off")
        fig.suptitle(f"{what} estimates by class (solved fits)", fontsize=10)
        fig.tight_layout(rect=(0, 0, 1, 0.95))
        save(fig, folder, file)

    errors = [c for c in columns if c.endswith("_y_rms_m") and (c.startswith("cal_") or c.startswith("val_")
                                                                or c.startswith("pop_"))]
    if errors:
        r, c = grid(len(errors))
        fig, axes = plt.subplots(r, c, figsize=(4.5 * c, 4.2 * r), squeeze=False)
        for k, name in enumerate(errors):
            boxes(axes[k // c][k % c], t, rows_of, name, name.replace("_", " "))
            axes[k // c][k % c].set_ylabel("RMS error along Y (m)", fontsize=8)
        for k in range(len(errors), r * c):
            axes[k // c][k % c].axis("off")
        fig.suptitle("errors by class: cal = calibration window, val = validation window, "
                     "pop = held-out vehicles with the fitting set's median parameters", fontsize=9)
        fig.tight_layout(rect=(0, 0, 1, 0.97))
        save(fig, folder, "errors.png")


if __name__ == "__main__":
    main()
