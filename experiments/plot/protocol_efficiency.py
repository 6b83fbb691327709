"""Tables 6.2-6.3: transmission and reception efficiency per scenario, mast (mean +- 2 sd over
runs) beside the thesis. Reception efficiency is (6.6) with errata 10 (docs/errata.md)."""
from plot_common import folder_argument, plt, read_csv, save


def main():
    folder = folder_argument()
    t = read_csv(folder, "efficiency.csv")
    k = list(range(len(t["scenario"])))
    labels = [f"{int(a)} nodes" for a in t["agents"]]
    if len(k) >= 2:
        labels[-2] += "\nindoor"
        labels[-1] += "\noutdoor"
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5), sharey=True)
    for ax, key, title in ((axes[0], "eta_t", "transmission efficiency (6.5), (6.7)"),
                           (axes[1], "eta_r", "reception efficiency (6.6, errata 10), (6.8)")):
        ax.bar([x - 0.2 for x in k], [100 * v for v in t[key]], 0.4, yerr=[200 * v for v in t[key + "_sd"]],
               capsize=3, color="C0", label="mast")
        if "thesis_" + key in t:  # only when the config gives the thesis's numbers
            ax.bar([x + 0.2 for x in k], [100 * v for v in t["thesis_" + key]], 0.4, color="0.6", label="thesis")
        ax.set_xticks(k)
        ax.set_xticklabels(labels, fontsize=8)
        ax.set_ylim(90, 100.5)
        ax.set_title(title)
        ax.grid(True, axis="y", alpha=0.3)
    axes[0].set_ylabel("%")
    axes[0].legend(fontsize=8)
    save(fig, folder, "efficiency.png")


if __name__ == "__main__":
    main()
