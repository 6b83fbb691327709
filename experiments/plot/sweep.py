"""Figure of a sweep (mast sweep --plot, and the suite): each gathered output against the first
parameter, one line per value of the second parameter when it has few values."""
import json
import math
import os

from plot_common import folder_argument, plt, read_csv, save


def main():
    folder = folder_argument()
    t = read_csv(folder, "sweep.csv")
    with open(os.path.join(folder, "sweep.json")) as f:
        meta = json.load(f)
    cols = list(t)  # the CSV's order: point, the parameters, success, the outputs
    params = cols[1:cols.index("success")]
    outputs = cols[cols.index("success") + 1:]
    if not params or not outputs:
        return
    x_key = params[0]
    groups = {None: list(range(len(t["point"])))}
    if len(params) > 1 and len(set(t[params[1]])) <= 10:
        groups = {}
        for k, v in enumerate(t[params[1]]):
            groups.setdefault(v, []).append(k)
    ncols = min(3, len(outputs))
    nrows = math.ceil(len(outputs) / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(5 * ncols, 3.8 * nrows), squeeze=False)
    for n, (a, out) in enumerate(zip(axes.flat, outputs)):
        for label, idx in groups.items():
            idx = sorted(idx, key=lambda k: t[x_key][k])
            xs = [t[x_key][k] for k in idx]
            ys = [t[out][k] for k in idx]
            text = label if isinstance(label, str) else f"{label:.3g}"
            a.plot(xs, ys, ".-", ms=3, lw=1, label=None if label is None else f"{params[1]} = {text}")
        bad = [k for k, s in enumerate(t["success"]) if s == 0]
        if bad:
            a.plot([t[x_key][k] for k in bad], [t[out][k] for k in bad], "rx", label="failed point")
        a.set_xlabel(x_key)
        a.set_title(out, fontsize=9)
        a.grid(True, alpha=0.3)
        if n == 0 and (len(groups) > 1 or bad):
            a.legend(fontsize=6)
        numeric = all(isinstance(x, float) for x in xs)  # a text parameter (a choice) is categorical
        if numeric and min(xs) > 0 and max(xs) / min(xs) > 50:
            a.set_xscale("log")
    for a in list(axes.flat)[len(outputs):]:
        a.axis("off")
    fig.suptitle(meta["sweep"]["description"], fontsize=10)
    save(fig, folder, "sweep.png")


if __name__ == "__main__":
    main()
