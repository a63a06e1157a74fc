"""Helpers shared by the output, simulation, restart and CLI tests (not a test module)."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import h5py
import numpy as np

import heat_case
from cases.settings import resolve

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent


def heat(**given):
    """(scene, model, settings) of the heat test case with the given settings."""
    values = resolve(heat_case.SETTINGS, given)
    scene, model = heat_case.build(values)
    return scene, model, values


def xdmf_references(xdmf_path) -> list[tuple[str, str, tuple]]:
    """(h5 file name, dataset path, declared dimensions) of every HDF DataItem in an XDMF file."""
    root = ET.parse(xdmf_path).getroot()
    refs = []
    for item in root.iter("DataItem"):
        assert item.get("Format") == "HDF"
        fname, path = item.text.strip().split(":", 1)
        dims = tuple(int(v) for v in item.get("Dimensions").split())
        refs.append((fname, path, dims))
    return refs


def xdmf_times(xdmf_path) -> list[float]:
    root = ET.parse(xdmf_path).getroot()
    grid = root.find("Domain").find("Grid")
    return [float(g.find("Time").get("Value")) for g in grid.findall("Grid")]


def assert_xdmf_consistent(h5_path, killed=False):
    """Every dataset the XDMF names exists in the .h5 with the declared shape; its times are the
    output times (for a killed run: the first of them, as the kill may fall between the flush of an
    output and the rewrite of the XDMF)."""
    h5_path = Path(h5_path)
    xdmf = h5_path.with_suffix(".xdmf")
    refs = xdmf_references(xdmf)
    assert refs, "the XDMF names no data"
    with h5py.File(h5_path, "r") as f:
        for fname, path, dims in refs:
            assert fname == h5_path.name
            assert path in f, f"XDMF names {path}, which is not in {h5_path}"
            assert f[path].shape == dims, (path, f[path].shape, dims)
        times = f["series/time"][()]
    listed = np.array(xdmf_times(xdmf))
    if killed:
        assert len(times) - 1 <= len(listed) <= len(times)
        times = times[:len(listed)]
    assert np.array_equal(listed, times)
    return refs


def kill_after_outputs(cmd, out_dir, outputs: int, timeout=30.0, name="heat-test"):
    """Start ``cmd``; SIGKILL it once the XDMF of run ``name`` in ``out_dir`` lists ``outputs``
    times. Returns the path of the run file."""
    proc = subprocess.Popen(cmd, env=cli_env(), cwd=out_dir, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    xdmf = Path(out_dir) / f"{name}.xdmf"
    deadline = time.monotonic() + timeout
    try:
        while time.monotonic() < deadline:
            if xdmf.exists() and len(xdmf_times(xdmf)) >= outputs:
                break
            if proc.poll() is not None:
                raise AssertionError(f"the run ended before it was killed: {proc.stderr.read().decode()}")
            time.sleep(0.01)
        os.kill(proc.pid, signal.SIGKILL)
    finally:
        proc.wait()
    assert proc.returncode == -signal.SIGKILL
    return Path(out_dir) / f"{name}.h5"


def cli_env() -> dict:
    """Environment for a `python -m cases.cli` subprocess that knows the heat test case."""
    env = dict(os.environ)
    env["TWOPHASE_CASES"] = str(HERE / "heat_case.py")
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), str(HERE), env.get("PYTHONPATH", "")])
    env.setdefault("MPLBACKEND", "Agg")
    return env


CLI = [sys.executable, "-m", "cases.cli"]


def compare_runs(a, b):
    """Assert two Results hold identical series, fields and final checkpoint, bit for bit."""
    assert sorted(a.series) == sorted(b.series)
    for name in a.series:
        assert np.array_equal(a.series[name], b.series[name]), name
    assert a.field_names == b.field_names
    for name in a.field_names:
        fa, fb = a.fields(name), b.fields(name)
        assert np.array_equal(fa.times, fb.times)
        assert fa.data.tobytes() == fb.data.tobytes(), name
    ca, cb = a.checkpoint(-1), b.checkpoint(-1)
    assert (ca.time, ca.step, ca.n_outputs) == (cb.time, cb.step, cb.n_outputs)
    for k in ca.state:
        assert np.asarray(ca.state[k]).tobytes() == np.asarray(cb.state[k]).tobytes(), k
    assert ca.rng_state == cb.rng_state
