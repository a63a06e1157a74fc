"""Case tailings-settling: a batch column of tailings settling in water onto a consolidating bed.

A closed column of height H and width W holds a uniform suspension at solids fraction nu0 under a
headspace of clear liquid (coupled mode, coupling/model.py). Below nu_min the grains carry no
stress and settle under drag, the suspension's top falling at Richardson & Zaki's u_t (1 - nu0)^n (Kynch 1952: the shock over
clear liquid); at the floor the grains pack beyond nu_min into a bed whose skeleton carries its
buoyant weight through the report's frictional stress (eq. 5-7) and consolidates while the liquid
is squeezed out of it (Gibson, England & Hussey 1967). Between free-slip walls the bed is in
uniaxial compaction, so at rest k_u p_c(nu(z)) = (rho_s - rho_f) g int_z^top nu dz, with k_u the
point law's vertical stress at uniaxial compaction (solids/envelope.py). docs/settling.md holds the
validation.

Series besides the model's: ``interface_height`` (m, the top of the material: the particles' bulk
volume over the width, which fills the column from the floor up to the top of the suspension),
``bed_height`` (m, the same for the particles in cells that carry stress),
``interface_speed_kynch`` (m/s, u_t (1 - nu0)^n) and ``bed_front_speed_kynch`` (m/s, Kynch's bed
front for a bed at nu_min, coupling/kynch.py).
"""
from __future__ import annotations

import functools
import math
import sys
from pathlib import Path

import numpy as np

from cases.figure_files import save_figure
from cases.settings import Setting, with_defaults, with_ranges
from cases.solids_settings import G, MATERIAL_SETTINGS, STEP_SETTINGS, granular_material, solver_options
from coupling import kynch
from coupling.drag import DRAG_LAWS, stokes_speed
from coupling.model import CoupledModel
from fluid.material import FluidMaterial
from solids.envelope import envelope_point
from twophase.errors import InputError
from twophase.scene import Block, Boundaries, Domain, Scene, TimeControl, Wall

NAME = "tailings-settling"
SUMMARY = "a batch column of tailings settling in water onto a bed that consolidates under its own weight"
SETTINGS = (
    *with_ranges(with_defaults(MATERIAL_SETTINGS, density=2650.0, c_prime=0.005, nu_min=0.4, nu_max=0.64,
                               deposit_packing=0.401), c_prime=(1e-3, 5.0)),
    Setting("height", 0.06, "m", "column height H", lo=0.0, lo_open=True),
    Setting("headspace", 0.003, "m", "clear liquid between the suspension and the lid at the start (at least 2 dx)",
            lo=0.0),
    Setting("width", 0.005, "m", "column width W", lo=0.0, lo_open=True),
    Setting("nu0", 0.1, "", "solids fraction of the initial suspension", lo=0.0, hi=1.0, lo_open=True, hi_open=True),
    Setting("diameter", 20e-6, "m", "grain diameter d", lo=0.0, lo_open=True),
    Setting("fluid_density", 1000.0, "kg/m^3", "liquid density rho_f", lo=0.0, lo_open=True),
    Setting("fluid_viscosity", 1e-3, "Pa s", "liquid dynamic viscosity mu", lo=0.0, lo_open=True),
    Setting("drag", "richardson-zaki", "", "drag law", choices=tuple(DRAG_LAWS)),
    Setting("rz_exponent", 4.7, "", "Richardson-Zaki exponent n (drag richardson-zaki)", lo=1.0, hi=10.0),
    Setting("dx", 0.001, "m", "grid spacing", lo=0.0, lo_open=True),
    Setting("end_time", 1800.0, "s", "simulated time", lo=0.0, lo_open=True),
    Setting("outputs", 60, "", "number of outputs", lo=1, hi=100000),
    *with_defaults(STEP_SETTINGS, particles_per_cell=2),
)


def build(settings: dict):
    return build_column(settings, NAME, (0.0, -G))


