"""The yield envelope (report CHC-PR-072 Figure 1, docs/theory.md §4 items 2, 3, 6) and the
``envelope`` case / subcommand."""
import argparse
import csv
import math

import numpy as np
import pytest
from hypothesis import assume, given, settings, strategies as st

from cases.envelope import command, draw_envelopes, register, resolve_n
from solids.envelope import (critical_state_flow_angle, critical_state_point, envelope_point, mobilised_friction_angle,
                             plane_strain_friction_angle, principal_stresses, yield_envelope)
from solids.frictional_stress import (N_FIXED, SRIVASTAVA_SUNDARESAN, compaction_ratio, frictional_stress,
                                      never_tensile_n)
from solids.kinematics import strain_rate_norm
from twophase.errors import InputError

N_SS = never_tensile_n(0.5)
NS = [1.03, N_SS, 2.0, 5.0]


def _distance_to_polyline(x, y, env):
    ax, ay, bx, by = env.S1[:-1], env.S2[:-1], env.S1[1:], env.S2[1:]
    dx, dy = bx - ax, by - ay
    t = np.clip(((x - ax) * dx + (y - ay) * dy) / np.maximum(dx * dx + dy * dy, 1e-300), 0.0, 1.0)
    return float(np.min(np.hypot(ax + t * dx - x, ay + t * dy - y)))


def _near_apex(e, n):
    """p = p_c b^(n-1) has an infinite slope at b = 0 (for n = 1.03, b = 1e-16 gives p = 0.33 p_c), so
    two round-off-different routes to the same direction disagree there: leave out 0 < b < 1e-6."""
    b = compaction_ratio(e[0] + e[1], strain_rate_norm(e[0], e[1], e[2], 0.0), 0.5, n)
    return 0.0 < b < 1e-6


@pytest.fixture(scope="module")
def envelopes():
    return {(n, c): yield_envelope(30.0, n, tension_cutoff=c) for n in NS for c in (False, True)}


def test_critical_state_point_is_on_every_envelope_and_mirrored(envelopes):
    s1, s2 = critical_state_point(30.0)
    assert (s1, s2) == pytest.approx((1.5, 0.5))
    for n in NS:
        S1, S2, S3 = envelope_point(np.array([3 * np.pi / 4, -np.pi / 4]), 30.0, n)
        assert (S1[0], S2[0], S3[0]) == pytest.approx((1.5, 0.5, 1.0))
        assert (S1[1], S2[1]) == pytest.approx((0.5, 1.5))
        assert _distance_to_polyline(1.5, 0.5, envelopes[(n, False)]) < 1e-6
        assert _distance_to_polyline(0.5, 1.5, envelopes[(n, False)]) < 1e-6


def test_envelope_is_closed_and_symmetric_about_the_diagonal(envelopes):
    for env in envelopes.values():
        assert env.S1[0] == env.S1[-1] and env.S2[0] == env.S2[-1]
        assert np.all(np.isfinite(env.S1)) and np.all(np.isfinite(env.S2))
        assert np.max(np.hypot(np.diff(env.S1), np.diff(env.S2))) < 0.8    # only the straight run to the apex is long
    theta = np.linspace(0.0, 2 * np.pi, 97)
    for n in NS:
        a1, a2, _ = envelope_point(theta, 30.0, n)
        b1, b2, _ = envelope_point(np.pi / 2 - theta, 30.0, n)
        assert np.allclose(a1, b2, atol=1e-9) and np.allclose(a2, b1, atol=1e-9)


def test_uniaxial_compaction_and_extension_points():
    expected = {1.03: (1.595, 0.748), N_SS: (1.918, 1.533), 5.0: (2.441, 2.441)}
    for n, (s1, s2) in expected.items():
        S1, S2, S3 = envelope_point(np.pi, 30.0, n)
        assert (float(S1), float(S2), float(S3)) == pytest.approx((s1, s2, s2), abs=6e-4)
    for n in (1.03, N_SS):
        S1, S2, _ = envelope_point(0.0, 30.0, n)
        assert abs(float(S1)) < 1e-9 and abs(float(S2)) < 1e-9


def test_tension_on_the_envelopes(envelopes):
    lowest = {k: min(e.S1.min(), e.S2.min(), e.S3.min()) for k, e in envelopes.items()}
    for n in (1.03, N_SS):
        assert lowest[(n, False)] >= -1e-12
    assert -0.02 < lowest[(2.0, False)] < -0.005
    assert -0.072 < lowest[(5.0, False)] < -0.065                 # "up to about 0.07 p_c"
    for n in NS:
        assert lowest[(n, True)] >= -1e-12


