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
    with open(path) as f:
        names = f.readline().strip().split(",")
        # loadtxt is several times faster than genfromtxt on the long series
        data = np.loadtxt(f, delimiter=",", ndmin=2)
    return {n: data[:, i] for i, n in enumerate(names)}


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


def shaping(out, name, basic_label, other, other_label, title):
    d = load(out, name)
    if d is None:
        return
    fig, axes = plt.subplots(3, 1, figsize=(6, 7), sharex=True)
    t = d["time"]
    panels = [("velocity", "velocity (m/s)"), ("acceleration", "acceleration (m/s²)"),
              ("jerk", "jerk (m/s³)")]
    for ax, (q, label) in zip(axes, panels):
        ax.plot(t, d["basic_" + q], "b--", label=basic_label)
        ax.plot(t, d[other + "_" + q], "r-", label=other_label)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="lower left", fontsize=8)
    axes[-1].set_xlabel("time (s)")
    # the paper's long titles: a line for the figure, one for its subject, so they fit the width
    axes[0].set_title(title.replace(": ", ":\n", 1), fontsize=10)
    save(fig, out, name)


def fig2(out):
    d = load(out, "fig2")
    if d is None:
        return
    fig, axes = plt.subplots(2, 1, figsize=(6, 5.5), sharex=True)
    for ax, a, title in zip(axes, ("x", "y"), ("X axis", "Y axis")):
        ax.plot(d["time"], d[a + "_measured"], "b-", lw=0.8, label="measured command")
        ax.plot(d["time"], d[a + "_model"], "r--", lw=0.8, label="reconstructed (identified model)")
        ax.set_ylabel("Command (A)")
        ax.set_title(title, fontsize=9)
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=7)
    axes[-1].set_xlabel("Time (s)")
    fig.suptitle("Fig. 2 Offline measured and estimated torque comparison", fontsize=10)
    save(fig, out, "fig2")


def fig3(out):
    d = load(out, "fig3")
    if d is None:
        return
    fig, axes = plt.subplots(2, 1, figsize=(6, 5.5), sharex=True)
    for ax, a, title in zip(axes, ("x", "y"), ("X axis", "Y axis")):
        ax.plot(d["time"], d[a + "_velocity"], "b-", lw=0.6, label="Measured velocity")
        ax.plot(d["time"], d[a + "_velocity_desired"], "r--", lw=1.0, label="Desired velocity")
        ax.set_ylabel("Velocity (m/s)")
        ax.set_ylim(-0.6, 0.6)
        ax.set_title(title, fontsize=9, loc="left")
        ax.grid(True, alpha=0.3)
    # above the axes, beside the panel's title: inside, it hid a peak
    axes[0].legend(loc="lower right", bbox_to_anchor=(1.0, 1.0), ncol=2, fontsize=7,
                   frameon=False)
    axes[-1].set_xlabel("Time (s)")
    fig.suptitle("Fig. 3 Open-loop reference velocity tracking (eq. 9)", fontsize=10)
    save(fig, out, "fig3")


def tracking(out, name, command_range, title):
    d = load(out, name)
    if d is None:
        return
    fig, axes = plt.subplots(3, 2, figsize=(8, 6.5), sharex=True)
    t = d["time"]
    for col, (c, label) in enumerate((("ct", "Computed-torque"), ("pid", "PID"))):
        axes[0, col].plot(t, d[c + "_velocity"], "b-", lw=0.6, label="measured")
        axes[0, col].plot(t, d[c + "_velocity_desired"], "r--", lw=1.0, label="desired")
        axes[0, col].set_ylim(-0.6, 0.6)
        axes[1, col].plot(t, d[c + "_error"], "k-", lw=0.8)
        axes[1, col].set_ylim(-0.2, 0.2)
        axes[2, col].plot(t, d[c + "_command"], "g-", lw=0.5)
        axes[2, col].set_ylim(-command_range, command_range)
        axes[0, col].set_title(label, fontsize=10)
        axes[2, col].set_xlabel("Time (s)")
        for ax in axes[:, col]:
            ax.grid(True, alpha=0.3)
    axes[0, 0].set_ylabel("Velocity (m/s)")
    axes[1, 0].set_ylabel("Velocity error (m/s)")
    axes[2, 0].set_ylabel("Command (A)")
    axes[0, 0].legend(loc="upper right", fontsize=7)
    fig.suptitle(title, fontsize=10)
    save(fig, out, name)


