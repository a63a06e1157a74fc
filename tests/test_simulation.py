"""The time loop: accuracy of a real model through it, the clock, determinism, the blow-up guard."""
from __future__ import annotations

import math

import numpy as np
import pytest

import heat_case
from cases.runner import case_series, run_case
from runfile_checks import assert_xdmf_consistent, heat
from twophase.errors import BlowUpError
from twophase.model import NO_SOLVE
from twophase.results import Result
from twophase.simulation import Simulation


def test_heat_mode_decays_as_the_analytic_solution(tmp_path):
    scene, model, _ = heat(n=32, end_time=2.0, output_interval=0.5)
    r = Simulation(scene, model, tmp_path / "h.h5", progress=False,
                   extra_series=case_series(heat_case, {})).run()
    kappa, L = 0.01, 1.0
    exact = np.exp(-2 * math.pi ** 2 * kappa * r.times / L ** 2)
    assert np.allclose(r.series["analytic_amplitude"], exact, rtol=1e-14)
    # O(dx^2 + dt) error: about 1.5e-4 here, and it shrinks with the grid
    assert np.max(r.series["relative_error"]) < 5e-4
    assert r.status == "finished"
    assert r.series["relative_error"][-1] < heat_relative_error(tmp_path, 16)


def heat_relative_error(tmp_path, n):
    scene, model, _ = heat(n=n, end_time=2.0, output_interval=0.5)
    r = Simulation(scene, model, tmp_path / f"h{n}.h5", progress=False,
                   extra_series=case_series(heat_case, {})).run()
    return r.series["relative_error"][-1]


def test_outputs_fall_exactly_on_the_output_times_and_the_end(tmp_path):
    scene, model, _ = heat(n=8, end_time=1.1, output_interval=0.25)
    r = Simulation(scene, model, tmp_path / "t.h5", progress=False).run()
    assert np.allclose(r.times, [0, 0.25, 0.5, 0.75, 1.0, 1.1], rtol=0, atol=1e-12)
    assert r.series["step"][0] == 0 and np.all(np.diff(r.series["step"]) > 0)
    # no step longer than the model allows (cfl * dx^2 / (4 kappa))
    assert np.max(r.series["dt"]) <= 0.5 * (1 / 8) ** 2 / (4 * 0.01) * (1 + 1e-12)
    assert r.checkpoint_times == [r.times[-1]]  # checkpoint_interval = 0: only the end


def test_fixed_dt_caps_the_step(tmp_path):
    scene, model, _ = heat(n=8, end_time=0.5, output_interval=0.25, dt=0.01)
    r = Simulation(scene, model, tmp_path / "f.h5", progress=False).run()
    assert np.max(r.series["dt"]) == pytest.approx(0.01)
    assert r.series["step"][-1] == 50


def test_checkpoints_follow_the_interval(tmp_path):
    scene, model, _ = heat(n=8, end_time=1.0, output_interval=0.1, checkpoint_interval=0.3)
    r = Simulation(scene, model, tmp_path / "c.h5", progress=False).run()
    assert np.allclose(r.checkpoint_times, [0.3, 0.6, 0.9, 1.0])


def test_same_inputs_give_the_same_output(tmp_path):
    a = run_case(heat_case, {"n": 8, "noise": 0.05, "seed": 3}, out=tmp_path / "a", progress=False, plot=False)
    b = run_case(heat_case, {"n": 8, "noise": 0.05, "seed": 3}, out=tmp_path / "b", progress=False, plot=False)
    c = run_case(heat_case, {"n": 8, "noise": 0.05, "seed": 4}, out=tmp_path / "c", progress=False, plot=False)
    assert a.attrs["seed"] == 3 and a.scene.time.seed == 3
    assert np.array_equal(a.fields("temperature").data, b.fields("temperature").data)
    assert not np.array_equal(a.fields("temperature").data, c.fields("temperature").data)


def test_progress_bar_runs(tmp_path, capsys):
    scene, model, _ = heat(n=8, end_time=0.5)
    Simulation(scene, model, tmp_path / "p.h5", progress=True).run()
    err = capsys.readouterr().err
    assert "steps/s" in err and "dt=" in err and "100%" in err


# --- the blow-up guard ----------------------------------------------------------------------------
def blow_up(tmp_path, **settings):
    """Run the heat case past its stability limit; return the BlowUpError and the Result."""
    given = dict(n=16, end_time=40.0, output_interval=1.0, stability=5.0)
    given.update(settings)
    scene, model, _ = heat(**given)
    with pytest.raises(BlowUpError) as err:
        Simulation(scene, model, tmp_path / "b.h5", progress=False).run()
    return str(err.value), Result.open(tmp_path / "b.h5")


def assert_stopped_cleanly(r: Result):
    assert r.status == "blow-up" and r.attrs["message"].startswith("blow-up at t =")
    for name, values in r.series.items():
        assert np.all(np.isfinite(values)), name
    for name in r.field_names:
        assert np.all(np.isfinite(r.fields(name).data)), name
    cp = r.checkpoint(-1)
    assert cp.time == r.times[-1]  # the last good state is the last output, kept as a checkpoint
    assert np.all(np.isfinite(cp.state["temperature"]))
    assert_xdmf_consistent(r.path)


