"""Studies and sweeps (cases/study.py): every combination runs once, a failed run is a row and not
the end, a second call resumes, the error is against the finest run and the Pareto front holds the
runs nothing beats; the same on a process pool and on a dask LocalCluster."""
from __future__ import annotations

import math

import pytest

from cases import study
from twophase.errors import InputError

QUICK = {"dx": 0.1, "outputs": 2, "end_displacement": 0.02}  # a passive run of about a second


def test_the_grid_is_every_combination_in_order():
    grid = study.points(study.parse_vary(["dx=0.1,0.05", "cfl=0.5,0.25,0.125"]))
    assert len(grid) == 6 and grid[0] == {"dx": "0.1", "cfl": "0.5"} and grid[-1] == {"dx": "0.05", "cfl": "0.125"}


def test_a_bad_vary_or_setting_is_refused_before_anything_runs(tmp_path):
    with pytest.raises(InputError, match="--vary expects NAME=V1,V2"):
        study.parse_vary(["dx"])
    with pytest.raises(InputError, match=r"dx = 5.0 is out of range"):
        study.run_study("passive-earth-pressure", {"dx": ["0.1", "5"]}, QUICK, out=tmp_path, progress=False)
    assert not list(tmp_path.iterdir())


def test_a_study_tables_errors_against_the_finest_run_and_resumes(tmp_path, monkeypatch):
    table = study.run_study("passive-earth-pressure", {"dx": ["0.1", "0.05"], "cfl": ["0.5", "0.25"]}, QUICK,
                            out=tmp_path, progress=False)
    rows = study.read_table(table)
    assert [r["key"] for r in rows] == ["dx=0.1,cfl=0.5", "dx=0.1,cfl=0.25", "dx=0.05,cfl=0.5", "dx=0.05,cfl=0.25"]
    assert all(r["status"] == "finished" for r in rows)
    ref = [r for r in rows if r["reference"] == "yes"]
    assert [r["key"] for r in ref] == ["dx=0.05,cfl=0.25"] and float(ref[0]["error"]) == 0.0
    h0 = float(ref[0]["headline"])
    for r in rows:
        assert float(r["error"]) == pytest.approx(abs(float(r["headline"]) - h0) / h0, rel=1e-12)
    front = study.pareto(rows)
    for r in front:  # nothing both cheaper and more accurate
        assert not any(float(o["wall_s"]) < float(r["wall_s"]) and float(o["error"]) < float(r["error"])
                       for o in rows if o["reference"] != "yes")
    assert table.with_suffix(".h5").exists() and table.with_suffix(".png").exists()

    def must_not_run(*args, **kwargs):
        raise AssertionError("a run already in the table was repeated")

    monkeypatch.setattr(study, "run_point", must_not_run)
    again = study.run_study("passive-earth-pressure", {"dx": ["0.1", "0.05"], "cfl": ["0.5", "0.25"]}, QUICK,
                            out=tmp_path, progress=False)
    assert [r["key"] for r in study.read_table(again)] == [r["key"] for r in rows]
    with pytest.raises(InputError, match="give it another --out"):  # other fixed settings: not the same study
        study.run_study("passive-earth-pressure", {"dx": ["0.1", "0.05"], "cfl": ["0.5", "0.25"]},
                        {**QUICK, "c_prime": "0.7"}, out=tmp_path, progress=False)


def test_a_failed_run_is_recorded_and_the_sweep_goes_on(tmp_path, monkeypatch):
    from cases import runner
    real = runner.run_case

    def run_case(module, settings, **kwargs):
        if settings["c_prime"] == "0.7":
            raise RuntimeError("a run that fails\non two lines")
        return real(module, settings, **kwargs)

    monkeypatch.setattr(runner, "run_case", run_case)
    table = study.run_study("passive-earth-pressure", {"c_prime": ["0.4", "0.7", "1.0"]}, QUICK, out=tmp_path,
                            mode="sweep", progress=False)
    rows = {r["key"]: r for r in study.read_table(table)}
    assert rows["c_prime=0.7"]["status"] == "failed"
    assert rows["c_prime=0.7"]["message"] == "RuntimeError: a run that fails on two lines"
    assert rows["c_prime=0.4"]["status"] == rows["c_prime=1.0"]["status"] == "finished"
    assert float(rows["c_prime=0.4"]["headline"]) < float(rows["c_prime=1.0"]["headline"])  # Kp grows with c'


def test_a_process_pool_gives_the_serial_figures(tmp_path):
    vary = {"dx": ["0.1", "0.05"]}
    serial = study.read_table(study.run_study("passive-earth-pressure", vary, QUICK, out=tmp_path / "s",
                                              mode="sweep", progress=False))
    pooled = study.read_table(study.run_study("passive-earth-pressure", vary, QUICK, out=tmp_path / "p",
                                              mode="sweep", workers=2, progress=False))
    assert [r["headline"] for r in pooled] == [r["headline"] for r in serial]


def test_a_four_point_sweep_on_a_dask_local_cluster(tmp_path):
    distributed = pytest.importorskip("distributed", reason="the optional extra 'distributed' is not installed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        table = study.run_study("passive-earth-pressure", {"c_prime": ["0.4", "0.5", "0.7", "1.0"]}, QUICK,
                                out=tmp_path, mode="sweep", scheduler=cluster.scheduler_address, progress=False)
    rows = study.read_table(table)
    assert [r["status"] for r in rows] == ["finished"] * 4
    kp = [float(r["headline"]) for r in rows]
    assert all(math.isfinite(k) for k in kp) and kp == sorted(kp)  # Kp grows with c'
