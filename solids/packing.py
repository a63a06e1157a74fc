"""The packing nu_p of the particles: every change to it, in the order a step makes them.

The solids fraction lives on the particles (solids/particles.py); only this module writes it.
At stage 5 of a step (solids/model.py), with the divergence (div v)_p the momentum step solved for
(solids/continuity.py):

1. continuity: nu_p <- nu_p exp(-dt (div v)_p), exact for a constant divergence over the step
   (report section 2.2), with two bounds of the frictional model's reach (compacted_fraction):
   a stressed particle dilates at most to nu_min, a stress-free one compacts at most to the
   material's deposit packing;
2. a stressed cell's compaction is taken by its loosest particles first, and no particle packs past
   its cell's packing (compact_loosest_first);

and at stage 6, in the spacing correction (solids/spacing.py):

3. particles looser than nu_min in over-filled cells pack, at most to nu_min (compact_loose).

Mass is never touched: only the bulk volume m_p / (rho_s nu_p) is.

Rule 2, the loosest first. The continuity equation is solved on the particles, nu_p <- nu_p f_p with f_p = exp(-dt (div v)_p)
(solids/particles.py); in a stressed cell that converges, that shrinks every particle's bulk volume
V_p = m_p / (rho_s nu_p) by the same factor. The cell's packing, and its critical pressure p_c(nu)
(report eq. 5) that resists the convergence, is one value; its particles, though, carry different
nu_p (material of different histories meets in a shear band, or loose material lands on a dense
layer). A particle denser than its cell would need p_c(nu_p) > p_c(nu_cell) to compact, a
pressure the cell does not carry; yet with one factor for all it was packed on towards nu_max,
which stalled the step (measured: the heap case's pour at dx = 0.025 m stopped at t = 0.25-0.29 s
and the column collapse at t = 0.63 s, both with a particle at nu_max in a cell of nu 0.45).

Here the cell's bulk-volume loss is the same as with one factor,

    dV = sum_p V_p (1 - 1/f_p),

but it is taken from the loosest particles first: they are packed up to a common level tau,

    sum_{p: nu_p < tau} (m_p / rho_s) (1/nu_p - 1/tau) = dV,

and the particles already at or above tau keep their nu_p (water filling). With equal nu_p and f_p
this is nu_p f exactly (the uniform rule). tau never exceeds M / (rho_s V') (V' the cell's bulk
volume after the step), the cell's packing, so the compaction step limit of solids/model.py can be
taken on the cell's mean packing. Mass is untouched; the cell's bulk volume changes as before. A
level that would reach nu_cap is held at nu_cap (the model's step limit keeps that from happening).

The cell's packing bounds its particles': no particle is packed past limit_p = nu_cell f_p,
nu_cell the cell's nu of solids/model.py (B-spline weighted, the one that sets p_c and so resists the
compaction). The water level counts the particles of the cell they lie in, while nu_cell also weighs
the neighbours; where loose material lands on a dense layer (a pour) or at the foot of a wall, the
dense group would be packed on while nu_cell stays low, towards nu_max, which the step's compaction
limit then could not pass (measured: a pour at phi = 1 deg stalled at t = 0.55 s with a particle at
nu_max on the floor under the feed). The bound leaves bulk volume the cell's convergence asked for
and no particle took; the spacing correction (solids/spacing.py) carries that overlap to the surface.

Rule 3, loose particles in over-filled cells: solids/spacing.py's module docstring.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from .spacing import ROUND_OFF
from .transfers import cells_to_particles, fill_ghosts


def compacted_fraction(nu, div, stressed, dt, nu_min, nu_max, deposit_packing=None):
    """nu_p exp(-dt (div v)_p) (exact for a constant divergence over the step), with two bounds of
    the frictional model's reach (mass is untouched: only the bulk volume m_p/(rho_s nu_p) is):

    - a particle in a stressed cell dilates at most to nu_min: there p_c(nu) = 0 and the yield set
      shrinks to the zero stress, so the dilatancy of eq. 6 (up to 3.5 times the shear rate at
      p -> 0 for n = 5) ends there at the latest;
    - a particle in a stress-free cell compacts at most to deposit_packing (default the mid packing
      (nu_min + nu_max)/2): packing further needs the pressure p_c(nu) of eq. 5, which a
      stress-free cell cannot supply (without this bound a surface particle was driven to nu_max,
      measured). It is the packing at which loose material that lands or piles up (a feed, a
      splash) starts to carry stress, and so sets that material's strength p_c."""
    new = nu * np.exp(-dt * div)
    dil = stressed & (new < nu)
    new[dil] = np.maximum(new[dil], np.minimum(nu[dil], nu_min))
    free = ~stressed & (new > nu)
    limit = 0.5 * (nu_min + nu_max) if deposit_packing is None else deposit_packing
    new[free] = np.minimum(new[free], np.maximum(nu[free], limit))
    return new


