"""Creeping incompressible flow of a fluid whose density varies from face to face, one implicit step.

    rho (u - u_n)/dt = -grad p + mu lap u + rho g + f,        div u = 0

on the MAC grid, with rho and the force density f (N/m^3) given on the faces for the step. The step
is backward Euler in the viscous term and in the restoring part of the buoyancy, and a projection
with the variable coefficient 1/rho:

    (rho/dt + c - mu lap) u*  = rho/dt u_n + rho g + f        (an implicit Helmholtz solve)
    div((dt/rho') grad p) = div u*,    u = u* - (dt/rho') grad p,   rho' = rho + c dt
                                                              (pressure.py, projection.py)

(Chorin 1968; the variable-coefficient projection of Bell & Marcus 1992). c (kg/(m^3 s)) is the
buoyancy's restoring response: over a step the flow carries the density, rho^{n+1} = rho^n -
dt u . grad rho, so the weight rho^{n+1} g on a component k holds -dt g_k (d rho/dx_k) u_k, which
damps a flow across a stable stratification (g_k d rho/dx_k > 0); taken at the end of the step,
c = dt max(g_k d rho/dx_k, 0) with the mean stratification along axis k, it keeps the internal
waves of a stratified suspension (buoyancy frequency sqrt(g |d rho/dz| / rho), ~40 rad/s at a
settling interface) stable at steps far longer than their period, and lets an unstable
stratification overturn at its explicit rate. The viscous term costs no
step limit: it is implicit, so a run's step is limited by whatever moves through the grid, not by
dx^2 rho/(4 mu). The momentum's advection is left out: this is the unsteady Stokes equation, the
regime of the settling suspensions it is built for (docs/settling.md gives their Reynolds numbers).

The Laplacian is the five-point one on each velocity component. A wall's normal velocity is zero
on its boundary face; beyond it the tangential ghost is -u (no-slip) or u (free-slip), a periodic
side wraps. Moving walls, inflow and outflow sides are refused.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from twophase.errors import InputError
from twophase.grid import StaggeredGrid

from .boundary import FluidBoundaries
from .operators import divergence_cell, subtract_gradient_faces
from .pressure import PressureSolver
from .projection import DIVERGENCE_TOL

KINDS = ("no-slip", "free-slip", "periodic")


def _component_laplacian(n_along: int, n_across: int, normal_periodic: bool, tangent_kinds, dx: float):
    """The five-point Laplacian (1/m^2) of one velocity component on its unknown faces.

    The component lives on (n_along + 1, n_across) faces (n_along cells in its own direction).
    Unknowns: the interior faces 1..n_along-1 (the boundary faces carry the wall's zero normal
    velocity), or 0..n_along-1 when that direction is periodic. tangent_kinds: the kinds of the two
    sides across. Returns (L, index of each unknown in the (n_along + 1) * n_across face array)."""
    first, last = (0, n_along - 1) if normal_periodic else (1, n_along - 1)
    along = np.arange(first, last + 1)
    na = along.size
    k = np.arange(na * n_across).reshape(na, n_across)
    rows, cols, vals = [], [], []

    def add(r, c, v):
        rows.append(r.ravel())
        cols.append(c.ravel())
        vals.append(np.broadcast_to(v, r.shape).ravel())

    diag = np.full((na, n_across), -4.0)
    # along the component: neighbours i +- 1 (a boundary face is a zero normal velocity)
    if normal_periodic:
        add(k, np.roll(k, -1, axis=0), 1.0)
        add(k, np.roll(k, 1, axis=0), 1.0)
    else:
        add(k[1:], k[:-1], 1.0)
        add(k[:-1], k[1:], 1.0)
    # across it: neighbours j +- 1, ghosts beyond the two sides
    lo_kind, hi_kind = tangent_kinds
    if lo_kind == "periodic":
        add(k, np.roll(k, 1, axis=1), 1.0)
        add(k, np.roll(k, -1, axis=1), 1.0)
    else:
        add(k[:, 1:], k[:, :-1], 1.0)
        add(k[:, :-1], k[:, 1:], 1.0)
        diag[:, 0] += -1.0 if lo_kind == "no-slip" else 1.0
        diag[:, -1] += -1.0 if hi_kind == "no-slip" else 1.0
    add(k, k, diag)
    n = na * n_across
    L = sp.csr_matrix((np.concatenate(vals) / dx ** 2, (np.concatenate(rows), np.concatenate(cols))), shape=(n, n))
    index = (along[:, None] * n_across + np.arange(n_across)[None, :]).ravel()
    return L, index


class VariableDensityFlow:
    """The implicit creeping-flow step above on ``grid`` with walls ``boundaries`` and dynamic
    viscosity ``viscosity`` (Pa s). Counters: pressure_solves, last_pressure_iterations,
    pressure_converged (of the last step)."""

    def __init__(self, grid: StaggeredGrid, boundaries, viscosity: float):
        if not isinstance(boundaries, FluidBoundaries):
            boundaries = FluidBoundaries.from_scene(boundaries)
        for s in ("left", "right", "bottom", "top"):
            kind = boundaries.kind(s)
            if kind not in KINDS:
                raise InputError(f"boundaries.{s}.kind = {kind!r} is not supported with a liquid and solids together: "
                                 f"use one of {', '.join(KINDS)}")
            if kind != "periodic" and boundaries.max_wall_speed(0.0) > 0:
                raise InputError(f"boundaries.{s}: the walls of a suspension are at rest (velocity 0)")
        self.grid = grid
        self.viscosity = float(viscosity)
        self.boundaries = boundaries
        b = boundaries
        px, py = b.periodic_x, b.periodic_y
        self.L_u, self.index_u = _component_laplacian(grid.nx, grid.ny, px, (b.kind("bottom"), b.kind("top")), grid.dx)
        # v runs along y: transpose its layout to (ny + 1, nx) for the assembly, back after
        self.L_v, idx = _component_laplacian(grid.ny, grid.nx, py, (b.kind("left"), b.kind("right")), grid.dx)
        jv, iv = np.divmod(idx, grid.nx)
        self.index_v = iv * (grid.ny + 1) + jv
        one_u, one_v = np.ones(grid.shape("u")), np.ones(grid.shape("v"))
        self.pressure = PressureSolver(grid, one_u, one_v, b.pressure_kinds())
        self.pressure_solves = 0
        self.last_pressure_iterations = 0
        self.pressure_converged = True

    def _viscous(self, L, index, rho, damping, rhs, dt):
        """Solve (rho/dt + c - mu L) x = rhs on the unknown faces; returns x on them."""
        r = rho.ravel()[index] / dt + damping.ravel()[index]
        if self.viscosity == 0.0:
            return rhs.ravel()[index] / r
        A = (sp.diags(r) - self.viscosity * L).tocsc()
        return spla.spsolve(A, rhs.ravel()[index])

    def step(self, u, v, rho_u, rho_v, force_u, force_v, gravity, dt, p0=None, rho_cells=None,
             velocity_scale=0.0):
        """One step of length dt (s) from the face velocities (u, v) (m/s) with the face densities
        rho (kg/m^3), force densities f (N/m^3) and the cell densities rho_cells (kg/m^3) for the
        buoyancy's restoring term (None: none); returns (u, v, p) at the end. velocity_scale (m/s):
        the speed the divergence tolerance is relative to, besides the predicted velocities."""
        g = self.grid
        gx, gy = gravity
        damp_u, damp_v = self.buoyancy_damping(rho_cells, gravity, dt)
        # the part of the force that a pressure of x alone (u-faces) and of y alone (v-faces)
        # balances exactly: the mean along each row of faces, integrated into p_bar, is left out of
        # the solve, so that its tolerance is relative to the flow, not to the hydrostatic dt g
        Fu, Fv = rho_u * gx + force_u, rho_v * gy + force_v
        Fu_bar = self._balanced(Fu, 0, self.boundaries.periodic_x)
        Fv_bar = self._balanced(Fv, 1, self.boundaries.periodic_y)
        ru = rho_u * u / dt + Fu - Fu_bar
        rv = rho_v * v / dt + Fv - Fv_bar
        un = np.zeros(g.shape("u"))
        vn = np.zeros(g.shape("v"))
        un.ravel()[self.index_u] = self._viscous(self.L_u, self.index_u, rho_u, damp_u, ru, dt)
        vn.ravel()[self.index_v] = self._viscous(self.L_v, self.index_v, rho_v, damp_v, rv, dt)
        if self.boundaries.periodic_x:
            un[-1] = un[0]
        if self.boundaries.periodic_y:
            vn[:, -1] = vn[:, 0]
        solver = self.pressure
        solver.set_coefficients(1.0 / (rho_u + dt * damp_u), 1.0 / (rho_v + dt * damp_v))
        rhs = divergence_cell(un, vn, g.dx) / dt
        scale = max(float(np.abs(un).max()), float(np.abs(vn).max()), velocity_scale)
        atol = DIVERGENCE_TOL * scale / (g.dx * dt) * np.sqrt(rhs.size)
        p_bar = self._pressure_of(Fu_bar[:, 0], Fv_bar[0, :])
        if float(np.linalg.norm(rhs)) <= atol:  # nothing to project (a column one cell wide, a fluid at rest)
            p = np.zeros_like(rhs)
            solver.last_iterations, solver.converged = 0, True
        else:
            p = solver.solve(rhs, None if p0 is None else p0 - p_bar, rtol=1e-10, atol=atol, maxiter=300)
        subtract_gradient_faces(un, vn, p, solver.beta_u, solver.beta_v, dt, g.dx, *solver.codes)
        p = p + p_bar
        self.pressure_solves += 1
        self.last_pressure_iterations = self.pressure.last_iterations
        self.pressure_converged = bool(self.pressure.converged)
        return un, vn, p

    def _balanced(self, F, axis, periodic):
        """The mean of the face force density F across ``axis``'s rows of faces (zero on a periodic
        axis, where no pressure difference can hold a net force), broadcast back to F's shape."""
        if periodic:
            return np.zeros_like(F)
        return np.broadcast_to(F.mean(axis=1 - axis, keepdims=True), F.shape).copy()

    def _pressure_of(self, fu_bar, fv_bar):
        """p_bar (Pa) at the cells with d p_bar/dx = fu_bar on the u-faces and d p_bar/dy = fv_bar on
        the v-faces (the interior ones), 0 in the first cell."""
        g = self.grid
        px = np.concatenate([[0.0], np.cumsum(fu_bar[1:-1] * g.dx)])
        py = np.concatenate([[0.0], np.cumsum(fv_bar[1:-1] * g.dx)])
        return px[:, None] + py[None, :]

    def buoyancy_damping(self, rho_cells, gravity, dt):
        """c = dt max(g_k d rho/dx_k, 0) on the interior faces (kg/(m^3 s)), with rho the cell
        densities averaged across axis k (the mean stratification along it: the cell-to-cell noise of
        a particle field would otherwise make c, and so 1/rho', jump from face to face)."""
        g = self.grid
        cu, cv = np.zeros(g.shape("u")), np.zeros(g.shape("v"))
        if rho_cells is None:
            return cu, cv
        gx, gy = gravity
        cu[1:-1] = dt * np.maximum(gx * np.diff(rho_cells.mean(axis=1)) / g.dx, 0.0)[:, None]
        cv[:, 1:-1] = dt * np.maximum(gy * np.diff(rho_cells.mean(axis=0)) / g.dx, 0.0)[None, :]
        return cu, cv
