"""The generic case runner: settings -> scene and model -> Simulation -> Result (+ figures).

Every case's Python call is one line::

    def run(out=None, progress=True, **settings):
        return run_case(sys.modules[__name__], settings, out=out, progress=progress)

Settings come, in increasing priority, from the case defaults, the ``[settings]`` table of a config
file and the ``settings`` given (``--set`` on the command line). The run is written to
``<out>/<NAME>.h5`` (default out: ``runs/<NAME>``) with its XDMF sidecar and the case's figures.
A config file holds only a ``[settings]`` table: a full scene is not an input of a case, whose
``build`` makes the scene from its settings (check a scene file with ``twophase check-scene``).
"""
from __future__ import annotations

import functools
import json
from pathlib import Path
from types import ModuleType

from twophase.errors import InputError, describe_range
from twophase.output import Output
from twophase.results import Result
from twophase.scene_io import read_toml
from twophase.simulation import CHECKPOINT_WALL, Simulation

from . import registry
from .settings import resolve


def case_module(case) -> ModuleType:
    """A case module from a module or a case name."""
    return case if isinstance(case, ModuleType) else registry.load(str(case))


def read_config(path) -> dict:
    """The ``[settings]`` table of a config TOML file; any other key is refused."""
    data = read_toml(path)
    unknown = [k for k in data if k != "settings"]
    if unknown:
        raise InputError(f"{path}: unknown key {unknown[0]!r}; a config file holds one table, [settings]")
    table = data.get("settings", {})
    if not isinstance(table, dict):
        raise InputError(f"{path}: settings must be a table [settings]")
    return table


def resolve_settings(module: ModuleType, settings: dict | None = None, config=None) -> dict:
    """The case's full settings: defaults, then the config file's [settings], then ``settings``."""
    given = {}
    if config is not None:
        table = read_config(config)
        try:
            resolve(module.SETTINGS, table)
        except InputError as err:
            raise InputError(f"{config}: {err}") from None
        given.update(table)
    given.update(settings or {})
    return resolve(module.SETTINGS, given)


def run_case(module, settings: dict | None = None, out=None, progress: bool = True, restart=None,
             config=None, plot: bool = True, checkpoint_wall: float = CHECKPOINT_WALL) -> Result:
    """Run a case and return its Result (figures, if the case draws any, in ``result.figures``).

    module    the case module (or its name)
    settings  setting name -> value (strings are parsed, as from ``--set``)
    out       output folder (default runs/<NAME>); for a restart, default the file's folder
    restart   a run file of this case to continue from its last checkpoint (settings come from it)
    config    a TOML file with a [settings] table
    plot      draw the case's figures after the run
    checkpoint_wall  wall time (s) after which a step between outputs is followed by a checkpoint
                     (0: checkpoints at outputs only)
    """
    module = case_module(module)
    if restart is not None:
        if settings or config is not None:
            raise InputError("--set/--config cannot be used with --restart: the run continues with the "
                             "settings stored in its file")
        return _restart(module, Path(restart), out, progress, plot, checkpoint_wall)
    values = resolve_settings(module, settings, config)
    scene, model = module.build(values)
    out_dir = Path(out) if out is not None else Path("runs") / module.NAME
    attrs = {"case": module.NAME, "settings_json": json.dumps(values)}
    attrs.update({f"settings.{k}": v for k, v in values.items()})
    writer = Output(out_dir / f"{module.NAME}.h5", attrs)
    sim = Simulation(scene, model, writer=writer, progress=progress, extra_series=case_series(module, values),
                     checkpoint_wall=checkpoint_wall)
    result = sim.run()
    return _figures(module, result, out_dir, plot)


def case_series(module, settings: dict):
    """The case's extra series as the time loop calls them, f(model) -> dict, or None."""
    series = getattr(module, "extra_series", None)
    return None if series is None else functools.partial(series, settings=settings)


