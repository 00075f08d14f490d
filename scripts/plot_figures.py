#!/usr/bin/python3
"""Draws the paper's figures from the CSVs that `iadctl reproduce` writes.

Usage: /usr/bin/python3 scripts/plot_figures.py OUT_DIR

Each figure has the panels, axes and units of the paper's figure (Lecours & Gosselin, ISER 2012)
and is written as OUT_DIR/<name>.png. A figure whose CSV is absent is skipped (`--only`).
Needs Debian's python3-matplotlib and python3-numpy (scripts/install-deps installs them).
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(out, name):
    path = os.path.join(out, name + ".csv")
    if not os.path.exists(path):
        return None
    return np.genfromtxt(path, delimiter=",", names=True)


def save(fig, out, name):
    fig.tight_layout()
    fig.savefig(os.path.join(out, name + ".png"), dpi=110)
    plt.close(fig)


def fig4(out):
    d = load(out, "fig4")
    if d is None:
        return
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    ax.plot(d["velocity_in"], d["none"], "k:", label="no saturation")
    ax.plot(d["velocity_in"], d["basic"], "b--", label="basic saturation")
    ax.plot(d["velocity_in"], d["cubic"], "r-", label="3rd order polynomial")
    ax.plot(d["velocity_in"], d["quintic"], "g-.", label="5th order polynomial")
    ax.set_xlim(0, 1.2)
    ax.set_ylim(0, 1.0)
    ax.set_xlabel("input velocity (m/s)")
    ax.set_ylabel("output velocity (m/s)")
    ax.set_title("Fig. 4 Theoretical velocity saturation")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left")
    save(fig, out, "fig4")


def shaping(out, name, other, other_label, title):
    d = load(out, name)
    if d is None:
        return
    fig, axes = plt.subplots(3, 1, figsize=(6, 7), sharex=True)
    t = d["time"]
    panels = [("velocity", "velocity (m/s)"), ("acceleration", "acceleration (m/s²)"),
              ("jerk", "jerk (m/s³)")]
    for ax, (q, label) in zip(axes, panels):
        ax.plot(t, d["basic_" + q], "b--", label="basic saturation")
        ax.plot(t, d[other + "_" + q], "r-", label=other_label)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="lower left", fontsize=8)
    axes[-1].set_xlabel("time (s)")
    axes[0].set_title(title)
    save(fig, out, name)


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    out = sys.argv[1]
    fig4(out)
    shaping(out, "fig5", "cubic", "3rd order polynomial",
            "Fig. 5 Desired velocity, acceleration and jerk: velocity saturation")
    shaping(out, "fig6", "smooth", "proposed transition (eq. 17)",
            "Fig. 6 Desired velocity, acceleration and jerk: acceleration limits")
    return 0


if __name__ == "__main__":
    sys.exit(main())