def build_column(settings: dict, name: str, gravity: tuple):
    """The closed column of the settings (free-slip walls, the suspension under its headspace) as a
    scene called ``name`` with gravity (g_x, g_y) (m/s^2) in the column's frame, and its coupled model."""
    s = settings
    dx = s["dx"]
    H, W = dx * max(round(s["height"] / dx), 2), dx * max(round(s["width"] / dx), 1)
    if s["headspace"] < 2 * dx - 1e-12 or s["headspace"] >= H:
        raise InputError(f"setting headspace = {s['headspace']!r} m is out of range: valid 2 dx = {2 * dx:g} m <= "
                         f"headspace < height = {H:g} m (a suspension within two cells of the lid is slowed by the "
                         "lid's face in the particles' interpolation and its top packs unstably, docs/settling.md)")
    material = granular_material(s)
    wall = Wall(kind="free-slip")
    end = s["end_time"]
    scene = Scene(name=name, phases=("solids", "fluid"), domain=Domain(W, H, dx), gravity=tuple(gravity),
                  solids=material, fluid=FluidMaterial(s["fluid_density"], s["fluid_viscosity"]),
                  boundaries=Boundaries(wall, wall, wall, wall), blocks=(Block(0.0, W, 0.0, H - s["headspace"], s["nu0"]),),
                  particles_per_cell=s["particles_per_cell"],
                  time=TimeControl(end_time=end, dt=s["dt"], cfl=s["cfl"], output_interval=end / s["outputs"],
                                   checkpoint_interval=end / s["outputs"]))
    model = CoupledModel(scene, drag=s["drag"], diameter=s["diameter"], rz_exponent=s["rz_exponent"],
                         **solver_options(s))
    return scene, model


def material_heights(model) -> tuple[float, float]:
    """(top of the material, top of the bed) (m): the bulk volume m_p/(rho_s nu_p) of all particles,
    and of those in cells that carried stress, over the column's width. The bulk volumes fill the
    column without gaps (solids/spacing.py), so these are the heights of the suspension's top and of
    the bed's, continuous in time rather than a cell's steps."""
    P = model.solids.particles
    volume = P.volume(model.scene.solids.density)
    width = model.grid.length_x
    stressed = model.solids.stressed_particles()
    bed = float(volume[stressed].sum()) / width if stressed is not None else 0.0
    return float(volume.sum()) / width, bed


def terminal_speed(settings: dict) -> float:
    """Stokes' settling speed u_t (m/s) of one of the settings' grains in the liquid."""
    s = settings
    return stokes_speed(s["diameter"], s["density"], s["fluid_density"], s["fluid_viscosity"], G)


def kynch_speeds(settings: dict) -> tuple[float, float]:
    """Kynch's interface speed and bed-front speed (m/s) for a bed at nu_min, Stokes' u_t and the
    Richardson-Zaki exponent."""
    s = settings
    return _kynch_speeds(s["nu0"], s["nu_min"], terminal_speed(s), s["rz_exponent"])


@functools.lru_cache(maxsize=16)
def _kynch_speeds(nu0, nu_b, u_t, n):
    """(top shock, bed front) speeds, once per suspension (extra_series asks at every output)."""
    front = kynch.bed_riemann(nu0, nu_b, u_t, n).front_speed if nu0 < nu_b else 0.0
    return kynch.interface_speed(nu0, u_t, n), front


def extra_series(model, settings: dict) -> dict:
    top, front = kynch_speeds(settings)
    interface, bed = material_heights(model)
    return {"interface_height": interface, "bed_height": bed, "interface_speed_kynch": top,
            "bed_front_speed_kynch": front}


def uniaxial_stress_ratio(phi_deg, n) -> float:
    """k_u: the point law's stress along the compaction axis over p_c at uniaxial compaction."""
    return float(envelope_point(math.pi, phi_deg, n)[0])


