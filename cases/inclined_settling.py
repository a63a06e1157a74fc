"""Case inclined-settling: the tailings suspension in a closed channel tilted from the vertical.

The channel is the tailings column (cases/tailings_settling.py) of width b and length L, with
gravity turned by the tilt theta in its frame (x across the width, y along the length):
g = G (-sin theta, -cos theta). The wall at x = b faces downwards; the grains settle away from it and
the clear liquid forming under it rises to the top (Boycott 1920). Ponder (1925) and Nakamura &
Kuroda (1937) give the rate at which clear liquid is produced, kinematically: the hindered speed
v0 = u_t (1 - nu0)^n times the horizontal width of the suspension's upper boundary, its top and the
part of the downward-facing wall it touches,

    S = v0 [b cos theta + (y_top - y_bed) sin theta]      (m^2/s per metre of depth),

with y_top the suspension's top along the upward-facing wall (x = 0) and y_bed the bed's top along
the downward-facing one (x = b, 0 where no bed has formed). For theta = 0 it is v0 b, the column's
interface speed times its width. docs/inclined-settling.md holds the comparison.

Series besides the model's: ``clear_volume`` (m^2 per metre of depth: the channel's area less the
particles' bulk volume) and ``clear_rate_pnk`` (m^2/s: S from the suspension's present extent).
"""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

from cases import tailings_settling as column
from cases.figure_files import save_figure
from cases.settings import Setting, with_defaults
from cases.solids_settings import G

NAME = "inclined-settling"
SUMMARY = "the tailings suspension settling in a closed channel tilted from the vertical (Boycott effect)"
SETTINGS = (
    *with_defaults(column.SETTINGS, height=0.01, width=0.002, headspace=0.0003, nu0=0.05, dx=1e-4,
                   end_time=10.0, outputs=20),
    Setting("angle", 30.0, "deg", "tilt of the channel from the vertical", lo=0.0, hi=90.0, hi_open=True),
)


def gravity(settings: dict) -> tuple[float, float]:
    """Gravity (m/s^2) in the channel's frame for its tilt."""
    theta = math.radians(settings["angle"])
    return -G * math.sin(theta), -G * math.cos(theta)


def build(settings: dict):
    return column.build_column(settings, NAME, gravity(settings))


def hindered_speed(settings: dict) -> float:
    """v0 = u_t (1 - nu0)^n (m/s), Kynch's top-shock speed of the vertical column."""
    return column.kynch_speeds(settings)[0]


def pnk_rate(settings: dict, width: float, y_top: float, y_bed: float) -> float:
    """Ponder-Nakamura-Kuroda's clear-liquid production S (m^2/s) for a suspension whose top meets the
    upward-facing wall at y_top (m) and whose bed meets the downward-facing wall at y_bed (m)."""
    theta = math.radians(settings["angle"])
    return hindered_speed(settings) * (width * math.cos(theta) + max(y_top - y_bed, 0.0) * math.sin(theta))


def suspension_extent(model, settings: dict) -> tuple[float, float]:
    """(y_top, y_bed) (m): the top of the cells along the upward-facing wall holding at least half the
    suspension's fraction nu0, and the top of the cells along the downward-facing wall whose skeleton
    carried stress in the last step (0 if none)."""
    dx = model.grid.dx
    held = np.nonzero(model.solids.mass_fraction[0] >= 0.5 * settings["nu0"])[0]
    bed = np.nonzero(model.exchange.carried[-1] > 0)[0]
    return (held.max() + 1) * dx if held.size else 0.0, (bed.max() + 1) * dx if bed.size else 0.0


def clear_volume(model, settings: dict) -> float:
    """The channel's area less the particles' bulk volume m_p/(rho_s nu_p) (m^2 per metre of depth)."""
    volume = model.solids.particles.volume(settings["density"])
    return model.grid.length_x * model.grid.length_y - float(volume.sum())


def extra_series(model, settings: dict) -> dict:
    y_top, y_bed = suspension_extent(model, settings)
    return {"clear_volume": clear_volume(model, settings),
            "clear_rate_pnk": pnk_rate(settings, model.grid.length_x, y_top, y_bed)}


def measured_rate(result) -> tuple[np.ndarray, np.ndarray]:
    """(t_mid, dV/dt) (s, m^2/s): the clear liquid's production between consecutive outputs."""
    t = np.asarray(result.series["time"])
    v = np.asarray(result.series["clear_volume"])
    return 0.5 * (t[1:] + t[:-1]), np.diff(v) / np.diff(t)


def plot(result, out_dir) -> list[Path]:
    """The mass fraction in the channel at four outputs; the clear liquid's production against PNK."""
    import matplotlib.pyplot as plt

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    s, st, g = result.series, result.settings, result.grid
    n_out = len(s["time"])
    picks = sorted({0, n_out // 3, (2 * n_out) // 3, n_out - 1})
    fig, axes = plt.subplots(1, len(picks) + 1, figsize=(2 * len(picks) + 6, 5),
                             gridspec_kw={"width_ratios": [1] * len(picks) + [3]})
    for ax, k in zip(axes, picks):
        mf = np.asarray(result.field("mass_fraction", k).data)
        im = ax.imshow(mf.T, origin="lower", extent=(0, g.length_x, 0, g.length_y), vmin=0,
                       vmax=2 * st["nu0"], cmap="viridis", aspect="auto")
        ax.set_title(f"t = {s['time'][k]:.3g} s", fontsize=9)
        ax.set_xlabel("x (m)")
    axes[0].set_ylabel(f"y (m), along the channel tilted {st['angle']:g}°")
    fig.colorbar(im, ax=axes[len(picks) - 1], label="solids fraction")
    a = axes[-1]
    tm, rate = measured_rate(result)
    a.plot(tm, rate, "o-", ms=3, label="model: d(clear volume)/dt")
    a.plot(s["time"], s["clear_rate_pnk"], "k-", label="Ponder–Nakamura–Kuroda")
    a.axhline(pnk_rate(st, g.length_x, 0.0, 0.0), color="0.5", ls="--", label=r"$v_0\, b \cos\theta$ (top alone)")
    a.set_xlabel("t (s)")
    a.set_ylabel(r"clear liquid produced (m$^2$/s per m depth)")
    a.legend(fontsize=8)
    return [save_figure(fig, out_dir / f"{NAME}.png")]


def headline(result) -> tuple[str, float]:
    """The case's figure for studies (cases/study.py): the clear volume (m^2) at the end."""
    return "clear_volume", float(result.series["clear_volume"][-1])


def run(out=None, progress=True, **settings):
    """Run the tilted channel; settings as in SETTINGS (e.g. ``run(angle=45.0)``)."""
    from cases.runner import run_case
    return run_case(sys.modules[__name__], settings, out=out, progress=progress)
