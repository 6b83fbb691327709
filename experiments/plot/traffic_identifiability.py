"""Figure of a traffic_identifiability run: every seed's estimate with its 2-sigma interval
(Gauss-Newton, or profile likelihood, which may be asymmetric), per parameter, against the true
value (intervals that miss the truth in red)."""
from plot_common import folder_argument, plt, read_csv, save


def main():
    folder = folder_argument()
    e = read_csv(folder, "estimates.csv")
    params = list(dict.fromkeys(e["parameter"]))  # the parameters' names, in the table's order
    fig, axes = plt.subplots(len(params), 1, figsize=(9, 2.2 * len(params)), squeeze=False)
    for a, name in enumerate(params):
        ax = axes[a][0]
        idx = [i for i, v in enumerate(e["parameter"]) if v == name and e["status"][i] == "ok"]
        for i in idx:
            inside = e["inside_2sigma"][i] == 1
            below, above = e["estimate"][i] - e["lower"][i], e["upper"][i] - e["estimate"][i]
            ax.errorbar(e["seed"][i], e["estimate"][i], yerr=[[below], [above]], fmt="o", ms=3,
                        color="C0" if inside else "C3", lw=0.8)
        ax.axhline(e["truth"][idx[0]] if idx else 0, color="k", lw=1)
        kind = e["interval"][idx[0]] if idx else ""
        ax.set_ylabel(f"{name}\n({kind.replace('_', '-')})" if kind else name)
    axes[-1][0].set_xlabel("seed")
    axes[0][0].set_title("estimates with 2-sigma intervals (red: the interval misses the truth, black)")
    save(fig, folder, "estimates.png")


if __name__ == "__main__":
    main()