def static_profile(settings: dict, nu_rows, dx):
    """The bed at rest: the solids fraction (nu_min + nu_max s)/(1 + s) whose k_u p_c carries the buoyant
    weight of the grains above, s = (rho_s - rho_f) g int_y^top nu dz / (k_u C), with the column's
    own nu(z) in the integral; and that vertical stress (Pa)."""
    s = settings
    k_u = uniaxial_stress_ratio(s["phi"], s["n"])
    C = s["c_prime"] * s["density"] * G
    above = np.cumsum((nu_rows * dx)[::-1])[::-1] - 0.5 * nu_rows * dx
    stress = (s["density"] - s["fluid_density"]) * G * above
    ratio = stress / (k_u * C)
    return (s["nu_min"] + s["nu_max"] * ratio) / (1.0 + ratio), stress


def plot(result, out_dir) -> list[Path]:
    """nu(z, t) with Kynch's waves over it; the two heights against time; the final nu and vertical
    stress against the static bed."""
    import matplotlib.pyplot as plt

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    s, st, g = result.series, result.settings, result.grid
    n_out = len(s["time"])
    rows = np.array([np.asarray(result.field("mass_fraction", k).data).mean(axis=0) for k in range(n_out)])
    t = np.asarray(s["time"])
    H = g.length_y - st["headspace"]
    top, front = kynch_speeds(st)
    fig, (a, b, c) = plt.subplots(1, 3, figsize=(15, 4.5))
    im = a.imshow(rows.T, origin="lower", aspect="auto", extent=(t[0], t[-1], 0, g.length_y), cmap="viridis",
                  vmin=0, vmax=st["nu_max"])
    fig.colorbar(im, ax=a, label=r"$\nu$ (row mean)")
    meet = (H / (top + front)) if top + front > 0 else t[-1]
    tt = np.linspace(0, min(meet, t[-1]), 50)
    a.plot(tt, H - top * tt, "w--", lw=1, label="Kynch: top shock")
    a.plot(tt, front * tt, "r--", lw=1, label=r"Kynch: bed front ($\nu_b = \nu_{min}$)")
    a.set_ylim(0, g.length_y)
    a.set_xlabel("t (s)")
    a.set_ylabel("z (m)")
    a.legend(loc="upper right", fontsize=8)
    b.plot(t, s["interface_height"], "o-", ms=3, label="interface (model)")
    b.plot(t, s["bed_height"], "s-", ms=3, label="bed (model)")
    b.plot(tt, H - top * tt, "k--", lw=1, label="Kynch")
    b.plot(tt, front * tt, "k--", lw=1)
    b.axhline(st["nu0"] * H / st["nu_min"], color="0.5", lw=0.8, label=r"$\nu_0 H/\nu_{min}$")
    b.set_xlabel("t (s)")
    b.set_ylabel("height (m)")
    b.legend(fontsize=8)
    y = g.y_centres
    nu_end = rows[-1]
    nu_static, stress_static = static_profile(st, nu_end, g.dx)
    syy = -np.asarray(result.field("stress_yy", -1).data).mean(axis=0)
    bed = nu_end > st["nu_min"]
    c.plot(nu_end, y, "o", ms=3, label=r"$\nu$ (model)")
    c.plot(np.where(bed, nu_static, np.nan), y, "-", label=r"static: $k_u p_c(\nu) = \Delta\rho g \int \nu$")
    c.set_xlabel(r"$\nu$")
    c.set_ylabel("z (m)")
    c2 = c.twiny()
    c2.plot(syy, y, "r.", ms=3, label=r"$-\sigma_{yy}$ (model)")
    c2.plot(np.where(bed, stress_static, np.nan), y, "r-", lw=0.8, label="buoyant weight above")
    c2.set_xlabel("vertical stress (Pa)", color="r")
    c.legend(loc="upper right", fontsize=8)
    c2.legend(loc="center right", fontsize=8)
    c.set_title(f"t = {t[-1]:g} s")
    return [save_figure(fig, out_dir / f"{NAME}.png")]


def headline(result) -> tuple[str, float]:
    """The case's figure for studies (cases/study.py): the bed height (m) at the end."""
    return "bed_height", float(result.series["bed_height"][-1])


def run(out=None, progress=True, **settings):
    """Run the settling column; settings as in SETTINGS (e.g. ``run(nu0=0.2, dx=0.0005)``)."""
    from cases.runner import run_case
    return run_case(sys.modules[__name__], settings, out=out, progress=progress)