def test_cutoff_only_changes_the_tensile_part(envelopes):
    th = np.linspace(0, 2 * np.pi, 361)
    a = np.array(envelope_point(th, 30.0, 5.0))
    b = np.array(envelope_point(th, 30.0, 5.0, tension_cutoff=True))
    tensile = a.min(axis=0) < 0
    assert tensile.any() and not tensile.all()
    assert np.allclose(a[:, ~tensile], b[:, ~tensile])
    assert np.all(b.min(axis=0)[tensile] == pytest.approx(0.0, abs=1e-12))


@settings(max_examples=120, deadline=None)
@given(st.tuples(*[st.floats(-1.0, 1.0, allow_nan=False)] * 3).filter(lambda e: math.hypot(*e) > 1e-2),
       st.sampled_from(NS), st.booleans())
def test_any_strain_rate_lands_on_the_envelope_at_its_principal_angle(e, n, cutoff):
    """Section 4 item 6: one angle, that of the principal strain rates, parametrises the locus."""
    r = frictional_stress(e[0], e[1], e[2], 1.0, 0.5, n, 0.0, SRIVASTAVA_SUNDARESAN, N_FIXED, cutoff)
    s_big, s_small = principal_stresses(r[3], r[4], r[6])
    mean, rad = 0.5 * (e[0] + e[1]), math.hypot(0.5 * (e[0] - e[1]), e[2])
    theta = math.atan2(mean - rad, mean + rad)             # (eps_1, eps_2) = (largest, smallest) rate
    S1, S2, S3 = envelope_point(theta, 30.0, n, tension_cutoff=cutoff)
    assume(not _near_apex(e, n))
    assert sorted([float(S1), float(S2)]) == pytest.approx(sorted([float(s_big), float(s_small)]), abs=1e-6)
    assert float(S3) == pytest.approx(-r[5], abs=1e-6)


def _drucker_prager_plane_strain_angle(k):
    """The plane-strain friction angle (deg) of the cone sqrt(J2) = k p under associated flow: the
    standard Drucker-Prager / Mohr-Coulomb match tan phi = k / sqrt(1 - 4 k^2 / 3), i.e.
    alpha = tan phi / sqrt(9 + 12 tan^2 phi) with alpha = k / 3 (Drucker & Prager 1952, Q. Appl.
    Math. 10, 157; also tabulated in Chen & Mizuno 1990, Nonlinear Analysis in Soil Mechanics)."""
    return math.degrees(math.atan(k / math.sqrt(1.0 - 4.0 * k * k / 3.0)))


def test_critical_state_mobilises_exactly_phi():
    for phi in (20.0, 30.0, 40.0):
        assert mobilised_friction_angle(*critical_state_point(phi)) == pytest.approx(phi, abs=1e-12)


@pytest.mark.parametrize("phi", [20.0, 30.0, 40.0])
def test_plane_strain_strength_of_a_dilating_cone_is_the_drucker_prager_match(phi):
    """n = 1.03: the dilating side is the cone |sigma'| = sqrt2 (n sin phi) p, stronger than phi in
    plane strain (21.1 / 32.6 / 45.8 deg); the critical-state model is the cone k = sin phi."""
    s = math.sin(math.radians(phi))
    assert plane_strain_friction_angle(phi, 1.03) == pytest.approx(_drucker_prager_plane_strain_angle(1.03 * s), abs=1e-6)
    assert plane_strain_friction_angle(phi, 1.03, model="critical-state") == pytest.approx(
        _drucker_prager_plane_strain_angle(s), abs=1e-6)
    assert plane_strain_friction_angle(phi, 1.03) > phi + 1.0


@pytest.mark.parametrize("phi", [20.0, 30.0, 40.0])
def test_the_report_exponent_stands_a_vertical_cut_at_low_pressure(phi):
    """n = 5 with the cut-off: below p_c eq. 7 gives A up to n p sin phi and the envelope meets the
    tension cut-off, a Mohr circle through the origin (90 deg)."""
    assert plane_strain_friction_angle(phi, 5.0) == pytest.approx(90.0, abs=1e-6)


def test_principal_stresses_sorts_compression_positive():
    s1, s2 = principal_stresses(np.array([-3.0, -1.0]), np.array([-1.0, -1.0]), np.array([0.0, 1.0]))
    assert np.allclose(s1, [3.0, 2.0]) and np.allclose(s2, [1.0, 0.0])


@pytest.mark.parametrize("args, name", [((0.0, 2.0), "phi"), ((90.0, 2.0), "phi"), ((30.0, 1.0), "n"),
                                        ((30.0, float("nan")), "n"), (("x", 2.0), "phi")])
