"""The frictional stress over all cells of a MAC grid (report CHC-PR-072 eq. 3-7 on the staggered
grid of twophase.grid; the point law is :func:`solids.frictional_stress.frictional_stress`).

For every cell (i, j), with u (nx+1, ny), v (nx, ny+1) the face velocities (m/s) and nu (nx, ny) the
cell solids fraction:

    eps_xx = (u[i+1, j] - u[i, j]) / dx,    eps_yy = (v[i, j+1] - v[i, j]) / dx            (1/s)
    eps_xy = 1/4 (gamma[i, j] + gamma[i+1, j] + gamma[i, j+1] + gamma[i+1, j+1])          (1/s)
    p_c    = p_c(nu[i, j])                                   (report eq. 5, Pa)
    (p, A, mu, sigma_xx, sigma_yy, sigma_zz, sigma_xy) = frictional_stress(eps, p_c, material)

gamma is the node shear rate 1/2 (du/dy + dv/dx) of :func:`solids.kinematics.node_shear_rate`
(zero-gradient at the domain edges) unless the caller passes its own, e.g. one that applies its
wall conditions. All outputs are cell-centred (nx, ny) arrays in Pa (mu in Pa s). The loop runs in
parallel over cell columns (numba ``prange``); each cell only reads its neighbours' data and writes
its own entries, so there is no scatter and no race.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit, prange

from .critical_pressure import critical_pressure
from .frictional_stress import frictional_stress
from .stress_constants import stress_constants
from .kinematics import node_shear_rate

FIELDS = ("p", "A", "mu", "sxx", "syy", "szz", "sxy")


class CellStress(NamedTuple):
    """Cell-centred frictional stress, each an (nx, ny) float64 array.

    p pressure (Pa, compression positive), A yield function (Pa), mu effective viscosity A/(sqrt2
    Delta) (Pa s), sxx, syy, szz, sxy the stress components (Pa, tension positive; szz out of plane).
    """

    p: np.ndarray
    A: np.ndarray
    mu: np.ndarray
    sxx: np.ndarray
    syy: np.ndarray
    szz: np.ndarray
    sxy: np.ndarray


@njit(cache=True, parallel=True)
def frictional_stress_kernel(u, v, nu, gamma, dx, nu_min, nu_max, C, sin_phi, n, delta_min,
                             model, n_rule, cutoff, p, a, mu, sxx, syy, szz, sxy):
    """Fill the seven (nx, ny) output arrays with the frictional stress of every cell.

    u (nx+1, ny), v (nx, ny+1) face velocities (m/s); nu (nx, ny) solids fraction; gamma
    (nx+1, ny+1) node shear rate (1/s); dx (m); material scalars as in
    :func:`solids.frictional_stress.frictional_stress` and :func:`solids.critical_pressure.
    critical_pressure`. Outputs in Pa (mu in Pa s).
    """
    nx, ny = nu.shape
    inv = 1.0 / dx
    for i in prange(nx):
        for j in range(ny):
            exx = (u[i + 1, j] - u[i, j]) * inv
            eyy = (v[i, j + 1] - v[i, j]) * inv
            exy = 0.25 * (gamma[i, j] + gamma[i + 1, j] + gamma[i, j + 1] + gamma[i + 1, j + 1])
            p_c = critical_pressure(nu[i, j], nu_min, nu_max, C)
            r = frictional_stress(exx, eyy, exy, p_c, sin_phi, n, delta_min, model, n_rule, cutoff)
            p[i, j] = r[0]
            a[i, j] = r[1]
            mu[i, j] = r[2]
            sxx[i, j] = r[3]
            syy[i, j] = r[4]
            szz[i, j] = r[5]
            sxy[i, j] = r[6]


def frictional_stress_field(u, v, nu, dx, material, *, node_shear=None, out=None) -> CellStress:
    """The frictional stress (report eq. 3-7) in every cell of a MAC grid.

    u (nx+1, ny) and v (nx, ny+1): face velocities (m/s); nu (nx, ny): solids fraction; dx: cell
    side (m); material: a :class:`solids.material.GranularMaterial`. ``node_shear`` optionally gives
    the (nx+1, ny+1) node shear rate 1/2 (du/dy + dv/dx) (1/s), e.g. with the solver's wall
    conditions; by default :func:`solids.kinematics.node_shear_rate` computes it. ``out`` optionally
    gives a CellStress of preallocated C-contiguous float64 arrays to fill (no allocation per step).

    Returns a :class:`CellStress`. Raises ValueError for mismatched shapes and InputError for a
    material the kernel cannot use (see :func:`solids.stress_constants.stress_constants`).
    """
    sin_phi, n, delta_min, model, n_rule, cutoff = stress_constants(material).point_law()
    u = np.ascontiguousarray(u, dtype=np.float64)
    v = np.ascontiguousarray(v, dtype=np.float64)
    nu = np.ascontiguousarray(nu, dtype=np.float64)
    nx, ny = nu.shape
    if u.shape != (nx + 1, ny) or v.shape != (nx, ny + 1):
        raise ValueError(f"u {u.shape}, v {v.shape} and nu {nu.shape} are not one MAC grid's faces and cells")
    if node_shear is None:
        node_shear = node_shear_rate(u, v, dx)
    else:
        node_shear = np.ascontiguousarray(node_shear, dtype=np.float64)
        if node_shear.shape != (nx + 1, ny + 1):
            raise ValueError(f"node_shear has shape {node_shear.shape}, the nodes need {(nx + 1, ny + 1)}")
    if out is None:
        out = CellStress(*(np.empty((nx, ny)) for _ in FIELDS))
    elif any(a.shape != (nx, ny) or a.dtype != np.float64 or not a.flags.c_contiguous for a in out):
        raise ValueError(f"out must hold C-contiguous float64 arrays of the cell shape {(nx, ny)}")
    frictional_stress_kernel(u, v, nu, node_shear, float(dx), float(material.nu_min), float(material.nu_max),
                             float(material.C), sin_phi, n, delta_min, model, n_rule, cutoff, *out)
    return out
