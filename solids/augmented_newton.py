"""The implicit momentum step by the method of multipliers with a semismooth Newton inner solve.

The step is the convex problem of solids/momentum_solve.py,

    min over face velocities u:  f(u) + sum_k w_k psi_k(eps_k(u)),   f(u) = sum_f m_f/(2 dt) |u_f - u*_f|^2,

eps = B u + e0, psi_k the plastic dissipation (the support function of the yield set K_k; for the
critical-state model with the conjugate psi*(sigma) = (p - p_c)^2 / (2 kappa) on its shear bound).
The method of multipliers (Hestenes 1969, Powell 1969; Rockafellar 1976) keeps the stress lambda
and minimises, in turn, the augmented Lagrangian

    L_r(u; lambda) = f(u) + sum_k w_k M_r(eps_k(u) + lambda_k / r),
    M_r(z) = min_g psi(g) + r/2 |g - z|^2 = sigma : z - |sigma|^2 / (2 r) - psi*(sigma),
    sigma = prox_{r psi*}(r z)   (the projection onto K for a plain yield set),

over u, then updates lambda <- sigma(u). M_r is the Moreau envelope of psi: convex, with the
Lipschitz gradient sigma, so L_r(.; lambda) is a strongly convex C^1 function whose gradient

    grad L_r = M/dt (u - u*) + B^T W sigma(lambda + r eps(u))

is semismooth. Its generalised Hessian M/dt + r B^T W J B, J = d sigma / d x of the projection
(symmetric and between 0 and the identity in the Frobenius metric, since the projection is the
gradient of a convex function and firmly non-expansive), is a sparse SPD matrix: each Newton step is
one sparse factorisation; an Armijo line search on L_r makes it globally convergent (the SSNAL
scheme of Li, Sun & Toh 2018, SIAM J. Optim. 28). J is taken per point by central differences of
the exact projection (solids/yield_set.py) and clipped to [0, I] in that metric.

Coulomb walls (tangential faces next to a friction wall) enter the same way with the traction t in
[-tau, tau], tau = tan(delta) sigma_n from the stress at the start of the outer iteration.

Convergence: the Newton step on the velocities (m/s) and the primal residual |lambda_new - lambda|/r
(1/s, times dx: a velocity) are both held to tol times the step's velocity scale, as in ALG2.
"""
from __future__ import annotations

import math

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numba import njit, prange

from .yield_set import MODEL_CRITICAL, project_critical_state, project_stress_warm

ARMIJO = 1e-4  # sufficient decrease of the line search
START_PENALTY = 10.0  # the first outer iteration's r, in units of the caller's (ALG2's) r
PENALTY_GROWTH = 4.0  # r grows by this factor at each outer iteration ...
PENALTY_SPAN = 1e4  # ... up to this multiple of its first value
MAX_HALVINGS = 40
FD_STEP = 1e-6  # relative step of the central differences of the projection


@njit(cache=True)
def _project(x0, x1, x2, x3, p_c, kappa, r, sin_phi, n_dil, n_com, model, cutoff, b_guess):
    """The stress update of one point at the trial x: (sxx, syy, szz, sxy, b, psi*)."""
    if model == MODEL_CRITICAL:
        s0, s1, s2, s3 = project_critical_state(x0, x1, x2, x3, p_c, kappa, r, sin_phi)
        conj = 0.0
        if kappa > 0.0 and (s0 != 0.0 or s1 != 0.0 or s2 != 0.0):
            p = -(s0 + s1 + s2) / 3.0
            conj = (p - p_c) ** 2 / (2.0 * kappa)
        return s0, s1, s2, s3, -1.0, conj
    s0, s1, s2, s3, b = project_stress_warm(x0, x1, x2, x3, p_c, sin_phi, n_dil, n_com, model, cutoff, b_guess)
    return s0, s1, s2, s3, b, 0.0


