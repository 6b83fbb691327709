"""Figures of the lane-less traffic runs (thesis 8.4): footprints at chosen instants with the
influence edges of the graph in force (cf. Fig. 8.9; Y edges solid, X edges dashed, the
pseudo-leader as a line across the road), one panel per graph visited (cf. Figs. 8.2-8.3),
and y(t), x(t) of every vehicle with the switching times."""
import json
import os

from matplotlib.patches import Rectangle

from plot_common import folder_argument, plt, read_csv, save


def rows_by(table, key):
    out = {}
    for i, v in enumerate(table[key]):
        out.setdefault(int(v), []).append(i)
    return out


def state_at(traj, t):
    """Row indices of the sample closest to t, one per vehicle."""
    times = sorted(set(traj["t_s"]))
    best = min(times, key=lambda s: abs(s - t))
    return best, [i for i, s in enumerate(traj["t_s"]) if s == best]


def draw(ax, traj, rows, edges, graph, width, leader_y, sizes, alpha=1.0, label_edges=True):
    pos = {int(traj["vehicle"][i]): (traj["x_m"][i], traj["y_m"][i]) for i in rows}
    for v, (x, y) in pos.items():
        length, w, modelled = sizes[v]
        ax.add_patch(Rectangle((y - length / 2, x - w / 2), length, w, color=f"C{v}",
                               alpha=alpha * (1.0 if modelled else 0.45), hatch=None if modelled else "//"))
    ax.axvline(leader_y, color="k", lw=0.8, ls=":")
    if not label_edges:
        return
    for k in range(len(edges["graph"])):
        if int(edges["graph"][k]) != graph:
            continue
        to, frm, kind = int(edges["to"][k]), int(edges["from"][k]), int(edges["kind"][k])
        x1, y1 = pos[to]
        if frm == -1:
            x0, y0 = x1, leader_y
        elif frm == -2:
            x0, y0 = 0.0, y1
        elif frm == -3:
            x0, y0 = width, y1
        else:
            x0, y0 = pos[frm]
        ax.annotate("", xy=(y1, x1), xytext=(y0, x0),
                    arrowprops=dict(arrowstyle="->", color="k" if kind == 0 else "0.45",
                                    ls="-" if kind == 0 else "--", lw=0.9))


def main():
    folder = folder_argument()
    traj = read_csv(folder, "trajectories.csv")
    edges = read_csv(folder, "edges.csv")
    switches = read_csv(folder, "switches.csv") if os.path.getsize(os.path.join(folder, "switches.csv")) else {"t_s": []}
    with open(os.path.join(folder, "plot_parameters.json")) as f:
        params = json.load(f)
    width = params["road_width_m"]
    sizes = {i: (v["length_m"], v["width_m"], v["modelled"]) for i, v in enumerate(params["vehicles"])}
    t_end = max(traj["t_s"])

    # Fig. 8.9-like: four instants, one panel each.
    instants = [0.0, t_end / 3, 2 * t_end / 3, t_end]
    fig, axes = plt.subplots(len(instants), 1, figsize=(12, 2.2 * len(instants)), sharex=True)
    for ax, t in zip(axes, instants):
        best, rows = state_at(traj, t)
        graph = int(traj["graph"][rows[0]])
        draw(ax, traj, rows, edges, graph, width, traj["leader_y_m"][rows[0]], sizes)
        ax.set_ylim(0, width)
        ax.set_ylabel("x (m)")
        ax.set_title(f"t = {best:.1f} s, graph {graph} (solid: Y edges, dashed: X edges, dotted: a_0^y)", fontsize=9)
        ax.grid(True, alpha=0.3)
    ys = traj["y_m"] + traj["leader_y_m"]
    axes[-1].set_xlim(min(ys) - 5, max(ys) + 5)
    axes[-1].set_xlabel("y along the road (m)")
    save(fig, folder, "positions.png")

    # Figs. 8.2-8.3-like: the graphs visited (up to six), at the start of their intervals.
    graphs = sorted(set(int(g) for g in edges["graph"])) if edges["graph"] else [0]
    shown = graphs[:6]
    fig, axes = plt.subplots(len(shown), 1, figsize=(12, 2.0 * len(shown)), squeeze=False)
    for ax, g in zip(axes[:, 0], shown):
        start = min(edges["start_s"][k] for k in range(len(edges["graph"])) if int(edges["graph"][k]) == g)
        best, rows = state_at(traj, start)
        draw(ax, traj, rows, edges, g, width, traj["leader_y_m"][rows[0]], sizes)
        y = [traj["y_m"][i] for i in rows] + [traj["leader_y_m"][rows[0]]]
        ax.set_xlim(min(y) - 8, max(y) + 5)
        ax.set_ylim(0, width)
        ax.set_ylabel("x (m)")
        ax.set_title(f"graph {g} from t = {start:.1f} s", fontsize=9)
    axes[-1, 0].set_xlabel("y along the road (m)")
    save(fig, folder, "graphs.png")

    # y(t), x(t).
    fig, (a0, a1) = plt.subplots(1, 2, figsize=(14, 4.5))
    for v, rows in rows_by(traj, "vehicle").items():
        t = [traj["t_s"][i] for i in rows]
        style = "-" if sizes[v][2] else "--"
        a0.plot(t, [traj["y_m"][i] for i in rows], style, color=f"C{v}", label=f"vehicle {v}")
        a1.plot(t, [traj["x_m"][i] for i in rows], style, color=f"C{v}")
    for ax in (a0, a1):
        for s in switches["t_s"]:
            ax.axvline(s, color="b", lw=0.5, alpha=0.5)
        ax.set_xlabel("t (s); blue: graph switches")
        ax.grid(True, alpha=0.3)
    a0.set_ylabel("y (m)")
    a1.set_ylabel("x (m)")
    a1.set_ylim(0, width)
    a0.legend(fontsize=8)
    save(fig, folder, "trajectories.png")


if __name__ == "__main__":
    main()
