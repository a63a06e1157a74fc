"""The command line: one-line errors with exit status 2, blow-up exit status, and every subcommand."""
from __future__ import annotations

import subprocess

import numpy as np
import pytest

from cases import cli
from runfile_checks import CLI, HERE, cli_env
from twophase.results import Result

GOOD_SCENE = """
name = "cli"
phases = ["solids"]

[domain]
length_x = 1.0
length_y = 0.5
dx = 0.05

[solids]
phi_deg = 31.0

[[blocks]]
x1 = 1.0
y1 = 0.4
nu = 0.53
"""


def run_cli(args, cwd):
    return subprocess.run(CLI + args, env=cli_env(), cwd=cwd, capture_output=True, text=True, timeout=60)


def assert_one_line_error(proc, *named):
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr and proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    for text in named:
        assert text in lines[0], lines[0]


@pytest.mark.parametrize("edit, named", [
    (("phi_deg = 31.0", "phii_deg = 31.0"), ["'solids.phii_deg'", "valid keys in [solids]", "phi_deg"]),
    (("phi_deg = 31.0", "phi_deg = 95.0"), ["solids.phi_deg = 95.0 is out of range", "0 < solids.phi_deg < 90"]),
])
def test_bad_scene_file_gives_one_line_and_status_2(tmp_path, edit, named):
    path = tmp_path / "bad.toml"
    path.write_text(GOOD_SCENE.replace(*edit))
    assert_one_line_error(run_cli(["check-scene", str(path)], tmp_path), str(path), *named)


def test_bad_config_file_gives_one_line_and_status_2(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("[settings]\nn = 8\nkapa = 0.1\n")
    assert_one_line_error(run_cli(["run", "heat-test", "--config", str(path)], tmp_path),
                          str(path), "unknown setting 'kapa'", "valid settings: n, length, kappa")


def test_blow_up_exits_non_zero_with_the_message(tmp_path):
    proc = run_cli(["run", "heat-test", "--no-progress", "--out", str(tmp_path), "--set", "stability=5",
                    "end_time=40"], tmp_path)
    assert proc.returncode == 3 and "Traceback" not in proc.stderr
    line = proc.stderr.strip().splitlines()[-1]
    assert "blow-up at t =" in line and "stability limit" in line and "last good state" in line
    r = Result.open(tmp_path / "heat-test.h5")
    assert r.status == "blow-up" and r.checkpoint().time == r.times[-1]


# --- in-process, for speed ------------------------------------------------------------------------
@pytest.fixture
def heat_registered(monkeypatch, tmp_path):
    monkeypatch.setenv("TWOPHASE_CASES", str(HERE / "heat_case.py"))
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_list_and_help(heat_registered, capsys):
    assert cli.main(["list"]) == 0
    out = capsys.readouterr().out
    assert any(line.startswith("heat-test") and "analytic decay" in line for line in out.splitlines())
    assert cli.main(["--help"]) == 0
    assert "check-scene" in capsys.readouterr().out
    assert cli.main(["run", "heat-test", "--help"]) == 0
    out = capsys.readouterr().out
    assert "--restart" in out and "kappa" in out and "m^2/s" in out and "0 < kappa" in out
    for sub in ("show", "plot", "check-scene", "list"):
        assert cli.main([sub, "--help"]) == 0
    assert cli.main([]) == 2


@pytest.mark.parametrize("argv, named", [
    (["run", "nope"], "unknown case 'nope'"),
    (["run", "heat-test", "--set", "n"], "--set expects key=value"),
    (["run", "heat-test", "--set", "n=8.5"], "setting n must be a whole number"),
    (["run", "heat-test", "--set", "cfl=2"], "cfl = 2.0 is out of range"),
    (["run", "heat-test", "--bogus"], "unrecognized arguments: --bogus"),
    (["run"], "name a case"),
    (["frobnicate"], "invalid choice: 'frobnicate'"),
    (["show", "missing.h5"], "no such file"),
    (["check-scene", "missing.toml"], "no such file"),
])
def test_input_errors_in_process(heat_registered, capsys, argv, named):
    assert cli.main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and named in err, err


def test_run_show_plot_restart(heat_registered, capsys):
    config = heat_registered / "c.toml"
    config.write_text("[settings]\nn = 8\nend_time = 0.5\ncheckpoint_interval = 0.25\n")
    assert cli.main(["run", "heat-test", "--config", str(config), "--set", "kappa=0.02", "--no-progress"]) == 0
    out = capsys.readouterr().out
    path = heat_registered / "runs" / "heat-test" / "heat-test.h5"
    assert f"wrote {path.relative_to(heat_registered)}" in out and "heat-decay.png" in out
    r = Result.open(path)
    assert r.settings["n"] == 8 and r.settings["kappa"] == 0.02 and r.attrs["settings.kappa"] == 0.02
    assert r.scene.domain.dx == 1 / 8

    assert cli.main(["show", str(path)]) == 0
    out = capsys.readouterr().out
    assert "status    finished" in out and "amplitude" in out and "temperature" in out and "seed 0" in out

    assert cli.main(["plot", str(path), "--out", "figs"]) == 0
    assert (heat_registered / "figs" / "heat-decay.png").stat().st_size > 0

    before = Result.open(path)
    assert cli.main(["run", "heat-test", "--restart", str(path), "--no-progress"]) == 0
    after = Result.open(path)
    assert np.array_equal(before.series["amplitude"], after.series["amplitude"])

    config.write_text("[settings]\nn = 8\n[scene]\nname = 'x'\n")
    assert cli.main(["run", "heat-test", "--config", str(config)]) == 2
    assert "a config file holds one table, [settings]" in capsys.readouterr().err


def test_check_scene_accepts_a_good_file(heat_registered, capsys):
    (heat_registered / "good.toml").write_text(GOOD_SCENE)
    assert cli.main(["check-scene", "good.toml"]) == 0
    assert "is valid" in capsys.readouterr().out


def test_generic_plot_for_a_run_without_a_case(heat_registered, capsys):
    from runfile_checks import heat
    from twophase.simulation import Simulation

    scene, model, _ = heat(n=8, end_time=0.5)
    r = Simulation(scene, model, "plain/plain.h5", progress=False).run()
    assert cli.main(["plot", str(r.path)]) == 0
    pngs = sorted(p.name for p in (heat_registered / "plain").glob("*.png"))
    assert "plain-series.png" in pngs and "plain-temperature.png" in pngs and "plain-gradient_x.png" in pngs


def test_help_piped_into_a_reader_that_stops_early_is_not_an_error(tmp_path):
    """twophase run CASE --help | head: the reader closes the pipe after one line."""
    proc = subprocess.Popen(CLI + ["run", "heap", "--help"], env=cli_env(), cwd=tmp_path,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    proc.stdout.readline()
    proc.stdout.close()
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=60) == 0
    assert "Traceback" not in err and "BrokenPipe" not in err
