"""Kinematics of the solids: strain rate, its deviator and the regularised norm Delta
(docs/theory.md §2; report CHC-PR-072 eq. 4; Srivastava & Sundaresan 2003).

The motion is two-dimensional plane strain: the velocity is (v_x, v_y) in the x-y plane, so
eps_33 = eps_13 = eps_23 = 0. The stress model uses the *three-dimensional* deviator

    eps = 1/2 (grad v + grad v^T)                        strain rate (1/s)
    S   = eps - 1/3 (div v) I                            deviator (1/s)
          S_11 = eps_xx - div/3,  S_22 = eps_yy - div/3,  S_33 = -div/3,  S_12 = eps_xy
    Delta = sqrt(S:S + Delta_min^2)                      regularised norm (1/s)     (eq. 4)
          S:S = S_11^2 + S_22^2 + S_33^2 + 2 S_12^2

Delta_min (1/s) keeps Delta > 0 in a material at rest; it is a numerical parameter.

On the MAC grid (twophase.grid) the normal rates live at cell centres,

    eps_xx[i, j] = (u[i+1, j] - u[i, j]) / dx,     eps_yy[i, j] = (v[i, j+1] - v[i, j]) / dx,

and the shear rate at the nodes (cell corners),

    gamma[i, j] = 1/2 (du/dy + dv/dx),   du/dy = (u[i, j] - u[i, j-1]) / dx,
                                         dv/dx = (v[i, j] - v[i-1, j]) / dx,

which :func:`node_shear_rate` evaluates. **Domain edges**: on a boundary node the derivative normal
to that boundary has only one side; it is extrapolated with zero gradient, i.e. copied from the
nearest interior node (du/dy on the bottom and top rows, dv/dx on the left and right columns; both
at the corners; 0 when the grid has a single cell across). The derivative *along* the boundary is
the ordinary difference of the boundary values. This is neutral about the wall condition, which
belongs to the solver: a solver that knows its walls (no-slip: du/dy = 2 u/dx at the wall; free
slip: 0) may fill the node array itself and pass it on to the stress evaluation.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def deviator(exx, eyy, exy):
    """3-D deviator (S_11, S_22, S_33, S_12) (1/s) of the plane-strain rate (exx, eyy, exy) (1/s).

    S = eps - 1/3 (div v) I with div v = exx + eyy and eps_33 = 0 (docs/theory.md §2).
    """
    third = (exx + eyy) / 3.0
    return exx - third, eyy - third, -third, exy


@njit(cache=True)
def strain_rate_norm(exx, eyy, exy, delta_min):
    """Delta = sqrt(S:S + Delta_min^2) (1/s), report eq. 4, for the plane-strain rate (1/s).

    S:S = S_11^2 + S_22^2 + S_33^2 + 2 S_12^2 with the 3-D deviator of :func:`deviator`.
    """
    s11, s22, s33, s12 = deviator(exx, eyy, exy)
    return math.sqrt(s11 * s11 + s22 * s22 + s33 * s33 + 2.0 * s12 * s12 + delta_min * delta_min)


@njit(cache=True)
def largest_deviator_eigenvalue(s11, s22, s33, s12):
    """The largest eigenvalue (1/s) of the 3-D plane-strain deviator: in-plane block
    [[S_11, S_12], [S_12, S_22]] and out-of-plane S_33 (a principal value by itself).

    In-plane: (S_11 + S_22)/2 + sqrt(((S_11 - S_22)/2)^2 + S_12^2); out of plane: S_33.
    """
    mean = 0.5 * (s11 + s22)
    half = 0.5 * (s11 - s22)
    top = mean + math.sqrt(half * half + s12 * s12)
    return top if top > s33 else s33


@njit(cache=True)
def _node_shear_rate(u, v, dx, out):
    # serial: a cheap gather (a few ms per 10^6 nodes); a parallel loop would cost seconds of compile
    nxp1, nyp1 = out.shape
    nx, ny = nxp1 - 1, nyp1 - 1
    inv = 1.0 / dx
    for i in range(nxp1):
        # zero-gradient copy of dv/dx across the left/right edges
        ii = np.int64(i)
        if ii < 1:
            ii = np.int64(1)
        elif ii > nx - 1:
            ii = np.int64(nx - 1)
        for j in range(nyp1):
            # zero-gradient copy of du/dy across the bottom/top edges
            jj = np.int64(j)
            if jj < 1:
                jj = np.int64(1)
            elif jj > ny - 1:
                jj = np.int64(ny - 1)
            dudy = 0.0
            if ny > 1:
                dudy = (u[i, jj] - u[i, jj - 1]) * inv
            dvdx = 0.0
            if nx > 1:
                dvdx = (v[ii, j] - v[ii - 1, j]) * inv
            out[i, j] = 0.5 * (dudy + dvdx)


def node_shear_rate(u, v, dx, out=None):
    """Shear strain rate gamma = 1/2 (du/dy + dv/dx) (1/s) at the grid nodes, shape (nx+1, ny+1).

    ``u`` (nx+1, ny) and ``v`` (nx, ny+1) are the MAC face velocities (m/s), ``dx`` the cell side
    (m). Edge nodes use the zero-gradient rule of the module text. ``out`` may be a preallocated
    float64 array of the node shape.
    """
    u = np.ascontiguousarray(u, dtype=np.float64)
    v = np.ascontiguousarray(v, dtype=np.float64)
    nx, ny = v.shape[0], u.shape[1]
    if u.shape != (nx + 1, ny) or v.shape != (nx, ny + 1):
        raise ValueError(f"u {u.shape} and v {v.shape} are not the faces of one MAC grid")
    if out is None:
        out = np.empty((nx + 1, ny + 1))
    elif out.shape != (nx + 1, ny + 1):
        raise ValueError(f"out has shape {out.shape}, the nodes need {(nx + 1, ny + 1)}")
    _node_shear_rate(u, v, float(dx), out)
    return out
