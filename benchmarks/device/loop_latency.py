#!/usr/bin/python3
"""The real-time loop's jitter and the links' latency with the emulators, beside the in-process
device, in one run (docs/devices.md#loop-jitter-and-link-latency).

    /usr/bin/python3 benchmarks/device/loop_latency.py build [--seconds S] [--realtime]

Runs `iadctl run` for S seconds on the in-process simulated device (sim), then on the hardware
device against `iadctl emulate netft` and `iadctl emulate drives` (hw: three processes over
loopback UDP), and prints each one's loop jitter and step time (p50, p99, max), and for hw the
age of each link's newest sample when the loop uses it (the kernel's receive stamp to the read:
the latency the controller sees), with the ratio hw / sim of the jitter. The same 40 N push on
x drives both (sim: the config's sine operator; hw: the sensor emulator's constant force).
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
import time

NUM = r"([0-9.]+|inf)"


def parse(text):
    """The timing lines of `iadctl run`'s report."""
    out = {}
    for name in ("jitter", "step"):
        m = re.search(name + r"\s+p50\s+" + NUM + r"\s+p99\s+" + NUM + r"\s+max\s+" + NUM, text)
        if m:
            out[name] = tuple(float(v) for v in m.groups())  # us
    for link in ("sensor", "drive"):
        m = re.search(link + r" link:.*sample age p50 " + NUM + " p99 " + NUM + " max " + NUM + " ms",
                      text)
        if m:
            out[link] = tuple(1e3 * float(v) for v in m.groups())  # us
    m = re.search(r"overruns (\d+) \((\d+) periods missed\)", text)
    if m:
        out["overruns"] = (int(m.group(1)), int(m.group(2)))
    m = re.search(r"rt loop: (\d+) of (\d+) periods", text)
    if m:
        out["periods"] = int(m.group(2))
    return out


class Emulator:
    def __init__(self, iadctl, args):
        self.p = subprocess.Popen([iadctl, "emulate"] + args, stdout=subprocess.PIPE,
                                  stderr=subprocess.STDOUT, text=True)
        deadline = time.time() + 5
        self.port = 0
        while time.time() < deadline:
            line = self.p.stdout.readline()
            m = re.search(r"listening on [0-9.]+:(\d+)", line)
            if m:
                self.port = int(m.group(1))
                break
        if not self.port:
            raise SystemExit("the emulator printed no port: " + " ".join(args))

    def stop(self):
        self.p.terminate()
        try:
            self.p.wait(5)
        except subprocess.TimeoutExpired:
            self.p.kill()


def run(iadctl, args):
    r = subprocess.run([iadctl, "run"] + args, capture_output=True, text=True, timeout=120)
    return r.returncode, r.stdout + r.stderr


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--realtime", action="store_true")
    a = ap.parse_args()
    iadctl = os.path.join(a.build, "apps", "iadctl", "iadctl")
    config = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "configs",
                          "iad4.yaml")
    rt = ["--realtime"] if a.realtime else []
    seconds = ["--seconds", str(a.seconds)]
    results = {}
    with tempfile.TemporaryDirectory() as d:
        code, text = run(iadctl, ["--config", config, "--device", "sim", "--out",
                                  os.path.join(d, "sim.csv")] + seconds + rt)
        results["sim"] = (code, parse(text), text)
        sensor = Emulator(iadctl, ["netft", "--port", "0", "--force", "40,0,0,0,0,0"])
        drives = Emulator(iadctl, ["drives", "--config", config, "--port", "0"])
        try:
            code, text = run(iadctl, [
                "--config", config, "--device", "hw", "--sensor",
                "netft://127.0.0.1:%d" % sensor.port, "--drives",
                "cia402+udp://127.0.0.1:%d" % drives.port, "--out", os.path.join(d, "hw.csv")
            ] + seconds + rt)
        finally:
            sensor.stop()
            drives.stop()
        results["hw"] = (code, parse(text), text)

    def row(name, key):
        v = results[name][1].get(key)
        return "%8.1f %8.1f %8.1f" % v if v else "%8s %8s %8s" % ("-", "-", "-")

    print("%.0f s per device, %s; times in us (p50 p99 max)" %
          (a.seconds, "SCHED_FIFO asked" if a.realtime else "no real-time scheduling"))
    print("%-6s | %-26s | %-26s | %-26s | %-26s | %s" %
          ("device", "loop jitter", "step", "force sample age", "drive sample age",
           "overruns (missed)"))
    for name in ("sim", "hw"):
        code, r, text = results[name]
        ov = r.get("overruns")
        print("%-6s | %s | %s | %s | %s | %s%s" %
              (name, row(name, "jitter"), row(name, "step"), row(name, "sensor"),
               row(name, "drive"), "%d (%d)" % ov if ov else "-",
               "" if code == 0 else "  [exit %d]" % code))
    js, jh = results["sim"][1].get("jitter"), results["hw"][1].get("jitter")
    if js and jh:
        print("ratio hw / sim of the jitter: p50 %.2f  p99 %.2f  max %.2f" %
              (jh[0] / js[0], jh[1] / js[1], jh[2] / js[2]))
    for name in ("sim", "hw"):
        if results[name][0] != 0 or not results[name][1].get("jitter"):
            sys.stderr.write("--- %s run:\n%s\n" % (name, results[name][2]))


if __name__ == "__main__":
    main()
