"""The variable-coefficient pressure equation and its algebraic-multigrid solver.

On the cells of the MAC grid we solve

    div(beta grad p) = f,      discretised with the five-point stencil
    sum over the four faces F of cell C:  beta_F (p_N(F) - p_C) / dx^2  =  f_C

with beta on the faces (beta_u on vertical faces, beta_v on horizontal ones). For the fluid alone
beta = 1/rho; in the two-phase mode it carries the fluid fraction, beta = (1 - nu)/rho_f, and f the
mixture divergence (docs/theory.md §6). Boundary sides are

* ``neumann``: no flux through the boundary face (its velocity is prescribed);
* ``dirichlet``: p = 0 on the boundary face, ``beta_F (0 - p_C) / (dx/2)`` -- second order overall;
* ``periodic``: the first and last columns (rows) are neighbours.

The matrix A = -(discrete operator) is symmetric positive semi-definite. It is solved by conjugate
gradients preconditioned with one V-cycle of a Ruge-Stueben (classical) AMG hierarchy from pyamg
(or smoothed aggregation): RS is the faster of the two on this five-point operator
(tests/benchmarks/bench_fluid_poisson.py times both). When no side is Dirichlet the constant is a null
vector: the right-hand side is made mean-free (its mean is the compatibility defect, kept in
``compatibility_defect``), the search directions are kept mean-free, and the mean of p is set to 0.

The hierarchy is the expensive part of a solve. It is built once and kept while the coefficients are
unchanged: :meth:`PressureSolver.set_coefficients` compares the new beta with the old (exactly) and
rebuilds only when they differ. Reusing a hierarchy for a changed operator is slower than rebuilding
(for an operator that changed by more than a few per cent), so a change always rebuilds;
tests/benchmarks/bench_fluid_flow.py measures what reuse saves when it is unchanged.
"""
from __future__ import annotations

import time as _time

import numpy as np
import pyamg
import scipy.sparse as sp
from numba import njit

from twophase.grid import StaggeredGrid

from .boundary import DIRICHLET, PERIODIC, PRESSURE_KINDS, SIDES

AMG_METHODS = ("ruge-stuben", "smoothed-aggregation")


@njit(cache=True)
def _assemble(beta_u, beta_v, dx, left, right, bottom, top):
    """COO triplets of A = -div(beta grad .) on the (nx, ny) cells, cell k = i * ny + j."""
    nx, ny = beta_u.shape[0] - 1, beta_u.shape[1]
    n = nx * ny
    rows = np.empty(5 * n, np.int64)
    cols = np.empty(5 * n, np.int64)
    vals = np.empty(5 * n)
    inv = 1.0 / (dx * dx)
    m = 0
    for i in range(nx):
        for j in range(ny):
            k = i * ny + j
            diag = 0.0
            # the four faces: (coefficient, neighbour cell or -1 for a boundary face, side code)
            for face in range(4):
                if face == 0:      # west face u[i, j]
                    b = beta_u[i, j]
                    nb = k - ny if i > 0 else ((nx - 1) * ny + j if left == PERIODIC else -1)
                    side = left
                elif face == 1:    # east face u[i+1, j]
                    b = beta_u[i + 1, j] if not (i == nx - 1 and right == PERIODIC) else beta_u[0, j]
                    nb = k + ny if i < nx - 1 else (j if right == PERIODIC else -1)
                    side = right
                elif face == 2:    # south face v[i, j]
                    b = beta_v[i, j]
                    nb = k - 1 if j > 0 else (i * ny + ny - 1 if bottom == PERIODIC else -1)
                    side = bottom
                else:              # north face v[i, j+1]
                    b = beta_v[i, j + 1] if not (j == ny - 1 and top == PERIODIC) else beta_v[i, 0]
                    nb = k + 1 if j < ny - 1 else (i * ny if top == PERIODIC else -1)
                    side = top
                if nb >= 0:
                    if nb != k:    # a one-cell periodic direction couples a cell to itself: no flux
                        rows[m] = k
                        cols[m] = nb
                        vals[m] = -b * inv
                        m += 1
                        diag += b * inv
                elif side == DIRICHLET:
                    diag += 2.0 * b * inv
            rows[m] = k
            cols[m] = k
            vals[m] = diag
            m += 1
    return rows[:m], cols[:m], vals[:m]


@njit(cache=True)
def _dot(a, b):
    """a . b by a plain loop: a BLAS ddot spawns threads, which on a shared two-core machine wait on
    each other (measured 9 ms instead of 0.07 ms for 262k entries under load)."""
    s = 0.0
    for k in range(a.size):
        s += a[k] * b[k]
    return s


