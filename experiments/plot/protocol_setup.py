"""Table 6.1: node 0's sync broadcasts and slot start packet, the thesis's sample beside mast's
(run 0 and the spread over runs), and the setup time over runs."""
from plot_common import folder_argument, plt, read_csv, save


def main():
    folder = folder_argument()
    t = read_csv(folder, "setup_packets.csv")
    runs = read_csv(folder, "setup_runs.csv")
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(12, 4.5))
    sync = [k for k, s in enumerate(t["is_slot_start"]) if s == 0]
    start = [k for k, s in enumerate(t["is_slot_start"]) if s == 1]
    for idx, label, marker in ((sync, "sync packet", "o"), (start, "slot start packet", "s")):
        x = [t["packet"][k] + (10 if label != "sync packet" else 0) for k in idx]
        if "thesis_s" in t:  # only when the config has a [thesis] table
            a1.plot(x, [t["thesis_s"][k] for k in idx], marker, mfc="none", color="k", ms=9, label=f"thesis, {label}")
        a1.errorbar(x, [t["mast_mean_s"][k] for k in idx], yerr=[2 * t["mast_sd_s"][k] for k in idx], fmt=marker,
                    color="C0", ms=4, capsize=3, label=f"mast mean +- 2 sd, {label}")
    a1.set_xlabel("packet (11 = slot start)")
    a1.set_ylabel("time of transmission (s)")
    a1.set_title("Node 0 during setup (cf. Table 6.1)")
    a1.grid(True, alpha=0.3)
    a1.legend(fontsize=8)
    a2.hist(runs["setup_s"], bins=15, color="C0", alpha=0.7, label="slot start packet")
    a2.hist(runs["all_sending_s"], bins=15, color="C1", alpha=0.7, label="every node has sent")
    if "thesis_s" in t:
        slot = t["thesis_s"][start[0]]
        a2.axvline(slot, color="k", ls="--", label=f"thesis slot start {slot:.4g} s")
    a2.set_xlabel("time (s)")
    a2.set_ylabel("runs")
    a2.set_title("Setup time over seeded runs")
    a2.legend(fontsize=8)
    save(fig, folder, "setup.png")


if __name__ == "__main__":
    main()
