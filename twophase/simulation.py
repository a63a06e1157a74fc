"""The time loop: advance a model to the end time, writing outputs and checkpoints, guarding
against blow-up.

The loop owns the clock. Each step is

    dt = min(model.stable_dt(), time to the next output, time to the end, scene.time.dt if > 0)

so outputs fall exactly at t = 0, output_interval, 2 output_interval, ... and at end_time. After
every step it asks ``model.check()``; at every output it also refuses any non-finite field or
series value. When something is wrong (or the model raises BlowUpError, or the stable step stops
being a positive number) the run stops: nothing non-finite is written, the last good state (that of
the last output) is stored as a checkpoint, and :class:`BlowUpError` is raised naming the time, the
place and the likely cause.

Checkpoints are written at the first output at or after each multiple of
``scene.time.checkpoint_interval`` (none when it is 0), after any step that ends ``checkpoint_wall``
seconds of wall time after the last checkpoint (a long run between outputs loses at most that
much), and always at the end. A checkpoint holds the model's state and the loop's own records since
the last output, so a run continued with :meth:`Simulation.restart` takes the same steps as the
uninterrupted run and its results are identical bit for bit: the dt sequence depends only on the
model state and the time.

A model whose step runs an iterative solve reports how it ended (``model.solver_status()``, a
twophase.model.SolverStatus). The loop records, at every output, ``solver_iterations`` (the most
iterations of a step since the last output), ``solver_residual`` (the largest final relative
residual since then), ``solver_iterations_total`` (iterations of every step so far, so that the
mean per step is this over ``step``) and ``unconverged_steps`` (steps so far whose solve stopped
short of its tolerance). A run that finishes with unconverged steps says so in the file's ``message``.
"""
from __future__ import annotations

import json
import math
import time as _wallclock
from pathlib import Path
from typing import Callable

import numpy as np

from .errors import BlowUpError, InputError
from .model import Model
from .output import Output
from .results import Result
from .scene import Scene

CHECKPOINT_WALL = 300.0  # s of wall time between checkpoints written between outputs

LOOP_SERIES = ("time", "step", "dt")
SOLVER_SERIES = ("solver_iterations", "solver_iterations_total", "solver_residual", "unconverged_steps")


def _version() -> str:
    from . import __version__

    return __version__


def _rng_state(model) -> str | None:
    rng = getattr(model, "rng", None)
    if isinstance(rng, np.random.Generator):
        return json.dumps(rng.bit_generator.state)
    return None


def _set_rng_state(model, text: str | None) -> None:
    rng = getattr(model, "rng", None)
    if text is not None and isinstance(rng, np.random.Generator):
        rng.bit_generator.state = json.loads(text)


def _first_bad(name: str, data: np.ndarray, grid, location: str) -> str:
    """Where the first non-finite value of a field is, in words."""
    bad = np.argwhere(~np.isfinite(data))
    idx = tuple(int(v) for v in bad[0])
    value = data[idx]
    where = f"index {idx}"
    if grid is not None and data.ndim == 2:
        x, y = grid.axes(location)
        where = f"{location} ({idx[0]}, {idx[1]}) at x = {x[idx[0]]:.4g} m, y = {y[idx[1]]:.4g} m"
    return f"field {name!r} is {value} at {where} ({len(bad)} non-finite values)"