def fig9(out):
    d = load(out, "fig9")
    if d is None:
        return
    fig, axes = plt.subplots(2, 1, figsize=(6, 5.5), sharex=True)
    for ax, (c, label) in zip(axes, (("ct", "Computed-torque"), ("pid", "PID"))):
        ax.plot(d["time"], d[c + "_velocity"], "b-", lw=0.6, label="Measured velocity")
        ax.plot(d["time"], d[c + "_velocity_desired"], "r--", lw=1.0, label="Desired velocity")
        ax.set_ylim(-0.1, 0.1)
        ax.set_ylabel("Velocity (m/s)")
        ax.set_title(label, fontsize=9, loc="left")
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="lower right", bbox_to_anchor=(1.0, 1.0), ncol=2, fontsize=7,
                   frameon=False)
    axes[-1].set_xlabel("Time (s)")
    fig.suptitle("Fig. 9 Y axis velocity tracking comparison at low velocity", fontsize=10)
    save(fig, out, "fig9")


def fig10(out):
    d = load(out, "fig10")
    if d is None:
        return
    fig, ax = plt.subplots(figsize=(6, 4.4))
    # a thin line joins each subject's two runs, both points carry the subject's number
    for s, tp, op, tc, oc in zip(d["subject"], d["pid_time"], d["pid_overshoot_cm"],
                                 d["ct_time"], d["ct_overshoot_cm"]):
        ax.plot([tp, tc], [op, oc], "-", color="0.75", lw=0.8, zorder=1)
        for x0, y0 in ((tp, op), (tc, oc)):
            ax.annotate("%d" % s, (x0, y0), fontsize=7, xytext=(4, 3), textcoords="offset points")
    ax.plot(d["pid_time"], d["pid_overshoot_cm"], "bs", ms=5, label="PID", zorder=2)
    ax.plot(d["ct_time"], d["ct_overshoot_cm"], "ro", ms=5, label="Computed-torque", zorder=2)
    ax.plot([d["pid_time"].mean()], [d["pid_overshoot_cm"].mean()], "bs", ms=12, mfc="none",
            mew=2, label="PID average (%.1f cm)" % d["pid_overshoot_cm"].mean())
    ax.plot([d["ct_time"].mean()], [d["ct_overshoot_cm"].mean()], "ro", ms=12, mfc="none",
            mew=2, label="Computed-torque average (%.1f cm)" % d["ct_overshoot_cm"].mean())
    ax.set_ylim(bottom=min(-1.0, ax.get_ylim()[0]))
    ax.set_xlabel("Time (s)")
    ax.set_ylabel("Overshoots: pen path outside the corridor (cm)")
    ax.set_title("Fig. 10 Distance of overshoots and time to complete the maze\n"
                 "(six simulated subjects, numbered; a line joins a subject's two runs)",
                 fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=7)
    save(fig, out, "fig10")


def corridor(ax, mx, my, half):
    """The maze's corridor: a rectangle per segment, extended by half a width past its ends."""
    from matplotlib.patches import Rectangle
    for i in range(len(mx) - 1):
        x0, x1 = sorted((mx[i], mx[i + 1]))
        y0, y1 = sorted((my[i], my[i + 1]))
        ax.add_patch(Rectangle((x0 - half, y0 - half), x1 - x0 + 2 * half, y1 - y0 + 2 * half,
                               fc="0.85", ec="none", zorder=0))


