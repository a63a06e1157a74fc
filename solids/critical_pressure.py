"""The critical-state pressure p_c(nu) of a granular packing (report CHC-PR-072 eq. 5).

The critical state is the state in which a granular material shears without changing its volume.
Its pressure depends on the solids volume fraction nu alone, through a relation that vanishes at a
loose limit nu_min and diverges at random close packing nu_max:

    p_c(nu) = C (nu - nu_min) / (nu_max - nu)      for nu_min < nu < nu_max          (eq. 5)
    p_c(nu) = 0                                    for nu <= nu_min

with C (Pa) = c' rho_s g L in the report (L = 1 m, c' = 0.4 ... 0.7). Its slope is

    dp_c/dnu = C (nu_max - nu_min) / (nu_max - nu)^2   for nu_min < nu < nu_max
    dp_c/dnu = 0                                       for nu <= nu_min (the right-hand slope
                                                       at nu = nu_min is C/(nu_max - nu_min))

**Beyond close packing.** eq. 5 is infinite at nu = nu_max and negative beyond it, which a solver
must never see silently. These functions therefore continue p_c *linearly* (value and slope
matched, so p_c stays C^1, finite and increasing) from the cap

    nu_cap = nu_max - NU_CAP_FRACTION (nu_max - nu_min)

where p_c(nu_cap) = C (1/NU_CAP_FRACTION - 1), i.e. 999 C for the default fraction 1e-3, far above
any pressure a physical run reaches (the report's cases sit at p_c of a few C). This is a safety net,
not physics: a state with nu >= nu_max is still a blow-up, which the solver's ``check()`` must report
(twophase.model.Model.check). MFIX, for comparison, switches to the much stiffer (and discontinuous)
1e25 (nu - nu_max)^10 beyond its EPS_max (calc_mu_s.f, FRICTION_PRINCETON branch).

The scalar kernels are ``numba.njit`` functions and trust their arguments (valid ranges are checked
once by :class:`solids.material.GranularMaterial`); :func:`critical_pressure_cells` evaluates a whole
field for a material.
"""
from __future__ import annotations

import numpy as np
from numba import njit

#: The linear continuation starts this fraction of (nu_max - nu_min) below nu_max.
NU_CAP_FRACTION = 1.0e-3


@njit(cache=True)
def critical_pressure(nu, nu_min, nu_max, C):
    """Critical-state pressure p_c (Pa) at solids fraction nu (report eq. 5).

    p_c = C (nu - nu_min)/(nu_max - nu) on nu_min < nu < nu_cap, 0 for nu <= nu_min, and the
    tangent line at nu_cap = nu_max - NU_CAP_FRACTION (nu_max - nu_min) beyond nu_cap (finite for
    every finite nu, see the module text). C in Pa; nu, nu_min, nu_max dimensionless.
    """
    if not nu > nu_min:                 # also catches NaN nu: no pressure from nothing
        return 0.0
    width = nu_max - nu_min
    gap = NU_CAP_FRACTION * width
    nu_cap = nu_max - gap
    if nu < nu_cap:
        return C * (nu - nu_min) / (nu_max - nu)
    p_cap = C * (width - gap) / gap
    slope_cap = C * width / (gap * gap)
    return p_cap + slope_cap * (nu - nu_cap)


@njit(cache=True)
def critical_pressure_derivative(nu, nu_min, nu_max, C):
    """Slope dp_c/dnu (Pa) of :func:`critical_pressure` (report eq. 5, differentiated).

    C (nu_max - nu_min)/(nu_max - nu)^2 on nu_min < nu < nu_cap, 0 for nu <= nu_min and the constant
    slope at nu_cap beyond it. It sets the stiffness of pressure waves, which grows like
    (nu_max - nu)^-2 as the packing closes.
    """
    if not nu > nu_min:
        return 0.0
    width = nu_max - nu_min
    gap = NU_CAP_FRACTION * width
    nu_cap = nu_max - gap
    if nu < nu_cap:
        d = nu_max - nu
        return C * width / (d * d)
    return C * width / (gap * gap)


@njit(cache=True)
def _critical_pressure_array(nu, nu_min, nu_max, C, p_c, slope):
    flat_nu = nu.reshape(nu.size)       # views: the arrays are C-contiguous
    flat_p = p_c.reshape(p_c.size)
    flat_s = slope.reshape(slope.size)
    for k in range(flat_nu.size):
        flat_p[k] = critical_pressure(flat_nu[k], nu_min, nu_max, C)
        flat_s[k] = critical_pressure_derivative(flat_nu[k], nu_min, nu_max, C)


def critical_packing(p, material):
    """The packing nu_c (dimensionless) whose critical pressure is p (Pa): eq. 5 inverted,

        p = C (nu_c - nu_min)/(nu_max - nu_c)   =>   nu_c = (C nu_min + p nu_max)/(C + p),

    nu_min for p <= 0. A material sheared at pressure p dilates (p < p_c) or compacts (p > p_c)
    towards nu_c(p), where the flow rule of eq. 6 has no volume change: the critical state
    (Srivastava & Sundaresan 2003). ``p`` is an array of pressures (compression positive)."""
    C = float(material.C)
    p = np.maximum(np.asarray(p, dtype=np.float64), 0.0)
    return (C * material.nu_min + p * material.nu_max) / (C + p)


def critical_pressure_cells(nu, material):
    """p_c (Pa) and dp_c/dnu (Pa) of eq. 5 for every entry of the array ``nu``.

    ``material`` is a :class:`solids.material.GranularMaterial` (nu_min, nu_max, C). Returns two new
    float64 arrays of the shape of ``nu``.
    """
    nu = np.ascontiguousarray(nu, dtype=np.float64)
    p_c = np.empty_like(nu)
    slope = np.empty_like(nu)
    _critical_pressure_array(nu, float(material.nu_min), float(material.nu_max), float(material.C), p_c, slope)
    return p_c, slope
