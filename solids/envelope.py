"""The yield envelope of the frictional model in principal-stress space (report CHC-PR-072 Figure 1,
eq. 3-7; Srivastava & Sundaresan 2003; docs/theory.md §4 item 6).

The stress of :func:`solids.frictional_stress.frictional_stress` is an isotropic function of the
strain rate: it shares the strain rate's principal axes, and with Delta_min = 0 it does not depend on
the strain rate's magnitude. So in plane strain the in-plane principal stresses depend only on the
*direction* of the in-plane principal strain rates (eps_1, eps_2) (eps_3 = 0), one angle theta:

    (eps_1, eps_2) = (cos theta, sin theta),         0 <= theta < 2 pi
    S_k(theta) = -sigma_kk(theta) / p_c               k = 1, 2 (and 3, out of plane)

(compression positive, normalised by p_c, dimensionless). As theta turns once the point
(S_1, S_2) traces the closed envelope, symmetric about S_1 = S_2 (swapping eps_1 and eps_2). Any
in-plane strain rate (eps_11, eps_22, eps_12) gives the point at the theta of its principal rates.
Landmarks:

* theta = 3 pi/4 (pure shear, eps_1 = -eps_2 < 0): the critical state (1 + sin phi, 1 - sin phi),
  the linear Mohr-Coulomb point; theta = -pi/4 gives its mirror.
* theta = pi (uniaxial compaction eps_1 = -1): e.g. (1.595, 0.748) for n = 1.03, phi = 30 deg.
* theta = 0 (uniaxial extension): the origin for n <= sqrt3/(2 sin phi).
* b clamped at n/(n-1) (strong compaction, n > ~2.8 at phi = 30 deg): the isotropic cap tip.

S_1 and S_2 are the stresses along the principal axes 1 and 2 of the strain rate, *not* sorted;
:func:`principal_stresses` sorts a stress's in-plane principal values (S_1 >= S_2) to place a
computed cell on the figure.

The curve is sampled adaptively in theta (segments longer than ``tol`` in the S plane are split,
down to a smallest step of 1e-9 rad). Where b tends to 0 with n close to 1, p = p_c b^(n-1) falls
to 0 only for b below round-off: the envelope there is the straight segment to the origin (the
stress direction no longer changes), which the polyline then contains as one segment.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from twophase.errors import InputError, check_range

from .frictional_stress import MODEL_CODES, N_FIXED, frictional_stress

_MIN_STEP = 1.0e-9   # smallest theta step of the adaptive sampling (rad)


class Envelope(NamedTuple):
    """A sampled yield envelope: theta (rad) and the principal stresses S1, S2 (in-plane) and S3
    (out of plane), compression positive, in units of p_c; the polyline is closed (last = first)."""

    theta: np.ndarray
    S1: np.ndarray
    S2: np.ndarray
    S3: np.ndarray


@njit(cache=True)
def _envelope_points(theta, sin_phi, n, model, cutoff, out):
    for k in range(theta.size):
        r = frictional_stress(math.cos(theta[k]), math.sin(theta[k]), 0.0, 1.0, sin_phi, n, 0.0,
                              model, N_FIXED, cutoff)
        out[0, k] = -r[3]
        out[1, k] = -r[4]
        out[2, k] = -r[5]


def _check(phi_deg, n, model):
    phi_deg = check_range("phi", phi_deg, 0, 90, lo_open=True, hi_open=True, unit="deg")
    if model not in MODEL_CODES:
        raise InputError(f"model = {model!r} is not valid: choose one of {', '.join(MODEL_CODES)}")
    n = check_range("n", n, 1, None, lo_open=True)
    return math.sin(math.radians(phi_deg)), n, MODEL_CODES[model]


def envelope_point(theta, phi_deg, n, *, tension_cutoff=False, model="srivastava-sundaresan"):
    """(S1, S2, S3)/p_c (compression positive) at the strain-rate angle(s) ``theta`` (rad).

    The in-plane principal strain rates are (cos theta, sin theta); phi_deg in degrees, n > 1.
    Returns three arrays of the shape of ``theta``. Raises InputError for bad phi, n or model.
    """
    sin_phi, n, code = _check(phi_deg, n, model)
    th = np.ascontiguousarray(np.atleast_1d(np.asarray(theta, dtype=np.float64)).ravel())
    out = np.empty((3, th.size))
    _envelope_points(th, sin_phi, n, code, bool(tension_cutoff), out)
    shape = np.shape(theta)
    return out[0].reshape(shape), out[1].reshape(shape), out[2].reshape(shape)


def yield_envelope(phi_deg, n, *, tension_cutoff=False, model="srivastava-sundaresan", tol=2.0e-3,
                   n_start=721) -> Envelope:
    """The closed yield envelope (report Figure 1) for friction angle phi_deg (deg) and exponent n.

    Locus of the principal stresses (S1, S2)/p_c over all in-plane strain-rate directions (module
    text), with or without the tension cut-off, for the Srivastava-Sundaresan or the critical-state
    model. Sampled from n_start uniform angles, refined until no segment is longer than ``tol``
    (in units of p_c) or the angle step reaches 1e-9 rad. Raises InputError for bad arguments.
    """
    sin_phi, n, code = _check(phi_deg, n, model)
    tol = check_range("tol", tol, 0, None, lo_open=True)
    cutoff = bool(tension_cutoff)
    theta = np.linspace(0.0, 2.0 * np.pi, int(n_start))
    pts = np.empty((3, theta.size))
    _envelope_points(theta, sin_phi, n, code, cutoff, pts)
    for _ in range(60):
        seg = np.hypot(np.diff(pts[0]), np.diff(pts[1]))
        step = np.diff(theta)
        split = np.flatnonzero((seg > tol) & (step > 2.0 * _MIN_STEP))
        if split.size == 0:
            break
        mid = 0.5 * (theta[split] + theta[split + 1])
        new = np.empty((3, mid.size))
        _envelope_points(mid, sin_phi, n, code, cutoff, new)
        theta = np.insert(theta, split + 1, mid)
        pts = np.insert(pts, split + 1, new, axis=1)
    pts[:, -1] = pts[:, 0]              # close exactly (theta = 2 pi is theta = 0)
    return Envelope(theta, pts[0], pts[1], pts[2])


def critical_state_point(phi_deg):
    """The critical state on the envelope, (S1, S2)/p_c = (1 + sin phi, 1 - sin phi) (report
    section 2.1: at the critical state p = p_c and A = p sin phi, the linear Mohr-Coulomb point).
    The mirror point (1 - sin phi, 1 + sin phi) is the same state with the axes swapped."""
    phi_deg = check_range("phi", phi_deg, 0, 90, lo_open=True, hi_open=True, unit="deg")
    s = math.sin(math.radians(phi_deg))
    return 1.0 + s, 1.0 - s


def principal_stresses(sxx, syy, sxy):
    """In-plane principal stresses (S1, S2), compression positive, S1 >= S2 (same units as input).

    S1,2 = -(sxx + syy)/2 +- sqrt(((sxx - syy)/2)^2 + sxy^2) for a tension-positive stress; accepts
    scalars or arrays (e.g. the CellStress of a run, to plot its cells on the envelope, report Fig. 6).
    """
    sxx, syy, sxy = (np.asarray(a, dtype=np.float64) for a in (sxx, syy, sxy))
    mean = -0.5 * (sxx + syy)
    radius = np.hypot(0.5 * (sxx - syy), sxy)
    return mean + radius, mean - radius


def mobilised_friction_angle(S1, S2):
    """The friction angle (deg) a stress mobilises in its plane: asin((S1 - S2)/(S1 + S2)) for
    in-plane principal stresses S1, S2 (compression positive, any units); the Mohr-Coulomb angle of
    the line through the origin that touches its Mohr circle. Scalars or arrays; 0 where S1 + S2 <= 0."""
    S1, S2 = np.asarray(S1, dtype=np.float64), np.asarray(S2, dtype=np.float64)
    total = S1 + S2
    ratio = np.divide(np.abs(S1 - S2), total, out=np.zeros(np.broadcast(S1, S2).shape), where=total > 0)
    return np.degrees(np.arcsin(np.minimum(ratio, 1.0)))


def critical_state_flow_angle(phi_deg):
    """atan(sin phi) (deg): the slope of a layer sheared parallel to its base at the critical state.

    At the critical state the stress is coaxial with the strain rate (pure shear gives the in-plane
    principal stresses (1 +- sin phi) p, module text), so in simple shear along a plane the principal
    axes lie at 45 deg to it and the plane carries sigma_n = p and tau = p sin phi: the layer slides
    on a friction of sin phi, not the tan phi of a Coulomb plane (Davis 1968: tan phi* =
    sin phi cos psi / (1 - sin phi sin psi) for dilatancy psi, here psi = 0). A flowing layer
    therefore speeds up on any slope steeper than atan(sin phi) and can stop only below it, while a
    slope at rest stands up to phi: 18.9 / 26.6 / 32.7 deg for phi = 20 / 30 / 40
    (tests/test_chute_friction.py, tests/validation/chute_flow.py). Raises InputError unless
    0 < phi_deg < 90."""
    check_range("phi_deg", phi_deg, 0, 90, lo_open=True, hi_open=True, unit="deg")
    return math.degrees(math.atan(math.sin(math.radians(phi_deg))))


def plane_strain_friction_angle(phi_deg, n, *, tension_cutoff=True, model="srivastava-sundaresan"):
    """The largest friction angle (deg) the yield envelope mobilises in plane strain: the steepest
    cohesionless slope (infinite-slope limit) that material in its strongest state can stand.

    The maximum of :func:`mobilised_friction_angle` over the envelope of :func:`yield_envelope`,
    refined in theta. At the critical state (isochoric shear) the envelope mobilises exactly phi
    (module text). Where the flow dilates, the out-of-plane deviator S_33 = -div v / 3 is not zero,
    the in-plane Mohr circle grows against the mean pressure, and more is mobilised: for n -> 1 the
    dilating side is the Drucker-Prager cone |sigma'| = sqrt2 k p, k = n sin phi, whose plane-strain
    angle under its own associated flow is tan phi_ps = k / sqrt(1 - 4 k^2 / 3) (the standard
    match of that cone to Mohr-Coulomb in plane strain): 45.8 deg for phi = 40, n = 1.03, and
    43.8 deg for the critical-state model (k = sin phi). For larger n, eq. 7 gives A up to
    n p sin phi at low p/p_c and the envelope reaches the tension cut-off, where a Mohr circle
    through the origin mobilises 90 deg. Raises InputError for bad arguments.
    """
    from scipy.optimize import minimize_scalar

    env = yield_envelope(phi_deg, n, tension_cutoff=tension_cutoff, model=model)  # checks the arguments
    angle = mobilised_friction_angle(env.S1, env.S2)
    k = int(np.argmax(angle))
    lo, hi = env.theta[max(k - 1, 0)], env.theta[min(k + 1, env.theta.size - 1)]

    def minus_angle(theta):
        S1, S2, _ = envelope_point(theta, phi_deg, n, tension_cutoff=tension_cutoff, model=model)
        return -float(mobilised_friction_angle(S1, S2))

    best = minimize_scalar(minus_angle, bounds=(lo, hi), method="bounded", options={"xatol": 1e-12})
    return max(float(angle[k]), -float(best.fun))
