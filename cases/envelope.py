"""Case ``envelope``: draw the yield envelopes of report CHC-PR-072 Figure 1.

For friction angle phi (30 deg in the report) and each exponent n (1.03, sqrt3/(2 sin phi), 2 and 5
by default) the envelope is the locus of the in-plane principal stresses (S1, S2)/p_c, compression
positive, over all strain-rate directions (:func:`solids.envelope.yield_envelope`, report eq. 3-7);
the critical state (1 + sin phi, 1 - sin phi) and its mirror are marked.

Writes ``DIR/envelope.png`` and ``DIR/envelope.csv`` (columns ``n,S1,S2``: one closed polyline per n,
in the order of the strain-rate angle). Command line::

    twophase envelope [--out DIR] [--phi DEG] [--n N [N ...]] [--cutoff]

It also prints, for each n, the steepest cohesionless slope the envelope stands in plane strain
(:func:`solids.envelope.plane_strain_friction_angle`; phi only at the critical state).

``--n`` takes numbers > 1 or the word ``ss`` for sqrt3/(2 sin phi). Without ``--cutoff`` the CSV and
the solid lines are the envelopes of eq. 3-7 as they stand; the figure adds the tension-cut-off
envelopes (report section 2.1) dashed where they differ. With ``--cutoff`` the cut-off envelopes
are the solid lines and the CSV.
"""
from __future__ import annotations

import csv
import math
from pathlib import Path

from twophase.errors import InputError, check_range

DEFAULT_NS = (1.03, "ss", 2.0, 5.0)


def resolve_n(value, phi_deg):
    """The exponent n (> 1) named by ``value``: a number, or ``"ss"`` for sqrt3/(2 sin phi)
    (Srivastava & Sundaresan's never-tensile choice, 1.732 at phi = 30 deg). Raises InputError."""
    if isinstance(value, str) and value.strip().lower() == "ss":
        n = math.sqrt(3.0) / (2.0 * math.sin(math.radians(phi_deg)))
        if not n > 1.0:
            raise InputError(f"n = ss = sqrt(3)/(2 sin phi) = {n:.4g} is out of range at phi = {phi_deg:g} deg: "
                             "valid n > 1, so ss needs phi < 60 (deg)")
        return n
    return check_range("n", value, 1, None, lo_open=True)


def _label(n, phi_deg):
    ss = math.sqrt(3.0) / (2.0 * math.sin(math.radians(phi_deg)))
    if abs(n - ss) < 1e-9:
        return f"n = √3/(2 sin φ) = {n:.3f}"
    return f"n = {n:g}"


