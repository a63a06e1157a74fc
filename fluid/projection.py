"""The pressure projection: the step that makes the velocity divergence-free.

Given a provisional face velocity w (m/s) and the step h (s) over which the pressure acts, find the
pressure p (Pa) and the corrected velocity u with (Chorin 1968; Brown, Cortez & Minion 2001)

    div(beta grad p) = div(w) / h,        u = w - h beta grad p,        so   div u = 0

on the MAC grid, beta = 1/rho on the faces for the fluid alone. Since the discrete divergence of
``u`` is h times the residual of the pressure equation, the solve is stopped on that divergence,
measured against the velocity scale: ``rms(div u) dx / max|w| <= divergence_tol``.
"""
from __future__ import annotations

import numpy as np

from .operators import divergence_cell, subtract_gradient_faces
from .pressure import PressureSolver

DIVERGENCE_TOL = 1e-12
"""Default relative divergence left by a projection, rms(div u) dx / max|u| (dimensionless)."""


def project(u: np.ndarray, v: np.ndarray, solver: PressureSolver, h: float, p0: np.ndarray | None = None,
            *, divergence_tol: float = DIVERGENCE_TOL, maxiter: int = 300) -> np.ndarray:
    """Project the face velocities (u, v) in place onto divergence-free fields; return p (Pa).

    The boundary-face normal velocities of wall and inflow sides must already be set; those of an
    outflow side are corrected with the pressure 0 on the boundary face. ``p0`` warm-starts the solve.
    """
    grid = solver.grid
    rhs = divergence_cell(u, v, grid.dx) / h
    scale = max(np.abs(u).max(), np.abs(v).max())
    # ||r||_2 <= tol  <=>  rms(div u) <= divergence_tol * scale / dx, with div u = h r
    atol = divergence_tol * scale / (grid.dx * h) * np.sqrt(rhs.size)
    p = solver.solve(rhs, p0, rtol=0.0, atol=atol, maxiter=maxiter)
    subtract_gradient_faces(u, v, p, solver.beta_u, solver.beta_v, h, grid.dx, *solver.codes)
    return p
