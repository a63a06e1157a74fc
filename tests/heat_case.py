"""Test case: explicit heat diffusion on the cell grid (a small but real model for the loop tests).

    dT/dt = kappa (d2T/dx2 + d2T/dy2) + noise dW/dt   on [0, L]^2,   T = 0 on the walls

discretised with the five-point Laplacian on cell centres (the wall value T = 0 is imposed by an
antisymmetric ghost cell) and forward Euler in time. The initial state is the lowest sine mode
T = A sin(pi x / L) sin(pi y / L), which decays as A exp(-2 pi^2 kappa t / L^2); the discrete
mode is an exact eigenvector of the discrete Laplacian, so the error against the analytic decay is
O(dx^2 + dt). Forward Euler is stable for dt <= dx^2 / (4 kappa); the model's stable_dt returns
``stability * cfl * dx^2 / (4 kappa)``, so ``stability > 2 / cfl`` drives it past its limit and the
checkerboard mode grows from round-off until check() (the discrete maximum principle) or the NaN
guard of the loop stops the run. ``noise`` > 0 adds white-noise heating (a stochastic heat
equation) drawn from the model's RNG, so checkpoints must carry the RNG state. ``pause`` sleeps
that many wall-clock seconds per step, to make a run slow enough to kill in a test.

Registered only for the tests (TWOPHASE_CASES=tests/heat_case.py, or cases.registry.register).
"""
from __future__ import annotations

import math
import sys
import time as wallclock

import numpy as np

from cases.settings import Setting
from twophase.model import Field
from twophase.scene import Domain, Scene, TimeControl
from fluid.material import FluidMaterial

NAME = "heat-test"
SUMMARY = "explicit heat diffusion of a sine mode against its analytic decay (test-only case)"
SETTINGS = (
    Setting("n", 16, "", "cells per side", lo=2, hi=512),
    Setting("length", 1.0, "m", "side of the square", lo=0, lo_open=True),
    Setting("kappa", 0.01, "m^2/s", "thermal diffusivity", lo=0, lo_open=True),
    Setting("amplitude", 1.0, "K", "initial amplitude of the sine mode", lo=0, lo_open=True),
    Setting("end_time", 1.0, "s", "simulated time", lo=0, lo_open=True),
    Setting("output_interval", 0.25, "s", "time between outputs", lo=0, lo_open=True),
    Setting("checkpoint_interval", 0.0, "s", "time between checkpoints (0: only at the end)", lo=0),
    Setting("dt", 0.0, "s", "fixed step (0: adaptive)", lo=0),
    Setting("cfl", 0.5, "", "fraction of the stable step", lo=0, hi=1, lo_open=True),
    Setting("stability", 1.0, "", "multiplier of the stability limit (> 2/cfl blows up)", lo=0, lo_open=True),
    Setting("noise", 0.0, "K/s^0.5", "white-noise heating amplitude", lo=0),
    Setting("guard", True, "", "let the model check its state (maximum principle)"),
    Setting("pause", 0.0, "s", "wall-clock sleep per step (test aid)", lo=0),
    Setting("seed", 0, "", "random seed", lo=0),
)


