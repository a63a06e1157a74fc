"""The frictional stress of a yielding granular material at one point
(report CHC-PR-072 eq. 3, 6, 7 and section 2.1; Srivastava & Sundaresan 2003; Schaeffer 1987;
MFIX calc_mu_s.f FRICTION_PRINCETON). Stress is **tension positive**, pressure compression positive,
SI units: stresses, p, p_c and A in Pa, strain rates and Delta in 1/s, mu in Pa s.

Given the plane-strain rate (eps_xx, eps_yy, eps_xy), its 3-D deviator S and norm Delta
(:mod:`solids.kinematics`) and the critical-state pressure p_c (:mod:`solids.critical_pressure`):

    b   = 1 - div v / (sqrt2 n sin(phi) Delta),  clamped to 0 <= b <= n/(n-1)     (eq. 6)
    p   = p_c b^(n-1)                                                              (eq. 6)
    A   = p sin(phi) [n - (n-1) (p/p_c)^(1/(n-1))] = p sin(phi) [n - (n-1) b]       (eq. 7)
    sigma = -p I + sqrt2 A S / Delta = -p I + 2 mu S,   mu = A / (sqrt2 Delta)      (eq. 3)

b > 1 is compaction (p > p_c), b < 1 dilation (p < p_c), b = 1 the critical state (A = p sin phi).
The clamp b <= n/(n-1) is the tip of the compaction cap (A = 0, isotropic p = p_c (n/(n-1))^(n-1));
b >= 0 is full dilation (p = A = 0). Hence p >= 0 and A >= 0 always.

Variants, chosen by small integer codes so that the kernels stay compiled once:

* ``model``: ``SRIVASTAVA_SUNDARESAN`` (the above) or ``CRITICAL_STATE`` (Schaeffer 1987:
  p = p_c, A = p_c sin phi, whatever the dilation).
* ``n_rule``: ``N_FIXED`` (one n, the report), ``N_MFIX`` (MFIX FRICTION_PRINCETON: n =
  sqrt3/(2 sin phi) where div v >= 0, dilating, and n = 1.03 where div v < 0, compacting; at
  div v = 0 both give b = 1, so the switch is continuous there) or ``N_MC_COMPACTION`` (the given
  n where div v >= 0 and 1.03 where div v < 0: Srivastava & Sundaresan's compaction exponent
  under the report's dilation branch, so the cap tip sits at 1.112 p_c, not 2.441 p_c for n = 5).
* ``cutoff``: the tension cut-off of report section 2.1. With s the largest eigenvalue of
  sqrt2 S/Delta, the largest principal stress is -p + A s; where it is positive A is reduced to
  p/s, which makes it exactly zero (no tensile principal stress, in plane or out of plane).

The scalar kernels trust their arguments; :func:`solids.stress_constants.stress_constants`
validates a :class:`solids.material.GranularMaterial` once and turns it into the kernel arguments.
"""
from __future__ import annotations

import math

from numba import njit

from .kinematics import deviator, largest_deviator_eigenvalue

SQRT2 = math.sqrt(2.0)

#: model codes
SRIVASTAVA_SUNDARESAN = 0
CRITICAL_STATE = 1
MODEL_CODES = {"srivastava-sundaresan": SRIVASTAVA_SUNDARESAN, "critical-state": CRITICAL_STATE}
#: n-rule codes
N_FIXED = 0
N_MFIX = 1
N_MC_COMPACTION = 2
N_RULE_CODES = {"fixed": N_FIXED, "mfix": N_MFIX, "mc-compaction": N_MC_COMPACTION}
#: MFIX's exponent for compacting material (Srivastava & Sundaresan 2003)
N_COMPACTING = 1.03


def never_tensile_n(sin_phi):
    """n = sqrt3/(2 sin phi), the exponent Srivastava & Sundaresan (2003) recommend: the envelope
    it gives is never tensile (1.732 for phi = 30 deg). Dimensionless; needs phi < 60 deg for n > 1."""
    return math.sqrt(3.0) / (2.0 * sin_phi)


@njit(cache=True)
def shape_exponent(div, sin_phi, n, n_rule):
    """The exponent n of eq. 6-7 at a point with divergence ``div`` (1/s).

    n_rule N_FIXED: ``n``. N_MFIX (MFIX FRICTION_PRINCETON): sqrt3/(2 sin phi) for div >= 0
    (dilating), 1.03 for div < 0 (compacting). N_MC_COMPACTION: ``n`` for div >= 0, 1.03 for div < 0.
    """
    if n_rule == N_MFIX:
        if div < 0.0:
            return N_COMPACTING
        return math.sqrt(3.0) / (2.0 * sin_phi)
    if n_rule == N_MC_COMPACTION and div < 0.0:
        return N_COMPACTING
    return n


