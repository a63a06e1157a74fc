"""What still moves in a heap run, cell by cell — a diagnostic, not a test.

    python tests/validation/heap_cells.py RUN.h5 [--steps 1] [--movers 8]

Restarts the run's model from its last checkpoint (the settings stored in the file), advances it by
``--steps`` steps, and prints:

- a map of the left half of the heap, one character per cell: ``.`` stress-free at rest, ``~``
  stress-free moving, ``o`` carrying stress at rest, ``X`` carrying stress moving (the fastest of
  the cell's particles against heap_measures.REST_SPEED), beside the digit of p/p_c (0 for 0-0.2, ...,
  9 for 1.8 and over; ``-`` stress-free): p/p_c > 1 is the compaction side, where eq. 7 is weaker
  than Mohr–Coulomb;
- the fastest particles: position, velocity, nu_p, and whether their cell carries stress.

The checkpoint's particles are printed as stored, before the extra steps. Used to sort the pours
of docs/heap.md that do not come to rest: a toe spreading, a surface layer sliding on a
slope above phi, stress-free grains on the surface, or grains pulled by a light face.
"""
from __future__ import annotations

import argparse

import twophase  # noqa: F401  (first, before numpy: its one-thread OpenBLAS default)
import numpy as np

from cases import heap
from cases import heap_measures
from cases.runner import resolve_settings
from solids.critical_pressure import critical_pressure_cells
from twophase.results import Result


def restart(path, steps):
    """The run's model at its last checkpoint, advanced by ``steps`` steps; and the checkpoint's
    particles with their stress flags, as stored."""
    run = Result.open(path)
    _, model = heap.build(resolve_settings(heap, run.settings))
    model.set_state(run.checkpoint(-1).state)
    stored = model.particles.copy(), model.stressed_particles()
    for _ in range(steps):
        model.advance(model.stable_dt())
    return model, stored


def cell_map(model):
    g = model.grid
    active = model.solver.active[:g.nx * g.ny].reshape(g.nx, g.ny)
    p = model.cell_pressure()
    p_c = critical_pressure_cells(model.nu.ravel(), model.material)[0].reshape(g.nx, g.ny)
    P = model.particles
    ic, jc = g.cell_of(P.x, P.y)
    speed = np.zeros((g.nx, g.ny))
    np.maximum.at(speed, (ic, jc), np.hypot(P.u, P.v))
    moving = speed >= heap_measures.REST_SPEED
    occupied = model.mass_fraction > 1e-3
    cols = np.flatnonzero(occupied.any(axis=1))
    rows = np.flatnonzero(occupied.any(axis=0))
    if not cols.size:
        return ["(no material)"]
    i0, i1 = cols.min(), min(cols.max() + 1, g.nx // 2 + 2)
    lines = []
    for j in range(rows.max(), -1, -1):
        state, ratio = "", ""
        for i in range(i0, i1):
            if not occupied[i, j]:
                state += " "
                ratio += " "
            elif active[i, j]:
                state += "X" if moving[i, j] else "o"
                ratio += str(min(int(p[i, j] / max(p_c[i, j], 1e-300) / 0.2), 9))
            else:
                state += "~" if moving[i, j] else "."
                ratio += "-"
        lines.append(f"{j:4d} {state}   {ratio}")
    return lines


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run")
    ap.add_argument("--steps", type=int, default=1)
    ap.add_argument("--movers", type=int, default=8)
    a = ap.parse_args(argv)
    model, (P, stressed) = restart(a.run, a.steps)
    print(f"t = {model.time:.4f} s after {a.steps} step(s) from the last checkpoint; legend: . ~ stress-free "
          f"(at rest, moving), o X carrying stress; digits: p/p_c in steps of 0.2")
    print("\n".join(cell_map(model)))
    speed = np.hypot(P.u, P.v)
    order = np.argsort(-speed)[:a.movers]
    moving = speed >= heap_measures.REST_SPEED
    n_st = int(np.sum(moving & stressed)) if stressed is not None else -1
    print(f"checkpoint: {P.count} particles, {int(moving.sum())} at or above {heap_measures.REST_SPEED} m/s "
          f"({n_st} of them in stress-carrying cells); the fastest:")
    for k in order:
        st = "?" if stressed is None else int(stressed[k])
        print(f"  x = {P.x[k]:.4f} y = {P.y[k]:.4f} m   u = {P.u[k]:+.2e} v = {P.v[k]:+.2e} m/s   "
              f"nu_p = {P.nu[k]:.4f}   stressed {st}")


if __name__ == "__main__":
    main()
