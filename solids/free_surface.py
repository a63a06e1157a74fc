"""Velocities beyond a free surface: extrapolation of the interior velocity into fringe faces.

The quadratic B-spline spreads a little of every surface particle's mass onto faces just outside
the material. Those faces are too light to belong to the momentum solve (their points carry no
stress), yet the surface particles read them back; left alone they would fall freely and drag the
surface particles with them. They take instead the mean of their solved neighbours of the same
velocity component, sweep by sweep (the extrapolation PIC/FLIP fluid solvers apply to air faces).
"""
from __future__ import annotations

import numpy as np


def extend_velocity(grid, u, known, wanted, sweeps=3):
    """Fill the velocity of the fringe faces (carrying a little mass, not solved for) from their
    known neighbours of the same component: the extrapolation of the interior velocity beyond a
    free surface. Fringe faces with no known neighbour within ``sweeps`` faces keep u (free fall)."""
    nx, ny = grid.nx, grid.ny
    n_u = (nx + 1) * ny
    out = u.copy()
    for lo, shape in ((0, (nx + 1, ny)), (n_u, (nx, ny + 1))):
        n = shape[0] * shape[1]
        a = out[lo:lo + n].reshape(shape)
        k = known[lo:lo + n].reshape(shape).copy()
        want = wanted[lo:lo + n].reshape(shape) & ~k
        for _ in range(sweeps):
            if not want.any():
                break
            s = np.zeros(shape)
            c = np.zeros(shape)
            for sl_to, sl_from in (((slice(1, None), slice(None)), (slice(None, -1), slice(None))),
                                   ((slice(None, -1), slice(None)), (slice(1, None), slice(None))),
                                   ((slice(None), slice(1, None)), (slice(None), slice(None, -1))),
                                   ((slice(None), slice(None, -1)), (slice(None), slice(1, None)))):
                s[sl_to] += np.where(k[sl_from], a[sl_from], 0.0)
                c[sl_to] += k[sl_from]
            fill = want & (c > 0)
            a[fill] = s[fill] / c[fill]
            k |= fill
            want &= ~fill
    return out
