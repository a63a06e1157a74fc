"""The run file: one HDF5 file per run, with an XDMF sidecar that ParaView opens directly.

Layout of ``<run>.h5`` (times in s, lengths in m)::

    /                       attributes: format = "twophase-run", format_version, twophase_version,
                            status (running | finished | blow-up | interrupted), message, seed, scene_toml (the
                            whole scene as TOML text), scene.<dotted key> (every scene parameter,
                            e.g. scene.domain.dx, scene.blocks[0].nu), plus what the caller adds
                            (the case runner adds case, settings_toml and settings.<name>)
    /grid                   attributes nx, ny, dx, x0, y0
    /grid/x_centres, y_centres, x_faces, y_faces     1-D coordinates, stored once
    /grid/node_xy, u_xy, v_xy                        (N, 2) point coordinates of the node, u-face and
                                                     v-face points, flattened in [i, j] order (XDMF)
    /series/time            output times, one entry per completed output (resizable)
    /series/step, dt        step count, and the largest step (s) since the previous output
    /series/<name>          every diagnostic and extra series, same length as /series/time
    /fields/<name>          attributes location (cell | u | v | node) and units
    /fields/<name>/<k>      the field at output k (k zero-padded to 6 digits, attribute time),
                            indexed [i, j] exactly as in memory (grid.py): shape grid.shape(location)
    /checkpoints/<k>        one group per checkpoint (k zero-padded): the arrays of
                            model.get_state(); attributes time, step, n_outputs (outputs written
                            before it), rng_state (JSON of the numpy bit generator, when the model
                            has one in ``model.rng``), loop (JSON of the time loop's records since
                            the last output) and complete (set last)

``<run>.xdmf`` lists every completed output time as a temporal collection per mesh: ``cells`` (a
2-D structured mesh through the cell corners; cell fields are Cell-centred, node fields
Node-centred on it), ``u_faces`` and ``v_faces`` (meshes through the face points, with the face
fields Node-centred). It names only datasets that exist.

Crash safety: the file is flushed after every output and every checkpoint, and the XDMF is rewritten
atomically (temporary file + rename) after the flush, so a run killed at any moment leaves a file
with every completed output and an XDMF that names only what is in it. Continuing from a checkpoint
removes what followed it in place, or, where a kill during a flush left links that cannot be removed,
copies what it keeps into a new file that replaces the old.
"""
from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path
from xml.sax.saxutils import escape, quoteattr

import h5py
import numpy as np

from .errors import InputError
from .grid import StaggeredGrid
from .scene import Scene

FORMAT = "twophase-run"
FORMAT_VERSION = 1
_PAD = 6  # digits of the output and checkpoint indices in dataset names


def key(index: int) -> str:
    """The dataset name of output or checkpoint ``index``: 000042."""
    return f"{index:0{_PAD}d}"


def attribute_value(value):
    """A plain value (str, number, bool, list) as something h5py stores as an attribute."""
    if isinstance(value, str):
        return value
    if isinstance(value, (list, tuple)):
        try:
            arr = np.asarray(value, dtype=np.float64) if len(value) else np.zeros(0)
            return arr
        except (TypeError, ValueError):
            return json.dumps(value)
    return value


@dataclass(frozen=True)
class Checkpoint:
    """A checkpoint read back from a run file."""

    index: int
    time: float
    step: int
    n_outputs: int
    state: dict
    rng_state: str | None
    loop: dict | None = None  # the time loop's records since the last output (Simulation.loop_record)


