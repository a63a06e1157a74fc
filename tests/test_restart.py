"""Checkpoint/restart: continuing a run reproduces the uninterrupted run bit for bit."""
from __future__ import annotations

import shutil

import pytest

import heat_case
from cases.runner import case_series, run_case
from runfile_checks import CLI, assert_xdmf_consistent, compare_runs, heat, kill_after_outputs
from twophase.errors import InputError
from twophase.results import Result
from twophase.simulation import Simulation

# white-noise heating draws from the model's RNG, so the RNG state must be restored too
NOISY = dict(n=8, end_time=2.0, output_interval=0.25, checkpoint_interval=0.5, noise=0.02, seed=11)


@pytest.mark.parametrize("checkpoint", [0, 2])
def test_restart_from_a_checkpoint_is_bit_for_bit(tmp_path, checkpoint):
    scene, model, _ = heat(**NOISY)
    full = Simulation(scene, model, tmp_path / "full.h5", progress=False,
                      extra_series=case_series(heat_case, {})).run()
    assert full.checkpoint_times == [0.5, 1.0, 1.5, 2.0]
    shutil.copy(full.path, tmp_path / "again.h5")
    _, fresh, _ = heat(**NOISY)  # a new model in its initial state
    sim = Simulation.restart(tmp_path / "again.h5", fresh, checkpoint=checkpoint, progress=False,
                             extra_series=case_series(heat_case, {}))
    assert fresh.time == full.checkpoint_times[checkpoint]
    again = sim.run()
    compare_runs(full, again)
    assert again.checkpoint_times == full.checkpoint_times
    assert again.status == "finished"
    assert_xdmf_consistent(again.path)



def test_a_file_whose_tail_cannot_be_removed_is_rebuilt_and_continues_bit_for_bit(tmp_path, monkeypatch):
    """A kill during a flush can leave links past the file's recorded end that h5py cannot unlink
    ("addr overflow", seen under SIGKILL with both cores loaded). Then the part before the
    checkpoint is copied into a new file, and the continued run is still the uninterrupted one."""
    import twophase.output as output

    scene, model, _ = heat(**NOISY)
    full = Simulation(scene, model, tmp_path / "full.h5", progress=False,
                      extra_series=case_series(heat_case, {})).run()
    shutil.copy(full.path, tmp_path / "again.h5")

    def broken(f, checkpoint, n_outputs):
        raise KeyError("Couldn't delete link (addr overflow)")

    monkeypatch.setattr(output, "drop_after", broken)
    _, fresh, _ = heat(**NOISY)
    sim = Simulation.restart(tmp_path / "again.h5", fresh, checkpoint=1, progress=False,
                             extra_series=case_series(heat_case, {}))
    assert fresh.time == full.checkpoint_times[1]
    again = sim.run()
    compare_runs(full, again)
    assert again.checkpoint_times == full.checkpoint_times
    assert_xdmf_consistent(again.path)

def test_continue_after_sigkill_matches_the_uninterrupted_run(tmp_path):
    settings = dict(n=8, end_time=4.0, output_interval=0.25, checkpoint_interval=0.5, noise=0.01, pause=0.02)
    cmd = CLI + ["run", "heat-test", "--no-progress", "--out", str(tmp_path)] + \
        ["--set"] + [f"{k}={v}" for k, v in settings.items()]
    path = kill_after_outputs(cmd, tmp_path, 6)
    assert Result.open(path).status == "running"
    continued = run_case(heat_case, restart=path, progress=False, plot=False)
    full = run_case(heat_case, settings, out=tmp_path / "full", progress=False, plot=False)
    compare_runs(full, continued)
    assert continued.status == "finished"
    assert_xdmf_consistent(path)


def test_restart_refuses_what_it_cannot_continue(tmp_path):
    r = run_case(heat_case, {"n": 8, "end_time": 0.5}, out=tmp_path, progress=False, plot=False)
    with pytest.raises(InputError, match="cannot be used with --restart"):
        run_case(heat_case, {"n": 16}, restart=r.path, progress=False)
    with pytest.raises(InputError, match="no such file"):
        run_case(heat_case, restart=tmp_path / "missing.h5", progress=False)
    with pytest.raises(InputError, match="as an HDF5 run file"):
        (tmp_path / "junk.h5").write_bytes(b"not hdf5")
        run_case(heat_case, restart=tmp_path / "junk.h5", progress=False)
    # a finished run continued is a no-op that keeps everything
    again = run_case(heat_case, restart=r.path, progress=False, plot=False)
    compare_runs(r, again)


class _CtrlC(heat_case.HeatModel):
    """A heat model whose run the user interrupts (Ctrl-C) after t = 0.8 s."""

    def advance(self, dt):
        super().advance(dt)
        if self.time > 0.8:
            raise KeyboardInterrupt


def test_ctrl_c_keeps_the_last_output_to_continue_from(tmp_path):
    scene, _, v = heat(**NOISY)
    model = _CtrlC(scene, v["kappa"], v["amplitude"], noise=v["noise"])
    with pytest.raises(KeyboardInterrupt):
        Simulation(scene, model, tmp_path / "cut.h5", progress=False).run()
    cut = Result.open(tmp_path / "cut.h5")
    assert cut.status == "interrupted" and cut.checkpoint_times == [0.5, 0.75]
    _, fresh, _ = heat(**NOISY)
    again = Simulation.restart(cut.path, fresh, progress=False).run()
    scene, model, _ = heat(**NOISY)
    full = Simulation(scene, model, tmp_path / "full.h5", progress=False).run()
    compare_runs(full, again)
