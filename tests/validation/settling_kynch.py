"""The settling column's suspension against Kynch's batch-settling solution, over a series of nu0.

    python tests/validation/settling_kynch.py --nu0 0.05 0.1 0.2 0.3 --dx 0.001 [--set c_prime=5]
    python tests/validation/settling_kynch.py --nu0 0.05 0.1 --dx 0.002 0.001 --set headspace=0.004 width=0.006
    python tests/validation/settling_kynch.py --nu0 0.38 --set nu_min=0.6 deposit_packing=0.601 c_prime=5 --dx 0.001

For each run of `tailings-settling` (Richardson-Zaki drag), against coupling/kynch.py for the bed
at nu_min (the first two commands: one shock onto the bed for every nu0, the second on two grids;
the third: a bed that carries stress only from 0.6, where nu0 = 0.38 settles as a rarefaction fan
followed by a shock):

- the interface speed (the straight part of the top of the suspension) against u_t (1 - nu0)^n;
- each wave of the bottom Riemann problem, followed by a level of the packing: for a shock its
  middle packing, for a fan the packings a quarter and three quarters through it; the height of
  that level in the row-mean mass fraction at each output against Kynch's (xi t, from the
  self-similar solution), and its rising speed (a straight line through the outputs while the
  wave is clear of the floor's first two cells and of the top shock) against Kynch's.
"""
from __future__ import annotations

import argparse
import tempfile
import time

import twophase  # noqa: F401  (first, before numpy: its one-thread OpenBLAS default)
import numpy as np

from cases.runner import case_module, run_case
from cases.tailings_settling import terminal_speed
from coupling import kynch
from settling_column import interface_fall_speed


def level_height(z, profile, level):
    """The highest height (m) at which the profile, read from the top down, first reaches level
    (linear between cell centres); 0 if it never does."""
    above = np.nonzero(profile >= level)[0]
    if not above.size:
        return 0.0
    k = above[-1]
    if k + 1 >= len(z):
        return float(z[k])
    a, b = profile[k], profile[k + 1]
    return float(z[k] + (a - level) / (a - b) * (z[k + 1] - z[k]))


def straight_speed(t, h, keep):
    """The slope (m/s) of h against t over the outputs keep (NaN with fewer than three)."""
    return float(np.polyfit(t[keep], h[keep], 1)[0]) if keep.sum() >= 3 else float("nan")


def wave_levels(sol):
    """(name, packing, Kynch's rising speed (m/s)) of the levels followed in each wave."""
    out = []
    for w in sol.waves:
        if w.kind == "shock":
            out.append((f"shock {w.upper:.3f}->{w.lower:.3f}", 0.5 * (w.upper + w.lower), w.speed))
        else:
            for q in (0.25, 0.75):
                nu = w.upper + q * (w.lower - w.upper)
                xi = -float(kynch.flux_slope(nu, sol.u_t, sol.n))  # z/t of that packing in the fan
                out.append((f"fan {w.upper:.3f}->{w.lower:.3f} at {nu:.3f}", nu, xi))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--nu0", type=float, nargs="+", default=[0.05, 0.1, 0.2, 0.3], help="initial solids fractions")
    ap.add_argument("--dx", type=float, nargs="+", default=[0.001], help="grid spacings (m)")
    ap.add_argument("--end-time", type=float, default=600.0, help="simulated time per run (s)")
    ap.add_argument("--set", nargs="*", default=[], help="further case settings name=value")
    a = ap.parse_args()
    extra = dict(kv.split("=", 1) for kv in a.set)
    print(f"{'nu0':>5} {'dx':>7} {'wall':>7} {'steps':>6} {'unconv':>6}  {'interface/Kynch':>15}  waves (speed vs Kynch)")
    for nu0 in a.nu0:
        for dx in a.dx:
            t0 = time.perf_counter()
            r = run_case(case_module("tailings-settling"),
                         {"dx": dx, "nu0": nu0, "end_time": a.end_time, "outputs": 120, **extra},
                         out=tempfile.mkdtemp(), progress=False, plot=False)
            wall = time.perf_counter() - t0
            s, st, g = r.series, r.settings, r.grid
            t = np.asarray(s["time"])
            H0 = g.length_y - st["headspace"]
            top_speed = float(s["interface_speed_kynch"][-1])
            speed = interface_fall_speed(t, np.asarray(s["interface_height"]), H0, top_speed)
            sol = kynch.bed_riemann(nu0, st["nu_min"], terminal_speed(st), st["rz_exponent"])
            history = r.fields("mass_fraction")
            tf, rows = np.asarray(history.times), np.asarray(history.data).mean(axis=1)
            z = g.y_centres
            texts = []
            for name, level, xi in wave_levels(sol):
                h = np.array([level_height(z, rows[k], level) for k in range(len(tf))])
                clear = (h > 2 * dx) & (xi * tf < (H0 - top_speed * tf) - 3 * dx) & (tf > 0)
                v = straight_speed(tf, h, clear)
                texts.append(f"{name}: {v:.3e} vs {xi:.3e} m/s ({v / xi - 1:+.1%})")
            print(f"{nu0:5.2f} {dx:7.4f} {wall:6.1f}s {int(s['step'][-1]):6d} {int(s['unconverged_steps'][-1]):6d}  "
                  f"{speed / top_speed - 1:+14.2%}   {sol.case}: " + "; ".join(texts), flush=True)


if __name__ == "__main__":
    main()