class Output:
    """Writes the run file ``path`` (``.h5``) and its XDMF sidecar (same name, ``.xdmf``).

    ``attrs`` are extra root attributes (plain values) recorded with the scene.
    """

    def __init__(self, path, attrs: dict | None = None):
        self.path = Path(path)
        if self.path.suffix != ".h5":
            self.path = self.path.with_name(self.path.name + ".h5")
        self.xdmf_path = self.path.with_suffix(".xdmf")
        self.attrs = dict(attrs or {})
        self.file: h5py.File | None = None
        self.grid: StaggeredGrid | None = None
        self._outputs: list = []  # what each completed output holds (see catalogue)
        self._blocks: dict = {}  # XDMF text of each output, kept between rewrites

    # --- opening ---------------------------------------------------------------------------
    def create(self, scene: Scene, version: str = "") -> None:
        """Start a new file (replacing any old one) with the scene, the grid and the attributes."""
        from .scene_io import dump_scene_toml, flatten, scene_to_dict

        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._outputs, self._blocks = [], {}
        try:
            self.file = h5py.File(self.path, "w")
        except OSError as err:
            raise InputError(f"cannot write {self.path}: {err}") from None
        f = self.file
        f.attrs["format"] = FORMAT
        f.attrs["format_version"] = FORMAT_VERSION
        f.attrs["twophase_version"] = version
        f.attrs["status"] = "running"
        f.attrs["message"] = ""
        f.attrs["seed"] = int(scene.time.seed)
        f.attrs["scene_toml"] = dump_scene_toml(scene)
        for k, v in flatten(scene_to_dict(scene)).items():
            f.attrs[f"scene.{k}"] = attribute_value(v)
        for k, v in self.attrs.items():
            f.attrs[k] = attribute_value(v)
        self.grid = grid = scene.grid()
        g = f.create_group("grid")
        for name in ("nx", "ny"):
            g.attrs[name] = int(getattr(grid, name))
        for name in ("dx", "x0", "y0"):
            g.attrs[name] = float(getattr(grid, name))
        for name in ("x_centres", "y_centres", "x_faces", "y_faces"):
            g[name] = getattr(grid, name)
        for loc in ("node", "u", "v"):
            X, Y = grid.coordinates(loc)
            g[f"{loc}_xy"] = np.stack([X.ravel(), Y.ravel()], axis=1)
        f.create_group("series")
        f.create_group("fields")
        f.create_group("checkpoints")
        self.flush()

    def resume(self, checkpoint: int = -1) -> Checkpoint:
        """Reopen an existing file to continue from one of its checkpoints (default: the last
        complete one). Outputs and checkpoints after it are removed: the continued run writes them
        again."""
        if not self.path.exists():
            raise InputError(f"no such file: {self.path}")
        try:
            self.file = h5py.File(self.path, "a")
        except OSError as err:
            raise InputError(f"cannot open {self.path} to continue it: {err}") from None
        f = self.file
        if f.attrs.get("format") != FORMAT:
            self.close()
            raise InputError(f"{self.path} is not a twophase run file")
        g = f["grid"]
        self.grid = StaggeredGrid(int(g.attrs["nx"]), int(g.attrs["ny"]), float(g.attrs["dx"]),
                                  float(g.attrs["x0"]), float(g.attrs["y0"]))
        done = complete_checkpoints(f)
        if not done:
            self.close()
            raise InputError(f"{self.path} holds no complete checkpoint to continue from")
        try:
            tried = done[::-1] if checkpoint == -1 else [done[checkpoint]]  # default: the last that reads whole
        except IndexError:
            self.close()
            raise InputError(f"{self.path} has checkpoints 0..{len(done) - 1}, not {checkpoint}") from None
        index, cp = first_readable(f, tried)
        if cp is None:
            self.close()
            raise InputError(f"{self.path}: checkpoint {checkpoint} does not read (the run was killed while writing it)")
        try:
            drop_after(f, index, cp.n_outputs)
        except DAMAGE:
            self._replace_with_part_before(index, cp.n_outputs)
            f = self.file
        f.attrs["status"] = "running"
        f.attrs["message"] = ""
        self.flush()
        self._outputs, self._blocks = catalogue(f), {}
        self.write_xdmf()
        return cp

    def _replace_with_part_before(self, checkpoint: int, n_outputs: int) -> None:
        """A run killed during a flush can leave links to objects past the file's recorded end, which
        cannot be unlinked: copy what precedes ``checkpoint`` into a new file that replaces this one."""
        self.close()
        rebuilt = self.path.with_name(self.path.name + ".rebuilt")
        with h5py.File(self.path, "r") as src, h5py.File(rebuilt, "w") as dst:
            copy_before(src, dst, checkpoint, n_outputs)
        os.replace(rebuilt, self.path)
        self.file = h5py.File(self.path, "a")

    # --- writing ---------------------------------------------------------------------------
    @property
    def n_outputs(self) -> int:
        """Number of completed outputs in the file."""
        s = self.file["series"]
        return int(s["time"].shape[0]) if "time" in s else 0

    def write_output(self, series: dict, fields: dict) -> int:
        """Append one output: ``series`` (name -> float, including "time") and ``fields``
        (name -> Field). Returns the output index. The file is flushed and the XDMF rewritten."""
        f = self.file
        k = self.n_outputs
        t = float(series["time"])
        entry = {}
        for name, fld in fields.items():
            data = np.asarray(fld.data)
            expect = self.grid.shape(fld.location)
            if data.shape[:2] != expect:
                raise ValueError(f"field {name!r} at {fld.location!r} has shape {data.shape}, expected {expect}")
            grp = f["fields"].require_group(name)
            grp.attrs["location"] = fld.location
            grp.attrs["units"] = fld.units
            if key(k) in grp:
                del grp[key(k)]
            ds = grp.create_dataset(key(k), data=data)
            ds.attrs["time"] = t
            entry[name] = (fld.location, data.shape, data.dtype)
        s = f["series"]
        names = list(series)
        if k > 0:
            missing = set(s) ^ set(names)
            if missing:
                raise ValueError(f"the series changed between outputs: {sorted(missing)}")
        # time last: an output counts as complete once its time is appended
        for name in [n for n in names if n != "time"] + ["time"]:
            if name not in s:
                s.create_dataset(name, shape=(0,), maxshape=(None,), dtype=np.float64, chunks=(256,))
            ds = s[name]
            ds.resize((k + 1,))
            ds[k] = float(series[name])
        self.flush()
        self._outputs.append((t, entry))
        self.write_xdmf()
        return k

    def write_checkpoint(self, time: float, step: int, n_outputs: int, state: dict,
                         rng_state: str | None = None, loop: dict | None = None) -> int:
        """Store a state to continue from, with the time loop's own records (a dict of numbers);
        returns the checkpoint index."""
        cps = self.file["checkpoints"]
        k = max((int(x) for x in cps), default=-1) + 1
        g = cps.create_group(key(k))
        for name, arr in state.items():
            g.create_dataset(name, data=np.asarray(arr))
        g.attrs["time"] = float(time)
        g.attrs["step"] = int(step)
        g.attrs["n_outputs"] = int(n_outputs)
        if rng_state is not None:
            g.attrs["rng_state"] = rng_state
        if loop is not None:
            g.attrs["loop"] = json.dumps(loop)
        g.attrs["complete"] = True
        self.flush()
        return k

    def set_status(self, status: str, message: str = "", **attrs) -> None:
        """Record how the run ended (or that it is running) in the root attributes."""
        self.file.attrs["status"] = status
        self.file.attrs["message"] = message
        for k, v in attrs.items():
            self.file.attrs[k] = attribute_value(v)
        self.flush()

    def flush(self) -> None:
        self.file.flush()

    def close(self) -> None:
        if self.file is not None:
            self.file.close()
            self.file = None

    # --- XDMF ------------------------------------------------------------------------------
    def write_xdmf(self) -> None:
        """Rewrite the XDMF sidecar atomically from what the file holds now."""
        text = xdmf_text(self._outputs, self.grid.nx, self.grid.ny, self.path.name, self._blocks)
        tmp = self.xdmf_path.with_name(self.xdmf_path.name + ".tmp")
        with open(tmp, "w", encoding="utf-8") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, self.xdmf_path)


