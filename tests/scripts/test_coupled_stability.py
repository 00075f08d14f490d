"""scripts/coupled-stability: the linear model of the device and a person's arm
(docs/safety.md#the-coupled-loop-linear) against a closed form, and its grid on the shipped
config (pytest, Debian's python3-pytest)."""
import copy
import pathlib
import subprocess
import sys
import importlib.util
from importlib.machinery import SourceFileLoader

import numpy as np
import yaml

ROOT = pathlib.Path(__file__).resolve().parents[2]
_loader = SourceFileLoader("coupled_stability", str(ROOT / "scripts" / "coupled-stability"))
CS = importlib.util.module_from_spec(importlib.util.spec_from_loader("coupled_stability", _loader))
_loader.exec_module(CS)
CONFIG = yaml.safe_load((ROOT / "configs" / "iad4.yaml").read_text())


def test_an_ideal_loop_is_the_admittance_plus_the_feedbacks_own():
    # a rigid plant (the mode at 100 kHz: its compliance within 1e-3), no delay, no lag, no filter, the exact model, no
    # force feed-forward: Y = 1/(m s + c) + 1/(M s + f_v + K_f K_fb) (both passive)
    cfg = copy.deepcopy(CONFIG)
    c, p = cfg["controller"], cfg["simulation"]["device"]["plant"]
    c["period"] = 1e-7
    c["force"]["lowpass_hz"] = 0
    ct = c["computed_torque"]
    ct.update(beta_inertia=1.0, beta_friction=1.0, model_lowpass_hz=0, force_feedforward=False)
    p["command_delay"] = 0
    ax = CS.Axis(cfg, 0)
    ax.mode_hz, ax.tau_i, ax.T = 1e5, 0.0, 0.0
    ax.model_mass, ax.model_viscous = ax.mass, ax.viscous
    s = 1j * np.logspace(-2, 3, 200)
    y = ax.admittance(s, "ct")
    closed = 1.0 / (ax.m * s + ax.c) + 1.0 / (ax.mass * s + ax.viscous + ax.kf * ax.k_fb)
    assert np.max(np.abs(y - closed) / np.abs(closed)) < 1e-3
    assert y.real.min() > 0.0


def test_an_unstable_loop_is_counted():
    # an arm of 1 MN/m is unstable on any loop with a delay; an arm of 1 N/m, 1 N s/m and
    # 0.1 kg (|Y Z_h| far below 1 at every frequency) is not
    ax = CS.Axis(CONFIG, 0)
    w = CS.frequencies(ax.T)
    y = ax.admittance(1j * w, "ct")
    assert CS.rhp_zeros(y, w, 1e6, 0.0, 0.0) > 0
    assert CS.rhp_zeros(y, w, 1.0, 1.0, 0.1) == 0


def test_the_shipped_grid_is_stable_with_soft_arms_and_not_at_five_kilonewtons():
    r = CS.analyse(CONFIG, ["x", "y"])
    for key, a in r.items():
        for cell, stable in a["stable"].items():
            k = float(cell.split(",")[0])
            if k <= 500.0:
                assert stable, (key, cell)  # the figures' subjects: 300-800 N/m
            if k >= 5000.0:
                assert not stable, (key, cell)  # a startled, co-contracted arm
    # the paper's 36 kg is below every passivity bound: stability rests on the person's damping
    for key, a in r.items():
        assert a["passive_mass"] is None or a["passive_mass"] > 36.0, key


def test_the_script_refuses_a_bad_axis_and_a_missing_config():
    run = lambda *a: subprocess.run([sys.executable, str(ROOT / "scripts" / "coupled-stability"), *a],
                                    capture_output=True, text=True, cwd=ROOT)
    r = run("--axes", "w")
    assert r.returncode == 2 and "unknown axis w" in r.stderr
    r = run("--config", "/nonexistent.yaml")
    assert r.returncode == 2 and "nonexistent" in r.stderr
    r = run("--json")
    assert r.returncode == 0 and '"x.ct"' in r.stdout
