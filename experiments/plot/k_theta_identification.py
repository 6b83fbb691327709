"""Figure of a k_theta identification run: every estimate with its 2-sigma interval against the
source's true gain."""
from plot_common import folder_argument, plt, read_csv, save


def main():
    folder = folder_argument()
    est = read_csv(folder, "estimates.csv")
    n = len(est["seed"])
    fig, ax = plt.subplots(figsize=(7, 4))
    for axis, marker in (("x", "o"), ("y", "s")):
        rows = [i for i in range(n) if est["axis"][i] == axis]
        ax.errorbar([est["seed"][i] + (0.15 if axis == "y" else -0.15) for i in rows],
                    [est["k_theta_mps2_per_rad"][i] for i in rows],
                    yerr=[2 * est["stderr_mps2_per_rad"][i] for i in rows], fmt=marker, capsize=3,
                    label=f"{'x (pitch)' if axis == 'x' else 'y (roll)'} +- 2 sigma")
    ax.axhline(est["true_k_theta_mps2_per_rad"][0], color="k", ls="--", lw=1, label="true gain")
    ax.set_xlabel("seed")
    ax.set_ylabel("k_theta (m/s^2 per rad)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, folder, "k_theta_estimates.png")


if __name__ == "__main__":
    main()
