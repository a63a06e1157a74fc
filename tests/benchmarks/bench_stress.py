"""Benchmark: the frictional stress (report CHC-PR-072 eq. 3-7) over 10^6 cells.

    python tests/benchmarks/bench_stress.py [--nx 1000] [--ny 1000] [--repeat 5]

Compares the numba grid kernel (solids.stress_field.frictional_stress_field, 1 and 2 threads) with
the same formula written as vectorised plain numpy, and reports cells per second (best of --repeat).
Compile time is measured separately: the script points NUMBA_CACHE_DIR at a fresh temporary folder
before numba is imported, so the first call compiles (and writes the cache); a child process then
times its first call again, which only loads the cache. Not collected by pytest (bench_*.py).
"""
from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time

if __name__ == "__main__" and "--child" not in sys.argv:
    # a fresh, empty numba cache, so that the first call below measures a real compile
    os.environ["NUMBA_CACHE_DIR"] = tempfile.mkdtemp(prefix="bench-numba-")

import twophase  # noqa: F401  (first, before numpy: its one-thread OpenBLAS default)
import numpy as np  # noqa: E402

SQRT2 = np.sqrt(2.0)


def make_state(nx, ny, seed=0):
    """A smooth shearing, compacting and dilating velocity field (m/s) and a fraction field."""
    rng = np.random.default_rng(seed)
    dx = 1.0 / nx
    xf, yc = np.arange(nx + 1) * dx, (np.arange(ny) + 0.5) * dx
    xc, yf = (np.arange(nx) + 0.5) * dx, np.arange(ny + 1) * dx
    u = 0.01 * np.sin(2 * np.pi * xf)[:, None] * np.cos(3 * np.pi * yc)[None, :] + 1e-4 * rng.normal(size=(nx + 1, ny))
    v = 0.01 * np.cos(np.pi * xc)[:, None] * np.sin(2 * np.pi * yf)[None, :] + 1e-4 * rng.normal(size=(nx, ny + 1))
    nu = rng.uniform(0.35, 0.66, size=(nx, ny))
    return u, v, nu, dx


def stress_numpy(u, v, nu, dx, m):
    """The same discretisation and formula as the numba kernel, in vectorised numpy (fixed n)."""
    sin_phi, n = np.sin(m.phi), m.n
    exx = np.diff(u, axis=0) / dx
    eyy = np.diff(v, axis=1) / dx
    dudy = np.diff(u, axis=1) / dx
    dudy = np.concatenate([dudy[:, :1], dudy, dudy[:, -1:]], axis=1)       # zero-gradient edges
    dvdx = np.diff(v, axis=0) / dx
    dvdx = np.concatenate([dvdx[:1], dvdx, dvdx[-1:]], axis=0)
    g = 0.5 * (dudy + dvdx)
    exy = 0.25 * (g[:-1, :-1] + g[1:, :-1] + g[:-1, 1:] + g[1:, 1:])
    w = m.nu_max - m.nu_min
    gap = 1e-3 * w
    cap = m.nu_max - gap
    with np.errstate(divide="ignore", invalid="ignore"):
        p_c = np.where(nu > m.nu_min,
                       np.where(nu < cap, m.C * (nu - m.nu_min) / (m.nu_max - nu),
                                m.C * (w - gap) / gap + m.C * w / gap**2 * (nu - cap)), 0.0)
    div = exx + eyy
    third = div / 3.0
    s11, s22, s33 = exx - third, eyy - third, -third
    delta = np.sqrt(s11**2 + s22**2 + s33**2 + 2 * exy**2 + m.delta_min**2)
    b = np.clip(1.0 - div / (SQRT2 * n * sin_phi * delta), 0.0, n / (n - 1.0))
    p = p_c * b ** (n - 1.0)
    a = np.maximum(p * sin_phi * (n - (n - 1.0) * b), 0.0)
    if m.tension_cutoff:
        top = np.maximum(0.5 * (s11 + s22) + np.hypot(0.5 * (s11 - s22), exy), s33)
        s_max = SQRT2 * top / delta
        with np.errstate(divide="ignore", invalid="ignore"):
            a = np.where(-p + a * s_max > 0.0, p / s_max, a)
    two_mu = SQRT2 * a / delta
    return p, a, 0.5 * two_mu, -p + two_mu * s11, -p + two_mu * s22, -p + two_mu * s33, two_mu * exy


def best(fn, repeat):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def first_call_seconds():
    """Import + first call on a tiny grid (compiles, or loads the numba cache)."""
    t = time.perf_counter()
    from solids.stress_field import frictional_stress_field
    from solids.material import GranularMaterial
    u, v, nu, dx = make_state(4, 3)
    frictional_stress_field(u, v, nu, dx, GranularMaterial())
    return time.perf_counter() - t


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nx", type=int, default=1000)
    ap.add_argument("--ny", type=int, default=1000)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        print(f"{first_call_seconds():.3f}")
        return 0

    compile_s = first_call_seconds()
    out = subprocess.run([sys.executable, __file__, "--child"], capture_output=True, text=True, check=True)
    cached_s = float(out.stdout.strip().splitlines()[-1])

    import numba

    from solids.stress_field import CellStress, frictional_stress_field
    from solids.material import GranularMaterial

    m = GranularMaterial(phi_deg=31.0, n=5.0, C=0.5 * 3000 * 9.81, tension_cutoff=True, delta_min=1e-6)
    u, v, nu, dx = make_state(args.nx, args.ny)
    cells = args.nx * args.ny
    out_arrays = CellStress(*(np.empty((args.nx, args.ny)) for _ in range(7)))

    ref = stress_numpy(u, v, nu, dx, m)
    got = frictional_stress_field(u, v, nu, dx, m, out=out_arrays)
    scale = max(np.abs(r).max() for r in ref)
    err = max(np.abs(g - r).max() for g, r in zip(got, ref)) / scale

    print(f"frictional stress over {args.nx} x {args.ny} = {cells:.3g} cells (n = 5, tension cut-off), "
          f"best of {args.repeat}; machine threads available: {numba.config.NUMBA_NUM_THREADS}")
    print(f"  compile (import + first call, empty cache): {compile_s:6.2f} s")
    print(f"  first call in a new process, cache loaded:  {cached_s:6.2f} s")
    t_np = best(lambda: stress_numpy(u, v, nu, dx, m), args.repeat)
    print(f"  numpy, vectorised       : {t_np * 1e3:8.1f} ms  {cells / t_np:10.3g} cells/s")
    results = {}
    for threads in (1, 2):
        if threads > numba.config.NUMBA_NUM_THREADS:
            continue
        numba.set_num_threads(threads)
        t = best(lambda: frictional_stress_field(u, v, nu, dx, m, out=out_arrays), args.repeat)
        results[threads] = t
        print(f"  numba, {threads} thread{'s' if threads > 1 else ' '}        : {t * 1e3:8.1f} ms  "
              f"{cells / t:10.3g} cells/s  ({t_np / t:4.1f}x numpy)")
    print(f"  max |numba - numpy| / max|stress| = {err:.2e}")
    shutil.rmtree(os.environ["NUMBA_CACHE_DIR"], ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
