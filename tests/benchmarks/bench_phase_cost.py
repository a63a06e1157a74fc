"""Benchmark: the cost per step of a one-phase run (dry solids, or liquid alone).

    python tests/benchmarks/bench_phase_cost.py dry|heap|fluid [--steps N] [--warmup W] [--dx DX] [--n-cells N]

Builds the case through the case API (cases.runner.case_module, resolve_settings, module.build),
takes W steps first (numba compilation, caches), then times N steps of
``dt = model.stable_dt(); model.advance(dt)`` with time.perf_counter and prints the wall time per
step (median and mean, ms), the particles (solids), a sha1 of the final state (particles' x, y, nu for
the solids; u, v, pressure for the liquid) and which modules of fluid, coupling and pyamg are loaded
(a dry run should load none of them; pyamg's submodules are counted, not listed).

    dry    passive-earth-pressure, dx = 0.05 m (default), solver alg2
    heap   heap, mode collapse, dx = 0.025 m (default)
    fluid  lid-driven-cavity, 128 x 128 cells (default)

Point PYTHONPATH at a source tree to measure that tree (with its own NUMBA_CACHE_DIR); the line
``tree`` says which one the imports came from.
"""
from __future__ import annotations

import argparse
import hashlib
import statistics
import sys
import time
from pathlib import Path

import twophase  # noqa: F401  (first, before numpy: its one-thread OpenBLAS default)
import numpy as np

from cases.runner import case_module, resolve_settings

CASES = {
    "dry": ("passive-earth-pressure", lambda a: {"dx": a.dx or 0.05}),
    "heap": ("heap", lambda a: {"dx": a.dx or 0.025, "mode": "collapse"}),
    "fluid": ("lid-driven-cavity", lambda a: {"n_cells": a.n_cells or 128}),
}
WATCHED = ("fluid", "coupling", "pyamg")


def state_hash(model) -> str:
    h = hashlib.sha1()
    P = getattr(model, "particles", None)
    arrays = (P.x, P.y, P.nu) if P is not None else (model.u, model.v, model.pressure)
    for arr in arrays:
        h.update(np.ascontiguousarray(arr, dtype=np.float64).tobytes())
    return h.hexdigest()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("which", choices=sorted(CASES))
    ap.add_argument("--steps", type=int, default=40)
    ap.add_argument("--warmup", type=int, default=3)
    ap.add_argument("--dx", type=float, default=None, help="grid spacing (dry, heap)")
    ap.add_argument("--n-cells", type=int, default=None, help="cells per side (fluid)")
    a = ap.parse_args()

    name, given = CASES[a.which]
    module = case_module(name)
    settings = resolve_settings(module, given(a))
    scene, model = module.build(settings)
    for _ in range(a.warmup):
        model.advance(model.stable_dt())
    times = []
    for _ in range(a.steps):
        t0 = time.perf_counter()
        dt = model.stable_dt()
        model.advance(dt)
        times.append(time.perf_counter() - t0)

    import solids
    loaded = {top: sorted(m for m in sys.modules if m.split(".")[0] == top) for top in WATCHED}
    P = getattr(model, "particles", None)
    print(f"tree       {Path(solids.__file__).resolve().parent.parent}")
    print(f"case       {name} {given(a)}")
    print(f"steps      {a.steps} (after {a.warmup} warm-up), t = {model.time:.6g} s")
    print(f"per step   median {1e3 * statistics.median(times):.3f} ms, mean {1e3 * statistics.fmean(times):.3f} ms, "
          f"min {1e3 * min(times):.3f} ms")
    if P is not None:
        print(f"particles  {len(P.x)}")
    print(f"state sha1 {state_hash(model)}")
    for top, mods in loaded.items():
        shown = mods if top != "pyamg" or not mods else [f"pyamg (+{len(mods) - 1} submodules)"]
        print(f"loaded {top:9s} {', '.join(shown) if mods else 'none'}")


if __name__ == "__main__":
    main()
