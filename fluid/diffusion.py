"""Viscous diffusion of momentum, explicit, on the MAC grid.

For a Newtonian fluid of constant kinematic viscosity nu = mu/rho (m^2/s) with div u = 0,
div(2 nu S(u)) = nu lap(u), discretised on each face with the five-point Laplacian

    (nu lap u)_{i,j} = nu (u_{i+1,j} + u_{i-1,j} + u_{i,j+1} + u_{i,j-1} - 4 u_{i,j}) / dx^2

whose wall neighbours are the ghost values of boundary.py (so a no-slip wall half a cell away is
second order). Explicit, the forward-Euler stage is stable for nu dt/dx^2 <= 1/4 (the 2-D heat
equation), which timestep.py combines with the advective limit. The explicit step is the cheaper
choice while the viscous limit dx^2/(4 nu) is not far below the advective one dx/(2|u|), i.e. for a
cell Reynolds number |u| dx/nu of order one or more: the two limits are about equal for the cavity at
Re = 100 on 64^2 cells, and the viscous one is 10 times the advective one for Taylor-Green at
Re = 100 on 64^2 cells. For slow viscous flow it is not: the
Poiseuille case (cell Reynolds number 0.3) takes ~9,000 steps, 4 s, to reach steady state, where an
implicit (Crank-Nicolson) viscous solve would take a few dozen steps. That is left for when a case
needs it.
"""
from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def viscous_acceleration(ue, ve, g, nu, dx):
    """nu lap(u), nu lap(v) (m/s^2) on all u and v faces from velocities padded with g ghosts."""
    nx = ve.shape[0] - 2 * g
    ny = ue.shape[1] - 2 * g
    du = np.empty((nx + 1, ny))
    dv = np.empty((nx, ny + 1))
    c = nu / (dx * dx)
    for i in range(nx + 1):
        I = g + i
        for j in range(ny):
            J = g + j
            du[i, j] = c * (ue[I + 1, J] + ue[I - 1, J] + ue[I, J + 1] + ue[I, J - 1] - 4.0 * ue[I, J])
    for i in range(nx):
        I = g + i
        for j in range(ny + 1):
            J = g + j
            dv[i, j] = c * (ve[I + 1, J] + ve[I - 1, J] + ve[I, J + 1] + ve[I, J - 1] - 4.0 * ve[I, J])
    return du, dv
