"""Figures of SUMO's trajectories identified (traffic_fit_sumo): SUMO's vehicles in the road
frame, distance along the road and lateral position against time by class (sumo_scene.png),
then the batch identification's figures (traffic_fit_batch.py). A run skipped because SUMO is
not installed has no trajectories and draws nothing."""
import os

import traffic_fit_batch
from plot_common import folder_argument, plt, read_csv, save


def main():
    folder = folder_argument()
    if not os.path.exists(os.path.join(folder, "sumo_trajectories.csv")):
        print("traffic_fit_sumo: no figures: the run was skipped (see report.md)")
        return
    t = read_csv(folder, "sumo_trajectories.csv")
    names = {}  # integer class -> text, from the tables that name both
    for table in ("vehicles.csv", "skipped.csv"):
        other = read_csv(folder, table)
        ids = set(int(v) for v in other.get("id", []))
        for i, vid in enumerate(t["id"]):
            if int(vid) in ids:
                k = other["id"].index(vid)
                names.setdefault(int(t["class"][i]), str(other["class"][k]))
    fig, (ax_y, ax_x) = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    colours = {}
    rows = {}
    for i, vid in enumerate(t["id"]):
        rows.setdefault(vid, []).append(i)
    for vid, idx in rows.items():
        cls = int(t["class"][idx[0]])
        colour = colours.setdefault(cls, f"C{len(colours)}")
        ts = [t["t"][i] for i in idx]
        ax_y.plot(ts, [t["y"][i] for i in idx], color=colour, lw=0.6)
        ax_x.plot(ts, [t["x"][i] for i in idx], color=colour, lw=0.4)
    ax_y.set_ylabel("distance along the road y (m)")
    ax_x.set_ylabel("lateral position x (m)")
    ax_x.set_xlabel("t (s)")
    ax_x.invert_yaxis()
    for cls, colour in sorted(colours.items()):
        ax_y.plot([], [], color=colour, label=names.get(cls, f"class {cls}"))
    ax_y.legend(fontsize=8, loc="upper left")
    ax_y.set_title("SUMO's sublane run: every vehicle in the road frame", fontsize=9)
    save(fig, folder, "sumo_scene.png")
    traffic_fit_batch.main()


if __name__ == "__main__":
    main()
