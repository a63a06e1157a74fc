"""Beverloo scaling of the bin discharge rate — a validation run, not a test.

    python tests/validation/bin_beverloo.py [--dx 0.02 | --cells 5] [--fill 1] [--n 2.5268]
                                            [--apertures 0.05,0.07,0.10,0.14] [--out runs/bin-beverloo]

For each aperture D the bin is 5 D wide and filled to --fill times its width (Beverloo's rate needs
a bin wider than ~2.5 D and a fill deeper than about the bin width). The grid is either one dx for
every D, or, with --cells N, dx = D / N for each D: every aperture resolved by the same N cells, so
the grid is not what varies with D (a fixed dx resolves D = 0.05 m by 2.5 cells at dx = 0.02, where
the slot arches, and the fixed-dx sweep at dx = 0.01 costs about 12 s per step). Each run goes
until about 70 % of the mass has left. Printed per run: the aperture as the grid resolves it (open faces x dx, which is what the
model sees; the cells across it), the mean rate W between 20 % and 60 % discharged (the
discharged mass over its time), the largest departure from W of the rates over each tenth of the
mass in that window (bin_flow.steady_rate) and of the per-output rates (bin_flow.spread_per_output),
and C_B = W / (rho_b g^1/2 D^3/2) with rho_b = rho_s nu0. Then the exponent of a least-squares fit
W ~ D^k over the resolved apertures, and the figure beverloo.png (log-log W against D, with slope 3/2).
--reuse reads finished runs with the same settings again (to add apertures to a sweep).

Why 3/2 (Beverloo, Leniger & van de Velde 1961, Chem. Eng. Sci. 15, 260): a rate-independent plastic
continuum under gravity in a wide bin has no length but D, so W = C rho_b g^1/2 D^3/2 in 2-D. Here
the model has one more length: C = c' rho_s g L with L = 1 m sets how far nu rises under the
overburden (rho_b g D / C is 0.05-0.15 over these D), a weak departure; the strong one is the grid:
D is resolved by 2.5-7 cells at dx = 0.02 m (hence --cells).
"""
from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import twophase  # noqa: F401  (first, before numpy: its one-thread OpenBLAS default)
import numpy as np

from cases import bin_flow as bf
from cases.runner import run_case
from cases.settings import resolve
from twophase.results import Result


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dx", default="0.02")
    ap.add_argument("--cells", type=int, default=0, help="if > 0: dx = D / cells for each aperture (overrides --dx)")
    ap.add_argument("--fill", type=float, default=1.0, help="fill height in bin widths (>= 1)")
    ap.add_argument("--n", default=str(math.sqrt(3) / (2 * math.sin(math.radians(20.0)))))
    ap.add_argument("--model", default="srivastava-sundaresan")
    ap.add_argument("--apertures", default="0.05,0.07,0.10,0.14")
    ap.add_argument("--out", default="runs/bin-beverloo")
    ap.add_argument("--reuse", action="store_true", help="read a finished run with the same settings instead of rerunning")
    a = ap.parse_args()
    out = Path(a.out)
    rows = []
    print(f"{'D m':>6s} {'D_grid m':>8s} {'cells':>5s} {'W kg/s/m':>9s} {'max dev':>8s} {'per out':>8s} {'C_B':>6s} {'steps':>6s} {'wall s':>7s}")
    for D in (float(v) for v in a.apertures.split(",")):
        dx = f"{D / a.cells:.6g}" if a.cells > 0 else a.dx
        settings = {"dx": dx, "n": a.n, "model": a.model, "aperture": D, "bin_width": 5 * D,
                    "fill_height": a.fill * 5 * D}
        s = resolve(bf.SETTINGS, settings)
        _, model = bf.build(s)
        d_grid = model.outflow.open_width()
        rho_b = s["density"] * s["nu0"]
        w_guess = rho_b * math.sqrt(9.81) * d_grid ** 1.5
        mass = model.initial_mass
        end = 0.7 * mass / (0.8 * w_guess) + 0.3  # about 70 % out if C_B ~ 1
        t0 = time.perf_counter()
        settings.update({"end_time": f"{end:.3f}", "outputs": 40})
        path = out / f"D{D:g}" / f"{bf.NAME}.h5"
        old = Result.open(path) if a.reuse and path.exists() else None
        note = ""
        if old is not None and old.status in ("finished", "blow-up") and old.settings == resolve(bf.SETTINGS, settings):
            res, note = old, ("" if old.status == "finished" else f"  (stopped at t = {old.times[-1]:.3g} s: {old.status})")
        else:
            try:
                res = run_case(bf, settings, out=path.parent, progress=False, plot=False)
            except Exception as err:  # a run that stops still counts if it wrote the 20-60 % window
                print(f"{D:6.3f} {d_grid:8.3f} {d_grid / s['dx']:5.0f} stopped: {str(err).splitlines()[0][:300]}")
                res = Result.open(path)
                note = f"  (stopped at t = {res.times[-1]:.3g} s)"
        W, dev = bf.steady_rate(res)
        spread = bf.spread_per_output(res)
        c_b = W / (rho_b * math.sqrt(9.81) * d_grid ** 1.5)
        rows.append((D, d_grid, W, dev))
        print(f"{D:6.3f} {d_grid:8.3f} {d_grid / s['dx']:5.0f} {W:9.2f} {dev:8.3f} {spread:8.3f} {c_b:6.3f} "
              f"{int(res.series['step'][-1]):6d} {time.perf_counter() - t0:7.1f}{note}", flush=True)
    ok = [(d, w) for _, d, w, _ in rows if np.isfinite(w)]
    if len(ok) >= 2:
        d, w = np.array(ok).T
        k, logc = np.polyfit(np.log(d), np.log(w), 1)
        print(f"fitted exponent of W against the resolved D: {k:.3f} (Beverloo 2-D: 1.5)")
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(5, 4))
        ax.loglog(d, w, "o", label="model (D as resolved)")
        dd = np.linspace(d.min() * 0.9, d.max() * 1.1, 20)
        ax.loglog(dd, np.exp(logc) * dd ** k, "-", label=f"fit, exponent {k:.2f}")
        ax.loglog(dd, w[0] * (dd / d[0]) ** 1.5, "k--", lw=0.8, label="slope 3/2 (Beverloo)")
        ax.set_xlabel("aperture D (m)")
        ax.set_ylabel("discharge rate W (kg/s per m)")
        ax.set_title(f"dx = D / {a.cells}" if a.cells > 0 else f"dx = {a.dx} m", fontsize=9)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3, which="both")
        fig.tight_layout()
        out.mkdir(parents=True, exist_ok=True)
        fig.savefig(out / "beverloo.png", dpi=120)
        print("wrote", out / "beverloo.png")


if __name__ == "__main__":
    main()
