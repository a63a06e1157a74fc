"""Is Kp converged in the time step? Passive earth pressure at a sequence of steps — a validation run.

    python tests/validation/passive_earth_dt.py [--dx 0.04] [--models n5,critical-state]
                                                [--divisors 1,4,16] [--dts 1e-4] [--out runs/passive-dt]
                                                [--set tol=1e-6 ...]

For each model the case runs at the CFL step (dt = 0, the adaptive step: |v| dt + |g| dt^2 <= cfl dx,
cut to land on each 0.05 s output: 40 steps, 0.025 s on average) and at fixed steps CFL/d for each
divisor d, plus any --dts given. The case is quasi-static and rate independent, so Kp(S/H) must not
depend on dt. Prints, per run: steps, wall time, mean and largest solver iterations, unconverged steps, the mean Kp over
S/H 0.05-0.1 and over 0.02-0.1, and the largest difference of the run's Kp(S/H) from the smallest
step's over S/H 0.02-0.1; then the dt -> 0 limit estimated from the two smallest steps (first-order
extrapolation). Draws kp_dt.png: Kp(S/H) for every step, one panel per model.
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

import twophase  # noqa: F401  (first, before numpy: its one-thread OpenBLAS default)
from cases import passive_earth_pressure as pep
from cases.runner import run_case

MODELS = {"n5": {}, "critical-state": {"model": "critical-state"}}
CFL_DT = 0.025  # the mean adaptive step of the case (s): two steps per 0.05 s output


def kp_curve(res):
    s, kp = res.series["S_over_H"], res.series["Kp"]
    return s[1:], kp[1:]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dx", default="0.04")
    ap.add_argument("--models", default="n5,critical-state")
    ap.add_argument("--divisors", default="1,4,16", help="steps CFL/d; d = 1 is the adaptive step itself")
    ap.add_argument("--dts", default="", help="more fixed steps (s), comma separated")
    ap.add_argument("--out", default="runs/passive-dt")
    ap.add_argument("--set", action="append", default=[], help="a case setting k=v for every run")
    args = ap.parse_args()
    common = dict(kv.split("=", 1) for kv in args.set)
    tag = "".join(f"_{k}{v}" for k, v in common.items())
    out = Path(args.out)
    steps = [(0.0 if float(d) == 1 else CFL_DT / float(d)) for d in args.divisors.split(",")]
    steps += [float(x) for x in args.dts.split(",") if x]
    curves = {}
    print(f"{'model':15s} {'dt (s)':>9s} {'steps':>6s} {'wall s':>7s} {'mean it':>8s} {'max it':>7s} {'unconv':>6s} "
          f"{'Kp .05-.1':>10s} {'Kp .02-.1':>10s}")
    for name in args.models.split(","):
        for dt in steps:
            settings = {"dx": args.dx, "dt": str(dt), "outputs": "20", **MODELS[name], **common}
            t0 = time.perf_counter()
            res = run_case(pep, settings, out=out / f"{name}_dx{args.dx}_dt{dt:g}{tag}", progress=False, plot=False)
            wall = time.perf_counter() - t0
            s, kp = kp_curve(res)
            curves[(name, dt)] = (s, kp)
            it = res.series["solver_iterations"][1:]
            n_steps = int(res.attrs.get("steps", 0))
            print(f"{name:15s} {dt if dt else CFL_DT:9.3g} {n_steps:6d} {wall:7.1f} {it.mean():8.0f} {it.max():7.0f} "
                  f"{int(res.series['unconverged_steps'][-1]):6d} {pep.band_mean_kp(s, kp, 0.05):10.4f} "
                  f"{pep.band_mean_kp(s, kp, 0.02):10.4f}", flush=True)
        ordered = sorted(steps, key=lambda d: -(d if d else CFL_DT))
        s_ref, kp_ref = curves[(name, ordered[-1])]
        for dt in ordered[:-1]:
            s, kp = curves[(name, dt)]
            m = s >= 0.02 - 1e-9
            dev = np.abs(kp[m] / kp_ref[m] - 1.0).max()
            print(f"{name:15s} dt {dt if dt else CFL_DT:.3g}: largest |Kp/Kp(dt = {ordered[-1]:.3g}) - 1| over "
                  f"S/H 0.02-0.1 = {100 * dev:.2f} %")
        if len(ordered) >= 2:
            (h1, h2) = [(d if d else CFL_DT) for d in ordered[-2:]]
            k1, k2 = (pep.band_mean_kp(*curves[(name, d)], 0.02) for d in ordered[-2:])
            limit = k2 + (k2 - k1) * h2 / (h1 - h2)
            k_cfl = pep.band_mean_kp(*curves[(name, ordered[0])], 0.02)
            print(f"{name:15s} dt -> 0 limit of mean Kp over S/H 0.02-0.1 (first order from the two smallest "
                  f"steps): {limit:.4f}; the CFL step is {100 * (k_cfl / limit - 1):+.2f} % from it")
    draw(curves, args.models.split(","), steps, out / f"kp_dt_dx{args.dx}{tag}.png")


def draw(curves, models, steps, path):
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(models), figsize=(5.5 * len(models), 4), squeeze=False)
    for ax, name in zip(axes[0], models):
        for dt in steps:
            s, kp = curves[(name, dt)]
            ax.plot(s, kp, ".-", label=f"dt = {dt:.3g} s" if dt else f"CFL ({CFL_DT} s)")
        ax.axhline(pep.rankine_kp(31.0), color="k", lw=0.8, ls="--", label="Rankine")
        ax.set_xlabel("S/H")
        ax.set_ylabel("Kp")
        ax.set_title(name)
        ax.legend(fontsize=8)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
