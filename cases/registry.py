"""The cases the command line knows, by name.

A case is a module with NAME, SUMMARY, SETTINGS, build(settings) -> (Scene, Model) and optionally
extra_series(model, settings) -> dict of series, plot(result, out_dir) and run(out=None, progress=True, **settings). Adding one
is one line in CASES below: ``"case-name": "cases.module_name"``. Modules are imported only when a
case is used, so a case whose module is missing (not written yet, or an optional dependency absent)
does not break the others.

More cases can be added without editing this file, e.g. for tests or for a user's own cases: the
environment variable ``TWOPHASE_CASES`` holds module names or ``.py`` file paths separated by the
path separator (``:`` on Linux), or call :func:`register`.
"""
from __future__ import annotations

import importlib
import importlib.util
import os
import sys
from pathlib import Path
from types import ModuleType

from twophase.errors import InputError

CASES = {
    "passive-earth-pressure": "cases.passive_earth_pressure",
    "bin-flow": "cases.bin_flow",
    "heap": "cases.heap",
    "taylor-green": "cases.taylor_green",
    "poiseuille": "cases.poiseuille",
    "lid-driven-cavity": "cases.lid_driven_cavity",
    "tailings-settling": "cases.tailings_settling",
    "inclined-settling": "cases.inclined_settling",
}

_extra: dict[str, ModuleType] = {}
REQUIRED = ("NAME", "SUMMARY", "SETTINGS", "build")


def _import(spec: str) -> ModuleType:
    """Import a module by dotted name or from a .py file path."""
    if spec.endswith(".py"):
        path = Path(spec).resolve()
        name = f"twophase_case_{path.stem}"
        if name in sys.modules:
            return sys.modules[name]
        if not path.exists():
            raise InputError(f"case module file not found: {path}")
        loader = importlib.util.spec_from_file_location(name, path)
        module = importlib.util.module_from_spec(loader)
        sys.modules[name] = module
        try:
            loader.loader.exec_module(module)
        except BaseException:
            del sys.modules[name]
            raise
        return module
    return importlib.import_module(spec)


def _check(module: ModuleType) -> ModuleType:
    missing = [a for a in REQUIRED if not hasattr(module, a)]
    if missing:
        raise InputError(f"module {module.__name__} is not a case: it lacks {', '.join(missing)}")
    return module


def register(module) -> str:
    """Add a case from a module object, a module name or a .py path; returns its NAME."""
    if not isinstance(module, ModuleType):
        module = _import(str(module))
    _check(module)
    _extra[module.NAME] = module
    return module.NAME


def _from_environment() -> None:
    for spec in filter(None, os.environ.get("TWOPHASE_CASES", "").split(os.pathsep)):
        try:
            mod = _import(spec.strip())
        except ModuleNotFoundError:
            continue
        if hasattr(mod, "NAME") and mod.NAME not in _extra:
            register(mod)


def names() -> list[str]:
    """Every registered case name (available or not), the built-in ones first."""
    _from_environment()
    return list(CASES) + [n for n in _extra if n not in CASES]


def _missing(err: ModuleNotFoundError, module_name: str) -> bool:
    """True when the error is that the case module itself does not exist."""
    return err.name is not None and (module_name == err.name or module_name.startswith(err.name + "."))


def load(name: str) -> ModuleType:
    """The module of case ``name``; InputError when there is no such case."""
    _from_environment()
    if name in _extra:
        return _extra[name]
    if name not in CASES:
        raise InputError(f"unknown case {name!r}; cases: {', '.join(available()) or 'none'}")
    try:
        return _check(importlib.import_module(CASES[name]))
    except ModuleNotFoundError as err:
        if _missing(err, CASES[name]):
            raise InputError(f"case {name!r} is registered but its module {CASES[name]} is not installed") from None
        raise


def available() -> list[str]:
    """The cases whose module exists (modules that fail to import for another reason are listed)."""
    out = []
    for n in names():
        if n in _extra:
            out.append(n)
            continue
        try:
            importlib.util.find_spec(CASES[n])
        except ModuleNotFoundError:
            continue
        if importlib.util.find_spec(CASES[n]) is not None:
            out.append(n)
    return out


def summaries() -> list[tuple[str, str]]:
    """(name, summary) of every available case; a module that fails to import says why."""
    rows = []
    for n in available():
        try:
            rows.append((n, str(load(n).SUMMARY)))
        except Exception as err:  # a broken case module must not break the list
            rows.append((n, f"(unavailable: {type(err).__name__}: {err})"))
    return rows
