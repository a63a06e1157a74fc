"""A solids run continues from a checkpoint to the same final state, bit for bit, in every solids
case and the coupled one: a checkpoint (at an output, or between outputs after a stretch of wall time) holds everything
a step depends on, and so does the time loop's own record."""
from __future__ import annotations

import shutil

import pytest

from cases import bin_flow, heap, passive_earth_pressure, tailings_settling
from cases.runner import case_series, resolve_settings, run_case
from runfile_checks import CLI, compare_runs, kill_after_outputs
from twophase.results import Result
from twophase.simulation import Simulation

# coarse runs of each case, several steps between outputs
RUNS = {
    "passive-earth-pressure": (passive_earth_pressure, {"dx": 0.1, "outputs": 8, "end_displacement": 0.08}),
    "bin-flow": (bin_flow, {"dx": 0.025, "bin_width": 0.3, "aperture": 0.1, "fill_height": 0.3, "end_time": 0.3,
                            "outputs": 6}),
    "heap": (heap, {"dx": 0.04, "feed_time": 0.4, "settle_time": 0.2, "outputs": 6}),
    "tailings-settling": (tailings_settling, {"dx": 0.002, "width": 0.006, "headspace": 0.004, "end_time": 400.0,
                                              "outputs": 8}),
}


@pytest.mark.parametrize("case", sorted(RUNS))
def test_a_run_killed_with_sigkill_continues_to_the_uninterrupted_result(tmp_path, case):
    module, settings = RUNS[case]
    cmd = CLI + ["run", case, "--no-progress", "--out", str(tmp_path), "--set"] + \
        [f"{k}={v}" for k, v in settings.items()]
    path = kill_after_outputs(cmd, tmp_path, 3, timeout=120.0, name=case)
    assert Result.open(path).status == "running"
    continued = run_case(module, restart=path, progress=False, plot=False)
    full = run_case(module, settings, out=tmp_path / "full", progress=False, plot=False)
    compare_runs(full, continued)
    assert continued.status == "finished"


@pytest.mark.parametrize("case", sorted(RUNS))
def test_a_checkpoint_between_outputs_continues_bit_for_bit(tmp_path, case):
    """With the wall-time interval at zero every step between outputs is followed by a checkpoint;
    the run continued from one of those, half way through, ends where the whole run ended."""
    module, settings = RUNS[case]
    full = run_case(module, settings, out=tmp_path / "full", progress=False, plot=False, checkpoint_wall=1e-9)
    between = [k for k, t in enumerate(full.checkpoint_times) if min(abs(t - s) for s in full.times) > 1e-12]
    assert len(between) >= 2
    k = between[len(between) // 2]
    copy = tmp_path / "again.h5"
    shutil.copy(full.path, copy)
    values = resolve_settings(module, settings)
    _, model = module.build(values)
    again = Simulation.restart(copy, model, checkpoint=k, progress=False, extra_series=case_series(module, values),
                               checkpoint_wall=1e-9).run()
    compare_runs(full, again)
    assert again.checkpoint_times == full.checkpoint_times
