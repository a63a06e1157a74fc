"""Benchmark: the passive-earth-pressure case at the report's resolution (dx = 0.02 m) to S/H = 0.1.

    python tests/benchmarks/bench_passive_earth.py [--dx 0.02] [--dt 0] [--wall-speed 0.05]

Prints wall time, steps, particles, particle-steps per second, ALG2 iterations and the steady Kp.
--dt 0 uses the adaptive CFL step; --dt 1e-4 is the report's step.
"""
from __future__ import annotations

import argparse
import time

import twophase  # noqa: F401  (first, before numpy: its one-thread OpenBLAS default)
import numpy as np

from cases import passive_earth_pressure as pep
from cases.runner import run_case


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dx", default="0.02")
    ap.add_argument("--dt", default="0")
    ap.add_argument("--wall-speed", default="0.05")
    ap.add_argument("--out", default="runs/bench-passive")
    a = ap.parse_args()
    t0 = time.perf_counter()
    res = run_case(pep, {"dx": a.dx, "dt": a.dt, "wall_speed": a.wall_speed, "outputs": 10}, out=a.out,
                   progress=True, plot=False)
    wall = time.perf_counter() - t0
    steps = int(res.attrs.get("steps", 0))
    n_p = int(res.series["particles"][-1])
    its = res.series["solver_iterations"]
    print(f"dx = {a.dx} m, dt = {a.dt or 'CFL'} s, wall speed {a.wall_speed} m/s")
    print(f"wall time {wall:.1f} s, {steps} steps, {n_p} particles, {n_p * steps / wall:.3g} particle-steps/s, "
          f"{wall / max(steps, 1):.3f} s/step")
    print(f"ALG2 iterations at the outputs: mean {np.mean(its[1:]):.0f}, max {np.max(its):.0f}")
    print(f"steady Kp {pep.steady_kp(res):.3f} (Rankine {pep.rankine_kp(31.0):.3f})")


if __name__ == "__main__":
    main()