def fig11(out):
    d = load(out, "fig11")
    m = load(out, "fig11_maze")
    if d is None or m is None:
        return
    o = load(out, "fig10")
    fig, axes = plt.subplots(1, 2, figsize=(8.5, 4.6), layout="constrained")
    half = 0.45  # cm: half the 0.9 cm corridor
    mx, my = 100 * m["x"], 100 * m["y"]
    for ax, (c, label) in zip(axes, (("pid", "PID"), ("ct", "Computed-torque"))):
        corridor(ax, mx, my, half)
        ax.plot(mx, my, "k:", lw=0.6, label="corridor (0.9 cm) and its centreline")
        ax.plot(100 * d[c + "_x"], 100 * d[c + "_y"], "b-", lw=0.8, label="pen path, subject 1")
        ax.plot([mx[0]], [my[0]], "g>", ms=6, label="start")
        ax.plot([mx[-1]], [my[-1]], "ks", ms=5, mfc="none", label="end")
        if o is not None:
            label += ": %.1f cm outside" % o[c + "_overshoot_cm"][0]
        ax.set_title(label, fontsize=9)
        ax.set_aspect("equal")
        ax.set_xlabel("x (cm)")
        ax.set_ylabel("y (cm)")
        ax.grid(True, alpha=0.2)
    # one frame for both panels: the same limits, whatever each path covers
    lo = [min(a.get_xlim()[0] for a in axes), min(a.get_ylim()[0] for a in axes)]
    hi = [max(a.get_xlim()[1] for a in axes), max(a.get_ylim()[1] for a in axes)]
    for ax in axes:
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
    # below the panels: inside, it hid the start of the maze
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=4, fontsize=7, frameon=False)
    fig.get_layout_engine().set(rect=(0.0, 0.06, 1.0, 0.94))
    fig.suptitle("Fig. 11 Maze trajectory with an example drawing (7 cm wide, 0.9 cm corridor)",
                 fontsize=10)
    fig.savefig(os.path.join(out, "fig11.png"), dpi=110)
    plt.close(fig)


def fig12(out):
    d = load(out, "fig12")
    if d is None:
        return
    p = load(out, "fig12_paths")
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.4), width_ratios=[1.5, 1],
                             layout="constrained")
    ax = axes[0]
    n = len(d["subject"])
    x = np.arange(n + 1)
    pid = np.append(d["pid_ratio"], d["pid_ratio"].mean())
    ct = np.append(d["ct_ratio"], d["ct_ratio"].mean())
    ax.bar(x - 0.2, pid, 0.4, color="tab:blue", label="PID")
    ax.bar(x + 0.2, ct, 0.4, color="tab:red", label="Computed-torque")
    # the paper's averages over its six people, beside this run's
    ax.plot([n - 0.4, n], [0.78, 0.78], "k--", lw=1.2, label="paper's average (0.78, 0.89)")
    ax.plot([n, n + 0.4], [0.89, 0.89], "k--", lw=1.2)
    for xi, v in ((n - 0.2, pid[-1]), (n + 0.2, ct[-1])):
        ax.annotate("%.2f" % v, (xi, v), ha="center", va="bottom", fontsize=7,
                    xytext=(0, 2), textcoords="offset points")
    ax.set_xticks(x)
    ax.set_xticklabels(["Subject%d" % s for s in d["subject"]] + ["Average"], rotation=30,
                       fontsize=8)
    ax.set_ylim(0.0, 1.08)  # the paper's axis starts at 0
    ax.set_ylabel("Excentricity (short axis / long axis)")
    ax.set_title("Fig. 12 Comparison of the circle excentricity", fontsize=10)
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(loc="lower left", fontsize=7)
    ax = axes[1]
    if p is not None:
        for c, style, label in (("pid", "b-", "PID, subject 1"), ("ct", "r-", "CT, subject 1"),
                                ("open_pid", "b:", "PID, rotating force"),
                                ("open_ct", "r:", "CT, rotating force")):
            ok = np.isfinite(p[c + "_x"])
            ax.plot(p[c + "_x"][ok], p[c + "_y"][ok], style, lw=0.7, label=label)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_title("measured x-y paths", fontsize=9)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="lower right", fontsize=6)
    else:
        ax.set_axis_off()
    fig.savefig(os.path.join(out, "fig12.png"), dpi=110)
    plt.close(fig)


