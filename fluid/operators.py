"""Difference operators of the MAC grid, named by where they take their input and put their result.

* ``divergence_cell(u, v, dx)``: faces -> cells,
  ``(D u)_{i,j} = (u_{i+1,j} - u_{i,j} + v_{i,j+1} - v_{i,j}) / dx``  (1/s);
* ``vorticity_node(u, v, dx, ...)``: faces -> nodes, ``omega = dv/dx - du/dy``  (1/s);
* ``subtract_gradient_faces(u, v, p, beta_u, beta_v, scale, dx, kinds)``: cells -> faces, in place,
  ``u_f <- u_f - scale * beta_f (p_E - p_W) / dx`` -- the velocity correction of the projection.

On the faces that are unknowns the gradient is minus the transpose of the divergence, weighted 2 on a
Dirichlet boundary face, so that D beta G is a symmetric operator (Harlow & Welch 1965; Chorin 1968).
At a Dirichlet side (pressure 0 on the boundary face) the boundary face sees ``(0 - p_1)/(dx/2)``; at a
Neumann side the boundary face is prescribed and left alone; across a periodic pair the first face
is corrected and copied to the last.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from .boundary import DIRICHLET, PERIODIC


@njit(cache=True)
def divergence_cell(u, v, dx):
    """Cell divergence (1/s) of the face velocities u (nx+1, ny) and v (nx, ny+1) (m/s)."""
    nx, ny = u.shape[0] - 1, u.shape[1]
    out = np.empty((nx, ny))
    inv = 1.0 / dx
    for i in range(nx):
        for j in range(ny):
            out[i, j] = (u[i + 1, j] - u[i, j] + v[i, j + 1] - v[i, j]) * inv
    return out


@njit(cache=True)
def vorticity_node(ue, ve, g, dx):
    """Vorticity dv/dx - du/dy (1/s) at the (nx+1, ny+1) nodes from velocities padded with g ghosts
    (see FluidBoundaries.pad), so that the wall values come from the boundary conditions."""
    nx = ve.shape[0] - 2 * g
    ny = ue.shape[1] - 2 * g
    out = np.empty((nx + 1, ny + 1))
    inv = 1.0 / dx
    for i in range(nx + 1):
        for j in range(ny + 1):
            dvdx = ve[g + i, g + j] - ve[g + i - 1, g + j]
            dudy = ue[g + i, g + j] - ue[g + i, g + j - 1]
            out[i, j] = (dvdx - dudy) * inv
    return out


@njit(cache=True)
def subtract_gradient_faces(u, v, p, beta_u, beta_v, scale, dx, left, right, bottom, top):
    """In place: u_f -= scale * beta_f * (grad p)_f on every face that is not prescribed.

    p (nx, ny) in Pa, beta (m^3/kg for the fluid, 1/rho), scale the step (s); the side codes are
    those of boundary.PRESSURE_KINDS.
    """
    nx, ny = p.shape
    inv = 1.0 / dx
    for i in range(1, nx):
        for j in range(ny):
            u[i, j] -= scale * beta_u[i, j] * (p[i, j] - p[i - 1, j]) * inv
    for j in range(ny):
        if left == PERIODIC:
            u[0, j] -= scale * beta_u[0, j] * (p[0, j] - p[nx - 1, j]) * inv
            u[nx, j] = u[0, j]
        else:
            if left == DIRICHLET:
                u[0, j] -= scale * beta_u[0, j] * (p[0, j] - 0.0) * 2.0 * inv
            if right == DIRICHLET:
                u[nx, j] -= scale * beta_u[nx, j] * (0.0 - p[nx - 1, j]) * 2.0 * inv
    for i in range(nx):
        for j in range(1, ny):
            v[i, j] -= scale * beta_v[i, j] * (p[i, j] - p[i, j - 1]) * inv
        if bottom == PERIODIC:
            v[i, 0] -= scale * beta_v[i, 0] * (p[i, 0] - p[i, ny - 1]) * inv
            v[i, ny] = v[i, 0]
        else:
            if bottom == DIRICHLET:
                v[i, 0] -= scale * beta_v[i, 0] * (p[i, 0] - 0.0) * 2.0 * inv
            if top == DIRICHLET:
                v[i, ny] -= scale * beta_v[i, ny] * (0.0 - p[i, ny - 1]) * 2.0 * inv
