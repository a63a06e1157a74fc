"""Grains and a liquid together: the frictional solids step with the drag and the liquid's pressure.

One step (coupling/liquid_drag.py gives the equations):

1. the mixture's volume flux q and the liquid pressure p (fluid/variable_density.py), from the
   summed momentum equations where the grains carry no stress and from the liquid's flow through
   the skeleton where they did in the last step;
2. the solids step of solids/model.py, its momentum solve with the drag and the liquid's pressure
   implicit (solids/exchange.py); where nu < nu_min the grains carry no stress and settle under drag
   alone, where they are packed beyond it the frictional stress of report eq. 5-7 carries the bed;
3. the liquid velocity u_f = (q - nu u_s)/(1 - nu) on each face, so that the mixture constraint
   div(nu u_s + (1 - nu) u_f) = 0 holds to the pressure solve's tolerance.

It implements twophase.model.Model. The step is the solids' CFL step, with the grains' speed bounded
by their terminal speed relative to q (no free-fall term: the drag stops the fall within a step).
"""
from __future__ import annotations

import numpy as np

from fluid.operators import divergence_cell
from fluid.variable_density import VariableDensityFlow
from solids.model import SolidsModel
from twophase.errors import InputError
from twophase.model import Field, SolverStatus

from .drag import drag_law, richardson_zaki
from .liquid_drag import LiquidDrag


class CoupledModel:
    """A scene with phases ("solids", "fluid"): its solids material, its liquid, its walls.

    drag          a name of coupling.drag.DRAG_LAWS
    diameter      the grain diameter d (m)
    rz_exponent   Richardson & Zaki's n for drag "richardson-zaki"
    solids_options  keyword arguments of solids.model.SolidsModel (penalty, tol, method, ...)
    """

    def __init__(self, scene, drag="richardson-zaki", diameter=1e-4, rz_exponent=4.7, **solids_options):
        if not (scene.has("solids") and scene.has("fluid")):
            raise InputError(f"scene {scene.name!r} must name both phases, solids and fluid, for the coupled model")
        law = drag_law(drag)  # an InputError naming the choices otherwise
        if not diameter > 0:
            raise InputError(f"diameter = {diameter!r} is out of range: valid diameter > 0 m")
        if drag == "richardson-zaki":
            n = float(rz_exponent)
            law = lambda nu, slip, d, rho_f, mu_f: richardson_zaki(nu, slip, d, rho_f, mu_f, n)  # noqa: E731
        if not scene.solids.density > scene.fluid.density:
            raise InputError(f"solids.density = {scene.solids.density} kg/m^3 must exceed the liquid's "
                             f"{scene.fluid.density} kg/m^3 for the grains to settle")
        grid = scene.grid()
        self.flow = VariableDensityFlow(grid, scene.boundaries, scene.fluid.viscosity)
        self.exchange = LiquidDrag(grid, self.flow, scene.solids.density, scene.fluid, law, diameter, scene.gravity)
        self.solids = SolidsModel(scene, exchange=self.exchange, **solids_options)
        self.scene, self.grid = scene, grid
        self._pressure_ok = True  # whether every pressure solve of the last advance() converged

    @property
    def time(self):
        return self.solids.time

    def stable_dt(self) -> float:
        return self.solids.stable_dt()

    def advance(self, dt: float) -> None:
        failures = self.exchange.pressure_failures
        self.solids.advance(dt)
        self._pressure_ok = self.exchange.pressure_failures == failures

    def solver_status(self) -> SolverStatus:
        s = self.solids.solver_status()
        return SolverStatus(s.iterations, s.residual, s.converged and self._pressure_ok)

    def mixture_divergence(self) -> float:
        """max |div(nu u_s + (1 - nu) u_f)| dt over the cells: the share of a cell's volume the last
        step's fluxes failed to balance (dimensionless)."""
        qu, qv = self.exchange.face_fields("q")
        dt = self.solids.last.get("dt", 0.0) if self.solids.last else 0.0
        return float(np.abs(divergence_cell(qu, qv, self.grid.dx)).max() * dt)

    def diagnostics(self) -> dict:
        d = self.solids.diagnostics()
        d["max_solids_speed"] = d["max_speed"]
        d["max_liquid_speed"] = float(np.abs(self.exchange.liquid_velocity).max())
        solids_volume = float(self.solids.particles.mass.sum()) / self.scene.solids.density
        d["liquid_volume"] = self.grid.length_x * self.grid.length_y - solids_volume
        d["mixture_divergence"] = self.mixture_divergence()
        d["pressure_iterations"] = float(self.flow.last_pressure_iterations)
        return d

    def fields(self) -> dict:
        out = {}
        for k, f in self.solids.fields().items():
            name = {"u": "solids_u", "v": "solids_v", "pressure": "solids_pressure"}.get(k, k)
            out[name] = f
        uf, vf = self.exchange.face_fields("liquid_velocity")
        out["liquid_u"] = Field(uf, "u", "m/s")
        out["liquid_v"] = Field(vf, "v", "m/s")
        out["liquid_pressure"] = Field(self.exchange.pressure, "cell", "Pa")
        return out

    def check(self):
        msg = self.solids.check()
        if msg:
            return msg
        for k in LiquidDrag.STATE:
            if not np.isfinite(getattr(self.exchange, k)).all():
                return f"non-finite liquid {k} at t={self.time:.6g} s: the coupled step diverged"
        return None

    def get_state(self) -> dict:
        st = self.solids.get_state()
        st.update(self.exchange.get_state())
        return st

    def set_state(self, st) -> None:
        self.solids.set_state(st)
        self.exchange.set_state(st)