DAMAGE = (KeyError, OSError, RuntimeError, ValueError)  # what h5py raises on a structure a kill broke


def complete_checkpoints(f: h5py.File) -> list[int]:
    """Indices of the checkpoints whose writing finished, in order. A checkpoint that a killed run
    left half-written may not even open (h5py gives None for it), or its attributes may not read:
    it is not complete. Where the list of checkpoints itself does not read (a kill during a flush),
    they are looked up by name in order until one is missing."""
    if "checkpoints" not in f:
        return []
    cps = f["checkpoints"]
    try:
        names = list(cps)
    except DAMAGE:
        names = []
        try:
            while key(len(names)) in cps:
                names.append(key(len(names)))
        except DAMAGE:
            pass
    done = []
    for k in names:
        try:
            g = cps.get(k)
            complete = (isinstance(g, h5py.Group) and bool(g.attrs.get("complete", False))
                        and all(a in g.attrs for a in ("time", "step", "n_outputs")))
        except DAMAGE:
            complete = False
        if complete:
            done.append(int(k))
    return sorted(done)


def first_readable(f: h5py.File, indices) -> tuple:
    """(index, Checkpoint) of the first of the checkpoints ``indices`` that reads whole; (None, None)
    if none does."""
    for index in indices:
        try:
            return index, read_checkpoint(f, index)
        except DAMAGE:
            continue
    return None, None


