"""The ``twophase`` command line.

    twophase list                                   the cases, one line each
    twophase run CASE [--set key=value ...] [--config FILE.toml] [--out DIR] [--restart FILE]
                      [--no-progress]               run a case (CASE --help lists its settings)
    twophase show FILE.h5                           summary of a run file
    twophase plot FILE.h5 [--out DIR]               the run's figures again
    twophase check-scene FILE.toml                  validate a scene file
    twophase envelope ...                           the stress-envelope tool (cases/envelope.py)

Exit status: 0 success; 2 bad input (one line on stderr naming the problem, no traceback);
3 the run blew up (the message names time, place and likely cause; the last good state is kept);
130 interrupted.
"""
from __future__ import annotations

import argparse
import math
import os
import sys

from twophase.errors import BlowUpError, InputError
from twophase.simulation import CHECKPOINT_WALL

EXIT_INPUT, EXIT_BLOWUP, EXIT_INTERRUPT = 2, 3, 130


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line and exit status 2."""

    def error(self, message):
        raise InputError(f"{message} (see '{self.prog} --help')")


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


def _parse_sets(items) -> dict:
    out = {}
    for item in items or []:
        if "=" not in item:
            raise InputError(f"--set expects key=value, got {item!r}")
        k, v = item.split("=", 1)
        if not k.strip():
            raise InputError(f"--set expects key=value, got {item!r}")
        out[k.strip()] = v.strip()
    return out


# --- subcommands -------------------------------------------------------------------------------
def cmd_list(args) -> int:
    from . import registry

    rows = registry.summaries()
    width = max((len(n) for n, _ in rows), default=0)
    for name, summary in rows:
        print(f"{name:<{width}}  {summary}")
    if not rows:
        print("no cases are installed")
    return 0


def cmd_study(args, mode) -> int:
    from . import study

    table = study.run_study(args.case, study.parse_vary(args.vary), _parse_sets([x for g in args.set for x in g]),
                            out=args.out, mode=mode, workers=args.workers, scheduler=args.scheduler,
                            progress=not args.no_progress)
    print(study.summary(table))
    return 0


def cmd_run(args, parser) -> int:
    from . import registry, runner

    if args.help:
        parser.print_help()
        if args.case:
            module = registry.load(args.case)
            print(f"\ncase {module.NAME}: {module.SUMMARY}\n\nsettings (--set name=value):")
            print(runner.settings_help(module))
        return 0
    if not args.case:
        raise InputError("twophase run: name a case (twophase list shows them)")
    module = registry.load(args.case)
    if not (math.isfinite(args.checkpoint_every) and args.checkpoint_every >= 0):
        raise InputError(f"--checkpoint-every = {args.checkpoint_every:g} is out of range: valid 0 <= seconds "
                         f"(0: checkpoints at outputs only)")
    result = runner.run_case(module, _parse_sets([x for group in args.set for x in group]), out=args.out,
                             progress=not args.no_progress, restart=args.restart, config=args.config,
                             checkpoint_wall=args.checkpoint_every)
    print(f"wrote {result.path} ({len(result.times)} outputs, t = {result.times[-1]:g} s) and "
          f"{result.path.with_suffix('.xdmf').name}")
    for p in getattr(result, "figures", []):
        print(f"wrote {p}")
    if result.attrs.get("message"):
        print(f"note: {result.attrs['message']}")
    return 0


def cmd_show(args) -> int:
    from twophase.results import Result

    print(Result.open(args.file).summary())
    return 0


def cmd_plot(args) -> int:
    from twophase.results import Result

    from .runner import plot_result

    for p in plot_result(Result.open(args.file), args.out):
        print(f"wrote {p}")
    return 0


def cmd_check_scene(args) -> int:
    from twophase.scene_io import load_scene

    scene = load_scene(args.file)
    g = scene.grid()
    print(f"{args.file}: scene {scene.name!r} is valid: phases {', '.join(scene.phases)}, grid {g.nx} x {g.ny} "
          f"cells of {g.dx:g} m, end_time {scene.time.end_time:g} s")
    return 0


# --- the parser --------------------------------------------------------------------------------
def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="twophase", description="Solid-liquid two-phase flow of granular material.",
                     epilog="twophase COMMAND --help describes each command.")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    p = sub.add_parser("list", help="list the cases", description="List the cases, one line each.")
    p.set_defaults(func=cmd_list)

    p = sub.add_parser("run", help="run a case", add_help=False,
                       description="Run a case and write <out>/<case>.h5, its .xdmf sidecar (ParaView) "
                                   "and the case's figures. 'twophase run CASE --help' lists its settings.")
    p.add_argument("case", nargs="?", metavar="CASE", help="the case name (see twophase list)")
    p.add_argument("-h", "--help", action="store_true", help="show this help (with CASE: its settings)")
    p.add_argument("--set", action="append", nargs="+", metavar="KEY=VALUE", default=[],
                   help="a case setting, repeatable")
    p.add_argument("--config", metavar="FILE.toml", help="case settings from the [settings] table of a TOML file "
                   "(--set overrides them)")
    p.add_argument("--out", metavar="DIR", help="output folder (default runs/CASE)")
    p.add_argument("--restart", metavar="FILE", help="continue the run in FILE from its last checkpoint")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--checkpoint-every", type=float, default=CHECKPOINT_WALL, metavar="SECONDS",
                   help=f"wall time between checkpoints written between outputs (s; default {CHECKPOINT_WALL:g}, "
                        f"0: at outputs only)")
    p.set_defaults(func=lambda a, _p=p: cmd_run(a, _p))

    for mode, what in (("study", "error of the case's headline figure against the finest run, and the wall "
                                 "time of each: a table and the Pareto front"),
                       ("sweep", "the case's headline figure against the varied settings")):
        p = sub.add_parser(mode, help=f"run a case over a grid of settings: {what.split(':')[0]}",
                           description=f"Run a case over every combination of the --vary values: {what}. "
                                       f"Writes DIR/CASE-{mode}.csv, .h5 and .png; running it again resumes.")
        p.add_argument("case", metavar="CASE")
        p.add_argument("--vary", action="append", default=[], metavar="NAME=V1,V2,...",
                       help="a setting and its values, repeatable")
        p.add_argument("--set", action="append", nargs="+", metavar="KEY=VALUE", default=[],
                       help="a setting held fixed, repeatable")
        p.add_argument("--out", metavar="DIR", help=f"folder of the table and the runs (default runs/CASE-{mode})")
        p.add_argument("--workers", type=int, default=1, help="runs at a time on this machine (default 1)")
        p.add_argument("--scheduler", metavar="ADDRESS", help="a dask.distributed scheduler (tcp://host:port) to "
                       "run on instead (pip install 'twophase[distributed]')")
        p.add_argument("--no-progress", action="store_true", help="no progress bar")
        p.set_defaults(func=lambda a, _m=mode: cmd_study(a, _m))

    p = sub.add_parser("show", help="summarise a run file", description="Summarise a run file: scene, times, "
                       "series ranges, fields, checkpoints.")
    p.add_argument("file", metavar="FILE.h5")
    p.set_defaults(func=cmd_show)

    p = sub.add_parser("plot", help="draw a run's figures again",
                       description="Draw the case's figures from a run file (a generic overview for runs "
                                   "without a case plot).")
    p.add_argument("file", metavar="FILE.h5")
    p.add_argument("--out", metavar="DIR", help="folder for the figures (default: the file's folder)")
    p.set_defaults(func=cmd_plot)

    p = sub.add_parser("check-scene", help="validate a scene TOML file",
                       description="Read and validate a scene TOML file; name the first problem.")
    p.add_argument("file", metavar="FILE.toml")
    p.set_defaults(func=cmd_check_scene)

    _register_envelope(sub)
    return parser


def _register_envelope(sub) -> None:
    """Add ``twophase envelope`` from cases/envelope.py, if that module exists and imports."""
    try:
        from . import envelope
    except ModuleNotFoundError as err:
        if err.name in ("cases.envelope", "envelope"):
            return
        _broken(sub, err)
        return
    except Exception as err:  # a broken optional module must not break the command line
        _broken(sub, err)
        return
    try:
        envelope.register(sub)
    except Exception as err:
        _broken(sub, err)


def _broken(sub, err) -> None:
    p = sub.add_parser("envelope", help="(unavailable)", add_help=True)
    p.add_argument("rest", nargs=argparse.REMAINDER)

    def fail(args, _err=err):
        print(f"twophase envelope: unavailable: {type(_err).__name__}: {_one_line(_err)}", file=sys.stderr)
        return 1

    p.set_defaults(func=fail)


def main(argv=None) -> int:
    """Entry point of the ``twophase`` console script; returns the exit status."""
    try:
        parser = build_parser()
        try:
            args = parser.parse_args(argv)
        except SystemExit as exit_:  # --help
            return int(exit_.code or 0)
        if getattr(args, "func", None) is None:
            parser.print_help()
            return EXIT_INPUT
        return int(args.func(args) or 0)
    except InputError as err:
        print(f"twophase: error: {_one_line(err)}", file=sys.stderr)
        return EXIT_INPUT
    except BlowUpError as err:
        print(f"twophase: stopped: {_one_line(err)}", file=sys.stderr)
        return EXIT_BLOWUP
    except KeyboardInterrupt:
        print("twophase: interrupted; the run file holds every completed output (continue it with "
              "twophase run CASE --restart FILE)", file=sys.stderr)
        return EXIT_INTERRUPT
    except BrokenPipeError:  # the reader of our output went away (twophase run CASE --help | head)
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())  # so that the interpreter's final flush does not fail too
        return 0


if __name__ == "__main__":
    sys.exit(main())
