"""Benchmark: the pressure equation on a 512^2 grid, solved to a relative residual of 1e-10.

    python tests/benchmarks/bench_fluid_poisson.py [n]

For constant and variable beta, all-Neumann (singular) and Dirichlet sides, and Ruge-Stueben vs
smoothed-aggregation hierarchies: the setup time (assembly + hierarchy), the solve time and the
CG iterations. Times are the best of three (the machine is shared).
"""
import sys
import time

import twophase  # noqa: F401  (first, before numpy: its one-thread OpenBLAS default)
import numpy as np

from fluid import PressureSolver
from twophase import StaggeredGrid


def best(f, repeat=3):
    out, t = None, np.inf
    for _ in range(repeat):
        start = time.perf_counter()
        out = f()
        t = min(t, time.perf_counter() - start)
    return out, t


def main(n=512):
    grid = StaggeredGrid(n, n, 1.0 / n)
    rng = np.random.default_rng(0)
    X, Y = grid.coordinates("cell")
    rhs = np.sin(3 * np.pi * X) * np.cos(2 * np.pi * Y) + 0.1 * rng.standard_normal(X.shape)
    smooth = lambda x, y: 1.0 + 0.9 * np.sin(2 * np.pi * x) * np.cos(3 * np.pi * y)
    cases = {
        "constant beta, all Neumann": (np.ones(grid.shape("u")), np.ones(grid.shape("v")), "neumann"),
        "constant beta, Dirichlet": (np.ones(grid.shape("u")), np.ones(grid.shape("v")), "dirichlet"),
        "beta 0.1..1.9 smooth, all Neumann": (smooth(*grid.coordinates("u")), smooth(*grid.coordinates("v")), "neumann"),
    }
    print(f"{n}^2 = {n * n} unknowns, rtol 1e-10, best of 3")
    print(f"{'problem':36s} {'amg':21s} {'setup s':>8s} {'solve s':>8s} {'iters':>5s} {'rel. residual':>13s} {'us/unknown':>10s}")
    for name, (bu, bv, kind) in cases.items():
        for amg in ("ruge-stuben", "smoothed-aggregation"):
            bc = {s: kind for s in ("left", "right", "bottom", "top")}
            solver, t_setup = best(lambda: PressureSolver(grid, bu, bv, bc, amg=amg))
            p, t_solve = best(lambda: solver.solve(rhs, rtol=1e-10))
            print(f"{name:36s} {amg:21s} {t_setup:8.3f} {t_solve:8.3f} {solver.last_iterations:5d} "
                  f"{solver.last_residual:13.2e} {(t_setup + t_solve) / (n * n) * 1e6:10.2f}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 512)