@njit(cache=True)
def _dense_matvec(M, b):
    """M b by plain loops (see _dot: no BLAS threads in the solve)."""
    out = np.zeros(M.shape[0])
    for i in range(M.shape[0]):
        s = 0.0
        for j in range(M.shape[1]):
            s += M[i, j] * b[j]
        out[i] = s
    return out


def _norm(a):
    return np.sqrt(_dot(a, a))


def _side_codes(bc) -> tuple[int, int, int, int]:
    kinds = dict(bc)
    for s in SIDES:
        if kinds.get(s) not in PRESSURE_KINDS:
            raise ValueError(f"pressure boundary {s} must be one of {', '.join(PRESSURE_KINDS)}, got {kinds.get(s)!r}")
    for a, b in (("left", "right"), ("bottom", "top")):
        if (kinds[a] == "periodic") != (kinds[b] == "periodic"):
            raise ValueError(f"pressure boundaries {a} and {b} must both be periodic or neither")
    return tuple(PRESSURE_KINDS[kinds[s]] for s in SIDES)


class PressureSolver:
    """Solves div(beta grad p) = f on ``grid``'s cells (see the module docstring).

    grid              the StaggeredGrid
    beta_u, beta_v    face coefficients, shapes grid.shape("u") and grid.shape("v"); > 0 inside
                      (a zero face blocks the flux; isolated regions are not handled)
    bc                mapping side -> "neumann" | "dirichlet" | "periodic" for left, right, bottom, top
    amg               "ruge-stuben" (default) or "smoothed-aggregation"
    max_coarse        size of the coarsest level, solved by its dense pseudo-inverse

    Counters: ``builds`` (hierarchies built), ``setup_seconds`` (their total time),
    ``last_iterations``, ``last_residual`` (relative, true residual), ``converged``.
    """

    def __init__(self, grid: StaggeredGrid, beta_u, beta_v, bc, *, amg: str = "ruge-stuben",
                 max_coarse: int = 100):
        if amg not in AMG_METHODS:
            raise ValueError(f"amg must be one of {', '.join(AMG_METHODS)}, got {amg!r}")
        self.grid = grid
        self.amg = amg
        self.max_coarse = int(max_coarse)
        self.codes = _side_codes(bc)
        self.bc = {s: dict(bc)[s] for s in SIDES}
        self.builds = 0
        self.setup_seconds = 0.0
        self.last_iterations = 0
        self.last_residual = 0.0
        self.converged = True
        self.compatibility_defect = 0.0
        self.beta_u = None
        self.beta_v = None
        self.set_coefficients(beta_u, beta_v)

    # --- the operator ------------------------------------------------------------------------
    def set_coefficients(self, beta_u, beta_v) -> bool:
        """Use new face coefficients; rebuild the AMG hierarchy only if they differ from the
        current ones. Returns True when it rebuilt."""
        beta_u = np.array(beta_u, dtype=np.float64, copy=True)
        beta_v = np.array(beta_v, dtype=np.float64, copy=True)
        if beta_u.shape != self.grid.shape("u") or beta_v.shape != self.grid.shape("v"):
            raise ValueError(f"beta_u must have shape {self.grid.shape('u')} and beta_v {self.grid.shape('v')}")
        if not (np.all(np.isfinite(beta_u)) and np.all(np.isfinite(beta_v)) and beta_u.min() >= 0 and beta_v.min() >= 0):
            raise ValueError("pressure coefficients beta must be finite and non-negative")
        if (self.beta_u is not None and np.array_equal(beta_u, self.beta_u)
                and np.array_equal(beta_v, self.beta_v)):
            return False
        self.beta_u, self.beta_v = beta_u, beta_v
        self._build()
        return True

    def _build(self):
        start = _time.perf_counter()
        g = self.grid
        rows, cols, vals = _assemble(self.beta_u, self.beta_v, g.dx, *self.codes)
        n = g.nx * g.ny
        self.matrix = sp.csr_matrix((vals, (rows, cols)), shape=(n, n))
        self.matrix.sum_duplicates()
        left, right, bottom, top = self.codes
        dirichlet_flux = 0.0
        if left == DIRICHLET:
            dirichlet_flux += self.beta_u[0].sum()
        if right == DIRICHLET:
            dirichlet_flux += self.beta_u[-1].sum()
        if bottom == DIRICHLET:
            dirichlet_flux += self.beta_v[:, 0].sum()
        if top == DIRICHLET:
            dirichlet_flux += self.beta_v[:, -1].sum()
        self.singular = dirichlet_flux == 0.0
        if self.amg == "ruge-stuben":
            self.hierarchy = pyamg.ruge_stuben_solver(self.matrix, max_coarse=self.max_coarse)
        else:
            self.hierarchy = pyamg.smoothed_aggregation_solver(self.matrix, symmetry="symmetric",
                                                                max_coarse=self.max_coarse)
        self._coarse_inverse = np.linalg.pinv(self.hierarchy.levels[-1].A.toarray())
        self.builds += 1
        self.setup_seconds += _time.perf_counter() - start

    def _v_cycle(self, b: np.ndarray) -> np.ndarray:
        """One V-cycle of the hierarchy from a zero guess: the (symmetric) preconditioner.

        The recursion of pyamg's MultilevelSolver.solve, with the coarsest level solved by its
        stored pseudo-inverse; written out so that no BLAS call (norms, dense solve) runs inside the
        iteration (see _dot)."""
        levels = self.hierarchy.levels
        rhs = [b]
        xs = []
        for lvl in levels[:-1]:
            x = np.zeros_like(rhs[-1])
            lvl.presmoother(lvl.A, x, rhs[-1])
            xs.append(x)
            rhs.append(lvl.R @ (rhs[-1] - lvl.A @ x))
        e = _dense_matvec(self._coarse_inverse, rhs[-1])
        for k in range(len(levels) - 2, -1, -1):
            lvl = levels[k]
            x = xs[k]
            x += lvl.P @ e
            lvl.postsmoother(lvl.A, x, rhs[k])
            e = x
        return e

    def rebuild(self) -> None:
        """Rebuild the hierarchy for the current coefficients (to measure what reuse saves)."""
        self._build()

    def apply(self, p: np.ndarray) -> np.ndarray:
        """The discrete div(beta grad p) of a cell field p (Pa -> Pa beta / m^2)."""
        return -(self.matrix @ np.ravel(p)).reshape(self.grid.shape("cell"))

    # --- the solve ---------------------------------------------------------------------------
    def solve(self, rhs: np.ndarray, p0: np.ndarray | None = None, *, rtol: float = 1e-10,
              atol: float = 0.0, maxiter: int = 300) -> np.ndarray:
        """p with div(beta grad p) = rhs, by AMG-preconditioned conjugate gradients from p0.

        Stops when ||r||_2 <= max(rtol ||rhs||_2, atol) (rhs made mean-free first when singular); starts
        from p0 only where its residual is below that of 0.
        """
        shape = self.grid.shape("cell")
        A = self.matrix
        b = -np.ascontiguousarray(rhs, dtype=np.float64).ravel()
        if b.size != A.shape[0]:
            raise ValueError(f"rhs must have the cell shape {shape}")
        if self.singular:
            self.compatibility_defect = -float(b.mean())
            b = b - b.mean()
        # CG reaches an accuracy relative to its first residual, not to b: a guess farther from the
        # solution than zero is (a warm start from a step whose pressure had another offset) would put
        # the tolerance below that floor, so the solve starts from whichever of p0 and 0 is closer.
        bnorm = _norm(b)
        x = np.zeros_like(b)
        r = b.copy()
        if p0 is not None:
            x0 = np.array(p0, dtype=np.float64).ravel()
            r0 = b - A @ x0
            if _norm(r0) < bnorm:
                x, r = x0, r0
        tol = max(rtol * bnorm, atol)
        it = 0
        rnorm = _norm(r)
        if rnorm > tol:
            z = self._v_cycle(r)
            if self.singular:
                z -= z.mean()
            d = z.copy()
            rz = _dot(r, z)
            while it < maxiter and rz > 0.0:  # rz <= 0: the residual is at the preconditioner's round-off
                Ad = A @ d
                alpha = rz / _dot(d, Ad)
                x += alpha * d
                r -= alpha * Ad
                it += 1
                rnorm = _norm(r)
                if rnorm <= tol:
                    break
                z = self._v_cycle(r)
                if self.singular:
                    z -= z.mean()
                rz_new = _dot(r, z)
                if not rz_new > 0.0:
                    break
                d *= rz_new / rz
                d += z
                rz = rz_new
        if self.singular:
            x -= x.mean()
        true_r = _norm(b - A @ x)
        self.last_iterations = it
        self.last_residual = float(true_r / bnorm) if bnorm > 0 else float(true_r)
        self.converged = bool(rnorm <= tol)
        return x.reshape(shape)
