"""Studies and sweeps: one case run over a grid of settings, its headline figure and cost tabled.

    twophase study CASE --vary dx=0.04,0.02 --vary cfl=0.5,0.125 [--set k=v ...] [--out DIR]
                        [--workers N | --scheduler tcp://host:port]
    twophase sweep CASE --vary c_prime=0.4,0.5,0.7 ...

Every combination of the --vary values is one run (the other settings at their --set value or
default). Each run records its wall time, steps, unconverged steps and the case's headline figure
(``headline(result) -> (name, value)`` of the case module: Kp for the passive case, the steady
discharge rate for the bin, ...). A study adds the relative error of each headline against the
finest run (smallest dx, then the shortest step: smallest cfl, then dt, then the tightest
tolerance) and draws the error against the wall time with the Pareto front (no other run both
cheaper and more accurate); a sweep draws the headline against each varied setting.

The table is ``DIR/CASE-study.csv`` (or ``-sweep``) and the same in ``.h5``, with each run's file
path; ``.json`` beside it says which settings were varied and which were fixed. A run that fails is recorded with its message and the others go on. Running the same command
again resumes: runs already in the table are not repeated. Runs go to a local process pool
(``workers``) or, given a scheduler address, to dask.distributed (the optional extra
``distributed``).
"""
from __future__ import annotations

import csv
import itertools
import json
import math
import time
from pathlib import Path

import numpy as np

from twophase.errors import InputError

#: settings ordered from the most to the least decisive for "finest" (smaller is finer, dt = 0 is the CFL step)
FINENESS = ("dx", "cfl", "dt", "tol")
COLUMNS = ("key", "status", "message", "wall_s", "steps", "unconverged_steps", "headline_name", "headline", "path")


def parse_vary(items) -> dict:
    """--vary name=v1,v2,... (repeatable) as {name: [v1, v2, ...]} (values as strings)."""
    vary = {}
    for item in items:
        if "=" not in item:
            raise InputError(f"--vary expects NAME=V1,V2,..., got {item!r}")
        name, values = item.split("=", 1)
        vals = [v.strip() for v in values.split(",") if v.strip()]
        if not vals:
            raise InputError(f"--vary {name} has no values")
        vary[name.strip()] = vals
    if not vary:
        raise InputError("a study or sweep needs at least one --vary NAME=V1,V2,...")
    return vary


def points(vary: dict) -> list[dict]:
    """Every combination of the varied values, in the order given."""
    names = list(vary)
    return [dict(zip(names, combo)) for combo in itertools.product(*(vary[n] for n in names))]


def point_key(point: dict) -> str:
    """The run's name in the table and on disk: name=value pairs joined by commas."""
    return ",".join(f"{k}={v}" for k, v in point.items())


def run_point(case: str, settings: dict, out_dir: str) -> dict:
    """One run of the study (picklable for a process pool or dask): a table row. Failures are rows."""
    from cases import registry
    from cases.runner import run_case
    module = registry.load(case)
    row = {"status": "failed", "message": "", "wall_s": math.nan, "steps": 0, "unconverged_steps": 0,
           "headline_name": "", "headline": math.nan, "path": ""}
    start = time.perf_counter()
    try:
        res = run_case(module, settings, out=out_dir, progress=False, plot=False)
        row["wall_s"] = time.perf_counter() - start
        row["path"] = str(res.path)
        row["steps"] = int(res.attrs.get("steps", 0))
        if "unconverged_steps" in res.series:
            row["unconverged_steps"] = int(res.series["unconverged_steps"][-1])
        row["status"] = "finished"
        row["message"] = str(res.attrs.get("message", ""))
        if hasattr(module, "headline"):
            row["headline_name"], row["headline"] = module.headline(res)
    except Exception as err:  # recorded, and the study goes on
        row["wall_s"] = time.perf_counter() - start
        row["message"] = f"{type(err).__name__}: {' '.join(str(err).split())}"
    return row


def read_table(path: Path) -> list[dict]:
    if not path.exists():
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def write_table(path: Path, rows: list[dict], names: list[str], extra=()) -> None:
    """The table as CSV and HDF5 (one dataset per column)."""
    import h5py
    cols = list(names) + list(COLUMNS) + list(extra)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow(r)
    with h5py.File(path.with_suffix(".h5"), "w") as f:
        for c in cols:
            values = [r.get(c, "") for r in rows]
            try:
                f[c] = np.array([float(v) for v in values])
            except (TypeError, ValueError):
                f[c] = np.array([str(v) for v in values], dtype=h5py.string_dtype())


def fineness(row: dict, names) -> tuple:
    """Sort key: the finest run first (dt = 0, the CFL step, counts as coarser than any fixed dt)."""
    key = []
    for n in FINENESS:
        if n in names:
            v = float(row[n])
            key.append(math.inf if n == "dt" and v == 0 else v)
    return tuple(key)