def drop_after(f: h5py.File, checkpoint: int, n_outputs: int) -> None:
    """Remove, in place, the checkpoints after ``checkpoint`` and the outputs from ``n_outputs`` on."""
    for k in list(f["checkpoints"]):
        if int(k) > checkpoint:
            del f["checkpoints"][k]
    for name in f["series"]:
        f["series"][name].resize((n_outputs,))
    for name in list(f["fields"]):
        for k in list(f["fields"][name]):
            if int(k) >= n_outputs:
                del f["fields"][name][k]


def copy_before(src: h5py.File, dst: h5py.File, checkpoint: int, n_outputs: int) -> None:
    """Copy into the empty file dst what drop_after keeps of src: its attributes and grid, the first
    n_outputs outputs and the complete checkpoints up to ``checkpoint``, touching nothing after them."""
    for k, v in src.attrs.items():
        dst.attrs[k] = v
    src.copy(src["grid"], dst, name="grid")
    series = dst.create_group("series")
    for name in src["series"]:
        series.create_dataset(name, data=src["series"][name][:n_outputs], maxshape=(None,), chunks=(256,))
    fields = dst.create_group("fields")
    for name in src["fields"]:
        grp, out = src["fields"][name], fields.create_group(name)
        for k, v in grp.attrs.items():
            out.attrs[k] = v
        for k in range(n_outputs):  # by name: the group's list may be what the kill broke
            if key(k) in grp:
                src.copy(grp[key(k)], out, name=key(k))
    checkpoints = dst.create_group("checkpoints")
    for k in complete_checkpoints(src):
        if k <= checkpoint:
            src.copy(src["checkpoints"][key(k)], checkpoints, name=key(k))


def read_checkpoint(f: h5py.File, index: int) -> Checkpoint:
    g = f["checkpoints"][key(index)]
    state = {}  # state names may hold '/' (e.g. "particles/x"), stored as nested groups

    def take(name, obj):
        if isinstance(obj, h5py.Dataset):
            state[name] = obj[()]

    g.visititems(take)
    rng = g.attrs.get("rng_state")
    loop = g.attrs.get("loop")
    return Checkpoint(index, float(g.attrs["time"]), int(g.attrs["step"]), int(g.attrs["n_outputs"]),
                      state, None if rng is None else str(rng), None if loop is None else json.loads(loop))


