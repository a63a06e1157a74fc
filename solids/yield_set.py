"""Projection of a stress onto the convex yield set K of the frictional model.

docs/theory.md §3 shows that the Srivastava–Sundaresan stress (report CHC-PR-072 eq. 3, 5-7) is
an associated flow rule on a convex set: in the plane of the pressure p (compression positive) and
the deviatoric magnitude q = |sigma'|, the envelope is traced by the parameter b in [0, n/(n-1)],

    p(b) = p_c b^(n-1),    q(b) = sqrt(2) A = sqrt(2) sin(phi) p_c b^(n-1) (n - (n-1) b),

and the strain rate that the formulas assign to the point b has the ratio

    tr(eps) / |S| = kappa(b) = sqrt(2) n sin(phi) (1 - b),

which is exactly the outward normal of the curve in the Frobenius metric |sigma|^2 = 3 p^2 + q^2.
So the stress of a strain-rate direction is the point of K with that normal, and the closest point of
K to a trial stress x (Euclidean projection) is the boundary point sigma(b) with

    x - sigma(b) = t * (normal at b),  t >= 0    <=>    3 (p(b) - p0) = kappa(b) (q0 - q(b)),   (*)

a scalar root in b (bracketed: the left side minus the right changes sign between the apex b = 0 and
the compaction tip b = n/(n-1)). Trial points in the apex's or the tip's normal cone project onto
that vertex. The set is isotropic, so the projection keeps the eigenvectors of x and acts on its
principal values (Lewis 1996, convex spectral functions); in plane strain the principal values are
the two in-plane eigenvalues and sigma_zz.

Variants, all convex:
- critical-state (Schaeffer 1987): K = {p = p_c, q <= sqrt(2) sin(phi) p_c} — a flat disc;
- MFIX's switched n: n_dil = sqrt(3)/(2 sin phi) on the dilation branch b < 1 and n_com = 1.03 on the
  compaction branch b > 1; both branches meet at the critical state with zero slope, so K stays convex
  (for any pair: "mc-compaction" keeps the report's n on the dilation branch with n_com = 1.03);
- tension cut-off (report section 2.1): K intersected with the cone of non-tensile stresses
  (every principal value <= 0, tension positive), see project_principal;
- nu <= nu_min (p_c = 0): K = {0}, the material carries no stress.

Stresses are tension positive (sigma) throughout; p = -tr(sigma)/3.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .frictional_stress import CRITICAL_STATE as MODEL_CRITICAL  # critical-state (Schaeffer)
from .frictional_stress import SRIVASTAVA_SUNDARESAN as MODEL_SS  # Srivastava–Sundaresan


@njit(cache=True)
def _curve(b, p_c, sin_phi, n_dil, n_com):
    """(p, q, kappa) of the envelope at parameter b; n switches at the critical state b = 1."""
    n = n_dil if b < 1.0 else n_com
    bn = b ** (n - 1.0)
    p = p_c * bn
    q = math.sqrt(2.0) * sin_phi * p * (n - (n - 1.0) * b)
    kappa = math.sqrt(2.0) * n * sin_phi * (1.0 - b)
    return p, q, kappa


@njit(cache=True)
def project_pq_warm(p0, q0, p_c, sin_phi, n_dil, n_com, model, b_guess):
    """Closest point (p, q) of K to (p0, q0) in the metric 3 dp^2 + dq^2 (q0 >= 0), and the envelope
    parameter b of that point (-1 where (p0, q0) is inside K or projects onto a vertex).

    b_guess in (0, b_tip), e.g. the b of the same point at the previous ALG2 iteration, narrows
    the bracket of the root search to a few evaluations around it (the result is the same root);
    any other value starts from the whole bracket (0, b_tip)."""
    if p_c <= 0.0:
        return 0.0, 0.0, -1.0
    if model == MODEL_CRITICAL:
        qmax = math.sqrt(2.0) * sin_phi * p_c
        return p_c, min(q0, qmax), -1.0
    b_tip = n_com / (n_com - 1.0)
    p_tip = p_c * b_tip ** (n_com - 1.0)
    # inside?
    if 0.0 <= p0 <= p_tip:
        n = n_dil if p0 < p_c else n_com
        b0 = (p0 / p_c) ** (1.0 / (n - 1.0))
        q_edge = math.sqrt(2.0) * sin_phi * p0 * (n - (n - 1.0) * b0)
        if q0 <= q_edge:
            return p0, q0, -1.0
    kappa_apex = math.sqrt(2.0) * n_dil * sin_phi
    kappa_tip = math.sqrt(2.0) * n_com * sin_phi * (1.0 - b_tip)  # negative
    if -3.0 * p0 >= kappa_apex * q0:
        return 0.0, 0.0, -1.0
    if 3.0 * (p0 - p_tip) >= -kappa_tip * q0:
        return p_tip, 0.0, -1.0
    # root of F(b) = 3 (p(b) - p0) - kappa(b) (q0 - q(b)) on (0, b_tip): F(0) < 0 < F(b_tip);
    # regula falsi with the Illinois modification (superlinear, always bracketed)
    lo, hi = 0.0, b_tip
    f_lo = -3.0 * p0 - kappa_apex * q0
    f_hi = 3.0 * (p_tip - p0) + kappa_tip * -q0
    if 0.0 < b_guess < b_tip:
        # bracket the root next to the guess: F is increasing in b, so step away from the guess
        # on the side the sign of F(guess) points to, growing the step fourfold, until F changes sign
        step = 1e-3 * b_tip
        p, q, kappa = _curve(b_guess, p_c, sin_phi, n_dil, n_com)
        f = 3.0 * (p - p0) - kappa * (q0 - q)
        if f > 0.0:
            hi, f_hi = b_guess, f
            while b_guess - step > lo:
                p, q, kappa = _curve(b_guess - step, p_c, sin_phi, n_dil, n_com)
                f = 3.0 * (p - p0) - kappa * (q0 - q)
                if f > 0.0:
                    hi, f_hi = b_guess - step, f
                    step *= 4.0
                else:
                    lo, f_lo = b_guess - step, f
                    break
        else:
            lo, f_lo = b_guess, f
            while b_guess + step < hi:
                p, q, kappa = _curve(b_guess + step, p_c, sin_phi, n_dil, n_com)
                f = 3.0 * (p - p0) - kappa * (q0 - q)
                if f > 0.0:
                    hi, f_hi = b_guess + step, f
                    break
                lo, f_lo = b_guess + step, f
                step *= 4.0
    side = 0
    p = q = 0.0
    b = 0.5 * (lo + hi)
    for _ in range(200):
        b = (lo * f_hi - hi * f_lo) / (f_hi - f_lo)
        if not (lo < b < hi):
            b = 0.5 * (lo + hi)
        p, q, kappa = _curve(b, p_c, sin_phi, n_dil, n_com)
        f = 3.0 * (p - p0) - kappa * (q0 - q)
        if f > 0.0:
            hi, f_hi = b, f
            if side == 1:
                f_lo *= 0.5
            side = 1
        else:
            lo, f_lo = b, f
            if side == -1:
                f_hi *= 0.5
            side = -1
        if hi - lo < 1e-14 * hi or abs(f) <= 1e-15 * (p_c + abs(p0) + q0):
            break
    return p, q, b


@njit(cache=True)
def project_pq(p0, q0, p_c, sin_phi, n_dil, n_com, model):
    """Closest point (p, q) of K to (p0, q0) in the metric 3 dp^2 + dq^2 (q0 >= 0)."""
    p, q, _ = project_pq_warm(p0, q0, p_c, sin_phi, n_dil, n_com, model, -1.0)
    return p, q


@njit(cache=True)
def _project_principal(s1, s2, s3, p_c, sin_phi, n_dil, n_com, model):
    """Project principal stresses (tension positive) onto K (no cut-off)."""
    p0 = -(s1 + s2 + s3) / 3.0
    d1, d2, d3 = s1 + p0, s2 + p0, s3 + p0
    q0 = math.sqrt(d1 * d1 + d2 * d2 + d3 * d3)
    p, q = project_pq(p0, q0, p_c, sin_phi, n_dil, n_com, model)
    if q0 > 0.0:
        f = q / q0
        return -p + f * d1, -p + f * d2, -p + f * d3
    return -p, -p, -p


@njit(cache=True)
def project_principal(s1, s2, s3, p_c, sin_phi, n_dil, n_com, model, cutoff):
    """Project principal stresses onto K, or with the tension cut-off onto K ∩ {s_i <= 0}.

    The cut-off projection follows from the optimality condition y = P_K(x - beta e_1), beta >= 0,
    for the largest principal value (constraint y_1 <= 0 with multiplier beta): since P_K is
    monotone, y_1(beta) decreases with beta and a bisection finds beta with y_1 = 0. If the second
    value is then tensile too, both are held at zero and the third is clipped to the segment of
    the compressive axis that lies in K."""
    a1, a2, a3 = _project_principal(s1, s2, s3, p_c, sin_phi, n_dil, n_com, model)
    if not cutoff or (a1 <= 0.0 and a2 <= 0.0 and a3 <= 0.0):
        return a1, a2, a3
    # sort descending, remembering where each value came from
    x = np.array([s1, s2, s3])
    order = np.argsort(-x)
    x1, x2, x3 = x[order[0]], x[order[1]], x[order[2]]
    scale = p_c + abs(x1) + abs(x2) + abs(x3)
    hi = scale
    for _ in range(60):
        y1, y2, y3 = _project_principal(x1 - hi, x2, x3, p_c, sin_phi, n_dil, n_com, model)
        if y1 <= 0.0:
            break
        hi *= 2.0
    lo = 0.0
    g_lo = a1
    g_hi = y1
    side = 0
    mid = hi
    for _ in range(200):
        mid = (lo * g_hi - hi * g_lo) / (g_hi - g_lo) if g_hi != g_lo else 0.5 * (lo + hi)
        if not (lo < mid < hi):
            mid = 0.5 * (lo + hi)
        y1, y2, y3 = _project_principal(x1 - mid, x2, x3, p_c, sin_phi, n_dil, n_com, model)
        if y1 > 0.0:
            lo, g_lo = mid, y1
            if side == 1:
                g_hi *= 0.5
            side = 1
        else:
            hi, g_hi = mid, y1
            if side == -1:
                g_lo *= 0.5
            side = -1
        if hi - lo <= 1e-14 * scale or abs(y1) <= 1e-14 * scale:
            break
    y1, y2, y3 = _project_principal(x1 - mid, x2, x3, p_c, sin_phi, n_dil, n_com, model)
    y1 = min(y1, 0.0)
    if y2 > 0.0:
        # both larger values at zero: y = (0, 0, t), t in [t_lo, 0] where (0, 0, t) is in K
        t_lo, t_hi = -3.0 * scale, 0.0
        for _ in range(100):
            t = 0.5 * (t_lo + t_hi)
            z1, z2, z3 = _project_principal(0.0, 0.0, t, p_c, sin_phi, n_dil, n_com, model)
            if abs(z1) + abs(z2) + abs(z3 - t) <= 1e-12 * scale:
                t_hi = t  # feasible: the segment extends at least to t
            else:
                t_lo = t
            if t_hi - t_lo <= 1e-14 * scale:
                break
        y1, y2, y3 = 0.0, 0.0, min(max(x3, t_hi), 0.0)
    out = np.empty(3)
    out[order[0]] = y1
    out[order[1]] = y2
    out[order[2]] = y3
    return out[0], out[1], out[2]


@njit(cache=True)
def _in_plane(sxx, syy, sxy):
    """In-plane principal values s1 >= s2 and (cos 2 theta, sin 2 theta) of their directions."""
    c = 0.5 * (sxx + syy)
    h = 0.5 * (sxx - syy)
    rad = math.sqrt(h * h + sxy * sxy)
    if rad > 0.0:
        return c + rad, c - rad, h / rad, sxy / rad
    return c, c, 1.0, 0.0


@njit(cache=True)
def _from_principal(t1, t2, t3, cos2, sin2):
    """(sxx, syy, szz, sxy) from in-plane principal values t1, t2 on the directions (cos2, sin2)."""
    cc = 0.5 * (t1 + t2)
    hh = 0.5 * (t1 - t2)
    return cc + hh * cos2, cc - hh * cos2, t3, hh * sin2


@njit(cache=True)
def project_stress(sxx, syy, szz, sxy, p_c, sin_phi, n_dil, n_com, model, cutoff):
    """Project a plane-strain stress (sxx, syy, szz, sxy) onto K; the eigenvectors are kept."""
    s1, s2, cos2, sin2 = _in_plane(sxx, syy, sxy)
    t1, t2, t3 = project_principal(s1, s2, szz, p_c, sin_phi, n_dil, n_com, model, cutoff)
    return _from_principal(t1, t2, t3, cos2, sin2)


@njit(cache=True)
def project_stress_warm(sxx, syy, szz, sxy, p_c, sin_phi, n_dil, n_com, model, cutoff, b_guess):
    """project_stress with a warm-started root search (project_pq_warm): returns the projected
    (sxx, syy, szz, sxy) and the envelope parameter b to pass as the next guess. Where the tension
    cut-off is active it falls back on project_stress (b = -1)."""
    s1, s2, cos2, sin2 = _in_plane(sxx, syy, sxy)
    p0 = -(s1 + s2 + szz) / 3.0
    d1, d2, d3 = s1 + p0, s2 + p0, szz + p0
    q0 = math.sqrt(d1 * d1 + d2 * d2 + d3 * d3)
    p, q, b = project_pq_warm(p0, q0, p_c, sin_phi, n_dil, n_com, model, b_guess)
    f = q / q0 if q0 > 0.0 else 0.0
    t1, t2, t3 = -p + f * d1, -p + f * d2, -p + f * d3
    if cutoff and (t1 > 0.0 or t2 > 0.0 or t3 > 0.0):
        a1, a2, a3, a4 = project_stress(sxx, syy, szz, sxy, p_c, sin_phi, n_dil, n_com, model, cutoff)
        return a1, a2, a3, a4, -1.0
    a1, a2, a3, a4 = _from_principal(t1, t2, t3, cos2, sin2)
    return a1, a2, a3, a4, b


@njit(cache=True)
def project_critical_state(sxx, syy, szz, sxy, p_c, kappa, r, sin_phi):
    """The critical-state (Schaeffer) stress update, with the pressure implicit in the compaction.

    The critical-state pressure follows the packing, p = p_c(nu^{n+1}) (report eq. 5). Over a step,
    nu^{n+1} = nu^n exp(-dt tr eps) gives, linearised, p = p_c - kappa tr eps with the compaction
    stiffness kappa = dt nu dp_c/dnu (Pa s), p >= 0 (the packing separates rather than pulls). This
    volumetric law has the convex conjugate dissipation psi_v*(p) = (p - p_c)^2 / (2 kappa), p >= 0.
    The shear is bounded by Mohr–Coulomb, q <= k min(p, p_c), k = sqrt(2) sin(phi) (q = |sigma'|,
    Frobenius; in plane strain at yield sigma_1/sigma_3 = (1 + sin phi)/(1 - sin phi)): a cylinder
    of radius k p_c (critical-state flow, no volume change) for p >= p_c, capped below by the
    Mohr–Coulomb cone (a looser-than-critical state cannot carry more shear than its pressure
    allows, and dilates). min(p, p_c) is concave, so the set is convex and the update

        sigma = argmin  psi_v*(p) + |sigma - x|^2 / (2 r)   over  q <= k min(p, p_c),

    at the trial x = lambda + r eps (p0 = -tr x / 3, q0 = |x'|, metric |sigma|^2 = 3 p^2 + q^2), is
    an exact proximal map: ALG2 keeps its convergence (the rigid disc p = p_c, q <= k p_c, the limit
    kappa -> 0, leaves the volume change undetermined and ALG2 did not converge, measured). The
    one-dimensional problem in p is piecewise quadratic: with s0 the trial deviator,

        no shear limit:  p = (r p_c + 3 kappa p0) / (r + 3 kappa)
        on the cone:     p = (r p_c + 3 kappa p0 + kappa k q0) / (r + 3 kappa + kappa k^2), p <= p_c,

    then p >= 0 and s = s0 min(1, k min(p, p_c) / q0). kappa -> infinity (nu near nu_max) is
    incompressible. Returns (sxx, syy, szz, sxy)."""
    k = math.sqrt(2.0) * sin_phi
    p0 = -(sxx + syy + szz) / 3.0
    dxx, dyy, dzz = sxx + p0, syy + p0, szz + p0
    q0 = math.sqrt(dxx * dxx + dyy * dyy + dzz * dzz + 2.0 * sxy * sxy)
    p = (r * p_c + 3.0 * kappa * p0) / (r + 3.0 * kappa)
    if p < p_c and q0 > k * p:
        p = (r * p_c + 3.0 * kappa * p0 + kappa * k * q0) / (r + 3.0 * kappa + kappa * k * k)
        p = min(p, p_c)
    if p <= 0.0:
        return 0.0, 0.0, 0.0, 0.0
    qmax = k * min(p, p_c)
    f = 1.0 if q0 <= qmax else qmax / q0
    return -p + f * dxx, -p + f * dyy, -p + f * dzz, f * sxy


__all__ = ["project_pq", "project_pq_warm", "project_principal", "project_stress", "project_stress_warm", "project_critical_state", "MODEL_SS", "MODEL_CRITICAL"]
_ = np  # numpy kept for callers that vectorise around these kernels
