"""Case poiseuille: plane Poiseuille flow, a channel driven by a uniform pressure gradient.

Between no-slip walls at y = 0 and y = h a pressure gradient -dp/dx = G (Pa/m) drives a steady
laminar flow with the parabolic profile

    u(y) = G y (h - y) / (2 mu),      centre speed  u_c = G h^2 / (8 mu)

The channel is periodic in x (four cells long: the flow does not vary
along it), and the mean gradient G enters as the body acceleration g_x = G / rho, the same force per
volume; the computed pressure is then the periodic remainder, zero here. The fluid starts at rest
and approaches the profile on the viscous time h^2/nu: the slowest mode decays as
exp(-pi^2 nu t / h^2), so by t = h^2/nu it is within 1e-4 of steady.

Recorded besides the model's series: ``centre_speed`` (m/s, mean of the two u values either side of
the centre line), ``exact_centre_speed`` and ``profile_error`` (max |u - exact| / u_c).
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from cases.settings import Setting
from fluid import FluidModel
from twophase.scene import Boundaries, Domain, Scene, TimeControl, Wall
from fluid.material import FluidMaterial

NAME = "poiseuille"
SUMMARY = "plane Poiseuille channel flow from rest to the parabolic profile, centre speed G h^2/(8 mu)"
CHANNEL_CELLS = 4  # cells along the periodic channel
SETTINGS = (
    Setting("n_cells", 32, "", "cells across the channel", lo=2, hi=4096),
    Setting("height", 0.01, "m", "channel height h", lo=0, lo_open=True),
    Setting("pressure_gradient", 0.08, "Pa/m", "driving gradient G = -dp/dx", lo=0),
    Setting("viscosity", 1.0e-3, "Pa s", "dynamic viscosity mu", lo=0, lo_open=True),
    Setting("density", 1000.0, "kg/m^3", "fluid density rho", lo=0, lo_open=True),
    Setting("end_time", 100.0, "s", "simulated time (h^2/nu = 100 s at the defaults)", lo=0, lo_open=True),
    Setting("output_interval", 5.0, "s", "time between outputs", lo=0, lo_open=True),
    Setting("dt", 0.0, "s", "largest time step; the CFL and viscous limits apply below it (0: those alone)", lo=0),
    Setting("cfl", 0.5, "", "fraction of the stable step", lo=0, hi=1, lo_open=True),
)


def exact_profile(y, G: float, h: float, mu: float):
    """u(y) = G y (h - y) / (2 mu) (m/s)."""
    return G * y * (h - y) / (2.0 * mu)


def build(settings: dict):
    n, h = settings["n_cells"], settings["height"]
    dx = h / n
    rho, mu, G = settings["density"], settings["viscosity"], settings["pressure_gradient"]
    periodic, wall = Wall(kind="periodic"), Wall(kind="no-slip")
    scene = Scene(name=NAME, phases=("fluid",), domain=Domain(CHANNEL_CELLS * dx, h, dx), gravity=(G / rho, 0.0),
                  fluid=FluidMaterial(rho, mu), boundaries=Boundaries(periodic, periodic, wall, wall),
                  time=TimeControl(end_time=settings["end_time"], dt=settings["dt"], cfl=settings["cfl"],
                                   output_interval=settings["output_interval"],
                                   checkpoint_interval=settings["output_interval"]))
    return scene, FluidModel.from_scene(scene)


def centre_speed(model) -> float:
    """u at the channel centre (m/s): the mean over the faces either side of it (exact for a
    parabola sampled symmetrically; for odd n the centre row itself)."""
    u = model.u[:-1].mean(axis=0)
    ny = u.size
    return float(u[ny // 2] if ny % 2 else 0.5 * (u[ny // 2 - 1] + u[ny // 2]))


def extra_series(model, settings: dict) -> dict:
    g = model.grid
    rho, mu = model.material.density, model.material.viscosity
    G, h = model.gravity[0] * rho, g.length_y
    exact = exact_profile(g.y_centres, G, h, mu)
    uc = G * h * h / (8.0 * mu)
    return {"centre_speed": centre_speed(model), "exact_centre_speed": uc,
            "profile_error": float(np.abs(model.u[0] - exact).max() / uc) if uc > 0 else 0.0}


def plot(result, out_dir) -> list[Path]:
    """The last velocity profile against the parabola, and the centre speed approaching G h^2/(8 mu)."""
    import matplotlib.pyplot as plt

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    s = result.series
    st = result.settings
    g = result.grid
    snap = result.field("u", -1)
    y = g.y_centres
    yy = np.linspace(0.0, g.length_y, 200)
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    a.plot(np.asarray(snap.data)[0], y, "o", label="model")
    a.plot(exact_profile(yy, st.get("pressure_gradient", 0.08), g.length_y, st.get("viscosity", 1e-3)), yy, "-",
           label=r"$G y (h-y) / 2\mu$")
    a.set_xlabel("u (m/s)")
    a.set_ylabel("y (m)")
    a.set_title(f"t = {snap.time:g} s")
    a.legend()
    b.plot(s["time"], s["centre_speed"], "o-", label="model")
    b.axhline(s["exact_centre_speed"][-1], color="k", lw=1, label=r"$G h^2 / 8\mu$")
    b.set_xlabel("t (s)")
    b.set_ylabel("centre speed (m/s)")
    b.set_title(f"steady error {s['centre_speed'][-1] / s['exact_centre_speed'][-1] - 1:+.2e}")
    b.legend()
    fig.tight_layout()
    path = out_dir / f"{NAME}.png"
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return [path]


def headline(result) -> tuple[str, float]:
    """The case's figure for studies (cases/study.py): the centre speed (m/s) at the end."""
    return "centre_speed", float(result.series["centre_speed"][-1])


def run(out=None, progress=True, **settings):
    """Run the Poiseuille channel; settings by name (n_cells, height, pressure_gradient, viscosity,
    density, end_time, ...). Writes ``<out>/poiseuille.h5`` and ``poiseuille.png``; returns the Result."""
    from cases.runner import run_case

    return run_case(sys.modules[__name__], settings, out=out, progress=progress)
