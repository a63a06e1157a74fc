"""Benchmark: the bin-flow case (0.5 m bin, 0.1 m slot, fill 1 m) at dx = 0.01 m.

    python tests/benchmarks/bench_bin_flow.py [--dx 0.01] [--end-time 3.5] [--n 5] [--model critical-state]
    python tests/benchmarks/bench_bin_flow.py --restart runs/bench-bin/bin-flow.h5   # continue an interrupted run

Prints wall time, steps, particles, particle-steps per second, ALG2 iterations and the discharge at
the end. When --end-time is shorter than 3.5 s it also prints the wall time extrapolated to 3.5 s
at the measured seconds per simulated second of the flowing part (from the second output on).

A long run (dx 0.01 m takes hours on a laptop) can be continued from its last checkpoint with
--restart; each leg's wall time is appended to ``bench-legs.json`` beside the run file and the
figures printed at the end are summed over all legs.
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import twophase  # noqa: F401  (first, before numpy: its one-thread OpenBLAS default)
import numpy as np

from cases import bin_flow as bf
from cases.runner import run_case


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dx", default="0.01")
    ap.add_argument("--end-time", default="3.5")
    ap.add_argument("--n", default="5")
    ap.add_argument("--model", default="critical-state")
    ap.add_argument("--outputs", default="10")
    ap.add_argument("--out", default="runs/bench-bin")
    ap.add_argument("--restart", default=None, help="continue this run file from its last checkpoint")
    a = ap.parse_args()
    if a.restart:
        ledger = Path(a.restart).parent / "bench-legs.json"
        legs = json.loads(ledger.read_text()) if ledger.exists() else []
        if not legs:
            print("warning: no bench-legs.json beside the run file; earlier legs' wall time is unknown")
        elif "wall_s" not in legs[-1]:  # the last leg was interrupted: count it up to its last checkpoint
            legs[-1]["wall_s"] = Path(a.restart).stat().st_mtime - legs[-1]["started"]
            legs[-1]["interrupted"] = True
    else:
        ledger = Path(a.out) / "bench-legs.json"
        ledger.parent.mkdir(parents=True, exist_ok=True)
        legs = []
    legs.append({"started": time.time()})
    ledger.write_text(json.dumps(legs))
    t0 = time.perf_counter()
    if a.restart:
        res = run_case(bf, out=Path(a.restart).parent, progress=True, restart=a.restart, plot=False)
        st = res.settings
        a.dx, a.end_time, a.n, a.model = st["dx"], st["end_time"], st["n"], st["model"]
    else:
        res = run_case(bf, {"dx": a.dx, "end_time": a.end_time, "n": a.n, "model": a.model, "outputs": a.outputs},
                       out=a.out, progress=True, plot=False)
    legs[-1].update(wall_s=time.perf_counter() - t0, end_step=int(res.attrs.get("steps", 0)))
    ledger.write_text(json.dumps(legs))
    wall = sum(leg["wall_s"] for leg in legs)
    print(f"{len(legs)} leg(s): " + ", ".join(f"{leg['wall_s']:.0f} s" + (" (to its last checkpoint)"
                                               if leg.get("interrupted") else "") for leg in legs))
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
