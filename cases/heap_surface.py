"""The free surface of a heap and its slope angle, measured from the particles.

Surface height. The floor [0, L] is cut into bins of width b (the grid spacing dx); the height of
bin i is the top of its highest particle,

    h_i = max_{p in bin i} y_p + h/2        (0 for an empty bin: bare floor),

h = dx / (particles per cell side) the lattice spacing, so h/2 is the half extent of a particle's
share of the material (a uniformly seeded block of height H measures exactly H).

Slope angle. H = max_i h_i is the heap height, at the apex bin i_a (the first bin of the maximum).
On each flank (bins left of i_a, bins right of i_a) the bins with 0.2 H <= h_i <= 0.8 H are fitted
by least squares with the line h = a + s x; the flank angle is atan(s) on the left flank and
atan(-s) on the right one (negative if the flank leans the wrong way), in degrees. A flank with fewer
than 3 such bins has no angle. The slope angle is the mean of the flank angles that exist. The
window (0.2, 0.8) leaves out the rounded apex and the toe, where the flow of a real or a simulated
heap departs from a plane.

Deposit fill. The particles' bulk volumes V_p = m_p / (rho_s nu_p) (solids/particles.py) over the
area under the profile,

    fill = sum_p V_p / (b sum_i h_i)       (over the bins with a height, and their particles),

is 1 for a uniformly seeded block, and should stay near 1 in a deposit: the packing nu_p the
particles carry (and the strength p_c(nu) it gives) is then the packing of the space the heap
occupies. Below 1 the particles stand apart as a skeleton whose mass fraction, fill x nu_p, is
lower than the packing that carries its stress (docs/heap.md, "The deposit's fill").
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

LOW, HIGH = 0.2, 0.8  # flank window as fractions of the heap height
MIN_BINS = 3  # bins a flank needs for a fitted line


@dataclass
class Flank:
    """A fitted flank: angle (deg), the line h = a + s x (m), and the x range of its bins (m)."""

    angle_deg: float
    a: float
    s: float
    x0: float
    x1: float


@dataclass
class Slope:
    """The slope measurement: angle_deg (mean of the flanks, nan if none), height H (m), apex x (m),
    and the left and right flanks (None where they have too few bins)."""

    angle_deg: float
    height: float
    apex_x: float
    left: Flank | None
    right: Flank | None


def surface_profile(x, y, length, bin_width, half_spacing, exclude=None):
    """(bin centres, h) of the particles at (x, y) (m) over [0, length]; bins whose centre lies in
    the interval ``exclude`` = (lo, hi) (m) get nan (e.g. under a falling feed stream)."""
    nb = max(int(round(length / bin_width)), 1)
    centres = (np.arange(nb) + 0.5) * (length / nb)
    h = np.zeros(nb)
    if len(x):
        k = np.clip(np.floor(np.asarray(x) * nb / length).astype(np.int64), 0, nb - 1)
        np.maximum.at(h, k, np.asarray(y) + half_spacing)
    if exclude is not None:
        h[(centres >= exclude[0]) & (centres <= exclude[1])] = np.nan
    return centres, h


def deposit_fill(x, bulk_volume, length, bin_width, h):
    """The share of the area under the profile h (m, from surface_profile with the same length and
    bin_width; nan bins left out with their particles) that the particles' bulk volumes (m^2 per m,
    at x) fill; nan where the profile encloses no area (module docstring)."""
    nb = len(h)
    area = bin_width * float(np.nansum(h))
    if area <= 0 or not len(x):
        return math.nan
    k = np.clip(np.floor(np.asarray(x) * nb / length).astype(np.int64), 0, nb - 1)
    return float(np.sum(np.asarray(bulk_volume)[np.isfinite(h)[k]]) / area)


def _fit(xs, hs, sign):
    if len(xs) < MIN_BINS:
        return None
    s, a = np.polyfit(xs, hs, 1)
    return Flank(math.degrees(math.atan(sign * s)), float(a), float(s), float(xs.min()), float(xs.max()))


def slope_angle(centres, h, low=LOW, high=HIGH) -> Slope:
    """The slope of the profile h over bin centres (see the module docstring)."""
    ok = np.isfinite(h)
    if not ok.any() or np.nanmax(h) <= 0:
        return Slope(math.nan, 0.0, math.nan, None, None)
    H = float(np.nanmax(h))
    ia = int(np.flatnonzero(ok & (h == H))[0])
    idx = np.arange(len(h))
    window = ok & (h >= low * H) & (h <= high * H)
    left = _fit(centres[window & (idx < ia)], h[window & (idx < ia)], 1.0)
    right = _fit(centres[window & (idx > ia)], h[window & (idx > ia)], -1.0)
    angles = [f.angle_deg for f in (left, right) if f is not None]
    return Slope(float(np.mean(angles)) if angles else math.nan, H, float(centres[ia]), left, right)