def test_bad_envelope_arguments_raise_input_error(args, name):
    with pytest.raises(InputError, match=rf"^{name}"):
        yield_envelope(*args)
    with pytest.raises(InputError, match=r"^model"):
        yield_envelope(30.0, 2.0, model="coulomb")


def test_critical_state_model_envelope_is_compressive_at_30_degrees():
    env = yield_envelope(30.0, 5.0, model="critical-state")
    assert min(env.S1.min(), env.S2.min()) > 0.0
    # p = p_c everywhere: the in-plane mean plus out of plane averages to 1
    assert np.allclose((env.S1 + env.S2 + env.S3) / 3.0, 1.0)


# --- the case and the command line --------------------------------------------------------------------
def test_draw_envelopes_writes_png_and_csv(tmp_path):
    png, csv_path = draw_envelopes(tmp_path / "out")
    assert png == tmp_path / "out" / "envelope.png" and csv_path == tmp_path / "out" / "envelope.csv"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20_000
    with open(csv_path, newline="") as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["n", "S1", "S2"]
    data = np.array(rows[1:], dtype=float)
    assert np.all(np.isfinite(data))
    assert sorted(set(data[:, 0])) == pytest.approx([1.03, N_SS, 2.0, 5.0])
    five = data[data[:, 0] == 5.0]
    assert five[:, 1:].max() == pytest.approx(1.25 ** 4, abs=1e-5) and five[:, 1:].min() < -0.06


def test_draw_envelopes_with_cutoff_has_no_tension(tmp_path):
    _, csv_path = draw_envelopes(tmp_path, phi_deg=25.0, ns=["ss", 5], tension_cutoff=True)
    data = np.loadtxt(csv_path, delimiter=",", skiprows=1)
    assert data[:, 1:].min() >= 0.0
    assert sorted(set(data[:, 0])) == pytest.approx([never_tensile_n(math.sin(math.radians(25.0))), 5.0])


def _parser():
    ap = argparse.ArgumentParser(prog="twophase")
    register(ap.add_subparsers(dest="cmd"))
    return ap


def test_register_adds_the_envelope_subcommand(tmp_path, capsys):
    args = _parser().parse_args(["envelope", "--out", str(tmp_path), "--phi", "30", "--n", "1.03", "ss", "5"])
    assert args.func is command
    assert args.func(args) == 0
    assert (tmp_path / "envelope.png").exists() and (tmp_path / "envelope.csv").exists()
    printed = capsys.readouterr().out
    assert "envelope.png" in printed
    assert "n = 1.03: 32.6 deg" in printed and "n = 5: 90.0 deg" in printed  # the plane-strain slopes
    assert _parser().parse_args(["envelope"]).out == "envelope-out"


@pytest.mark.parametrize("extra, name", [(["--phi", "95"], "phi"), (["--phi", "abc"], "phi"), (["--n", "1"], "n"),
                                         (["--n", "ss", "--phi", "70"], "n"), (["--n", "two"], "n"),
                                         (["--n", "-3"], "n")])
def test_bad_command_line_values_raise_input_error(tmp_path, extra, name):
    args = _parser().parse_args(["envelope", "--out", str(tmp_path / "x")] + extra)
    with pytest.raises(InputError, match=rf"^{name}"):
        args.func(args)


def test_resolve_n():
    assert resolve_n("ss", 30.0) == pytest.approx(math.sqrt(3.0))
    assert resolve_n(" SS ", 30.0) == pytest.approx(math.sqrt(3.0))
    assert resolve_n("2.5", 30.0) == 2.5


@pytest.mark.parametrize("phi", [20.0, 30.0, 40.0])
@pytest.mark.parametrize("model", ["srivastava-sundaresan", "critical-state"])
def test_critical_state_flow_angle_is_the_slope_its_shear_plane_holds(phi, model):
    """In simple shear the shear plane lies at 45 deg to the strain rate's principal axes, and the stress
    is coaxial: on that plane sigma_n = (S1 + S2)/2 and tau = (S1 - S2)/2 of the pure-shear point
    (theta = 3 pi/4). Their ratio is sin phi, so the steepest slope a layer flowing at the critical
    state can stop on is atan(sin phi) (18.9 / 26.6 / 32.7 deg), below the phi a slope at rest stands."""
    S1, S2, _ = envelope_point(3.0 * math.pi / 4.0, phi, 5.0, model=model)
    plane = math.degrees(math.atan2(abs(float(S1) - float(S2)) / 2.0, (float(S1) + float(S2)) / 2.0))
    assert plane == pytest.approx(critical_state_flow_angle(phi), abs=1e-9)
    assert critical_state_flow_angle(phi) < phi