def draw_envelopes(out_dir, phi_deg=30.0, ns=None, *, tension_cutoff=False):
    """Draw report Figure 1 to ``out_dir/envelope.png`` and write ``out_dir/envelope.csv``.

    phi_deg: friction angle (deg); ns: exponents (numbers > 1 or "ss"), default 1.03, ss, 2, 5;
    tension_cutoff: use the cut-off envelopes for the CSV and the solid lines. Returns
    (png_path, csv_path) as pathlib.Path. Raises InputError for bad values.
    """
    import matplotlib
    if matplotlib.get_backend().lower() not in ("agg", "pdf", "svg", "ps", "cairo"):
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from solids.envelope import critical_state_point, yield_envelope

    phi_deg = check_range("phi", phi_deg, 0, 90, lo_open=True, hi_open=True, unit="deg")
    values = DEFAULT_NS if ns is None else tuple(ns)
    if not values:
        raise InputError("n: give at least one exponent (a number > 1 or ss)")
    n_values = [resolve_n(v, phi_deg) for v in values]
    out = Path(out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise InputError(f"out = {str(out)!r} cannot be used as an output folder: {err.strerror}") from None
    png_path, csv_path = out / "envelope.png", out / "envelope.csv"

    curves = [yield_envelope(phi_deg, n, tension_cutoff=tension_cutoff) for n in n_values]
    with open(csv_path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["n", "S1", "S2"])
        for n, e in zip(n_values, curves):
            last = None
            for s1, s2 in zip(e.S1, e.S2):
                row = [f"{n:.10g}", f"{round(s1, 6) + 0.0:.6f}", f"{round(s2, 6) + 0.0:.6f}"]  # no "-0.000000"
                if row != last:                   # runs of one point (apex, cap tip) written once
                    w.writerow(row)
                last = row

    fig, ax = plt.subplots(figsize=(6.4, 7.6), dpi=150, layout="constrained")
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    top = max(max(e.S1.max(), e.S2.max()) for e in curves)
    bottom = min(0.0, min(min(e.S1.min(), e.S2.min()) for e in curves))
    lo, hi = bottom - 0.12, top * 1.06 + 0.05
    ax.axvspan(lo, 0.0, color="0.93", zorder=0)
    ax.axhspan(lo, 0.0, color="0.93", zorder=0)
    ax.axhline(0.0, color="0.5", lw=0.7)
    ax.axvline(0.0, color="0.5", lw=0.7)
    ax.plot([lo, hi], [lo, hi], ls=":", color="0.55", lw=0.9, label=r"isotropic stress $S_1 = S_2$")
    dashed_any = False
    for k, (n, e) in enumerate(zip(n_values, curves)):
        c = colours[k % len(colours)]
        ax.plot(e.S1, e.S2, color=c, lw=1.8, label=_label(n, phi_deg))
        if not tension_cutoff and min(e.S1.min(), e.S2.min()) < -1e-9:
            cut = yield_envelope(phi_deg, n, tension_cutoff=True)
            ax.plot(cut.S1, cut.S2, color=c, lw=1.1, ls="--")
            dashed_any = True
    if dashed_any:
        ax.plot([], [], color="0.3", lw=1.1, ls="--", label="same n, with tension cut-off")
    s1, s2 = critical_state_point(phi_deg)
    ax.plot([s1, s2], [s2, s1], ls="none", marker="*", ms=13, mfc="gold", mec="black", zorder=5,
            label=f"critical state (1 ± sin φ) = ({s1:.2f}, {s2:.2f})")
    ax.text(0.5 * lo, hi - 0.04 * (hi - lo), "tension", color="0.45", fontsize=8, ha="center", va="top",
            rotation=90)
    ax.set_xlim(lo, hi)
    ax.set_ylim(lo, hi)
    ax.set_aspect("equal")
    ax.set_xlabel(r"$S_1/p_c$   (principal stress on strain-rate axis 1, compression > 0)")
    ax.set_ylabel(r"$S_2/p_c$   (principal stress on strain-rate axis 2, compression > 0)")
    which = "with tension cut-off" if tension_cutoff else "Srivastava–Sundaresan, eq. 3–7"
    ax.set_title(f"Yield envelopes, plane strain, φ = {phi_deg:g}°  ({which})", fontsize=10)
    ax.grid(True, lw=0.4, alpha=0.5)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2, fontsize=8, frameon=False)
    fig.savefig(png_path)
    plt.close(fig)
    return png_path, csv_path


def command(args) -> int:
    """Run the ``envelope`` subcommand from parsed arguments; returns the exit status (0)."""
    from solids.envelope import plane_strain_friction_angle

    png, csv_path = draw_envelopes(args.out, phi_deg=args.phi, ns=args.n, tension_cutoff=args.cutoff)
    print(f"wrote {png}")
    print(f"wrote {csv_path}")
    phi = check_range("phi", args.phi, 0, 90, lo_open=True, hi_open=True, unit="deg")
    print(f"steepest cohesionless slope each envelope stands in plane strain (phi = {phi:g} deg at the "
          "critical state; solids.envelope.plane_strain_friction_angle):")
    for v in (DEFAULT_NS if args.n is None else args.n):
        n = resolve_n(v, phi)
        angle = plane_strain_friction_angle(phi, n, tension_cutoff=args.cutoff)
        print(f"  {_label(n, phi)}: {angle:.1f} deg")
    return 0


def register(subparsers):
    """Add the ``envelope`` subcommand to an argparse ``subparsers`` object (sets func=command)."""
    p = subparsers.add_parser(
        "envelope",
        help="draw the yield envelopes of report Figure 1 (S1/p_c vs S2/p_c)",
        description="Draw the yield envelopes of the frictional model (report CHC-PR-072 Figure 1) "
                    "to DIR/envelope.png and write DIR/envelope.csv (columns n,S1,S2).",
    )
    p.add_argument("--out", metavar="DIR", default="envelope-out", help="output folder (default: envelope-out)")
    p.add_argument("--phi", metavar="DEG", default="30", help="angle of internal friction in degrees, 0 < phi < 90 (default: 30)")
    p.add_argument("--n", metavar="N", nargs="+", default=None,
                   help="exponents n > 1, or ss for sqrt(3)/(2 sin phi) (default: 1.03 ss 2 5)")
    p.add_argument("--cutoff", action="store_true", help="use the tension cut-off envelopes (report section 2.1)")
    p.set_defaults(func=command)
    return p
