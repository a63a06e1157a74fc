"""Case taylor-green: the decaying Taylor-Green vortex, the exact solution that checks the fluid solver.

On the periodic box [0, 2 pi]^2 (m) with wavenumber k = 1 1/m,

    u = U0 sin(x) cos(y) e^(-2 nu t),   v = -U0 cos(x) sin(y) e^(-2 nu t),
    p = (rho U0^2 / 4) (cos 2x + cos 2y) e^(-4 nu t)

solves the incompressible Navier-Stokes equations exactly (Taylor & Green 1937): advection is
balanced by the pressure gradient and only viscosity acts, so the amplitude decays as e^(-2 nu t).
The Reynolds number is Re = U0 L / nu with L = 1/k = 1 m; the fluid
has rho = 1000 kg/m^3 and mu = rho U0 L / Re. There is no gravity.

Recorded besides the model's series: ``amplitude`` (m/s, the projection of u on the vortex mode),
``exact_amplitude`` and ``velocity_error`` (rms of u - exact over U0 e^(-2 nu t)).
"""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

from cases.settings import Setting
from fluid import FluidModel
from twophase.scene import Boundaries, Domain, Scene, TimeControl, Wall
from fluid.material import FluidMaterial

NAME = "taylor-green"
SUMMARY = "decaying Taylor-Green vortex on a periodic 2 pi box against its exact e^(-2 nu t) decay"
DENSITY = 1000.0
LENGTH = 1.0  # 1/k (m)
SETTINGS = (
    Setting("n_cells", 64, "", "cells per side of the 2 pi box", lo=4, hi=4096),
    Setting("reynolds", 100.0, "", "Reynolds number U0 L / nu (L = 1 m)", lo=0, lo_open=True),
    Setting("velocity", 1.0, "m/s", "initial peak velocity U0", lo=0, lo_open=True),
    Setting("end_time", 2.0, "s", "simulated time", lo=0, lo_open=True),
    Setting("output_interval", 0.25, "s", "time between outputs", lo=0, lo_open=True),
    Setting("dt", 0.0, "s", "largest time step; the CFL and viscous limits apply below it (0: those alone)", lo=0),
    Setting("cfl", 0.5, "", "fraction of the stable step", lo=0, hi=1, lo_open=True),
)


def exact_velocity(grid, U0: float, nu: float, t: float):
    """The exact face velocities (m/s) at time t (s)."""
    decay = math.exp(-2.0 * nu * t)
    Xu, Yu = grid.coordinates("u")
    Xv, Yv = grid.coordinates("v")
    return U0 * decay * np.sin(Xu) * np.cos(Yu), -U0 * decay * np.cos(Xv) * np.sin(Yv)


def build(settings: dict):
    n = settings["n_cells"]
    U0 = settings["velocity"]
    mu = DENSITY * U0 * LENGTH / settings["reynolds"]
    side = 2.0 * math.pi * LENGTH
    periodic = Wall(kind="periodic")
    scene = Scene(name=NAME, phases=("fluid",), domain=Domain(side, side, side / n), gravity=(0.0, 0.0),
                  fluid=FluidMaterial(DENSITY, mu), boundaries=Boundaries(periodic, periodic, periodic, periodic),
                  time=TimeControl(end_time=settings["end_time"], dt=settings["dt"], cfl=settings["cfl"],
                                   output_interval=settings["output_interval"],
                                   checkpoint_interval=settings["output_interval"]))
    model = FluidModel.from_scene(scene)
    model.set_velocity(*exact_velocity(model.grid, U0, model.nu, 0.0), project_it=False)
    return scene, model


def extra_series(model, settings: dict) -> dict:
    """Amplitude of the vortex mode against the exact decay, and the rms velocity error."""
    U0 = settings["velocity"]
    eu, ev = exact_velocity(model.grid, 1.0, model.nu, 0.0)
    amplitude = float((np.sum(model.u * eu) + np.sum(model.v * ev)) / (np.sum(eu ** 2) + np.sum(ev ** 2)))
    exact = U0 * math.exp(-2.0 * model.nu * model.time)
    du = model.u - exact * eu
    dv = model.v - exact * ev
    rms = math.sqrt((np.sum(du ** 2) + np.sum(dv ** 2)) / (du.size + dv.size))
    return {"amplitude": amplitude, "exact_amplitude": exact, "velocity_error": rms / exact}


def plot(result, out_dir) -> list[Path]:
    """Decay of the amplitude against e^(-2 nu t), and the last vorticity field."""
    import matplotlib.pyplot as plt

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    s = result.series
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    a.semilogy(s["time"], s["amplitude"], "o", label="model")
    a.semilogy(s["time"], s["exact_amplitude"], "-", label=r"$U_0 e^{-2\nu t}$")
    a.set_xlabel("t (s)")
    a.set_ylabel("amplitude (m/s)")
    a.set_title(f"Taylor-Green, Re = {result.settings.get('reynolds', '?')}, "
                f"{result.settings.get('n_cells', '?')}$^2$ cells")
    a.legend()
    snap = result.field("vorticity", -1)
    g = result.grid
    im = b.imshow(np.asarray(snap.data).T, origin="lower", extent=(0, g.length_x, 0, g.length_y), cmap="RdBu_r")
    fig.colorbar(im, ax=b, label="vorticity (1/s)")
    b.set_title(f"t = {snap.time:g} s, velocity error {s['velocity_error'][-1]:.2e}")
    b.set_xlabel("x (m)")
    b.set_ylabel("y (m)")
    fig.tight_layout()
    path = out_dir / f"{NAME}.png"
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return [path]


def headline(result) -> tuple[str, float]:
    """The case's figure for studies (cases/study.py): the final rms velocity error."""
    return "velocity_error", float(result.series["velocity_error"][-1])


def run(out=None, progress=True, **settings):
    """Run the Taylor-Green vortex; settings by name (n_cells, reynolds, velocity, end_time, ...).
    Writes ``<out>/taylor-green.h5`` and ``taylor-green.png``; returns the Result."""
    from cases.runner import run_case

    return run_case(sys.modules[__name__], settings, out=out, progress=progress)
