"""Benchmark: the passive-earth-pressure case at the report's resolution (dx = 0.02 m) to S/H = 0.1.

    python tests/benchmarks/bench_passive_earth.py [--dx 0.02] [--dt 0] [--wall-speed 0.05]
                                                   [--solvers alg2,newton] [--tols 1e-4]
                                                   [--model srivastava-sundaresan]

For each solver and tolerance, in one run: wall time, steps, particles, particle-steps per second,
time per step, iterations per step (ALG2 iterations or Newton steps; the mean over the steps and
the largest), unconverged steps and Kp: the mean over S/H 0.02-0.1 and over the second half of the
run, S/H 0.05-0.1. --dt 0 uses the adaptive
CFL step; --dt 1e-4 is the report's step.
"""
from __future__ import annotations

import argparse
import itertools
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
    ap.add_argument("--solvers", default="alg2,newton")
    ap.add_argument("--tols", default="1e-4")
    ap.add_argument("--model", default="srivastava-sundaresan")
    ap.add_argument("--out", default="runs/bench-passive")
    a = ap.parse_args()
    print(f"{a.model}, dx = {a.dx} m, dt = {a.dt if float(a.dt) else 'CFL'} s, wall speed {a.wall_speed} m/s")
    print(f"{'solver':7s} {'tol':>6s} {'wall s':>7s} {'steps':>6s} {'particles':>9s} {'p-steps/s':>10s} {'s/step':>7s} "
          f"{'mean it':>8s} {'max it':>7s} {'unconv':>6s} {'Kp.02-.1':>8s} {'Kp.05-.1':>8s}")
    for solver, tol in itertools.product(a.solvers.split(","), a.tols.split(",")):
        t0 = time.perf_counter()
        res = run_case(pep, {"dx": a.dx, "dt": a.dt, "wall_speed": a.wall_speed, "outputs": 10, "solver": solver,
                             "tol": tol, "model": a.model}, out=f"{a.out}/{solver}-{tol}", progress=False, plot=False)
        wall = time.perf_counter() - t0
        steps = int(res.attrs.get("steps", 0))
        n_p = int(res.series["particles"][-1])
        mean_it = res.series["solver_iterations_total"][-1] / max(steps, 1)
        print(f"{solver:7s} {tol:>6s} {wall:7.1f} {steps:6d} {n_p:9d} {n_p * steps / wall:10.3g} {wall / max(steps, 1):7.3f} "
              f"{mean_it:8.0f} {np.max(res.series['solver_iterations']):7.0f} {int(res.series['unconverged_steps'][-1]):6d} "
              f"{pep.band_mean_kp(res.series['S_over_H'], res.series['Kp'], 0.02):8.4f} "
              f"{pep.steady_kp(res):8.4f}", flush=True)
    print(f"(Rankine {pep.rankine_kp(31.0):.3f})")


if __name__ == "__main__":
    main()
