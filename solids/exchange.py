"""The solids' side of a momentum exchange with a second phase (a liquid around the grains).

A granular material alone feels gravity, its walls and its own stress. In a liquid it also feels the
drag and the liquid's pressure gradient, both of which depend on the grains' velocity. The coupled
step (coupling/) keeps that dependence implicit by handing the frictional momentum solve
(solids/momentum_solve.py) a modified inertia: per face, a drag that is linear in the solids
velocity, beta_eff (u_target - u_s), adds beta_eff V dt to the face's mass and moves its target
velocity, so the solve minimises

    sum_faces M_eff/(2 dt) |u - u*_eff|^2  +  the frictional dissipation

with the yield set untouched. The solids package knows nothing of the liquid: it calls an object
with this interface, built by the coupling package, at fixed points of its step (solids/model.py).
"""
from __future__ import annotations

from typing import Protocol

import numpy as np


class MomentumExchange(Protocol):
    def implicit_terms(self, model, mass: np.ndarray, u_star: np.ndarray,
                       dt: float) -> tuple[np.ndarray, np.ndarray, float, float]:
        """From the face masses (kg per unit depth) and the velocities after gravity (m/s), return
        (effective mass, effective target velocity, density scale of the penalty (kg/m^3), velocity
        scale of the solve's tolerance (m/s)) for a step of dt (s). Called once per attempted step."""

    def after_solve(self, model, u: np.ndarray) -> None:
        """The solids' face velocities the momentum solve found (m/s): the second phase's share of
        the step follows from them."""

    def accept(self) -> None:
        """The attempted step stands (the solids model undoes and retries a failed one)."""

    def speed_bound(self) -> float:
        """The largest speed (m/s) the grains reach through the exchange, for the CFL step: with the
        drag, the grains' speed relative to the second phase is bounded by their terminal speed."""
