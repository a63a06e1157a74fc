"""The contract between the time loop and a physics model.

The kernel advances any object with this shape and knows nothing else about it (the pattern of
pyro2's simulation contract and Oceananigans' model/simulation split): the solids solver, the fluid
solver and the coupled step each implement it. The loop owns the clock, the output cadence, the
progress bar, checkpoints and the blow-up guard; the model owns its state and its physics.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np


@dataclass(frozen=True)
class Field:
    """A field for output: ``data`` at grid ``location`` ("cell", "u", "v" or "node"), with units."""

    data: np.ndarray
    location: str = "cell"
    units: str = ""


@dataclass(frozen=True)
class SolverStatus:
    """How the iterative solve(s) of the last ``advance`` ended: the most iterations any of its
    solves took, the largest final residual (relative: the quantity the solver compares with its
    tolerance, so converged means residual <= tolerance), and whether every solve converged."""

    iterations: int
    residual: float
    converged: bool

    def then(self, iterations: int, residual: float, converged: bool) -> "SolverStatus":
        """This status with one more solve folded in (the most iterations, the largest residual)."""
        return SolverStatus(max(self.iterations, int(iterations)), max(self.residual, float(residual)),
                            self.converged and bool(converged))


NO_SOLVE = SolverStatus(0, 0.0, True)  # the status of an advance that has not solved yet


@runtime_checkable
class Model(Protocol):
    """What the time loop needs from a physics model. Times in s."""

    time: float

    def stable_dt(self) -> float:
        """The largest step (s) the model allows now (CFL, or its own limits)."""

    def advance(self, dt: float) -> None:
        """Advance the state by dt (s) and ``time`` with it."""

    def diagnostics(self) -> dict[str, float]:
        """Scalars recorded as time series at every output (``/series/<name>`` in the file)."""

    def fields(self) -> dict[str, Field]:
        """Fields written at every output (``/fields/<name>``)."""

    # Optional: a model whose step runs an iterative solve also has
    #     def solver_status(self) -> SolverStatus
    # describing the last call of advance(); the loop records it (twophase.simulation).

    def check(self) -> str | None:
        """None while the state is physical; otherwise a message naming where and what failed
        (NaN, inf, nu >= nu_max) and the likely cause."""

    def get_state(self) -> dict[str, np.ndarray]:
        """Everything needed to continue the run exactly: arrays (and 0-d arrays for scalars)."""

    def set_state(self, state: dict[str, np.ndarray]) -> None:
        """Restore a state returned by get_state; continuing then reproduces the original run."""