# mesh name -> (points, the locations of the fields it carries with their centring)
_MESHES = {
    "cells": ("node", {"cell": "Cell", "node": "Node"}),
    "u_faces": ("u", {"u": "Node"}),
    "v_faces": ("v", {"v": "Node"}),
}


def _item(dims, h5name, path, number="Float", precision=8) -> str:
    d = " ".join(str(n) for n in dims)
    return (f'<DataItem Dimensions="{d}" NumberType="{number}" Precision="{precision}" '
            f'Format="HDF">{escape(h5name)}:{escape(path)}</DataItem>')


def catalogue(f: h5py.File) -> list:
    """What each completed output of the open run file holds:
    [(time, {field name: (location, shape, dtype)}), ...]."""
    times = f["series"]["time"][()] if "time" in f["series"] else np.zeros(0)
    fields = {n: (str(g.attrs["location"]), g) for n, g in f["fields"].items()}
    out = []
    for k, t in enumerate(times):
        entry = {}
        for n, (loc, g) in fields.items():
            if key(k) in g:
                ds = g[key(k)]
                entry[n] = (loc, ds.shape, ds.dtype)
        out.append((float(t), entry))
    return out


def _xdmf_block(mesh: str, k: int, t: float, entries: dict, nx: int, ny: int, h5name: str) -> str:
    """The <Grid> of one mesh at output k, or "" when no field of that output lives on it."""
    points, centring = _MESHES[mesh]
    present = [(n, e) for n, e in entries.items() if e[0] in centring and len(e[1]) == 2]
    if not present:
        return ""
    shapes = {"cell": (nx, ny), "u": (nx + 1, ny), "v": (nx, ny + 1), "node": (nx + 1, ny + 1)}
    pshape = shapes[points]
    lines = [f'      <Grid Name="{mesh}_{key(k)}" GridType="Uniform">',
             f'        <Time Value="{float(t)!r}"/>',
             f'        <Topology TopologyType="2DSMesh" Dimensions="{pshape[0]} {pshape[1]}"/>',
             '        <Geometry GeometryType="XY">',
             "          " + _item((pshape[0] * pshape[1], 2), h5name, f"/grid/{points}_xy"),
             "        </Geometry>"]
    for n, (loc, shape, dtype) in present:
        dtype = np.dtype(dtype)
        number = "Float" if dtype.kind == "f" else "Int"
        lines.append(f"        <Attribute Name={quoteattr(n)} AttributeType=\"Scalar\" Center=\"{centring[loc]}\">")
        lines.append("          " + _item(shape, h5name, f"/fields/{n}/{key(k)}", number, dtype.itemsize))
        lines.append("        </Attribute>")
    lines.append("      </Grid>")
    return "\n".join(lines)


def xdmf_text(outputs: list, nx: int, ny: int, h5name: str, blocks: dict | None = None) -> str:
    """The XDMF 3 document for ``outputs`` (as made by :func:`catalogue`) of an nx x ny grid whose
    data are in the file ``h5name``. ``blocks`` caches the text of each output between calls."""
    blocks = {} if blocks is None else blocks
    lines = ['<?xml version="1.0" ?>', '<!DOCTYPE Xdmf SYSTEM "Xdmf.dtd" []>', '<Xdmf Version="3.0">',
             "  <Domain>"]
    for mesh in _MESHES:
        parts = []
        for k, (t, entries) in enumerate(outputs):
            if (mesh, k) not in blocks:
                blocks[(mesh, k)] = _xdmf_block(mesh, k, t, entries, nx, ny, h5name)
            if blocks[(mesh, k)]:
                parts.append(blocks[(mesh, k)])
        if parts:
            lines.append(f'    <Grid Name="{mesh}" GridType="Collection" CollectionType="Temporal">')
            lines.extend(parts)
            lines.append("    </Grid>")
    lines += ["  </Domain>", "</Xdmf>", ""]
    return "\n".join(lines)


__all__ = ["Output", "Checkpoint", "complete_checkpoints", "read_checkpoint", "catalogue", "xdmf_text", "key"]
