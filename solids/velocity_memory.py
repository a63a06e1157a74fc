"""The start-of-step velocity of the implicit step: the last solved grid velocity, carried with the material.

The inertia of the momentum step is M (u - u_old)/dt (solids/momentum_solve.py). Taking u_old from
the particles, u_old = P2G(G2P(u^n)), makes it the last solution passed through the particle round
trip, which is not the identity: the B-spline transfers smooth every velocity that is not affine over
a stencil (a shear band, a rigid block's edge, the wall) by a fixed share per cycle. The difference
(u^n - P2G(G2P(u^n)))/dt then enters the step as a force, and as it is paid once a step its total
over a fixed time grows as 1/dt: in the quasi-static passive-earth case Kp rose from 3.97 (dt 0.025 s)
to 4.33 (dt 3.9e-4 s) at dx 0.04 m (measured; docs/solver-consistency.md).

Here u_old is the last solved velocity u^n advected with itself over the step the particles took
(semi-Lagrangian, Courant 1952 / Staniforth & Cote 1991):

    u_old(x_f) = u^n(x_f - dt u^n(x_f)),

bilinear interpolation of each MAC component at the departure point (the other component averaged
onto the face). As dt -> 0 this tends to u^n, and the smoothing of the interpolation, c (1 - c) dx^2/2
per step at the Courant number c = |u| dt / dx, is a diffusion of at most |u| dx / 2 per unit time:
bounded as dt shrinks and vanishing with dx. The momentum that moves with the material (u . grad u,
a stream accelerating into an opening) is kept. Faces whose departure stencil holds a face that
carried no mass at the last step (material that has just arrived, a feed) take the particles'
velocity, P2G, as before.
"""
from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def _interpolate(a, had, fx, fy):
    """Bilinear value of a at fractional index (fx, fy), and whether its four nodes all had mass."""
    nx, ny = a.shape
    fx = min(max(fx, 0.0), nx - 1.0)
    fy = min(max(fy, 0.0), ny - 1.0)
    i = min(int(fx), nx - 2) if nx > 1 else 0
    j = min(int(fy), ny - 2) if ny > 1 else 0
    tx = fx - i if nx > 1 else 0.0
    ty = fy - j if ny > 1 else 0.0
    i1 = min(i + 1, nx - 1)
    j1 = min(j + 1, ny - 1)
    ok = had[i, j] and had[i1, j] and had[i, j1] and had[i1, j1]
    val = ((1 - tx) * (1 - ty) * a[i, j] + tx * (1 - ty) * a[i1, j]
           + (1 - tx) * ty * a[i, j1] + tx * ty * a[i1, j1])
    return val, ok


@njit(cache=True)
def advected_velocity(u, v, had_u, had_v, dx, dt):
    """(u_old, v_old, valid_u, valid_v): the MAC field (u (nx+1, ny), v (nx, ny+1)) at the departure
    points x_f - dt u(x_f) of its own faces; valid where every face of the stencil had mass."""
    nxp, ny = u.shape
    nx = nxp - 1
    uo = np.empty_like(u)
    vo = np.empty_like(v)
    ok_u = np.zeros(u.shape, dtype=np.bool_)
    ok_v = np.zeros(v.shape, dtype=np.bool_)
    for i in range(nx + 1):
        for j in range(ny):
            # v averaged onto the u face (i dx, (j + 1/2) dx) from its up to four neighbours
            s = 0.0
            c = 0
            for ii in (i - 1, i):
                if 0 <= ii < nx:
                    s += v[ii, j] + v[ii, j + 1]
                    c += 2
            vf = s / c if c else 0.0
            # departure point in u-face index space: x / dx, y / dx - 1/2
            val, ok = _interpolate(u, had_u, i - dt * u[i, j] / dx, j - dt * vf / dx)
            uo[i, j] = val
            ok_u[i, j] = ok
    for i in range(nx):
        for j in range(ny + 1):
            s = 0.0
            c = 0
            for jj in (j - 1, j):
                if 0 <= jj < ny:
                    s += u[i, jj] + u[i + 1, jj]
                    c += 2
            uf = s / c if c else 0.0
            val, ok = _interpolate(v, had_v, i - dt * uf / dx, j - dt * v[i, j] / dx)
            vo[i, j] = val
            ok_v[i, j] = ok
    return uo, vo, ok_u, ok_v
