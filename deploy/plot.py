#!/usr/bin/python3
"""Plots of a softloop run (called by softloop-run; needs Debian's python3-matplotlib, run with /usr/bin/python3).

Usage: plot.py RESULTS_DIR PHASE [PHASE ...]
For every tracking phase RESULTS_DIR/PHASE/tracking.csv (t, desired x_d, ground-truth x, applied tensions) gives
  PHASE/path_3d.png      desired vs actual tip path in 3-D
  PHASE/path_axes.png    desired vs actual per axis over time
  PHASE/error.png        tracking error |x - x_d| over time
  PHASE/tensions.png     applied tendon tensions over time
and, over all phases, RESULTS_DIR/tracking_error.png: the error of every phase on one time axis (paper, Fig. 10).
"""
import csv
import math
import multiprocessing
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], [[float(v) for v in r] for r in rows[1:] if r]
    return {name: [r[i] for r in data] for i, name in enumerate(header)}


def error(t):
    return [math.dist((a, b, c), (d, e, f)) for a, b, c, d, e, f in
            zip(t["x_x_m"], t["x_y_m"], t["x_z_m"], t["xd_x_m"], t["xd_y_m"], t["xd_z_m"])]


def mm(v):
    return [1e3 * x for x in v]


def plot_phase(folder, name):
    t = read(os.path.join(folder, "tracking.csv"))
    time = t["t_s"]

    fig = plt.figure(figsize=(6, 5))
    ax = fig.add_subplot(projection="3d")
    ax.plot(mm(t["xd_x_m"]), mm(t["xd_y_m"]), mm(t["xd_z_m"]), "k--", lw=1, label="desired $x^d$")
    ax.plot(mm(t["x_x_m"]), mm(t["x_y_m"]), mm(t["x_z_m"]), "C0", lw=1.2, label="actual $x$ (ground truth)")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_zlabel("z [mm]")
    ax.set_title(f"{name}: tip path")
    ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "path_3d.png"), dpi=110)
    plt.close(fig)

    fig, axes = plt.subplots(3, 1, figsize=(7, 6), sharex=True)
    for ax, axis in zip(axes, "xyz"):
        ax.plot(time, mm(t[f"xd_{axis}_m"]), "k--", lw=1, label="desired")
        ax.plot(time, mm(t[f"x_{axis}_m"]), "C0", lw=1.2, label="actual")
        ax.set_ylabel(f"{axis} [mm]")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=8)
    axes[0].set_title(f"{name}: tip position per axis")
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "path_axes.png"), dpi=110)
    plt.close(fig)

    e = mm(error(t))
    rms = math.sqrt(sum(v * v for v in e) / len(e))
    fig, ax = plt.subplots(figsize=(7, 3))
    ax.plot(time, e, "C3", lw=1)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("|x - x^d| [mm]")
    ax.set_title(f"{name}: tracking error (RMS {rms:.2f} mm)")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "error.png"), dpi=110)
    plt.close(fig)

    taus = sorted(k for k in t if k.startswith("tau_"))
    fig, ax = plt.subplots(figsize=(7, 3))
    for k in taus:
        ax.plot(time, t[k], lw=1, label=k.replace("_N", "").replace("tau_", "T"))
    ax.set_xlabel("t [s]")
    ax.set_ylabel("tension [N]")
    ax.set_title(f"{name}: applied tensions")
    ax.legend(loc="upper right", fontsize=8, ncol=len(taus))
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "tensions.png"), dpi=110)
    plt.close(fig)
    return time, e, rms


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    results, phases = sys.argv[1], sys.argv[2:]
    folders = [os.path.join(results, name) for name in phases]
    for folder in folders:
        if not os.path.exists(os.path.join(folder, "tracking.csv")):
            sys.exit(f"plot.py: {folder}/tracking.csv: no such file")
    # one phase per core (matplotlib draws on one)
    with multiprocessing.get_context("fork").Pool(min(len(phases), os.cpu_count() or 1)) as pool:
        curves = pool.starmap(plot_phase, zip(folders, phases))
    fig, ax = plt.subplots(figsize=(8, 3.5))
    for name, (time, e, rms) in zip(phases, curves):
        ax.plot(time, e, lw=1, label=f"{name} (RMS {rms:.2f} mm)")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("|x - x^d| [mm]")
    ax.set_yscale("log")
    ax.set_ylim(bottom=0.01)  # the first samples sit exactly on p0
    ax.set_title("tracking error from the ground-truth RobotState")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(os.path.join(results, "tracking_error.png"), dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()
