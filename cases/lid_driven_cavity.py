"""Case lid-driven-cavity: the square cavity whose lid slides at constant speed.

A unit square (L = 1 m) of fluid is closed by no-slip walls; the top wall moves at U (m/s) along +x.
The Reynolds number Re = U L / nu sets the flow: one primary vortex, with corner eddies appearing as
Re grows. The reference is the steady solution of Ghia, Ghia & Shin (1982, J. Comput. Phys. 48, 387,
Tables I and II, 129^2 multigrid), whose centre-line velocities at Re = 100, 400 and 1000 are kept
below and drawn with the computed ones. The fluid has rho = 1000 kg/m^3, mu = rho U L / Re, no
gravity, and starts at rest; at Re = 100 the flow is steady after about t = 10 L/U.

Recorded besides the model's series: ``min_u_centre`` (the minimum of u along x = L/2, over U;
Ghia: -0.21090 at Re = 100) and ``max_v_centre``/``min_v_centre`` along y = L/2.
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from cases.settings import Setting
from fluid import FluidModel
from twophase.scene import Boundaries, Domain, Scene, TimeControl, Wall
from fluid.material import FluidMaterial

NAME = "lid-driven-cavity"
SUMMARY = "square cavity under a sliding lid, centre-line velocities against Ghia et al. (1982)"
DENSITY = 1000.0
LENGTH = 1.0
SETTINGS = (
    Setting("n_cells", 64, "", "cells per side", lo=4, hi=4096),
    Setting("reynolds", 100.0, "", "Reynolds number U L / nu", lo=0, lo_open=True),
    Setting("lid_velocity", 1.0, "m/s", "lid speed U", lo=0, lo_open=True),
    Setting("end_time", 20.0, "s", "simulated time", lo=0, lo_open=True),
    Setting("output_interval", 1.0, "s", "time between outputs", lo=0, lo_open=True),
    Setting("dt", 0.0, "s", "largest time step; the CFL and viscous limits apply below it (0: those alone)", lo=0),
    Setting("cfl", 0.5, "", "fraction of the stable step", lo=0, hi=1, lo_open=True),
)

# Ghia, Ghia & Shin (1982): u/U along the vertical centre line (Table I), v/U along the horizontal
# one (Table II), at the points y (resp. x) of their 129-point grid.
GHIA_Y = (1.0, 0.9766, 0.9688, 0.9609, 0.9531, 0.8516, 0.7344, 0.6172, 0.5, 0.4531, 0.2813, 0.1719,
          0.1016, 0.0703, 0.0625, 0.0547, 0.0)
GHIA_X = (1.0, 0.9688, 0.9609, 0.9531, 0.9453, 0.9063, 0.8594, 0.8047, 0.5, 0.2344, 0.2266, 0.1563,
          0.0938, 0.0781, 0.0703, 0.0625, 0.0)
GHIA_U = {100: (1.0, 0.84123, 0.78871, 0.73722, 0.68717, 0.23151, 0.00332, -0.13641, -0.20581, -0.21090,
                -0.15662, -0.10150, -0.06434, -0.04775, -0.04192, -0.03717, 0.0)}
GHIA_V = {100: (0.0, -0.05906, -0.07391, -0.08864, -0.10313, -0.16914, -0.22445, -0.24533, 0.05454, 0.17527,
                0.17507, 0.16077, 0.12317, 0.10890, 0.10091, 0.09233, 0.0)}


def build(settings: dict):
    n, U = settings["n_cells"], settings["lid_velocity"]
    mu = DENSITY * U * LENGTH / settings["reynolds"]
    wall = Wall(kind="no-slip")
    lid = Wall(kind="no-slip", velocity=((0.0, U, 0.0),))
    scene = Scene(name=NAME, phases=("fluid",), domain=Domain(LENGTH, LENGTH, LENGTH / n), gravity=(0.0, 0.0),
                  fluid=FluidMaterial(DENSITY, mu), boundaries=Boundaries(wall, wall, wall, lid),
                  time=TimeControl(end_time=settings["end_time"], dt=settings["dt"], cfl=settings["cfl"],
                                   output_interval=settings["output_interval"],
                                   checkpoint_interval=settings["output_interval"]))
    return scene, FluidModel.from_scene(scene)


def centre_lines(u: np.ndarray, v: np.ndarray, grid):
    """u along x = L/2 at the cell-centre heights, v along y = L/2 at the cell-centre abscissae
    (interpolated linearly between the two faces or rows either side of the centre line)."""
    nx, ny = grid.nx, grid.ny
    u_mid = u[nx // 2] if nx % 2 == 0 else 0.5 * (u[nx // 2] + u[nx // 2 + 1])
    v_mid = v[:, ny // 2] if ny % 2 == 0 else 0.5 * (v[:, ny // 2] + v[:, ny // 2 + 1])
    return u_mid, v_mid


def extra_series(model, settings: dict) -> dict:
    U = model.boundaries.max_wall_speed(model.time)
    u_mid, v_mid = centre_lines(model.u, model.v, model.grid)
    return {"min_u_centre": float(u_mid.min() / U), "max_v_centre": float(v_mid.max() / U),
            "min_v_centre": float(v_mid.min() / U)}


def plot(result, out_dir) -> list[Path]:
    """Speed and streamlines of the last output, and the centre-line profiles against Ghia et al."""
    import matplotlib.pyplot as plt

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    g = result.grid
    st = result.settings
    U = st.get("lid_velocity", 1.0)
    re = st.get("reynolds", 100.0)
    u = np.asarray(result.field("u", -1).data)
    snap = result.field("v", -1)
    v = np.asarray(snap.data)
    uc, vc = 0.5 * (u[1:] + u[:-1]), 0.5 * (v[:, 1:] + v[:, :-1])
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.8))
    x, y = g.x_centres, g.y_centres
    im = a.pcolormesh(x, y, np.hypot(uc, vc).T / U, shading="nearest", cmap="viridis")
    a.streamplot(x, y, uc.T, vc.T, color="w", density=1.2, linewidth=0.6)
    fig.colorbar(im, ax=a, label="|u| / U")
    a.set_aspect("equal")
    a.set_title(f"Re = {re:g}, {g.nx}$^2$ cells, t = {snap.time:g} s")
    u_mid, v_mid = centre_lines(u, v, g)
    b.plot(u_mid / U, y / g.length_y, "-", label="u(x = L/2) / U")
    b.plot(x / g.length_x, v_mid / U, "-", label="v(y = L/2) / U")
    key = int(round(re))
    if key in GHIA_U and abs(re - key) < 1e-9:
        b.plot(GHIA_U[key], GHIA_Y, "o", mfc="none", color="C0", label="Ghia et al. 1982, u")
        b.plot(GHIA_X, GHIA_V[key], "s", mfc="none", color="C1", label="Ghia et al. 1982, v")
    b.set_xlabel("u/U  (or x/L)")
    b.set_ylabel("y/L  (or v/U)")
    b.legend(fontsize=8)
    b.grid(alpha=0.3)
    fig.tight_layout()
    path = out_dir / f"{NAME}.png"
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return [path]


def headline(result) -> tuple[str, float]:
    """The case's figure for studies (cases/study.py): the least u/U on the vertical centre line."""
    return "min_u_centre", float(result.series["min_u_centre"][-1])


def run(out=None, progress=True, **settings):
    """Run the lid-driven cavity; settings by name (n_cells, reynolds, lid_velocity, end_time, ...).
    Writes ``<out>/lid-driven-cavity.h5`` and ``lid-driven-cavity.png``; returns the Result."""
    from cases.runner import run_case

    return run_case(sys.modules[__name__], settings, out=out, progress=progress)
