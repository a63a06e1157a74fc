"""Momentum advection on the MAC grid: finite-volume fluxes with a limited upwind reconstruction.

For the x-velocity on its face control volume (and likewise for v)

    (du/dt)_adv = -[ (U q)_{i+1/2,j} - (U q)_{i-1/2,j} ] / dx - [ (V q)_{i,j+1/2} - (V q)_{i,j-1/2} ] / dx

in conservation form, d(uu)/dx + d(vu)/dy, which equals u . grad u when div u = 0. The advecting
velocities are face averages, U_{i+1/2,j} = (u_{i,j} + u_{i+1,j})/2 at cell centres and
V_{i,j+1/2} = (v_{i-1,j+1} + v_{i,j+1})/2 at nodes, so they are discretely divergence-free around the
u control volume whenever the cells are. The advected value q at a control-volume face is the
upwind-biased reconstruction

    q = q_U + phi(r) (q_D - q_U) / 2,   r = (q_U - q_UU) / (q_D - q_U),
    phi(r) = max(0, min(2 r, (1 + 2 r)/3, 2))                       (Koren 1993)

which is the third-order kappa = 1/3 upwind interpolation where the field is smooth and falls back to
first-order upwind at steep gradients, so the scheme is total-variation diminishing.

Why a limiter and not semi-Lagrangian advection: the flux form with a method-of-lines Runge-Kutta
step (SSP-RK2, see model.py) is second order in time as well as space, conserves momentum to
round-off, and projecting each stage keeps the step consistent with the incompressible equations; a
semi-Lagrangian step split from the projection is first order in time (so first order overall at a
fixed CFL number) and does not conserve. The price is the CFL limit, (|u| + |v|) dt/dx <= 1/2 for
the forward-Euler stage with phi <= 2 (Sweby 1984), which timestep.py enforces.
"""
from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def _interface(q_uu, q_u, q_d):
    """Koren-limited value at the interface between the upwind value q_u and the downwind q_d."""
    d_down = q_d - q_u
    d_up = q_u - q_uu
    if d_up * d_down <= 0.0:
        return q_u
    a_up, a_down = abs(d_up), abs(d_down)
    s = min(2.0 * a_up, (a_down + 2.0 * a_up) / 3.0, 2.0 * a_down)
    return q_u + 0.5 * s if d_down > 0.0 else q_u - 0.5 * s


@njit(cache=True)
def _upwind(vel, q_m2, q_m1, q_p1, q_p2):
    """Flux vel * q at the interface between q_m1 and q_p1 (q_m2, q_p2 one further out)."""
    if vel >= 0.0:
        return vel * _interface(q_m2, q_m1, q_p1)
    return vel * _interface(q_p2, q_p1, q_m1)


@njit(cache=True)
def momentum_advection(ue, ve, g, dx):
    """-(div(u u), div(u v)) (m/s^2) on all u and v faces, from velocities padded with g >= 2
    ghost layers (boundary.FluidBoundaries.pad). Returns arrays of the u and v face shapes."""
    nx = ve.shape[0] - 2 * g
    ny = ue.shape[1] - 2 * g
    au = np.empty((nx + 1, ny))
    av = np.empty((nx, ny + 1))
    inv = 1.0 / dx
    for i in range(nx + 1):
        I = g + i
        for j in range(ny):
            J = g + j
            # x-fluxes at the cell centres i -1/2 (west) and i + 1/2 (east) of the u control volume
            Uw = 0.5 * (ue[I - 1, J] + ue[I, J])
            Ue = 0.5 * (ue[I, J] + ue[I + 1, J])
            fw = _upwind(Uw, ue[I - 2, J], ue[I - 1, J], ue[I, J], ue[I + 1, J])
            fe = _upwind(Ue, ue[I - 1, J], ue[I, J], ue[I + 1, J], ue[I + 2, J])
            # y-fluxes at the nodes j - 1/2 (south) and j + 1/2 (north): v averaged over cells i-1, i
            Vs = 0.5 * (ve[I - 1, J] + ve[I, J])
            Vn = 0.5 * (ve[I - 1, J + 1] + ve[I, J + 1])
            fs = _upwind(Vs, ue[I, J - 2], ue[I, J - 1], ue[I, J], ue[I, J + 1])
            fn = _upwind(Vn, ue[I, J - 1], ue[I, J], ue[I, J + 1], ue[I, J + 2])
            au[i, j] = -(fe - fw + fn - fs) * inv
    for i in range(nx):
        I = g + i
        for j in range(ny + 1):
            J = g + j
            Vs = 0.5 * (ve[I, J - 1] + ve[I, J])
            Vn = 0.5 * (ve[I, J] + ve[I, J + 1])
            fs = _upwind(Vs, ve[I, J - 2], ve[I, J - 1], ve[I, J], ve[I, J + 1])
            fn = _upwind(Vn, ve[I, J - 1], ve[I, J], ve[I, J + 1], ve[I, J + 2])
            Uw = 0.5 * (ue[I, J - 1] + ue[I, J])
            Ue = 0.5 * (ue[I + 1, J - 1] + ue[I + 1, J])
            fw = _upwind(Uw, ve[I - 2, J], ve[I - 1, J], ve[I, J], ve[I + 1, J])
            fe = _upwind(Ue, ve[I - 1, J], ve[I, J], ve[I + 1, J], ve[I + 2, J])
            av[i, j] = -(fe - fw + fn - fs) * inv
    return au, av