@njit(cache=True, parallel=True)
def point_updates(lam, eps, r, p_c, kappa, points, sin_phi, n_dil, n_com, model, cutoff, b_env, sigma, value,
                  jac, with_jacobian):
    """At each listed point k: sigma_k = prox(lam_k + r eps_k) (eps: in-plane xx, yy, xy; zz = 0),
    value_k = sigma : z - |sigma|^2/(2 r) - psi*(sigma), z = eps + lam/r (the Moreau envelope M_r);
    with with_jacobian, jac_k = the 3 x 3 in-plane Hessian of M_r's r-scaled envelope in row form,
    G J (G = diag(1, 1, 2) the Frobenius weights of xx, yy, xy), symmetrised and clipped to
    eigenvalues in [0, 1] in the G metric."""
    g = np.array([1.0, 1.0, 2.0])
    comp = np.array([0, 1, 3])
    for j in prange(points.shape[0]):
        k = points[j]
        x = np.empty(4)
        x[0] = lam[k, 0] + r * eps[j, 0]
        x[1] = lam[k, 1] + r * eps[j, 1]
        x[2] = lam[k, 2]
        x[3] = lam[k, 3] + r * eps[j, 2]
        s0, s1, s2, s3, b, conj = _project(x[0], x[1], x[2], x[3], p_c[k], kappa[k], r, sin_phi, n_dil, n_com,
                                           model, cutoff, b_env[k])
        b_env[k] = b
        sigma[j, 0], sigma[j, 1], sigma[j, 2], sigma[j, 3] = s0, s1, s2, s3
        z0, z1, z2, z3 = x[0] / r, x[1] / r, x[2] / r, x[3] / r
        value[j] = (s0 * z0 + s1 * z1 + s2 * z2 + 2.0 * s3 * z3
                    - (s0 * s0 + s1 * s1 + s2 * s2 + 2.0 * s3 * s3) / (2.0 * r) - conj)
        if not with_jacobian:
            continue
        h = FD_STEP * (abs(x[0]) + abs(x[1]) + abs(x[2]) + abs(x[3]) + p_c[k]) + 1e-300
        D = np.empty((3, 3))
        for c in range(3):
            xp = x.copy()
            xm = x.copy()
            xp[comp[c]] += h
            xm[comp[c]] -= h
            a = _project(xp[0], xp[1], xp[2], xp[3], p_c[k], kappa[k], r, sin_phi, n_dil, n_com, model, cutoff, b)
            m = _project(xm[0], xm[1], xm[2], xm[3], p_c[k], kappa[k], r, sin_phi, n_dil, n_com, model, cutoff, b)
            D[0, c] = (a[0] - m[0]) / (2.0 * h)
            D[1, c] = (a[1] - m[1]) / (2.0 * h)
            D[2, c] = (a[3] - m[3]) / (2.0 * h)
        # S = G^(1/2) D G^(-1/2) is the derivative in orthonormal coordinates: symmetrise, clip to [0, 1]
        S = np.empty((3, 3))
        for a_ in range(3):
            for c in range(3):
                S[a_, c] = math.sqrt(g[a_]) * D[a_, c] / math.sqrt(g[c])
        S = 0.5 * (S + S.T)
        ev, V = np.linalg.eigh(S)
        for c in range(3):
            ev[c] = min(max(ev[c], 0.0), 1.0)
        S = (V * ev) @ V.T
        for a_ in range(3):
            for c in range(3):  # back to row form: G J = G^(1/2) S G^(1/2)
                jac[j, a_, c] = math.sqrt(g[a_]) * S[a_, c] * math.sqrt(g[c])


def spd_solve(A, b):
    """x = A^-1 b for a sparse symmetric positive definite A: SuperLU in its symmetric mode (a
    minimum-degree ordering of A + A^T, pivots taken on the diagonal, which an SPD matrix allows)."""
    lu = spla.splu(A.tocsc(), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options=dict(SymmetricMode=True))
    return lu.solve(b)


def _block_matrix(jac, weight, n_act):
    """The (3 n_act)^2 sparse matrix of the per-point 3 x 3 blocks weight_j jac_j in the row order
    of the strain-rate operator (all xx rows, then yy, then xy)."""
    j = np.arange(n_act)
    rows = (np.arange(3)[:, None, None] * n_act + j[None, None, :]).repeat(3, axis=1)
    cols = (np.arange(3)[None, :, None] * n_act + j[None, None, :]).repeat(3, axis=0)
    vals = np.transpose(jac, (1, 2, 0)) * weight[None, None, :]
    return sp.csr_matrix((vals.ravel(), (rows.ravel(), cols.ravel())), shape=(3 * n_act, 3 * n_act))


class NewtonProblem:
    """One step's data for the Newton solve (built by PlasticMomentumSolver.solve)."""

    def __init__(self, Ba, e_fixed, point_weight, diag, u_star, points, p_c, kappa, friction=None):
        self.Ba, self.BaT = Ba.tocsr(), Ba.T.tocsr()
        self.e_fixed = e_fixed
        self.point_weight = point_weight  # w_j of each active point (m^2 per unit depth)
        self.row_weight = np.concatenate([point_weight, point_weight, 2.0 * point_weight])
        self.diag = diag  # m/dt per free face
        self.u_star = u_star
        self.points = points
        self.p_c, self.kappa = p_c, kappa
        self.friction = friction  # (faces' positions among the free faces, length, U, normal point, normal
        #                           component, tan delta) of the Coulomb wall faces, or None


