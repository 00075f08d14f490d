#!/usr/bin/python3
"""Times iad::ident against its numpy/scipy peers on the same sizes, in the same run.

    /usr/bin/python3 benchmarks/ident/peers.py BUILD_DIR/benchmarks/ident/ident_benchmark

Peers (Debian python3-numpy, python3-scipy), 10^6 samples each:
  numpy.linalg.lstsq on a 10^6 x 3 regressor           vs BM_LeastSquares (QR with std devs)
  scipy.signal.filtfilt(h, [1], x), h = firwin(251)    vs BM_Filtfilt (same padding)
  a plain-Python RLS (3 parameters, lists and floats)   vs BM_Rls
Prints each time and the ratio peer / iadctl (goal: >= 4 for lstsq and filtfilt, >= 10 for RLS).
The plain-Python RLS is timed on 10^5 samples and scaled by 10.
"""
import json
import subprocess
import sys
import time

import numpy as np
from scipy.signal import filtfilt, firwin

N = 1_000_000
T = 0.002


def best_of(fn, repeat=3):
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def python_rls(phi, y, p0=1e4):
    theta = [0.0, 0.0, 0.0]
    p = [[p0 if i == j else 0.0 for j in range(3)] for i in range(3)]
    for k in range(len(y)):
        f = phi[k]
        pf = [p[i][0] * f[0] + p[i][1] * f[1] + p[i][2] * f[2] for i in range(3)]
        g = f[0] * pf[0] + f[1] * pf[1] + f[2] * pf[2]
        e = y[k] - (f[0] * theta[0] + f[1] * theta[1] + f[2] * theta[2])
        kk = [v / (1.0 + g) for v in pf]
        theta = [theta[i] + kk[i] * e for i in range(3)]
        p = [[p[i][j] - kk[i] * pf[j] for j in range(3)] for i in range(3)]
    return theta


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    out = subprocess.run([sys.argv[1], "--benchmark_format=json",
                          "--benchmark_filter=BM_(LeastSquares|Filtfilt|Rls)$"],
                         check=True, capture_output=True, text=True).stdout
    ours = {b["name"]: b["real_time"] * {"ms": 1e-3, "us": 1e-6, "ns": 1e-9}[b["time_unit"]]
            for b in json.loads(out)["benchmarks"]}

    rng = np.random.default_rng(1)
    phi = np.column_stack([rng.standard_normal(N), rng.standard_normal(N), np.sign(rng.standard_normal(N))])
    y = phi @ np.array([10.0, 7.0, 1.8]) + 0.1 * rng.standard_normal(N)
    t = np.arange(N) * T
    x = (0.3 * np.sin(2 * np.pi * 0.7 * t) + 0.05 * np.sin(2 * np.pi * 23.0 * t + 1.0)
         + 0.01 * np.sin(2 * np.pi * 97.0 * t))
    h = firwin(251, 10.0, window="hamming", fs=1 / T)
    phi_list = phi[:100_000].tolist()
    y_list = y[:100_000].tolist()

    peers = {
        "BM_LeastSquares": ("numpy.linalg.lstsq", best_of(lambda: np.linalg.lstsq(phi, y, rcond=None))),
        "BM_Filtfilt": ("scipy.signal.filtfilt", best_of(lambda: filtfilt(h, [1.0], x))),
        "BM_Rls": ("plain-Python RLS", 10 * best_of(lambda: python_rls(phi_list, y_list), 1)),
    }
    print("%-24s %12s %12s %8s" % ("peer", "peer [ms]", "iadctl [ms]", "ratio"))
    for name, (peer, secs) in peers.items():
        print("%-24s %12.1f %12.1f %8.1f" % (peer, 1e3 * secs, 1e3 * ours[name], secs / ours[name]))


if __name__ == "__main__":
    main()
