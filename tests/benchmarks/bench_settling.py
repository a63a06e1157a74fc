"""Benchmark: the tailings-settling column, 0.06 m at 0.5 mm cells, 1800 s of settling and
consolidation (the coupled mode's cost: wall time, steps, iterations per step of the frictional
solve and of the mixture's pressure solve).

    python tests/benchmarks/bench_settling.py [--dx 0.0005] [--end-time 1800]
"""
from __future__ import annotations

import argparse
import platform
import tempfile
import time

import numpy as np

from cases.runner import case_module, run_case


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dx", type=float, default=0.0005)
    ap.add_argument("--end-time", type=float, default=1800.0)
    a = ap.parse_args()
    t0 = time.perf_counter()
    r = run_case(case_module("tailings-settling"), {"dx": a.dx, "end_time": a.end_time}, out=tempfile.mkdtemp(),
                 progress=False, plot=False)
    wall = time.perf_counter() - t0
    s = r.series
    steps = int(s["step"][-1])
    print(f"machine: {platform.processor() or platform.machine()}, {platform.python_version()}")
    print(f"dx = {a.dx:g} m, {r.grid.nx} x {r.grid.ny} cells, {int(s['particles'][-1])} particles, "
          f"{a.end_time:g} s simulated")
    print(f"wall {wall:.1f} s, {steps} steps ({wall / steps * 1e3:.1f} ms a step), "
          f"{int(s['unconverged_steps'][-1])} unconverged; frictional solve iterations a step: mean "
          f"{s['solver_iterations_total'][-1] / steps:.1f}, largest {np.max(s['solver_iterations']):.0f}; "
          f"pressure iterations at the outputs: mean {np.mean(s['pressure_iterations']):.1f}")


if __name__ == "__main__":
    main()
