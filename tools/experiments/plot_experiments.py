#!/usr/bin/python3
"""plot_experiments.py: PNG plots of the reduced-model experiments from their CSV files.

usage: plot_experiments.py DIR   (reads DIR/*.csv written by the experiments tool; writes
walk_push.png, basins.png and flywheel_push.png for the experiments whose data exist)
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(path):
    return np.genfromtxt(path, delimiter=",", names=True)


def walk_push(d):
    t = load(os.path.join(d, "walk_push_ticks.csv"))
    s = load(os.path.join(d, "walk_push_steps.csv"))
    fig, ax = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    ax[0].plot(t["t_s"], t["com_y_m"], label="CoM y")
    ax[0].plot(t["t_s"], t["cop_y_m"], label="CoP y")
    ax[0].step(t["t_s"], t["stance_y_m"], where="post", label="stance foot y")
    ax[0].plot(s["t_s"], s["foot_y_m"], "k.", label="touchdowns")
    ax[0].set_ylabel("lateral position [m]")
    ax[0].legend(loc="upper left", fontsize=8)
    ax[1].plot(t["t_s"], t["com_yd_mps"])
    ax[1].set_ylabel("CoM lateral velocity [m/s]")
    ax[2].plot(s["t_s"], np.abs(s["offset_y_m"]), "o-")
    ax[2].axhline(0.17, color="gray", ls="--", lw=0.8)
    ax[2].axhline(0.6, color="gray", ls="--", lw=0.8)
    ax[2].set_ylabel("step width [m]")
    ax[2].set_xlabel("time [s]")
    for a in ax:
        a.axvline(3.2, color="r", lw=0.8)
    fig.suptitle("Walking in place, +0.4 m/s lateral push at 3.2 s (thesis Fig. 5.1)")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "walk_push.png"), dpi=110)
    plt.close(fig)


def basins(d):
    fig, ax = plt.subplots(2, 3, figsize=(14, 8), constrained_layout=True)
    cmap = plt.get_cmap("viridis").copy()
    cmap.set_bad("white")
    for g, gait in enumerate(["x", "y"]):
        for k, strat in enumerate(["placement", "timing", "both"]):
            m = load(os.path.join(d, f"basin_{gait}_{strat}.csv"))
            phases = np.unique(m["phase_s"])
            dvs = np.unique(m["dv_mps"])
            z = m["steps"].reshape(len(phases), len(dvs)).T.astype(float)
            frac = np.mean(z >= 0)
            z[z < 0] = np.nan
            dp = phases[1] - phases[0] if len(phases) > 1 else 0.5
            dd = dvs[1] - dvs[0] if len(dvs) > 1 else 1.0
            im = ax[g][k].imshow(z, origin="lower", aspect="auto", cmap=cmap, vmin=0, vmax=8,
                                 extent=[phases[0] - dp / 2, phases[-1] + dp / 2,
                                         dvs[0] - dd / 2, dvs[-1] + dd / 2])
            ax[g][k].set_title(f"{gait}: {strat} (recovered {frac:.0%})")
            ax[g][k].set_xlabel("time after touchdown [s]")
            if k == 0:
                ax[g][k].set_ylabel(f"{gait} velocity change [m/s]")
    fig.colorbar(im, ax=ax, label="steps to converge (white: fell)")
    fig.suptitle("Basins of attraction (thesis Fig. 6.1)")
    fig.savefig(os.path.join(d, "basins.png"), dpi=110)
    plt.close(fig)


def flywheel(d):
    fig, ax = plt.subplots(4, 2, figsize=(12, 10), sharex=True)
    for a, axis in enumerate(["sagittal", "coronal"]):
        for ctl, style in [("ddp", "--"), ("qp", "-")]:
            f = load(os.path.join(d, f"flywheel_{axis}_{ctl}.csv"))
            lab = "DDP policy" if ctl == "ddp" else "flywheel QP"
            ax[0][a].plot(f["t_s"], f["x_m"], style, label=lab)
            ax[1][a].plot(f["t_s"], f["theta_rad"], style, label=lab)
            ax[2][a].plot(f["t_s"], f["cop_m"], style, label=lab)
            ax[3][a].plot(f["t_s"], f["tau_Nm"], style, label=lab)
        ax[0][a].set_title(f"{axis} push")
        ax[0][a].set_ylabel("CoM [m]")
        ax[1][a].set_ylabel("flywheel angle [rad]")
        ax[2][a].set_ylabel("CoP [m]")
        ax[3][a].set_ylabel("torque [N m]")
        ax[3][a].set_xlabel("time [s]")
        ax[0][a].legend(fontsize=8)
        for r in range(4):
            ax[r][a].axvspan(1.0, 1.1, color="k", alpha=0.15)
    fig.suptitle("LIPFM balance: 350 N backwards / 200 N sideways for 0.1 s (thesis Fig. 5.9)")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "flywheel_push.png"), dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    d = sys.argv[1]
    made = []
    if os.path.exists(os.path.join(d, "walk_push_ticks.csv")):
        walk_push(d)
        made.append("walk_push.png")
    if os.path.exists(os.path.join(d, "basin_y_both.csv")):
        basins(d)
        made.append("basins.png")
    if os.path.exists(os.path.join(d, "flywheel_coronal_qp.csv")):
        flywheel(d)
        made.append("flywheel_push.png")
    print("plots: " + " ".join(os.path.join(d, m) for m in made))
    return 0


if __name__ == "__main__":
    sys.exit(main())