def _restart(module, path: Path, out, progress, plot, checkpoint_wall) -> Result:
    old = Result.open(path)
    if old.case != module.NAME:
        raise InputError(f"{path} is a run of {old.case or 'no case'!r}, not of {module.NAME!r}")
    values = resolve(module.SETTINGS, old.settings)
    scene, model = module.build(values)
    if scene != old.scene:
        raise InputError(f"case {module.NAME!r} now builds a different scene from the one in {path}; "
                         f"it cannot be continued exactly")
    sim = Simulation.restart(path, model, progress=progress, extra_series=case_series(module, values),
                             checkpoint_wall=checkpoint_wall)
    result = sim.run()
    return _figures(module, result, Path(out) if out is not None else path.parent, plot)


def _figures(module, result: Result, out_dir: Path, plot: bool) -> Result:
    result.figures = []
    if plot and hasattr(module, "plot"):
        result.figures = [Path(p) for p in module.plot(result, out_dir)]
    return result


def settings_help(module: ModuleType) -> str:
    """The case's settings as a table: name, default, units, valid range, help."""
    rows = []
    for s in module.SETTINGS:
        if s.choices:
            valid = " | ".join(map(str, s.choices))
        elif isinstance(s.default, bool):
            valid = "true | false"
        elif isinstance(s.default, str):
            valid = "text"
        elif s.lo is None and s.hi is None:
            valid = "any"
        else:
            valid = describe_range(s.name, s.lo, s.hi, s.lo_open, s.hi_open)
        default = str(s.default).lower() if isinstance(s.default, bool) else f"{s.default}"
        rows.append((s.name, default, s.units or "-", valid, s.help))
    w = [max(len(r[c]) for r in rows + [("name", "default", "units", "valid", "")]) for c in range(4)]
    head = f"  {'name':<{w[0]}}  {'default':<{w[1]}}  {'units':<{w[2]}}  {'valid':<{w[3]}}  meaning"
    lines = [head] + [f"  {a:<{w[0]}}  {b:<{w[1]}}  {c:<{w[2]}}  {d:<{w[3]}}  {e}" for a, b, c, d, e in rows]
    return "\n".join(lines)


def overview_plot(result: Result, out_dir) -> list[Path]:
    """Generic figures of a run: every series against time, and the last output of every field."""
    import matplotlib
    import matplotlib.pyplot as plt
    import numpy as np

    matplotlib.use("Agg", force=False)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    stem = result.path.stem
    paths = []
    names = [n for n in result.series if n not in ("time", "step", "dt")]
    if names:
        fig, axes = plt.subplots(len(names), 1, figsize=(6, 1.8 * len(names)), sharex=True, squeeze=False)
        for ax, n in zip(axes[:, 0], names):
            ax.plot(result.times, result.series[n], ".-")
            ax.set_ylabel(n, fontsize=8)
        axes[-1, 0].set_xlabel("t (s)")
        fig.tight_layout()
        paths.append(out_dir / f"{stem}-series.png")
        fig.savefig(paths[-1], dpi=80)
        plt.close(fig)
    g = result.grid
    for n in result.field_names:
        snap = result.field(n, -1)
        if snap.data.ndim != 2:
            continue
        fig, ax = plt.subplots(figsize=(5, 4))
        x, y = g.axes(snap.location)
        im = ax.pcolormesh(x, y, np.asarray(snap.data).T, shading="nearest")
        fig.colorbar(im, ax=ax, label=f"{n} ({snap.units or '-'})")
        ax.set_aspect("equal")
        ax.set_title(f"{n}, t = {snap.time:g} s")
        paths.append(out_dir / f"{stem}-{n}.png")
        fig.savefig(paths[-1], dpi=80)
        plt.close(fig)
    return paths


def plot_result(result: Result, out_dir=None) -> list[Path]:
    """The figures of a run again: the case's own plot, or the generic overview."""
    out_dir = Path(out_dir) if out_dir is not None else result.path.parent
    module = None
    if result.case:
        try:
            module = registry.load(result.case)
        except InputError:
            module = None
    if module is not None and hasattr(module, "plot"):
        return [Path(p) for p in module.plot(result, out_dir)]
    return overview_plot(result, out_dir)
