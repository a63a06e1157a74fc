"""Benchmark: the fluid step -- throughput, the pressure solve's share, and what reusing the AMG
hierarchy saves; plus the Taylor-Green convergence from 32^2 to 128^2.

    python tests/benchmarks/bench_fluid_flow.py [n] [steps]

1. Lid-driven cavity at Re = 1000 on n^2 cells (default 256), started from a developed state: cell
   steps per second of FluidModel.advance (two projected SSP-RK2 stages) and the fraction of the
   time spent in the pressure projection.
2. The same steps with the hierarchy rebuilt before every step (what a changing beta costs): the
   time per step saved by reuse.
3. Taylor-Green, Re = 100, t = 1 s at 32, 64, 128 cells per side: rms velocity error and order.
"""
import math
import sys
import time

import twophase  # noqa: F401  (first, before numpy: its one-thread OpenBLAS default)
import numpy as np

import cases.lid_driven_cavity as cavity
import cases.taylor_green as taylor_green
from cases.settings import resolve
import fluid.model


def timed_steps(model, steps, rebuild=False):
    """Wall time per step and the part of it inside the projection (best of three blocks)."""
    projection_time = [0.0]
    original = fluid.model.project

    def timed_project(*args, **kwargs):
        start = time.perf_counter()
        out = original(*args, **kwargs)
        projection_time[0] += time.perf_counter() - start
        return out

    fluid.model.project = timed_project
    try:
        per_step, share = np.inf, 0.0
        for _ in range(3):
            projection_time[0] = 0.0
            start = time.perf_counter()
            for _ in range(steps):
                if rebuild:
                    model.pressure_solver.rebuild()
                model.advance(model.stable_dt())
            elapsed = (time.perf_counter() - start) / steps
            if elapsed < per_step:
                per_step, share = elapsed, projection_time[0] / steps / elapsed
    finally:
        fluid.model.project = original
    return per_step, share


def throughput(n, steps):
    scene, model = cavity.build(resolve(cavity.SETTINGS, {"n_cells": n, "reynolds": 1000.0}))
    for _ in range(20):                                  # compile, and let the lid start the flow
        model.advance(model.stable_dt())
    cells = n * n
    per_step, share = timed_steps(model, steps)
    setup = np.inf
    for _ in range(3):
        start = time.perf_counter()
        model.pressure_solver.rebuild()
        setup = min(setup, time.perf_counter() - start)
    its = model.pressure_iterations
    print(f"cavity {n}^2, Re 1000: {per_step * 1e3:.1f} ms/step = {cells / per_step / 1e6:.3f} M cell-steps/s; "
          f"pressure projection {100 * share:.0f}% of the step ({its} CG iterations in the last step's 2 solves)")
    per_step_rebuild, share_rebuild = timed_steps(model, steps, rebuild=True)
    print(f"  rebuilding the hierarchy every step: {per_step_rebuild * 1e3:.1f} ms/step "
          f"(setup alone {setup * 1e3:.1f} ms); reuse saves {(per_step_rebuild - per_step) * 1e3:.1f} ms/step "
          f"= {100 * (1 - per_step / per_step_rebuild):.0f}%")


def convergence():
    errors = []
    for n in (32, 64, 128):
        values = resolve(taylor_green.SETTINGS, {"n_cells": n})
        scene, model = taylor_green.build(values)
        start = time.perf_counter()
        while model.time < 1.0 - 1e-12:
            model.advance(min(model.stable_dt(), 1.0 - model.time))
        errors.append(taylor_green.extra_series(model, values)["velocity_error"])
        order = "" if len(errors) < 2 else f", order {math.log2(errors[-2] / errors[-1]):.2f}"
        print(f"taylor-green {n}^2, Re 100, t = 1 s: {model.steps} steps, rms velocity error "
              f"{errors[-1]:.3e}{order} ({time.perf_counter() - start:.1f} s)")


if __name__ == "__main__":
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 256
    steps = int(sys.argv[2]) if len(sys.argv) > 2 else 10
    throughput(n, steps)
    convergence()
