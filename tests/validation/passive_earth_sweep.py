"""Passive earth pressure parameter study (report Figs. 4 and 7) — a validation run, not a test.

    python tests/validation/passive_earth_sweep.py [--dx 0.04] [--out runs/passive-sweep] [--slow]

Runs the case for c' = 0.4, 0.5, 0.7 at n = 5 (Fig. 4), for n = 1.03, sqrt(3)/(2 sin phi), 2, 5 and
the critical-state model at c' = 0.5 (Fig. 7), the critical-state model with wall friction
delta = 19.2 deg, and at V = 0.2 m/s (with --slow also V = 0.0125 and 0.003125 m/s, factors 4
and 16 below the default 0.05: the rate-independence check; the slowest takes 361 steps); prints the steady Kp of each (mean over the second half
of the run) and Kp_overburden at the end with the wall time, and draws the overlays.
"""
from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import twophase  # noqa: F401  (first, before numpy: its one-thread OpenBLAS default)
from cases import passive_earth_pressure as pep
from cases.passive_earth_figures import compare_kp
from cases.runner import run_case


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dx", default="0.04")
    ap.add_argument("--out", default="runs/passive-sweep")
    ap.add_argument("--slow", action="store_true", help="add the V = 0.0125 m/s run (4x the steps)")
    args = ap.parse_args()
    out = Path(args.out)
    n_ss = math.sqrt(3) / (2 * math.sin(math.radians(31)))
    runs = {
        "c'=0.4": {"c_prime": 0.4}, "c'=0.5": {"c_prime": 0.5}, "c'=0.7": {"c_prime": 0.7},
        "n=1.03": {"n": 1.03}, f"n={n_ss:.3f}": {"n": n_ss}, "n=2": {"n": 2.0},
        "critical-state": {"model": "critical-state"},
        "critical-state, d=19.2": {"model": "critical-state", "wall_friction": 19.2},
        "c'=0.5, V=0.2 m/s": {"wall_speed": 0.2},
    }
    if args.slow:
        runs["c'=0.5, V=0.0125 m/s"] = {"wall_speed": 0.0125}
        runs["c'=0.5, V=0.003125 m/s"] = {"wall_speed": 0.003125}
    results = {}
    print(f"{'run':22s} {'steady Kp':>10s} {'Kp_ob end':>10s} {'max nu':>8s} {'p<p_c':>6s} {'p/p_c':>6s} "
          f"{'steps':>6s} {'wall s':>7s}")
    for label, kw in runs.items():
        settings = {"dx": args.dx, **{k: str(v) for k, v in kw.items()}}
        t0 = time.perf_counter()
        try:
            res = run_case(pep, settings, out=out / label.replace(" ", "").replace(",", "_").replace("'", "").replace("/", "per"),
                           progress=False, plot=False)
        except Exception as err:  # a run that stops is reported, the study goes on
            print(f"{label:22s} stopped: {str(err).splitlines()[0][:90]}")
            continue
        results[label] = res
        branch = pep.envelope_branch(res)  # cells within 0.6 m of the wall at the end
        print(f"{label:22s} {pep.steady_kp(res):10.3f} {res.series['Kp_overburden'][-1]:10.3f} "
              f"{res.series['max_nu'].max():8.4f} {branch['dilating_share']:6.2f} {branch['median_p_over_pc']:6.2f} "
              f"{int(res.attrs.get('steps', 0)):6d} {time.perf_counter() - t0:7.1f}", flush=True)
    print(f"Rankine (1 + sin phi)/(1 - sin phi) = {pep.rankine_kp(31.0):.3f}")
    fig4 = [k for k in ("c'=0.4", "c'=0.5", "c'=0.7") if k in results]
    fig7 = [k for k in ("n=1.03", f"n={n_ss:.3f}", "n=2", "c'=0.5", "critical-state") if k in results]
    if fig4:
        print("wrote", compare_kp([results[k] for k in fig4], fig4, out / "figure4_kp_cprime.png"))
    if fig7:
        print("wrote", compare_kp([results[k] for k in fig7], [k.replace("c'=0.5", "n=5") for k in fig7],
                                  out / "figure7_kp_n.png"))


if __name__ == "__main__":
    main()
