"""Figures of Experiment 3 (thesis Figs. 5.10-5.11, Table 5.4): difference trajectories at the
reference sampling period against 10 ms and 20 ms (and the last rate that tracks), and the
consensus time and RMS deviation against the sampling period."""
import json
import os

from plot_common import folder_argument, plt, read_csv, save


def by_rate(traj):
    runs = {}
    for i, rate in enumerate(traj["rate_hz"]):
        r = runs.setdefault(rate, {k: [] for k in traj})
        for k in traj:
            r[k].append(traj[k][i])
    return runs


def main():
    folder = folder_argument()
    sweep = read_csv(folder, "sweep.csv")
    runs = by_rate(read_csv(folder, "trajectories.csv"))
    with open(os.path.join(folder, "plot_parameters.json")) as f:
        ref_rate = json.load(f)["reference_rate_hz"]
    tracked = [r for r, ok in zip(sweep["rate_hz"], sweep["tracked"]) if ok]
    compare = [r for r in (100.0, 50.0) if r in runs]
    if tracked and tracked[-1] not in compare:
        compare.append(tracked[-1])
    fig, axes = plt.subplots(1, len(compare), figsize=(5 * len(compare), 4.5), squeeze=False)
    ref = runs[ref_rate]
    for ax, rate in zip(axes[0], compare):
        r = runs[rate]
        ax.plot(ref["e_m"], ref["e_rate_mps"], "k-", lw=1.2, label=f"T_s = {1e3 / ref_rate:g} ms")
        ax.plot(r["e_m"], r["e_rate_mps"], "C1--", lw=1.2, label=f"T_s = {1e3 / rate:.4g} ms")
        ax.set_xlabel("e (m)")
        ax.set_ylabel("e' (m/s)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("Experiment 3: difference trajectories (cf. Figs. 5.10-5.11)")
    save(fig, folder, "phase_planes.png")

    periods = [1e3 * p for p in sweep["sample_period_s"]]
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    a1.plot(periods, sweep["consensus_time_s"], "C0o-", label="this run")
    if "thesis_consensus_time_s" in sweep:  # only when the config has a [thesis] table
        a1.plot(periods, sweep["thesis_consensus_time_s"], "ks", label="thesis (Table 5.4)")
    for p, ok in zip(periods, sweep["tracked"]):
        if not ok:
            a1.axvline(p, color="r", alpha=0.3)
    a1.set_ylabel("consensus time (s)")
    a1.legend(fontsize=8)
    a1.grid(True, alpha=0.3)
    a2.plot(periods, sweep["rms_position_m"], "C0o-", label="RMS of e - e_ref (m)")
    a2.plot(periods, sweep["rms_velocity_mps"], "C2o-", label="RMS of e' - e'_ref (m/s)")
    a2.set_xscale("log")
    a2.set_yscale("symlog", linthresh=1e-3)
    a2.set_ylim(bottom=0)
    a2.set_xlabel("sampling period T_s (ms); red: tracking fails")
    a2.set_ylabel("RMS deviation from the reference")
    a2.legend(fontsize=8)
    a2.grid(True, alpha=0.3)
    for p, ok in zip(periods, sweep["tracked"]):
        if not ok:
            a2.axvline(p, color="r", alpha=0.3)
    save(fig, folder, "sweep.png")


if __name__ == "__main__":
    main()
