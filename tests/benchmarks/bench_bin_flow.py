"""Benchmark: the bin-flow case (0.5 m bin, 0.1 m slot, fill 1 m) at dx = 0.01 m.

    python tests/benchmarks/bench_bin_flow.py [--dx 0.01] [--end-time 3.5] [--n 5] [--model srivastava-sundaresan]

Prints wall time, steps, particles, particle-steps per second, ALG2 iterations and the discharge at
the end. When --end-time is shorter than 3.5 s it also prints the wall time extrapolated to 3.5 s
at the measured seconds per simulated second of the flowing part (from the second output on).
"""
from __future__ import annotations

import argparse
import time

import twophase  # noqa: F401  (first, before numpy: its one-thread OpenBLAS default)
import numpy as np

from cases import bin_flow as bf
from cases.runner import run_case


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dx", default="0.01")
    ap.add_argument("--end-time", default="3.5")
    ap.add_argument("--n", default="5")
    ap.add_argument("--model", default="srivastava-sundaresan")
    ap.add_argument("--outputs", default="10")
    ap.add_argument("--out", default="runs/bench-bin")
    a = ap.parse_args()
    t0 = time.perf_counter()
    res = run_case(bf, {"dx": a.dx, "end_time": a.end_time, "n": a.n, "model": a.model, "outputs": a.outputs},
                   out=a.out, progress=True, plot=False)
    wall = time.perf_counter() - t0
    s = res.series
    steps = int(res.attrs.get("steps", 0))
    psteps = float(np.sum(np.diff(s["step"]) * s["particles"][1:]))  # particles x steps, per output interval
    its = s["solver_iterations"]
    print(f"dx = {a.dx} m, {a.model}, n = {a.n}, t = 0..{a.end_time} s")
    print(f"wall time {wall:.1f} s, {steps} steps, {int(s['particles'][0])} -> {int(s['particles'][-1])} particles, "
          f"{psteps / wall:.3g} particle-steps/s, {wall / max(steps, 1):.3f} s/step")
    print(f"ALG2 iterations at the outputs: mean {np.mean(its[1:]):.0f}, max {np.max(its):.0f}")
    print(f"discharged {s['discharged_mass'][-1]:.2f} kg/m, rate at the end {s['discharge_rate'][-1]:.2f} kg/s/m, "
          f"aperture velocity {s['aperture_velocity'][-1]:.3f} m/s")
    if float(a.end_time) < 3.5:
        t_sim = float(a.end_time)
        print(f"extrapolated wall time to 3.5 s at {wall / t_sim:.1f} wall s per simulated s: {wall * 3.5 / t_sim:.0f} s "
              "(a lower bound once the flow, and with it the CFL step count, grows)")


if __name__ == "__main__":
    main()
