"""Figures of the k_theta tuning run: what a wrong k_theta does (switches and overshoot against
its relative error) and the gains tried by the procedure."""
from plot_common import folder_argument, plt, read_csv, save


def main():
    folder = folder_argument()
    wrong = read_csv(folder, "wrong_gain.csv")
    fig, ax = plt.subplots(figsize=(6.5, 4))
    err = [100 * e for e in wrong["relative_error"]]
    ax.plot(err, wrong["switches_x"], "o-", color="C0", label="switches")
    ax.set_xlabel("relative error of k_theta (%)")
    ax.set_ylabel("switches before the hand-off", color="C0")
    ax2 = ax.twinx()
    ax2.plot(err, wrong["overshoot_m"], "s--", color="C3", label="overshoot")
    ax2.set_ylabel("overshoot past the target (m)", color="C3")
    ax.grid(True, alpha=0.3)
    ax.set_title("What a wrong k_theta does (2 m move)")
    save(fig, folder, "wrong_gain.png")

    hist = read_csv(folder, "tuning_history.csv")
    fig, ax = plt.subplots(figsize=(6.5, 4))
    for start in sorted(set(hist["start_error"])):
        for axis in (0, 1):
            rows = [i for i in range(len(hist["trial"]))
                    if hist["start_error"][i] == start and int(hist["axis"][i]) == axis]
            ax.plot(range(len(rows)), [hist["k_theta_mps2_per_rad"][i] for i in rows], ".-",
                    label=f"start {100 * start:+.0f} %, axis {'xy'[axis]}")
    ax.set_xlabel("flight")
    ax.set_ylabel("law k_theta (m/s^2 per rad)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, folder, "tuning_history.png")


if __name__ == "__main__":
    main()
