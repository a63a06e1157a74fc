"""The tilted channel's clear-liquid production against Ponder-Nakamura-Kuroda.

    python tests/validation/inclined_pnk.py --angle 0 30 45 --dx 0.0002 0.0001

For each run of `inclined-settling` (the case's defaults otherwise: a 10 mm channel 2 mm wide, nu0
0.05, 20 um quartz in water), the clear liquid produced between outputs (the channel's area less the
particles' bulk volume) against PNK's rate S = v0 [b cos theta + (y_top - y_bed) sin theta] from the
suspension's extent at the same outputs (cases/inclined_settling.py): the ratio over the first
output, and its mean and range over the outputs after --settle seconds (the channel's first
overturning, when its level top turns horizontal, left out), and the clear volume produced by the
end against that of the upright channel on the same grid.
"""
from __future__ import annotations

import argparse
import tempfile
import time

import twophase  # noqa: F401  (first, before numpy: its one-thread OpenBLAS default)
import numpy as np

from cases import inclined_settling as inc
from cases.runner import case_module, run_case


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--angle", type=float, nargs="+", default=[0.0, 30.0, 45.0], help="tilts from the vertical (deg)")
    ap.add_argument("--dx", type=float, nargs="+", default=[0.0002, 0.0001], help="grid spacings (m)")
    ap.add_argument("--end-time", type=float, default=10.0, help="simulated time per run (s)")
    ap.add_argument("--settle", type=float, default=2.0, help="time left out of the mean (s)")
    ap.add_argument("--every", type=float, default=0.5, help="time between outputs (s)")
    ap.add_argument("--set", nargs="*", default=[], help="further case settings name=value")
    a = ap.parse_args()
    extra = dict(kv.split("=", 1) for kv in a.set)
    print(f"{'angle':>5} {'dx':>7} {'wall':>7} {'steps':>6} {'unconv':>6}  {'first':>6}  "
          f"{'mean (min-max) after settle':>28}  clear volume at the end vs upright")
    upright = {}
    for angle in a.angle:
        for dx in a.dx:
            t0 = time.perf_counter()
            r = run_case(case_module("inclined-settling"),
                         {"dx": dx, "headspace": 3 * dx, "angle": angle, "end_time": a.end_time,
                          "outputs": int(round(a.end_time / a.every)), **extra},
                         out=tempfile.mkdtemp(), progress=False, plot=False)
            wall = time.perf_counter() - t0
            s = r.series
            tm, rate = inc.measured_rate(r)
            pnk = 0.5 * (np.asarray(s["clear_rate_pnk"])[1:] + np.asarray(s["clear_rate_pnk"])[:-1])
            ratio = rate / pnk
            late = ratio[tm > a.settle]
            v = float(s["clear_volume"][-1] - s["clear_volume"][0])
            if angle == 0.0:
                upright[dx] = v
            vs = f"{v / upright[dx]:.2f}" if dx in upright else "-"
            print(f"{angle:5.0f} {dx:7.5f} {wall:6.1f}s {int(s['step'][-1]):6d} {int(s['unconverged_steps'][-1]):6d}  "
                  f"{ratio[0]:6.3f}  {late.mean():10.3f} ({late.min():.3f}-{late.max():.3f})          {vs}", flush=True)


if __name__ == "__main__":
    main()
