"""Bin discharge, present model against the critical-state model (report section 4, Figs. 8-10) —
a validation run, not a test.

    python tests/validation/bin_models.py [--dx 0.02] [--n 5] [--end-time 3.5] [--out runs/bin-models]

Runs the bin-flow case (0.5 m bin, 0.1 m slot, phi = 20 deg) with the Srivastava-Sundaresan model at
the given n (repeat --n for several) and with the critical-state model, draws the mean aperture
velocity of all of them on one figure (Fig. 10: aperture_velocity_models.png) and prints, for each,
the discharge rate and the aperture velocity at the end and averaged over the run, the stagnant-corner
ratios at the end, and the relative differences from the critical-state run (over the common time
span, if a run stopped early: what it wrote is read back). --reuse reads finished runs again.
"""
from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import twophase  # noqa: F401  (first, before numpy: its one-thread OpenBLAS default)
import numpy as np

from cases import bin_flow as bf
from cases.bin_flow_figures import compare_aperture_velocity
from cases.runner import run_case
from cases.settings import resolve
from twophase.results import Result


def _row(label, res, wall):
    s = res.series
    print(f"{label:18s} {s['discharge_rate'][-1]:8.2f} {np.mean(s['discharge_rate'][1:]):8.2f} "
          f"{s['aperture_velocity'][-1]:9.4f} {np.mean(s['aperture_velocity'][1:]):9.4f} "
          f"{s['corner_speed_ratio'][-1]:10.4f} {s['corner_mean_speed_ratio'][-1]:11.4f} "
          f"{s['discharged_mass'][-1]:10.2f} {wall:7.1f}  t_end {s['time'][-1]:.3f} s", flush=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dx", default="0.02")
    ap.add_argument("--n", action="append", default=None, help="SS exponent(s); default 5")
    ap.add_argument("--end-time", default="3.5")
    ap.add_argument("--fill-height", default="1.0")
    ap.add_argument("--out", default="runs/bin-models")
    ap.add_argument("--reuse", action="store_true", help="read a finished run with the same settings instead of rerunning")
    a = ap.parse_args()
    out = Path(a.out)
    runs = {f"SS n={n}": {"model": "srivastava-sundaresan", "n": n} for n in (a.n or ["5"])}
    runs["critical-state"] = {"model": "critical-state"}
    results = {}
    print(f"{'run':18s} {'W end':>8s} {'W mean':>8s} {'v_ap end':>9s} {'v_ap mean':>9s} {'corner max':>10s} "
          f"{'corner mean':>11s} {'discharged':>10s} {'wall s':>7s}  (W kg/s per m, v m/s)")
    for label, kw in runs.items():
        settings = {"dx": a.dx, "end_time": a.end_time, "fill_height": a.fill_height, **kw}
        t0 = time.perf_counter()
        folder = out / label.replace(" ", "").replace("=", "")
        if a.reuse and (folder / f"{bf.NAME}.h5").exists():
            old = Result.open(folder / f"{bf.NAME}.h5")
            if old.status == "finished" and old.settings == resolve(bf.SETTINGS, settings):
                results[label] = res = old
                _row(label, res, math.nan)
                continue
        try:
            res = run_case(bf, settings, out=folder, progress=False)
        except Exception as err:  # a run that stops is reported with what it wrote, the study goes on
            print(f"{label:18s} stopped: {str(err).splitlines()[0][:400]}")
            try:
                res = Result.open(folder / f"{bf.NAME}.h5")
            except Exception:
                continue
            bf.plot(res, folder)
            results[label] = res
            _row(label, res, time.perf_counter() - t0)
            continue
        results[label] = res
        _row(label, res, time.perf_counter() - t0)
    if "critical-state" in results:
        c = results["critical-state"].series
        for label, res in results.items():
            if label == "critical-state":
                continue
            s = res.series
            k = min(len(s["time"]), len(c["time"]))
            dw = np.mean(s["discharge_rate"][1:k]) / max(np.mean(c["discharge_rate"][1:k]), 1e-300) - 1
            dv = np.mean(s["aperture_velocity"][1:k]) / max(np.mean(c["aperture_velocity"][1:k]), 1e-300) - 1
            print(f"{label} vs critical-state, means over 0..{s['time'][k - 1]:.2f} s: rate {100 * dw:+.1f} %, "
                  f"aperture velocity {100 * dv:+.1f} %")
    if results:
        out.mkdir(parents=True, exist_ok=True)
        print("wrote", compare_aperture_velocity(list(results.values()), list(results), out / "aperture_velocity_models.png"))


if __name__ == "__main__":
    main()