class Simulation:
    """Drives ``model`` through ``scene.time`` writing the run file.

    scene         the Scene the model was built from (its ``time`` table sets the clock)
    model         any object with the twophase.model.Model shape
    writer        an Output, a path for the .h5 file, or None for runs/<scene.name>/<scene.name>.h5
    progress      show a tqdm progress bar on stderr (simulated time; steps/s, dt and ETA)
    extra_series  callable(model) -> dict[str, float] of derived scalars recorded at each output
    checkpoint_wall  wall time (s) after which a step is followed by a checkpoint, 0 for none
    """

    def __init__(self, scene: Scene, model: Model, writer=None, progress: bool = True,
                 extra_series: Callable | None = None, checkpoint_wall: float = CHECKPOINT_WALL):
        self.scene = scene
        self.model = model
        if writer is None:
            writer = Path("runs") / scene.name / f"{scene.name}.h5"
        self.output = writer if isinstance(writer, Output) else Output(writer)
        self.progress = progress
        self.extra_series = extra_series
        if not (math.isfinite(checkpoint_wall) and checkpoint_wall >= 0):
            raise InputError(f"checkpoint_wall = {checkpoint_wall!r} is out of range: valid 0 <= checkpoint_wall (s)")
        self.checkpoint_wall = checkpoint_wall
        self._last_checkpoint_wall = _wallclock.perf_counter()
        self.step = 0
        self.last_dt = 0.0  # the largest step since the last output
        self._resumed = False
        self._good = None  # (time, step, n_outputs, state, rng, loop record) of the last output
        self._good_saved = False
        self.unconverged_steps = 0  # steps whose solve stopped short of its tolerance, so far
        self._iterations = 0  # the most iterations of a step since the last output
        self.total_iterations = 0  # iterations of every step so far
        self._residual = 0.0  # the largest final residual since the last output

    # --- continuing a run ------------------------------------------------------------------
    @classmethod
    def restart(cls, path, model: Model, checkpoint: int = -1, progress: bool = True,
                extra_series: Callable | None = None, checkpoint_wall: float = CHECKPOINT_WALL) -> "Simulation":
        """Continue the run in file ``path`` from its last (or the given) checkpoint.

        ``model`` must be built from the same scene and settings (the case runner does that from
        the file); its state is replaced by the checkpoint's. The run appends to the same file.
        """
        scene = Result.open(path).scene
        out = Output(path)
        cp = out.resume(checkpoint)
        model.set_state({k: np.array(v, copy=True) for k, v in cp.state.items()})
        if model.time != cp.time:
            model.time = cp.time
        _set_rng_state(model, cp.rng_state)
        sim = cls(scene, model, writer=out, progress=progress, extra_series=extra_series,
                  checkpoint_wall=checkpoint_wall)
        sim.step = cp.step
        if cp.loop is not None:
            sim._set_loop_record(cp.loop)
        else:  # a file from before the loop record: its checkpoints were all at outputs
            if "unconverged_steps" in out.file["series"] and cp.n_outputs > 0:
                sim.unconverged_steps = int(out.file["series"]["unconverged_steps"][cp.n_outputs - 1])
            if "solver_iterations_total" in out.file["series"] and cp.n_outputs > 0:
                sim.total_iterations = int(out.file["series"]["solver_iterations_total"][cp.n_outputs - 1])
        sim._resumed = True
        sim._good = (cp.time, cp.step, cp.n_outputs, cp.state, cp.rng_state, sim.loop_record())
        sim._good_saved = True
        return sim

    def loop_record(self) -> dict:
        """What the loop has counted that is not in the model's state: the largest step and the
        solve records since the last output, and the solve totals so far."""
        return {"last_dt": self.last_dt, "iterations": self._iterations, "residual": self._residual,
                "unconverged_steps": self.unconverged_steps, "total_iterations": self.total_iterations}

    def _set_loop_record(self, rec: dict) -> None:
        self.last_dt = float(rec["last_dt"])
        self._iterations = int(rec["iterations"])
        self._residual = float(rec["residual"])
        self.unconverged_steps = int(rec["unconverged_steps"])
        self.total_iterations = int(rec["total_iterations"])

    # --- the clock -------------------------------------------------------------------------
    def output_time(self, k: int) -> float:
        """Time (s) of output k: k * output_interval, the last one at end_time."""
        tc = self.scene.time
        return min(k * tc.output_interval, tc.end_time)

    @property
    def n_outputs_total(self) -> int:
        """How many outputs a complete run writes (t = 0 and end_time included)."""
        tc = self.scene.time
        return int(math.ceil(tc.end_time / tc.output_interval - 1e-9)) + 1

    def _next_checkpoint_time(self, t: float) -> float:
        ci = self.scene.time.checkpoint_interval
        if ci <= 0:
            return math.inf
        return (math.floor(t / ci + 1e-9) + 1) * ci

    # --- the loop --------------------------------------------------------------------------
    def run(self) -> Result:
        """Advance to scene.time.end_time; returns the Result. Raises BlowUpError on blow-up."""
        tc = self.scene.time
        model, out = self.model, self.output
        if not self._resumed:
            out.create(self.scene, _version())
        bar = None
        try:
            if not self._resumed:
                self._write_output()
            n_out = out.n_outputs
            next_cp = self._next_checkpoint_time(model.time)
            tol = 1e-9 * tc.output_interval
            bar = self._progress_bar(model.time)
            wall0, steps0 = _wallclock.perf_counter(), self.step
            while n_out < self.n_outputs_total:
                t = model.time
                t_out = self.output_time(n_out)
                to_output = t_out - t
                if to_output > tol:
                    dt = self._stable_dt(t)
                    dt = min(dt, to_output, tc.end_time - t)
                    if tc.dt > 0:
                        dt = min(dt, tc.dt)
                    try:
                        model.advance(dt)
                    except BlowUpError as err:
                        self._stop(str(err))
                    self.step += 1
                    self.last_dt = max(self.last_dt, dt)
                    self._record_solve()
                    if not model.time > t:
                        self._stop(f"the time did not advance from t = {t!r} s with dt = {dt!r} s")
                    problem = model.check()
                    if problem:
                        self._stop(problem)
                    if bar is not None:
                        bar.update(model.time - t)
                        rate = (self.step - steps0) / max(_wallclock.perf_counter() - wall0, 1e-9)
                        bar.set_postfix_str(f"{rate:.3g} steps/s, dt={self.last_dt:.3g} s", refresh=False)
                    if t_out - model.time > tol:
                        if (self.checkpoint_wall > 0 and
                                _wallclock.perf_counter() - self._last_checkpoint_wall >= self.checkpoint_wall):
                            self._checkpoint_now()
                        continue
                self._write_output()
                n_out = out.n_outputs
                if model.time >= next_cp - tol and n_out < self.n_outputs_total:
                    self._checkpoint_good()
                    next_cp = self._next_checkpoint_time(model.time)
            if not self._good_saved:
                self._checkpoint_good()
            out.set_status("finished", self.convergence_message(), steps=self.step)
        except KeyboardInterrupt:
            # keep the last output's state so that the run can be continued from it
            if self._good is not None and not self._good_saved:
                self._checkpoint_good()
            out.set_status("interrupted", f"interrupted at t = {model.time:.6g} s (step {self.step})",
                           steps=self.step)
            raise
        finally:
            if bar is not None:
                bar.close()
            out.close()
        return Result.open(out.path)

    def _record_solve(self) -> None:
        """Fold the model's report on the last step's solve into the output's figures."""
        report = getattr(self.model, "solver_status", None)
        if report is None:
            return
        st = report()
        self._iterations = max(self._iterations, int(st.iterations))
        self.total_iterations += int(st.iterations)
        self._residual = max(self._residual, float(st.residual))
        if not st.converged:
            self.unconverged_steps += 1

    def convergence_message(self) -> str:
        """'' when every step's solve converged; else one line saying how many did not."""
        if not self.unconverged_steps:
            return ""
        return (f"{self.unconverged_steps} of {self.step} steps ended with the solve unconverged (at its "
                f"iteration cap): figures from those steps are not converged results")

    def _stable_dt(self, t: float) -> float:
        try:
            dt = self.model.stable_dt()
        except BlowUpError as err:  # e.g. a step limit that collapsed: stop as for any blow-up
            self._stop(str(err))
        try:
            ok = math.isfinite(dt) and dt > 0
        except TypeError:
            ok = False
        if not ok:
            self._stop(f"the model's stable time step is {dt!r} at t = {t:.6g} s: the state has most "
                       f"likely become unphysical (check the last output)")
        return float(dt)

    def _progress_bar(self, t0: float):
        if not self.progress:
            return None
        from tqdm import tqdm

        total = self.scene.time.end_time
        return tqdm(total=total, initial=t0, desc=self.scene.name, unit="s",
                    bar_format="{desc}: {percentage:3.0f}%|{bar}| t={n:.4g}/{total:.4g} s "
                               "[{elapsed}<{remaining}{postfix}]", dynamic_ncols=True, leave=True)

    def _write_output(self) -> None:
        """One output: series and fields, refusing anything non-finite."""
        model = self.model
        t = float(model.time)
        series = {"time": t, "step": float(self.step), "dt": float(self.last_dt)}
        fields = model.fields()
        grid = self.output.grid
        for name, fld in fields.items():
            if "/" in name:
                raise ValueError(f"field name {name!r} may not contain '/'")
            data = np.asarray(fld.data)
            if data.dtype.kind in "fc" and not np.all(np.isfinite(data)):
                self._stop(f"{_first_bad(name, data, grid, fld.location)} at t = {t:.6g} s (step "
                           f"{self.step}); likely cause: a time step above the stability limit")
        extra = dict(model.diagnostics())
        if self.extra_series is not None:
            more = dict(self.extra_series(model))
            clash = set(more) & set(extra)
            if clash:
                raise ValueError(f"extra series repeat model diagnostics: {sorted(clash)}")
            extra.update(more)
        if hasattr(model, "solver_status"):
            solve = dict(zip(SOLVER_SERIES, (float(self._iterations), float(self.total_iterations), self._residual,
                                             float(self.unconverged_steps))))
            clash = set(solve) & set(extra)
            if clash:
                raise ValueError(f"series names {sorted(clash)} are reserved for the solver's records")
            extra.update(solve)
        clash = set(extra) & set(LOOP_SERIES)
        if clash:
            raise ValueError(f"series names {sorted(clash)} are reserved for the loop")
        for name, v in extra.items():
            v = float(v)
            if not math.isfinite(v):
                self._stop(f"series {name!r} = {v} at t = {t:.6g} s (step {self.step}): the state is no "
                           f"longer finite; likely cause: a time step above the stability limit")
            series[name] = v
        k = self.output.write_output(series, fields)
        self.last_dt = 0.0
        self._iterations, self._residual = 0, 0.0
        self._good = (t, self.step, k + 1, self._state_copy(), _rng_state(model), self.loop_record())
        self._good_saved = False

    def _state_copy(self) -> dict:
        """The model's state, copied (the model goes on changing its arrays)."""
        return {name: np.array(v, copy=True) for name, v in self.model.get_state().items()}

    def _checkpoint_good(self) -> int:
        """Store the state of the last output."""
        k = self.output.write_checkpoint(*self._good)
        self._good_saved = True
        self._last_checkpoint_wall = _wallclock.perf_counter()
        return k

    def _checkpoint_now(self) -> int:
        """Store the state after the step just taken (between outputs)."""
        model = self.model
        k = self.output.write_checkpoint(float(model.time), self.step, self.output.n_outputs, self._state_copy(),
                                         _rng_state(model), self.loop_record())
        self._last_checkpoint_wall = _wallclock.perf_counter()
        return k

    def _stop(self, problem: str):
        """Stop on blow-up: keep the last good state as a checkpoint and raise BlowUpError."""
        out = self.output
        t = self.model.time
        kept = ""
        if self._good is not None:
            if not self._good_saved:
                self._checkpoint_good()
            kept = (f"; the last good state (t = {self._good[0]:.6g} s, step {self._good[1]}) is kept as a "
                    f"checkpoint in {out.path}")
        message = f"blow-up at t = {t:.6g} s (step {self.step}): {problem}{kept}"
        out.set_status("blow-up", message, steps=self.step)
        raise BlowUpError(message)


def run(scene: Scene, model: Model, path=None, progress: bool = True, extra_series=None) -> Result:
    """Shorthand: ``Simulation(scene, model, path, progress, extra_series).run()``."""
    return Simulation(scene, model, writer=path, progress=progress, extra_series=extra_series).run()


__all__ = ["Simulation", "run"]
