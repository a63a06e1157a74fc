"""The stable time step of the explicit fluid step.

Each stage of the SSP-RK2 step is a forward-Euler step, and SSP-RK2 keeps its stability region
(strong-stability-preserving coefficient 1; Gottlieb, Shu & Tadmor 2001). The forward-Euler stage
of the limited advection is total-variation diminishing for (|u|_max + |v|_max) dt / dx <= 1/2
(advection.py) and the explicit diffusion stable for nu dt / dx^2 <= 1/4 (diffusion.py). Both act at
once, so their rates add:

    dt = cfl / ( 2 (|u|_max + |v|_max) / dx  +  4 nu / dx^2 ),     0 < cfl <= 1.

The wall and inflow speeds count in |u|_max, so a cavity started at rest from a moving lid has the
right step from the first one.
"""
from __future__ import annotations

import math


def stable_time_step(max_u: float, max_v: float, nu: float, dx: float, cfl: float,
                     fallback: float = math.inf) -> float:
    """The largest stable step (s) for the speeds max_u, max_v (m/s), kinematic viscosity nu (m^2/s)
    and cell size dx (m); ``fallback`` when nothing moves and nothing diffuses."""
    rate = 2.0 * (max_u + max_v) / dx + 4.0 * nu / (dx * dx)
    if rate <= 0.0:
        return fallback
    return cfl / rate