class HeatModel:
    """Forward-Euler heat diffusion on the cells of ``scene``'s grid (twophase.model.Model)."""

    def __init__(self, scene: Scene, kappa: float, amplitude: float, stability=1.0, noise=0.0,
                 guard=True, pause=0.0):
        self.grid = scene.grid()
        self.cfl = scene.time.cfl
        self.kappa, self.amplitude, self.stability = kappa, amplitude, stability
        self.noise, self.guard, self.pause = noise, guard, pause
        self.length = self.grid.length_x
        X, Y = self.grid.coordinates("cell")
        self.mode = np.sin(math.pi * X / self.length) * np.sin(math.pi * Y / self.length)
        self.temperature = amplitude * self.mode
        self.time = 0.0
        self.rng = np.random.default_rng(scene.time.seed)
        self.last_dt = 0.0

    def _padded(self) -> np.ndarray:
        """T with one ghost cell all round, antisymmetric so that T = 0 on the walls."""
        T = self.temperature
        P = np.zeros((T.shape[0] + 2, T.shape[1] + 2))
        P[1:-1, 1:-1] = T
        P[0, 1:-1], P[-1, 1:-1] = -T[0], -T[-1]
        P[1:-1, 0], P[1:-1, -1] = -T[:, 0], -T[:, -1]
        return P

    def limit_dt(self) -> float:
        """The forward-Euler stability limit dx^2 / (4 kappa) (s)."""
        return self.grid.dx ** 2 / (4 * self.kappa)

    def stable_dt(self) -> float:
        return self.stability * self.cfl * self.limit_dt()

    def advance(self, dt: float) -> None:
        P = self._padded()
        lap = (P[2:, 1:-1] + P[:-2, 1:-1] + P[1:-1, 2:] + P[1:-1, :-2] - 4 * P[1:-1, 1:-1]) / self.grid.dx ** 2
        with np.errstate(over="ignore", invalid="ignore"):
            self.temperature = self.temperature + dt * self.kappa * lap
        if self.noise > 0:
            self.temperature += self.noise * math.sqrt(dt) * self.rng.standard_normal(self.temperature.shape)
        self.time += dt
        self.last_dt = dt
        if self.pause:
            wallclock.sleep(self.pause)

    def amplitude_now(self) -> float:
        """Projection of T on the initial mode (K)."""
        return float(np.sum(self.temperature * self.mode) / np.sum(self.mode ** 2))

    def diagnostics(self) -> dict:
        with np.errstate(over="ignore", invalid="ignore"):
            return {"amplitude": self.amplitude_now(),
                    "max_temperature": float(np.max(np.abs(self.temperature))),
                    "energy": float(np.sum(self.temperature ** 2) * self.grid.cell_volume)}

    def fields(self) -> dict:
        P = self._padded()
        dx = self.grid.dx
        # u faces i = 0..nx between cells i-1 and i; v faces likewise; nodes: mean of 4 cells
        gx = (P[1:, 1:-1] - P[:-1, 1:-1]) / dx
        gy = (P[1:-1, 1:] - P[1:-1, :-1]) / dx
        node = 0.25 * (P[1:, 1:] + P[:-1, 1:] + P[1:, :-1] + P[:-1, :-1])
        return {"temperature": Field(self.temperature.copy(), "cell", "K"),
                "gradient_x": Field(gx, "u", "K/m"),
                "gradient_y": Field(gy, "v", "K/m"),
                "temperature_node": Field(node, "node", "K")}

    def check(self):
        if not self.guard:
            return None
        T = self.temperature
        finite = np.isfinite(T)
        if not finite.all():
            i, j = (int(v) for v in np.argwhere(~finite)[0])
            return self._where(i, j, f"temperature is {T[i, j]}")
        if self.noise == 0:
            i, j = np.unravel_index(int(np.argmax(np.abs(T))), T.shape)
            if abs(T[i, j]) > self.amplitude * (1 + 1e-6):
                return self._where(int(i), int(j), f"temperature {T[i, j]:.4g} K exceeds the initial maximum "
                                   f"{self.amplitude:.4g} K (explicit diffusion must not create extrema)")
        return None

    def _where(self, i, j, what):
        x, y = self.grid.x_centres[i], self.grid.y_centres[j]
        return (f"{what} in cell ({i}, {j}) at x = {x:.3g} m, y = {y:.3g} m; likely cause: dt = "
                f"{self.last_dt:.3g} s above the stability limit dx^2/(4 kappa) = {self.limit_dt():.3g} s")

    def get_state(self) -> dict:
        return {"temperature": self.temperature.copy(), "time": np.array(self.time)}

    def set_state(self, state: dict) -> None:
        self.temperature = np.array(state["temperature"], dtype=np.float64)
        self.time = float(state["time"])


def build(settings: dict):
    L, n = settings["length"], settings["n"]
    scene = Scene(name="heat", phases=("fluid",), fluid=FluidMaterial(), gravity=(0.0, 0.0),
                  domain=Domain(L, L, L / n),
                  time=TimeControl(end_time=settings["end_time"], dt=settings["dt"], cfl=settings["cfl"],
                                   output_interval=settings["output_interval"],
                                   checkpoint_interval=settings["checkpoint_interval"], seed=settings["seed"]))
    model = HeatModel(scene, settings["kappa"], settings["amplitude"], settings["stability"],
                      settings["noise"], settings["guard"], settings["pause"])
    return scene, model


def extra_series(model: HeatModel, settings: dict) -> dict:
    """The analytic amplitude A exp(-2 pi^2 kappa t / L^2) and the relative error against it."""
    exact = model.amplitude * math.exp(-2 * math.pi ** 2 * model.kappa * model.time / model.length ** 2)
    return {"analytic_amplitude": exact, "relative_error": abs(model.amplitude_now() - exact) / exact}


def plot(result, out_dir):
    """Amplitude against the analytic decay, and the last temperature field."""
    import matplotlib.pyplot as plt
    from pathlib import Path

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    s = result.series
    fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.5))
    a.plot(s["time"], s["amplitude"], "o", label="model")
    a.plot(s["time"], s["analytic_amplitude"], "-", label="analytic")
    a.set_xlabel("t (s)")
    a.set_ylabel("amplitude (K)")
    a.legend()
    snap = result.field("temperature", -1)
    g = result.grid
    im = b.imshow(snap.data.T, origin="lower", extent=(0, g.length_x, 0, g.length_y))
    fig.colorbar(im, ax=b, label="T (K)")
    b.set_title(f"t = {snap.time:g} s")
    path = out_dir / "heat-decay.png"
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return [path]


def run(out=None, progress=True, **settings):
    """Run the heat test case; returns the Result."""
    from cases.runner import run_case

    return run_case(sys.modules[__name__], settings, out=out, progress=progress)


__all__ = ["HeatModel", "build", "extra_series", "plot", "run"]
