"""Case settings: the named, typed, unit-carrying knobs a user turns with ``--set key=value``.

Every case declares its settings as a tuple of :class:`Setting`. The same quantity has the same name
in every case (``phi``, ``dx``, ``dt``, ``model``, ``n``, ``c_prime``, ``wall_friction``, ...); the
solids cases share theirs through :mod:`cases.solids_settings`.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

from twophase.errors import InputError, check_range


@dataclass(frozen=True)
class Setting:
    """One case setting.

    name     the key used by ``--set name=value`` and by the Python call ``run(name=value)``
    default  the default value; its type (float, int, str, bool) is the setting's type
    units    SI units ("m", "s", "deg", "" for dimensionless)
    help     one line for ``--help``
    lo, hi   valid range for numbers (None: unbounded); lo_open/hi_open make the ends strict
    choices  the valid values for a string setting
    """

    name: str
    default: object
    units: str = ""
    help: str = ""
    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    hi_open: bool = False
    choices: tuple = ()

    def parse(self, value):
        """Convert ``value`` (a string from the command line, or a Python value) and check it."""
        kind = type(self.default)
        if kind is bool:
            if isinstance(value, str):
                low = value.strip().lower()
                if low not in ("true", "false", "1", "0", "yes", "no"):
                    raise InputError(f"setting {self.name} must be true or false, got {value!r}")
                value = low in ("true", "1", "yes")
            return bool(value)
        if kind is str:
            value = str(value)
            if self.choices and value not in self.choices:
                raise InputError(f"setting {self.name} = {value!r} is not valid: choose one of {', '.join(self.choices)}")
            return value
        try:
            number = kind(float(value)) if kind is int else float(value)
        except (TypeError, ValueError):
            raise InputError(f"setting {self.name} must be a number ({self.units or 'dimensionless'}), got {value!r}") from None
        if kind is int and float(value) != int(float(value)):
            raise InputError(f"setting {self.name} must be a whole number, got {value!r}")
        check_range(self.name, number, self.lo, self.hi, lo_open=self.lo_open, hi_open=self.hi_open, unit=self.units)
        return number


def resolve(settings: tuple, given: dict) -> dict:
    """The full settings dict: defaults overridden by ``given``, each value parsed and checked.
    An unknown name raises InputError listing the valid ones."""
    known = {s.name: s for s in settings}
    unknown = [k for k in given if k not in known]
    if unknown:
        raise InputError(f"unknown setting {unknown[0]!r}; valid settings: {', '.join(known)}")
    values = {s.name: s.default for s in settings}
    for k, v in given.items():
        values[k] = known[k].parse(v)
    return values


def with_defaults(settings: tuple, **defaults) -> tuple:
    """The settings with some defaults replaced (a case whose physics differs from the shared default)."""
    return _replaced(settings, {k: {"default": v} for k, v in defaults.items()})


def with_ranges(settings: tuple, **ranges) -> tuple:
    """The settings with some valid ranges replaced, name=(lo, hi) with closed ends: a case whose
    tested range differs from the shared one (tests/test_extremes.py)."""
    return _replaced(settings, {k: {"lo": lo, "hi": hi, "lo_open": False, "hi_open": False}
                                for k, (lo, hi) in ranges.items()})


def _replaced(settings: tuple, changes: dict) -> tuple:
    """The settings with the fields of the named ones changed; an unknown name raises KeyError."""
    unknown = set(changes) - {s.name for s in settings}
    if unknown:
        raise KeyError(f"no such settings: {sorted(unknown)}")
    return tuple(replace(s, **changes[s.name]) if s.name in changes else s for s in settings)
