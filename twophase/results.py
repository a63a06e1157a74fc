"""Reading a run back: the :class:`Result` every run returns, opened from its HDF5 file.

    >>> r = Result.open("runs/heat/heat.h5")
    >>> r.series["time"], r.series["amplitude"]        # numpy arrays, one entry per output
    >>> snap = r.field("temperature", -1)               # the last output: snap.time, snap.data
    >>> hist = r.fields("temperature")                  # hist.times, hist.data[k] at output k
    >>> r.scene.domain.dx, r.attrs["seed"]

The series and attributes are read when the result is opened; fields are read on demand, each call
opening the file briefly, so a Result keeps no file handle.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np

from .errors import InputError
from .output import FORMAT, complete_checkpoints, key, read_checkpoint
from .scene import Scene


@dataclass(frozen=True)
class Snapshot:
    """One field at one output: time (s), data indexed [i, j], its grid location and units."""

    time: float
    data: np.ndarray
    location: str
    units: str


@dataclass(frozen=True)
class FieldHistory:
    """One field at every output: times (s), shape (n,); data, shape (n, *grid.shape(location))."""

    times: np.ndarray
    data: np.ndarray
    location: str
    units: str


def _plain(v):
    if isinstance(v, bytes):
        return v.decode()
    if isinstance(v, np.generic):
        return v.item()
    return v


class Result:
    """A finished (or interrupted, or stopped) run, read from its file ``path``."""

    def __init__(self, path):
        self.path = Path(path)
        try:
            f = h5py.File(self.path, "r")
        except FileNotFoundError:
            raise InputError(f"no such file: {self.path}") from None
        except OSError as err:
            raise InputError(f"cannot read {self.path} as an HDF5 run file: {err}") from None
        with f:
            if f.attrs.get("format") != FORMAT:
                raise InputError(f"{self.path} is not a twophase run file")
            self.attrs = {k: _plain(v) for k, v in f.attrs.items()}
            self.series = {k: ds[()] for k, ds in f["series"].items()}
            self._fields = {n: (str(g.attrs["location"]), str(g.attrs["units"]), sorted(g))
                            for n, g in f["fields"].items()}
            self.checkpoint_times = [float(f["checkpoints"][key(i)].attrs["time"])
                                     for i in complete_checkpoints(f)]
        self.series.setdefault("time", np.zeros(0))
        self._scene = None

    @classmethod
    def open(cls, path) -> "Result":
        """The result stored in the run file ``path``."""
        return cls(path)

    # --- what the run was ------------------------------------------------------------------
    @property
    def scene(self) -> Scene:
        """The Scene of the run, rebuilt from the TOML text stored in the file."""
        if self._scene is None:
            from .scene_io import scene_from_toml

            self._scene = scene_from_toml(self.attrs["scene_toml"])
        return self._scene

    @property
    def grid(self):
        return self.scene.grid()

    @property
    def case(self) -> str | None:
        """The case name, for runs made by the case runner."""
        return self.attrs.get("case")

    @property
    def settings(self) -> dict:
        """The resolved case settings (empty for runs not made by the case runner)."""
        text = self.attrs.get("settings_json")
        return json.loads(text) if text else {}

    @property
    def status(self) -> str:
        """running (still going, or killed), finished, blow-up or interrupted (Ctrl-C)."""
        return str(self.attrs.get("status", ""))

    @property
    def times(self) -> np.ndarray:
        """The output times (s)."""
        return self.series["time"]

    # --- fields ----------------------------------------------------------------------------
    @property
    def field_names(self) -> list[str]:
        return list(self._fields)

    def _info(self, name):
        try:
            return self._fields[name]
        except KeyError:
            raise InputError(f"{self.path} has no field {name!r}; fields: {', '.join(self._fields) or 'none'}") from None

    def field(self, name: str, index: int = -1) -> Snapshot:
        """The field ``name`` at output ``index`` (negative counts from the last output)."""
        loc, units, _ = self._info(name)
        n = len(self.times)
        k = index + n if index < 0 else index
        if not 0 <= k < n:
            raise InputError(f"output index {index} is out of range: the run has {n} outputs")
        with h5py.File(self.path, "r") as f:
            ds = f["fields"][name][key(k)]
            return Snapshot(float(ds.attrs["time"]), ds[()], loc, units)

    def fields(self, name: str) -> FieldHistory:
        """The field ``name`` at every output where it was written."""
        loc, units, keys = self._info(name)
        keys = [k for k in keys if int(k) < len(self.times)]
        with h5py.File(self.path, "r") as f:
            g = f["fields"][name]
            data = np.stack([g[k][()] for k in keys]) if keys else np.zeros((0, 0, 0))
            times = np.array([float(g[k].attrs["time"]) for k in keys])
        return FieldHistory(times, data, loc, units)

    # --- checkpoints -----------------------------------------------------------------------
    def checkpoint(self, index: int = -1):
        """A stored checkpoint (twophase.output.Checkpoint: time, step, n_outputs, state, rng_state)."""
        with h5py.File(self.path, "r") as f:
            done = complete_checkpoints(f)
            if not done:
                raise InputError(f"{self.path} holds no checkpoint")
            try:
                return read_checkpoint(f, done[index])
            except IndexError:
                raise InputError(f"{self.path} has {len(done)} checkpoints, not index {index}") from None

    def __repr__(self):
        t = self.times
        span = f"t = {t[0]:g}..{t[-1]:g} s" if len(t) else "no outputs"
        return f"Result({str(self.path)!r}, {self.status}, {len(t)} outputs, {span})"

    def summary(self) -> str:
        """A few lines describing the run: scene, times, series ranges, fields, checkpoints."""
        s = self.scene
        g = self.grid
        t = self.times
        lines = [f"file      {self.path}",
                 f"status    {self.status}" + (f": {self.attrs.get('message')}" if self.attrs.get("message") else ""),
                 f"scene     {s.name!r}: phases {', '.join(s.phases)}; grid {g.nx} x {g.ny} cells of {g.dx:g} m; "
                 f"end_time {s.time.end_time:g} s, output every {s.time.output_interval:g} s; seed {s.time.seed}",
                 f"version   twophase {self.attrs.get('twophase_version', '?')}"]
        if self.case:
            sets = ", ".join(f"{k}={v}" for k, v in self.settings.items())
            lines.append(f"case      {self.case}: {sets}")
        lines.append(f"outputs   {len(t)}" + (f" at t = {t[0]:g} .. {t[-1]:g} s" if len(t) else ""))
        if self.checkpoint_times:
            cps = ", ".join(f"{x:g}" for x in self.checkpoint_times)
            lines.append(f"checkpoints at t = {cps} s")
        lines.append("series    (min .. max, last)")
        for name, v in self.series.items():
            if name == "time":
                continue
            if len(v):
                lines.append(f"  {name:<24} {np.min(v):.6g} .. {np.max(v):.6g}, last {v[-1]:.6g}")
            else:
                lines.append(f"  {name:<24} (empty)")
        lines.append("fields    (location, units)")
        for name, (loc, units, _) in self._fields.items():
            lines.append(f"  {name:<24} {loc}, {units or '-'}")
        return "\n".join(lines)
