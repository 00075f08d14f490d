#!/usr/bin/python3
"""Reference vectors for the zero-phase FIR of iad::ident (tests/ident/signal_test.cpp).

Run with Debian's python3 (python3-numpy, python3-scipy):

    /usr/bin/python3 scripts/gen_ident_reference.py

It writes, into tests/ident/data/, for each case (taps, cut-off [Hz], fs = 500 Hz, samples):

  fir_<taps>.csv         column h: scipy.signal.firwin(taps, cutoff, window="hamming", fs=500)
  zero_phase_<taps>.csv  columns x, centred, filtfilt, filtfilt_pad10:
      x         a seeded test signal (numpy default_rng(seed): sum of sines plus white noise)
      centred   numpy.convolve(odd_ext(x, (taps-1)//2), h, "valid"): the centred one-pass
                application with odd extension of the ends (iad::ident::filter_centred)
      filtfilt  scipy.signal.filtfilt(h, [1.0], x) with its defaults: method="pad",
                padtype="odd", padlen=3*taps (iad::ident::filtfilt with padlen < 0)
      filtfilt_pad10  scipy.signal.filtfilt(h, [1.0], x, padlen=10) (iad::ident::filtfilt(h, x, 10))

Values are written with 17 significant digits; the C++ test compares to 1e-9.
"""
import os
import sys

import numpy as np
import scipy
from scipy.signal import filtfilt, firwin
from scipy.signal._arraytools import odd_ext

CASES = [  # taps, cutoff [Hz], samples, seed
    (251, 10.0, 800, 4),
    (31, 40.0, 200, 5),
]
FS = 500.0


def signal(n, seed):
    rng = np.random.default_rng(seed)
    t = np.arange(n) / FS
    return (0.3 * np.sin(2 * np.pi * 0.7 * t) + 0.05 * np.sin(2 * np.pi * 23.0 * t + 1.0)
            + 0.2 * t + 0.01 * rng.standard_normal(n))


def write(path, names, columns):
    with open(path, "w") as f:
        f.write(",".join(names) + "\n")
        for row in zip(*columns):
            f.write(",".join("%.17g" % v for v in row) + "\n")


def main():
    out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "ident", "data")
    os.makedirs(out, exist_ok=True)
    for taps, cutoff, n, seed in CASES:
        h = firwin(taps, cutoff, window="hamming", fs=FS)
        x = signal(n, seed)
        half = (taps - 1) // 2
        centred = np.convolve(odd_ext(x, half), h, "valid")
        ff = filtfilt(h, [1.0], x)  # defaults: padtype="odd", padlen=3*taps, method="pad"
        assert len(centred) == n and len(ff) == n
        write(os.path.join(out, "fir_%d.csv" % taps), ["h"], [h])
        ff10 = filtfilt(h, [1.0], x, padlen=10)
        write(os.path.join(out, "zero_phase_%d.csv" % taps),
              ["x", "centred", "filtfilt", "filtfilt_pad10"], [x, centred, ff, ff10])
    print("scipy %s, numpy %s: wrote %d cases to %s" % (scipy.__version__, np.__version__,
                                                        len(CASES), os.path.normpath(out)),
          file=sys.stderr)


if __name__ == "__main__":
    main()
