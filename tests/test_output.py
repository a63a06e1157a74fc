"""The run file: HDF5 round trip of a scene and a field, the XDMF sidecar, crash safety."""
from __future__ import annotations

import h5py
import numpy as np

from runfile_checks import CLI, assert_xdmf_consistent, heat, kill_after_outputs, xdmf_times
from twophase.model import Field
from twophase.output import Output
from twophase.results import Result
from twophase.scene import Domain, Scene, TimeControl
from fluid.material import FluidMaterial
from twophase.simulation import Simulation


def test_scene_and_field_round_trip(tmp_path):
    scene = Scene(name="io", phases=("fluid",), fluid=FluidMaterial(998.0, 1.3e-3),
                  domain=Domain(0.3, 0.2, 0.05), time=TimeControl(end_time=1.0, seed=42))
    grid = scene.grid()
    rng = np.random.default_rng(1)
    fields = {loc: Field(rng.standard_normal(grid.shape(loc)), loc, "Pa") for loc in ("cell", "u", "v", "node")}
    out = Output(tmp_path / "io.h5", {"case": "manual"})
    out.create(scene, "9.9")
    out.write_output({"time": 0.0, "pressure_max": 3.5}, fields)
    out.write_output({"time": 0.5, "pressure_max": 4.5}, {k: Field(2 * f.data, f.location, f.units)
                                                           for k, f in fields.items()})
    out.write_checkpoint(0.5, 10, 2, {"p": fields["cell"].data, "count": np.array(3)}, '{"x": 1}')
    out.close()

    r = Result.open(tmp_path / "io.h5")
    assert r.scene == scene
    assert r.attrs["seed"] == 42 and r.attrs["twophase_version"] == "9.9" and r.case == "manual"
    assert r.attrs["scene.fluid.viscosity"] == 1.3e-3 and r.attrs["scene.domain.dx"] == 0.05
    assert np.array_equal(r.series["time"], [0.0, 0.5])
    assert np.array_equal(r.series["pressure_max"], [3.5, 4.5])
    for loc, f in fields.items():
        snap = r.field(loc, 1)
        assert snap.time == 0.5 and snap.location == loc and snap.units == "Pa"
        assert np.array_equal(snap.data, 2 * f.data)
        hist = r.fields(loc)
        assert hist.data.shape == (2, *grid.shape(loc))
        assert np.array_equal(hist.data[0], f.data)
    cp = r.checkpoint()
    assert (cp.time, cp.step, cp.n_outputs, cp.rng_state) == (0.5, 10, 2, '{"x": 1}')
    assert np.array_equal(cp.state["p"], fields["cell"].data) and cp.state["count"] == 3
    with h5py.File(tmp_path / "io.h5", "r") as f:
        assert np.array_equal(f["grid/x_centres"][()], grid.x_centres)
        assert f["grid/node_xy"].shape == ((grid.nx + 1) * (grid.ny + 1), 2)
    assert_xdmf_consistent(tmp_path / "io.h5")


def test_xdmf_names_only_datasets_that_exist(tmp_path):
    scene, model, _ = heat(n=8, end_time=0.6, output_interval=0.2)
    r = Simulation(scene, model, tmp_path / "heat.h5", progress=False).run()
    refs = assert_xdmf_consistent(r.path)
    paths = {p for _, p, _ in refs}
    # every field at every output is named, on the mesh of its location
    for name in r.field_names:
        for k in range(len(r.times)):
            assert f"/fields/{name}/{k:06d}" in paths
    assert {"/grid/node_xy", "/grid/u_xy", "/grid/v_xy"} <= paths
    assert xdmf_times(r.path.with_suffix(".xdmf")) == [0.0, 0.2, 0.4, 0.6]
    text = r.path.with_suffix(".xdmf").read_text()
    assert 'Center="Cell"' in text and 'Center="Node"' in text
    assert not list(tmp_path.glob("*.tmp"))


def test_sigkill_leaves_a_readable_file_with_every_completed_output(tmp_path):
    """Kill a run with SIGKILL after a few outputs: the file opens and holds them all."""
    cmd = CLI + ["run", "heat-test", "--no-progress", "--out", str(tmp_path), "--set", "n=8",
                 "end_time=4", "output_interval=0.25", "checkpoint_interval=0.5", "pause=0.02"]
    path = kill_after_outputs(cmd, tmp_path, 5)
    r = Result.open(path)
    assert r.status == "running"  # it never got to say finished
    n = len(r.times)
    assert 5 <= n < 17
    assert np.allclose(r.times, 0.25 * np.arange(n))
    for name in r.field_names:
        hist = r.fields(name)
        assert len(hist.times) == n and np.all(np.isfinite(hist.data))
    assert_xdmf_consistent(path, killed=True)
    assert r.checkpoint_times and r.checkpoint_times[-1] <= r.times[-1]


def test_a_checkpoint_that_does_not_open_is_not_complete(tmp_path):
    """A run killed while writing a checkpoint can leave an entry that h5py cannot open (it gives
    None for it, seen once in CI under SIGKILL) or whose attributes do not all read: complete_checkpoints
    skips it, as it skips an entry without the 'complete' mark, and keeps the finished ones."""
    from twophase.output import complete_checkpoints
    with h5py.File(tmp_path / "f.h5", "w") as f:
        cps = f.create_group("checkpoints")
        cps.create_group("000000").attrs.update({"time": 0.5, "step": 3, "n_outputs": 2, "complete": True})
        cps.create_group("000001")  # begun, not finished
        cps["000002"] = h5py.SoftLink("/nowhere")  # opens as None
        cps.create_group("000003").attrs["complete"] = True  # its other attributes lost
        assert complete_checkpoints(f) == [0]
