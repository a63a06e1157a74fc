"""The tailings-settling column against its two references: Kynch's top shock u_t (1 - nu0)^n and
the 1-D settling-consolidation column of tests/gibson_column.py (Gibson's large-strain consolidation
with the same effective stress k_u p_c(nu) and the drag's permeability), at the grid spacings given.

    python tests/validation/settling_column.py --dx 0.001 0.0005

Prints, per dx: the wall time and steps, the interface speed over its straight part against
Kynch's, the heights against Gibson's, the packing against the static bed in the solids-volume
coordinate zeta (k_u p_c(nu) = (rho_s - rho_f) g (Z - zeta)), the final largest solids speed.
"""
from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
import gibson_column as gc  # noqa: E402

from cases.runner import case_module, run_case  # noqa: E402
from cases.solids_settings import G  # noqa: E402
from cases.tailings_settling import static_profile, uniaxial_stress_ratio  # noqa: E402


def interface_fall_speed(t, top, H0, kynch_speed):
    """The falling speed (m/s) of the suspension's top over its straight part: after a tenth of the
    time Kynch's interface takes to cross the column, while above half the initial height H0 (m)."""
    straight = (t > 0.1 * H0 / kynch_speed) & (top > 0.5 * H0)
    return -float(np.polyfit(t[straight], top[straight], 1)[0])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dx", type=float, nargs="+", default=[0.001, 0.0005])
    ap.add_argument("--set", nargs="*", default=[], help="further case settings name=value")
    a = ap.parse_args()
    extra = dict(kv.split("=", 1) for kv in a.set)
    for dx in a.dx:
        t0 = time.perf_counter()
        r = run_case(case_module("tailings-settling"), {"dx": dx, **extra}, out=tempfile.mkdtemp(), progress=False,
                     plot=False)
        wall = time.perf_counter() - t0
        s, st = r.series, r.settings
        t, top = np.asarray(s["time"]), np.asarray(s["interface_height"])
        n, nu0 = st["rz_exponent"], st["nu0"]
        kynch_speed = float(s["interface_speed_kynch"][-1])
        H0 = r.grid.length_y - st["headspace"]
        speed = interface_fall_speed(t, top, H0, kynch_speed)
        k_u = uniaxial_stress_ratio(st["phi"], st["n"])
        C = st["c_prime"] * st["density"] * G
        nu_min, nu_max = st["nu_min"], st["nu_max"]

        def stress(nu):
            nu = np.asarray(nu, float)
            out = np.zeros_like(nu)
            k = nu > nu_min
            out[k] = k_u * C * (nu[k] - nu_min) / (nu_max - nu[k])
            return out

        def mobility(nu):  # Richardson-Zaki: nu (1 - nu)^2 / beta, beta = 18 mu nu (1 - nu)^(2 - n) / d^2
            return (1.0 - np.asarray(nu, float)) ** n * st["diameter"] ** 2 / (18 * st["fluid_viscosity"])

        _, nu_g, _, dz = gc.solve_column(nu0, H0, stress, mobility, st["density"] - st["fluid_density"], t[-1],
                                         cells=100, times=t)
        h_g = gc.column_height(nu_g, dz)
        b_g = gc.bed_height(nu_g, dz, nu_min)
        bed = np.asarray(s["bed_height"])
        # the final packing against the static bed in the solids-volume coordinate
        mf = np.asarray(r.field("mass_fraction", -1).data).mean(axis=0)
        nu_rows = np.asarray(r.field("nu", -1).data).mean(axis=0)
        static, _ = static_profile(st, mf, dx)
        full = mf > 0.9 * nu_rows  # rows the bed fills
        err = np.abs(nu_rows[full] / static[full] - 1)
        print(f"dx = {dx:g} m: {wall:.1f} s wall, {int(s['step'][-1])} steps, "
              f"{int(s['unconverged_steps'][-1])} unconverged, solver iterations per step (largest) "
              f"{np.max(s['solver_iterations']):.0f}")
        print(f"  interface speed {speed:.4e} m/s, Kynch {kynch_speed:.4e} ({speed / kynch_speed - 1:+.2%})")
        for k in sorted(set(np.searchsorted(t, [60, 120, 180, 240, 300, 600, 1800]).clip(0, len(t) - 1))):
            print(f"  t = {t[k]:6.0f} s: interface {top[k]:.5f} m, Gibson's top {h_g[k]:.5f} m ({top[k] / h_g[k] - 1:+.2%});"
                  f" bed {bed[k]:.5f} m, Gibson's {b_g[k]:.5f} m")
        print(f"  final packing in the full rows against the static bed: largest error {err.max():.2%}, mean {err.mean():.2%}"
              f" over {int(full.sum())} rows; floor row {nu_rows[0]:.4f} vs {static[0]:.4f}")
        print(f"  final max solids speed {s['max_solids_speed'][-1]:.2e} m/s, solids mass {s['solids_mass'][0]:.6g} -> "
              f"{s['solids_mass'][-1]:.6g} kg/m, max nu {np.max(s['max_nu']):.4f}")


if __name__ == "__main__":
    main()