def add_errors(rows: list[dict], names) -> dict | None:
    """Relative error of each finished run's headline against the finest finished run's."""
    done = [r for r in rows if r["status"] == "finished" and math.isfinite(float(r["headline"]))]
    if not done:
        return None
    ref = min(done, key=lambda r: fineness(r, names))
    h0 = float(ref["headline"])
    for r in rows:
        h = float(r["headline"]) if r["status"] == "finished" else math.nan
        r["error"] = abs(h - h0) / abs(h0) if math.isfinite(h) and h0 != 0 else math.nan
        r["reference"] = "yes" if r is ref else ""
    return ref


def pareto(rows: list[dict]) -> list[dict]:
    """The runs no other run beats in both wall time and error (the reference itself left out)."""
    cand = [r for r in rows if r.get("reference") != "yes" and math.isfinite(float(r.get("error", math.nan)))]
    front = [r for r in cand if not any(float(o["wall_s"]) <= float(r["wall_s"]) and float(o["error"]) <= float(r["error"])
                                        and (float(o["wall_s"]), float(o["error"])) != (float(r["wall_s"]), float(r["error"]))
                                        for o in cand)]
    return sorted(front, key=lambda r: float(r["wall_s"]))


def run_study(case: str, vary: dict, fixed: dict | None = None, out=None, mode: str = "study", workers: int = 1,
              scheduler: str | None = None, progress: bool = True) -> Path:
    """Run (or resume) a study or sweep; returns the CSV table's path (module docstring)."""
    from cases import registry
    from cases.runner import resolve_settings
    if mode not in ("study", "sweep"):
        raise InputError(f"mode = {mode!r}: choose study or sweep")
    if int(workers) < 1:
        raise InputError(f"--workers = {workers} is out of range: valid 1 <= workers")
    module = registry.load(case)
    fixed = dict(fixed or {})
    grid = points(vary)
    for p in grid:  # refuse a bad setting before anything runs
        resolve_settings(module, {**fixed, **p})
    out = Path(out) if out is not None else Path("runs") / f"{module.NAME}-{mode}"
    out.mkdir(parents=True, exist_ok=True)
    table = out / f"{module.NAME}-{mode}.csv"
    names = list(vary)
    _check_same_study(table.with_suffix(".json"), {"case": module.NAME, "varied": names, "fixed": fixed})
    rows = read_table(table)
    have = {r["key"] for r in rows}
    todo = [p for p in grid if point_key(p) not in have]
    jobs = [(module.NAME, {**fixed, **p}, str(out / point_key(p))) for p in todo]
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=len(grid), initial=len(grid) - len(todo), desc=f"{module.NAME} {mode}", unit="run")

    def finish(p, row):
        rows.append({**p, "key": point_key(p), **row})
        if mode == "study":
            add_errors(rows, names)
        write_table(table, rows, names, ("error", "reference") if mode == "study" else ())
        if bar is not None:
            bar.update(1)

    try:
        for p, row in zip(todo, _execute(jobs, workers, scheduler)):
            finish(p, row)  # the table is written after every run, so a killed study resumes
    finally:
        if bar is not None:
            bar.close()
    from cases.study_figures import pareto_figure, sweep_figure
    (pareto_figure if mode == "study" else sweep_figure)(rows, names, table.with_suffix(".png"))
    return table


def _check_same_study(path: Path, what: dict) -> None:
    """Record what a table holds beside it; refuse to resume a table made with other fixed settings."""
    if path.exists():
        old = json.loads(path.read_text())
        if old != what:
            raise InputError(f"{path.with_suffix('.csv')} holds a {old['case']} study of {', '.join(old['varied'])} with "
                             f"--set {old['fixed'] or 'nothing'}; this one differs: give it another --out")
    path.write_text(json.dumps(what))


def _execute(jobs, workers, scheduler):
    """The rows of the jobs, in the jobs' order."""
    if scheduler:
        try:
            from dask.distributed import Client
        except ImportError:
            raise InputError("--scheduler needs dask.distributed: pip install 'twophase[distributed]'") from None
        with Client(scheduler) as client:
            futures = [client.submit(run_point, *job, pure=False) for job in jobs]
            for fut in futures:
                yield fut.result()
        return
    if workers == 1 or len(jobs) <= 1:
        for job in jobs:
            yield run_point(*job)
        return
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor
    with ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn")) as pool:
        for row in pool.map(run_point, *zip(*jobs)):
            yield row


def summary(table: Path) -> str:
    """The table in a few lines for the terminal."""
    rows = read_table(table)
    lines = [f"{len(rows)} runs in {table} (and {table.with_suffix('.h5').name}, {table.with_suffix('.png').name})"]
    for r in rows:
        err = f", error {float(r['error']):.3g}" if r.get("error") not in (None, "", "nan") else ""
        what = f"{r['headline_name']} {float(r['headline']):.6g}" if r["status"] == "finished" else r["message"]
        lines.append(f"  {r['key']}: {r['status']}, {float(r['wall_s']):.1f} s, {what}{err}")
    return "\n".join(lines)


__all__ = ["parse_vary", "points", "run_point", "run_study", "pareto", "summary"]
