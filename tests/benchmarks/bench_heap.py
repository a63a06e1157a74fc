"""Benchmark: a pour of the heap case (defaults: dx = 0.025 m, 1.2 s of feed and 1 s of settling).

    python tests/benchmarks/bench_heap.py [--dx 0.025] [--phi 30] [--out runs/bench-heap]

Prints wall time, steps, particles at the end, particle-steps per second (the sum over the steps of
the particles present, over the wall time), ALG2 iterations, and the final slope and speed.
"""
from __future__ import annotations

import argparse
import time

import twophase  # noqa: F401  (first, before numpy: its one-thread OpenBLAS default)
import numpy as np

from cases import heap
from cases.runner import case_series, resolve_settings
from twophase.simulation import Simulation


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dx", default="0.025")
    ap.add_argument("--phi", default="30")
    ap.add_argument("--out", default="runs/bench-heap")
    a = ap.parse_args()
    s = resolve_settings(heap, {"dx": a.dx, "phi": a.phi, "outputs": 10})
    scene, model = heap.build(s)
    counts = []
    advance = model.advance

    def counted(dt):  # count the particles each step moves
        counts.append(model.particles.count)
        advance(dt)

    model.advance = counted
    t0 = time.perf_counter()
    res = Simulation(scene, model, writer=f"{a.out}/heap.h5", progress=False, extra_series=case_series(heap, s)).run()
    wall = time.perf_counter() - t0
    ser = res.series
    print(f"pour, dx = {a.dx} m, phi = {a.phi} deg, {scene.grid().nx} x {scene.grid().ny} cells, "
          f"t = {ser['time'][-1]:.3g} s")
    print(f"wall time {wall:.1f} s, {len(counts)} steps, {model.particles.count} particles at the end, "
          f"{sum(counts) / wall:.3g} particle-steps/s, {wall / max(len(counts), 1):.3f} s/step")
    its = ser["solver_iterations"]
    print(f"ALG2 iterations at the outputs: mean {np.mean(its[1:]):.0f}, max {np.max(its):.0f}")
    print(f"final slope {ser['slope_angle'][-1]:.1f} deg, max speed {ser['max_speed'][-1]:.2e} m/s, "
          f"fed {ser['fed_mass'][-1]:.3g} kg/m")


if __name__ == "__main__":
    main()