def safety(out):
    d = load(out, "safety")
    if d is None:
        return
    cases = [n[: -len("_velocity")] for n in d if n.endswith("_velocity")]
    fig, ax = plt.subplots(figsize=(7, 4.2))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, c in enumerate(cases):
        ax.plot(d["time"], d[c + "_velocity"], lw=0.9, color=colours[i % len(colours)],
                ls="-" if i < len(colours) else "--", label=c.replace("_", " "))
    ax.axvline(0.0, color="k", lw=0.5, ls=":")
    ax.set_xlim(-0.3, 2.0)
    ax.set_xlabel("Time from the stop's first period (s)")
    ax.set_ylabel("x drive velocity (m/s)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", fontsize=6, ncol=2)
    ax.set_title("One stop of each kind (measured, the simulated device; not in the paper)",
                 fontsize=9)
    save(fig, out, "safety")


def mismatch(out):
    """Not in the paper: Figs 7/8's error reduction against the model's mismatch."""
    d = load(out, "mismatch")
    if d is None:
        return
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.8), sharey=True)
    paper = {0: 0.50, 1: 0.32}
    for axis, ax in enumerate(axes):
        rows = d["axis"] == axis
        frictions = np.unique(d["friction_factor"][rows])
        colours = plt.cm.viridis(np.linspace(0.0, 0.9, len(frictions)))
        for friction, colour in zip(frictions, colours):
            sel = rows & (d["friction_factor"] == friction)
            ax.plot(d["mass_factor"][sel], d["error_reduction"][sel], "o-", color=colour,
                    lw=1.0, ms=3, label="friction x %.2f" % friction)
        ax.axhline(paper[axis], color="r", ls="--", lw=1.0, label="paper (%.2f)" % paper[axis])
        ax.set_xlabel("model mass / plant mass")
        ax.set_title("%s axis" % "XY"[axis], fontsize=10)
        ax.set_ylim(0.0, 1.0)
        ax.set_xlim(0.78, 1.22)
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("velocity error reduction, CT vs PID")
    axes[1].legend(loc="lower center", ncol=3, fontsize=7)
    fig.suptitle("Figs 7/8: error reduction against model mismatch (missing points: the "
                 "controller refuses the model)", fontsize=9)
    save(fig, out, "mismatch")


def variable_admittance(out):
    """Not in the paper: constant against variable admittance damping (the operator's intent)."""
    d = load(out, "variable_admittance")
    p = load(out, "variable_admittance_push")
    if d is None or p is None:
        return
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.9))
    s = d["subject"]
    w = 0.38
    for ax, task, title in ((axes[0], "maze", "Maze"), (axes[1], "circles", "Circles")):
        c, v = d[task + "_const_effort"], d[task + "_var_effort"]
        ax.bar(s - w / 2, c, w, color="b", label="constant c (mean %.1f N·s)" % c.mean())
        ax.bar(s + w / 2, v, w, color="r", label="variable c (mean %.1f N·s)" % v.mean())
        ax.set_xlabel("subject")
        ax.set_ylabel("effort ∫|f| dt (N·s)")
        ax.set_xticks(s)
        ax.grid(True, axis="y", alpha=0.3)
        ax.legend(loc="lower right", fontsize=7)
        if task == "maze":
            sub = "overshoot mean %.2f → %.2f cm, time %.1f → %.1f s" % (
                d["maze_const_overshoot_cm"].mean(), d["maze_var_overshoot_cm"].mean(),
                d["maze_const_time"].mean(), d["maze_var_time"].mean())
        else:
            sub = "axis ratio mean %.3f → %.3f" % (d["circles_const_ratio"].mean(),
                                                   d["circles_var_ratio"].mean())
        ax.set_title("%s: operator's effort per subject\n(%s)" % (title, sub), fontsize=9)
    ax = axes[2]
    ax.plot(p["time"], p["const_velocity"], "b-", lw=1.2, label="v_d, constant c")
    ax.plot(p["time"], p["var_velocity"], "r-", lw=1.2, label="v_d, variable c")
    ax.set_xlabel("Time (s)")
    ax.set_ylabel("Desired velocity (m/s)")
    ax.grid(True, alpha=0.3)
    tw = ax.twinx()
    tw.plot(p["time"], p["var_damping"], "k--", lw=0.9, label="variable c")
    tw.set_ylabel("Damping c (N·s/m)")
    lines = ax.get_lines() + tw.get_lines()
    ax.legend(lines, [ln.get_label() for ln in lines], loc="upper right", fontsize=7)
    ax.set_xlim(0.0, 3.0)
    ax.set_title("30 N on x for 1 s, then let go (ideal device)", fontsize=9)
    fig.suptitle("Variable admittance from the operator's intent (this project's law, not in "
                 "the paper)", fontsize=10)
    save(fig, out, "variable_admittance")