@njit(cache=True)
def compact_loosest_first(cell, nu, mass, factor, density, nu_cap, limit):
    """New nu of particles that compact with their cell (factor f_p > 1 each), cell: the cell index
    of each, limit: the most each may reach; returns the new nu per particle (module docstring)."""
    n = nu.shape[0]
    out = nu.copy()
    order = np.argsort(cell, kind="mergesort")
    start = 0
    while start < n:
        c = cell[order[start]]
        stop = start
        while stop < n and cell[order[stop]] == c:
            stop += 1
        idx = order[start:stop]
        dv = 0.0
        for p in idx:
            dv += mass[p] / (density * nu[p]) * (1.0 - 1.0 / factor[p])
        srt = idx[np.argsort(nu[idx], kind="mergesort")]
        sm = 0.0
        sv = 0.0
        tau = nu_cap
        k = 0
        for q in range(srt.shape[0]):
            p = srt[q]
            sm += mass[p] / density
            sv += mass[p] / (density * nu[p])
            k = q + 1
            if sv > dv:
                tau = sm / (sv - dv)
                if q + 1 == srt.shape[0] or tau <= nu[srt[q + 1]]:
                    break
            else:
                tau = nu_cap
        tau = min(tau, nu_cap)
        for q in range(k):
            p = srt[q]
            t = min(tau, limit[p])
            if t > out[p]:
                out[p] = t
        start = stop
    return out


def cell_packing(cell, nu, mass, n_cells):
    """Per-particle mean packing of its group in its cell: M / (rho_s V) = sum m / sum (m / nu)."""
    m_c = np.bincount(cell, weights=mass, minlength=n_cells)
    v_c = np.bincount(cell, weights=mass / nu, minlength=n_cells)
    return (m_c / np.where(v_c > 0, v_c, 1.0))[cell]


def compact_loose(P, fill, dx, nu_min, tolerance=0.0):
    """Pack the particles looser than nu_min that sit in over-filled cells to at most nu_min, by the
    local fill: nu_p <- min(nu_min, nu_p F_p) (module docstring). In place; returns how many."""
    sym = ((1.0, 0.0), (1.0, 0.0))
    f_p = np.empty(P.count)
    cells_to_particles(P.x, P.y, fill_ghosts(fill, True, True, sym, sym), dx, f_p)
    loose = (P.nu < nu_min) & (f_p > 1.0 + max(tolerance, ROUND_OFF))
    P.nu[loose] = np.minimum(nu_min, P.nu[loose] * f_p[loose])
    return int(loose.sum())


def packing_after_step(P, div, stressed, cell, cell_nu, dt, material):
    """The particles' packing after a step (rules 1 and 2 of the module docstring): P the particles
    (before they move), div their (div v)_p (1/s), stressed whether each is in a stressed cell,
    cell its cell index, cell_nu its cell's packing (solids/model.py stage 1), dt (s)."""
    mat = material
    new = compacted_fraction(P.nu, div, stressed, dt, mat.nu_min, mat.nu_max, mat.deposit_packing)
    comp = stressed & (div < 0)
    if comp.any():
        f = np.exp(-dt * div[comp])
        new[comp] = compact_loosest_first(cell[comp], P.nu[comp], P.mass[comp], f, mat.density, mat.nu_max,
                                          cell_nu[comp] * f)
    return new