def newton_solve(solver, prob: NewtonProblem, u0, r, velocity_scale, max_outer=50, max_newton=30):
    """Minimise the step's problem from u0; updates solver.lam (and the wall tractions) in place.
    r: ALG2's penalty of this step (Pa s). The inner solves are inexact: each stops at a tenth of the
    last outer residual, the last at a tenth of tol.
    Returns (u on the free faces, iterations (Newton steps in all), converged, residual, history)."""
    lam, op = solver.lam, solver.op
    pts = prob.points
    n_act = len(pts)
    consts = (solver.sin_phi, solver.n_dil, solver.n_com, solver.model, solver.cutoff)
    sigma = np.zeros((n_act, 4))
    value = np.zeros(n_act)
    jac = np.zeros((n_act, 3, 3))
    u = u0.copy()
    tol = solver.tol
    r *= START_PENALTY
    r_max = r * PENALTY_SPAN
    history = []
    newton_steps = 0
    residual = math.inf
    rw = r / op.dx
    if prob.friction is not None:
        pos, length, U, normal_point, normal_comp, tan_delta = prob.friction
        lw = solver.lam_wall_free.copy()  # the traction on those faces (N/m^2 per unit depth)
        tau = np.zeros(len(pos))

    def evaluate(u, with_jacobian):
        eps = (prob.Ba @ u + prob.e_fixed).reshape(3, n_act).T.copy() if n_act else np.zeros((0, 3))
        if n_act:
            point_updates(lam, eps, r, prob.p_c, prob.kappa, pts, *consts, solver.b_env, sigma, value, jac,
                          with_jacobian)
        du = u - prob.u_star
        phi = 0.5 * float(prob.diag @ (du * du)) + float(prob.point_weight @ value)
        grad = prob.diag * du
        if n_act:
            grad += prob.BaT @ (prob.row_weight * np.concatenate([sigma[:, 0], sigma[:, 1], sigma[:, 3]]))
        hdiag = prob.diag.copy()
        if prob.friction is not None:
            trial = lw + rw * (u[pos] - U)
            t = np.clip(trial, -tau, tau)
            phi += float(length @ (t * trial / rw - t * t / (2.0 * rw)))
            np.add.at(grad, pos, length * t)
            np.add.at(hdiag, pos, length * rw * (np.abs(trial) < tau))
        return phi, grad, hdiag

    converged = False
    inner_tol = max(0.1 * tol, 1e-2)
    for outer in range(1, max_outer + 1):
        if outer > 1:
            r = min(r * PENALTY_GROWTH, r_max)
            rw = r / op.dx
        if prob.friction is not None:  # the Coulomb bound from the current normal stress
            tau = tan_delta * np.maximum(-lam[normal_point, normal_comp], 0.0)
        inner_ok = False
        phi, grad, hdiag = evaluate(u, True)
        for _ in range(max_newton):
            H = sp.diags(hdiag)
            if n_act:
                H = H + r * (prob.BaT @ _block_matrix(jac, prob.point_weight, n_act) @ prob.Ba)
            d = spd_solve(H, -grad)
            newton_steps += 1
            slope = float(grad @ d)
            t = 1.0
            for _h in range(MAX_HALVINGS):
                phi_t = evaluate(u + t * d, False)[0]
                if phi_t <= phi + ARMIJO * t * slope:
                    break
                t *= 0.5
            u = u + t * d
            phi, grad, hdiag = evaluate(u, True)
            step = t * float(np.abs(d).max()) if len(d) else 0.0
            scale = velocity_scale + (float(np.abs(u).max()) if len(u) else 0.0)
            history.append((outer, step / scale, t))
            if step <= inner_tol * scale:
                inner_ok = True
                break
        # multiplier update: lambda <- sigma(u)
        scale = velocity_scale + (float(np.abs(u).max()) if len(u) else 0.0)
        change = float(np.abs(sigma - lam[pts]).max()) / r if n_act else 0.0
        lam[pts] = sigma
        if prob.friction is not None and len(pos):
            new = np.clip(lw + rw * (u[pos] - U), -tau, tau)
            change = max(change, float(np.abs(new - lw).max()) / rw)
            lw = new
            solver.lam_wall_free = new
        residual = change * op.dx / scale
        history.append((outer, residual, -1.0))
        if residual <= tol and inner_ok and inner_tol <= tol:
            converged = True
            break
        inner_tol = max(0.1 * tol, 0.1 * residual)
    return u, newton_steps, converged, residual, history