def test_model_check_stops_the_run_with_time_place_and_cause(tmp_path):
    msg, r = blow_up(tmp_path)
    assert "blow-up at t =" in msg and "in cell (" in msg and "x =" in msg
    assert "stability limit" in msg and "last good state" in msg and str(r.path) in msg
    assert_stopped_cleanly(r)
    t_stop = float(msg.split("t = ")[1].split(" s")[0])
    assert r.times[-1] < t_stop < r.times[-1] + 1.0


def test_non_finite_field_at_output_stops_the_run(tmp_path):
    """With the model's own check off, the loop's output guard catches the NaN/inf fields."""
    # dt = 5 dx^2/(4 kappa): the checkerboard mode grows 9-fold a step, to overflow in ~340 steps
    msg, r = blow_up(tmp_path, guard=False, stability=10.0, end_time=400.0, output_interval=20.0)
    assert ("field" in msg or "series" in msg) and ("inf" in msg or "nan" in msg)
    assert_stopped_cleanly(r)
    assert len(r.times) >= 2


class _NaN(heat_case.HeatModel):
    """A heat model whose state turns NaN in one cell after t = 0.3 s (with its own check off)."""

    def advance(self, dt):
        super().advance(dt)
        if self.time > 0.3:
            self.temperature[3, 5] = np.nan


def test_the_output_guard_names_the_field_and_the_cell(tmp_path):
    scene, _, values = heat(n=8, end_time=1.0, output_interval=0.25)
    model = _NaN(scene, values["kappa"], values["amplitude"], guard=False)
    with pytest.raises(BlowUpError) as err:
        Simulation(scene, model, tmp_path / "nan.h5", progress=False).run()
    msg = str(err.value)
    # injected at (3, 5) in the step to t = 0.375 s; one more step spreads it over the 5-point stencil
    assert "field 'temperature' is nan at cell (2, 5) at x = 0.3125 m, y = 0.6875 m (5 non-finite values)" in msg
    r = Result.open(tmp_path / "nan.h5")
    assert np.allclose(r.times, [0.0, 0.25])
    assert_stopped_cleanly(r)


class _Failing(heat_case.HeatModel):
    """A heat model whose solver reports failure itself (BlowUpError from advance)."""

    def advance(self, dt):
        super().advance(dt)
        if self.time > 0.3:
            raise BlowUpError(f"solver diverged at t = {self.time:.3g} s")


def test_blow_up_raised_by_the_model_keeps_the_last_good_state(tmp_path):
    scene, _, values = heat(n=8, end_time=1.0, output_interval=0.25)
    model = _Failing(scene, values["kappa"], values["amplitude"])
    with pytest.raises(BlowUpError, match="solver diverged"):
        Simulation(scene, model, tmp_path / "m.h5", progress=False).run()
    r = Result.open(tmp_path / "m.h5")
    assert np.allclose(r.times, [0.0, 0.25])
    assert_stopped_cleanly(r)


def test_a_stable_step_that_is_not_a_positive_number_stops_the_run(tmp_path):
    scene, model, _ = heat(n=8, end_time=1.0, output_interval=0.25)
    model.stable_dt = lambda: float("nan")
    with pytest.raises(BlowUpError, match="stable time step is nan"):
        Simulation(scene, model, tmp_path / "n.h5", progress=False).run()
    assert Result.open(tmp_path / "n.h5").checkpoint().time == 0.0


def test_a_blow_up_raised_by_stable_dt_marks_the_run_file(tmp_path):
    """A model whose step limit collapses raises BlowUpError from stable_dt (the solids compaction
    stall); the loop stops as for any blow-up: status 'blow-up', last good state kept."""
    scene, model, _ = heat(n=8, end_time=1.0, output_interval=0.25)
    real = model.stable_dt

    def stalling():
        if model.time > 0.3:
            raise BlowUpError("solids step stalled at t=0.3 s")
        return real()

    model.stable_dt = stalling
    with pytest.raises(BlowUpError, match="stalled"):
        Simulation(scene, model, tmp_path / "s.h5", progress=False).run()
    r = Result.open(tmp_path / "s.h5")
    assert r.status == "blow-up"
    assert_stopped_cleanly(r)


class _ClaimsSolverSeries(heat_case.HeatModel):
    """A model with an iterative solve whose own diagnostics reuse a name of the loop's solve records."""

    def solver_status(self):
        return NO_SOLVE

    def diagnostics(self):
        return {**super().diagnostics(), "unconverged_steps": 0.0}


def test_a_diagnostic_may_not_take_the_name_of_a_solve_record(tmp_path):
    """The loop's unconverged_steps must not be silently replaced by (or replace) a model's own series."""
    scene, _, values = heat(n=8, end_time=0.5, output_interval=0.25)
    model = _ClaimsSolverSeries(scene, values["kappa"], values["amplitude"])
    with pytest.raises(ValueError, match="unconverged_steps.*reserved"):
        Simulation(scene, model, tmp_path / "s.h5", progress=False).run()
