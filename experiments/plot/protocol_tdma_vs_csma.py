"""Figure of thesis 6.2: TDMA against CSMA/CA by agent count on the same channel.
Left: the worst outage of any link (log scale) for each protocol, with TDMA's bound
(1 + longest loss run) x frame + 2 x slot error. Right: reception efficiency (6.6, errata 10
of docs/errata.md) and the delivered update rate per link."""
import json
import os

from matplotlib.ticker import NullLocator

from plot_common import folder_argument, plt, read_csv, save

STYLE = {0: ("C0", "o-"), 1: ("C3", "s-"), 2: ("C1", "^--")}


def main():
    folder = folder_argument()
    t = read_csv(folder, "comparison.csv")
    with open(os.path.join(folder, "plot_parameters.json")) as f:
        par = json.load(f)
    names = par["protocols"]
    names[1] = f"{names[1]} at {par['csma_rate_hz']:g} Hz"
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(12, 4.5))
    a2r = a2.twinx()
    for code in sorted(set(int(p) for p in t["protocol"])):
        rows = [k for k, p in enumerate(t["protocol"]) if int(p) == code]
        n = [t["agents"][k] for k in rows]
        color, style = STYLE.get(code, ("k", "x-"))
        a1.plot(n, [t["worst_outage_s"][k] for k in rows], style, color=color, label=f"{names[code]}: worst")
        a1.plot(n, [t["p99_outage_s"][k] for k in rows], ":", color=color, lw=1, label=f"{names[code]}: 99th pct")
        if code == 0:
            a1.plot(n, [t["tdma_bound_s"][k] for k in rows], "k_", ms=14, mew=2, label="TDMA bound")
        a2.plot(n, [100 * t["eta_r"][k] for k in rows], style, color=color, label=names[code])
        a2r.plot(n, [t["updates_per_link_hz"][k] for k in rows], ":", color=color, marker=style[0], mfc="none")
    a1.set_xscale("log")
    a1.set_yscale("log")
    a1.set_xlabel("agents (all in range)")
    a1.set_ylabel("outage: gap between deliveries on a link (s)")
    a1.set_title(f"worst over {par['runs']} runs of {par['duration_s']:g} s")
    a1.grid(True, which="both", alpha=0.3)
    a1.legend(fontsize=7)
    a2.set_xscale("log")
    a2.set_xlabel("agents (all in range)")
    a2.set_ylabel("reception efficiency eta_r (%), solid")
    a2r.set_ylabel("delivered updates per link (Hz), dotted")
    a2r.set_yscale("log")
    a2.grid(True, alpha=0.3)
    a2.legend(fontsize=7, loc="lower left")
    for a in (a1, a2):
        ticks = sorted(set(t["agents"]))
        a.set_xticks(ticks)
        a.set_xticklabels([f"{x:g}" for x in ticks])
        a.xaxis.set_minor_locator(NullLocator())
    fig.suptitle("TDMA against CSMA/CA on the same channel (thesis 6.2)")
    save(fig, folder, "outages.png")
    distribution(folder, names)


def distribution(folder, names):
    """Fraction of the outages longer than x, per protocol, at the smallest and largest n."""
    d = read_csv(folder, "outage_distribution.csv")
    counts = sorted(set(d["agents"]))
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5), sharey=True)
    for ax, n in zip(axes, (counts[0], counts[-1])):
        for code in sorted(set(int(p) for p in d["protocol"])):
            rows = [k for k in range(len(d["agents"])) if d["agents"][k] == n and int(d["protocol"][k]) == code]
            x = [d["outage_s"][k] for k in rows]
            y = [d["fraction_longer"][k] for k in rows]
            keep = [(a, b) for a, b in zip(x, y) if b > 0]
            if keep:
                color, style = STYLE.get(code, ("k", "x-"))
                ax.plot([a for a, _ in keep], [b for _, b in keep], style, color=color, ms=3, label=names[code])
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("outage x (s)")
        ax.set_title(f"{n:g} agents")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    axes[0].set_ylabel("fraction of gaps longer than x")
    fig.suptitle("Outage distributions: TDMA's stop at its frame, CSMA/CA's have a tail")
    save(fig, folder, "outage_distribution.png")


if __name__ == "__main__":
    main()