@njit(cache=True)
def compaction_ratio(div, delta, sin_phi, n):
    """b = 1 - div/(sqrt2 n sin(phi) Delta), clamped to 0 <= b <= n/(n-1) (report eq. 6).

    ``div`` = div v and ``delta`` = Delta in 1/s; b is dimensionless. NaN passes through.
    """
    b = 1.0 - div / (SQRT2 * n * sin_phi * delta)
    if b < 0.0:
        return 0.0
    cap = n / (n - 1.0)
    if b > cap:
        return cap
    return b


@njit(cache=True)
def frictional_pressure(p_c, b, n):
    """p = p_c b^(n-1) (Pa), report eq. 6, from the critical pressure p_c (Pa) and the clamped b."""
    return p_c * b ** (n - 1.0)


@njit(cache=True)
def yield_function(p, p_c, sin_phi, n):
    """A = p sin(phi) [n - (n-1) (p/p_c)^(1/(n-1))] (Pa), report eq. 7, taken >= 0.

    p and p_c in Pa; 0 where p_c <= 0 (no material strength). The kernel :func:`frictional_stress`
    uses the equal form p sin(phi) [n - (n-1) b], which needs no fractional power.
    """
    if not p_c > 0.0:
        return 0.0
    a = p * sin_phi * (n - (n - 1.0) * (p / p_c) ** (1.0 / (n - 1.0)))
    return a if a > 0.0 else 0.0


@njit(cache=True)
def tension_cutoff(p, a, s_max):
    """A after the tension cut-off (Pa), report section 2.1.

    The largest principal stress is -p + A s_max with s_max the largest eigenvalue of sqrt2 S/Delta
    (dimensionless). Where it is positive (tensile), A is reduced to p/s_max, else A is kept.
    """
    if -p + a * s_max > 0.0:
        return p / s_max
    return a


@njit(cache=True)
def effective_viscosity(a, delta):
    """mu = A/(sqrt2 Delta) (Pa s), so that the deviatoric stress is 2 mu S (report eq. 3)."""
    return a / (SQRT2 * delta)


@njit(cache=True)
def frictional_stress(exx, eyy, exy, p_c, sin_phi, n, delta_min, model, n_rule, cutoff):
    """The frictional stress at one point (report eq. 3-7, section 2.1).

    Arguments: the plane-strain rate exx = du/dx, eyy = dv/dy, exy = 1/2 (du/dy + dv/dx) (1/s);
    the critical pressure p_c (Pa); sin(phi); n (> 1, used with n_rule N_FIXED); Delta_min (1/s,
    >= 0; 0 is allowed for a non-zero strain rate); the integer codes ``model``
    (SRIVASTAVA_SUNDARESAN | CRITICAL_STATE), ``n_rule`` (N_FIXED | N_MFIX) and the bool ``cutoff``.

    Returns (p, A, mu, sigma_xx, sigma_yy, sigma_zz, sigma_xy): pressure p (Pa) and yield function
    A (Pa), both >= 0; effective viscosity mu = A/(sqrt2 Delta) (Pa s); the stress
    sigma = -p I + sqrt2 A S/Delta (Pa, tension positive; zz is the out-of-plane normal stress).
    """
    div = exx + eyy
    s11, s22, s33, s12 = deviator(exx, eyy, exy)
    delta = math.sqrt(s11 * s11 + s22 * s22 + s33 * s33 + 2.0 * s12 * s12 + delta_min * delta_min)
    if model == CRITICAL_STATE:
        p = p_c
        a = p_c * sin_phi
    else:
        n_here = shape_exponent(div, sin_phi, n, n_rule)
        b = compaction_ratio(div, delta, sin_phi, n_here)
        p = frictional_pressure(p_c, b, n_here)
        a = p * sin_phi * (n_here - (n_here - 1.0) * b)
        if a < 0.0:                      # round-off at the cap tip b = n/(n-1)
            a = 0.0
    if cutoff:
        s_max = SQRT2 * largest_deviator_eigenvalue(s11, s22, s33, s12) / delta
        a = tension_cutoff(p, a, s_max)
    two_mu = SQRT2 * a / delta
    return (p, a, 0.5 * two_mu, -p + two_mu * s11, -p + two_mu * s22, -p + two_mu * s33, two_mu * s12)