def payload(out):
    """Not in the paper: the payload online on the pick and place."""
    d = load(out, "payload")
    if d is None:
        return
    fig, axes = plt.subplots(1, 3, figsize=(15, 3.9))
    t = d["time"]
    ax = axes[0]
    for kg, c in ((20, "g"), (60, "b"), (113, "r")):
        ax.plot(t, d["est_%d" % kg], c + "-", lw=1.2, label="estimate, %d kg attached" % kg)
        ax.axhline(kg, color=c, ls=":", lw=0.8)
    ax.set_xlabel("Time (s)")
    ax.set_ylabel("Payload estimate (kg)")
    ax.set_title("The model's payload (dotted: the truth)", fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", fontsize=7)
    ax = axes[1]
    for kg, c in ((20, "g"), (60, "b"), (113, "r")):
        ax.plot(t, d["z_%d" % kg], c + "-", lw=1.2, label="z, %d kg, estimate on" % kg)
    ax.plot(t, d["z_off_60"], "k--", lw=1.0, label="z, 60 kg, estimate off")
    ax.set_xlabel("Time (s)")
    ax.set_ylabel("z from its start (mm)")
    ax.set_title("z on the pick and place (lifted, carried back, lowered)", fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", fontsize=7)
    ax = axes[2]
    ax.plot(t, d["hand_z_60"], "b-", lw=1.0, label="60 kg, estimate on")
    ax.plot(t, d["hand_z_off_60"], "k--", lw=1.0, label="60 kg, estimate off")
    ax.set_xlabel("Time (s)")
    ax.set_ylabel("Operator's force on z (N)")
    ax.set_title("What the hand pushes on z", fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", fontsize=7)
    save(fig, out, "payload")


FIGURES = [
    (fig2, ()),
    (fig3, ()),
    (fig4, ()),
    (shaping, ("fig5", "basic saturation", "cubic", "3rd order polynomial",
               "Fig. 5 Desired velocity, acceleration and jerk: velocity saturation")),
    (shaping, ("fig6", "basic acceleration limit", "smooth", "proposed transition (eq. 17)",
               "Fig. 6 Desired velocity, acceleration and jerk: acceleration limits")),
    (tracking, ("fig7", 20, "Fig. 7 X axis velocity error and command noise: "
                "computed-torque and PID")),
    (tracking, ("fig8", 10, "Fig. 8 Y axis velocity error and command noise: "
                "computed-torque and PID")),
    (mismatch, ()),
    (fig9, ()),
    (fig10, ()),
    (fig11, ()),
    (fig12, ()),
    (safety, ()),
    (variable_admittance, ()),
    (payload, ()),
]


def draw(job):
    out, i = job
    function, args = FIGURES[i]
    function(out, *args)


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    out = sys.argv[1]
    jobs = [(out, i) for i in range(len(FIGURES))]
    # two processes: the figures are independent and the machine has two cores
    try:
        import multiprocessing
        with multiprocessing.get_context("fork").Pool(2) as pool:
            pool.map(draw, jobs, chunksize=1)
    except (ImportError, OSError):
        for job in jobs:
            draw(job)
    return 0


if __name__ == "__main__":
    sys.exit(main())
