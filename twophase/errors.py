"""Exceptions shared by every package, and the range check that names the offending parameter."""
from __future__ import annotations

import math


class TwophaseError(Exception):
    """Base class of the errors this project raises on purpose."""


class InputError(TwophaseError, ValueError):
    """Bad input from a user: a scene, a setting, a file. The command line prints it in one line
    and exits with status 2."""


class BlowUpError(TwophaseError, RuntimeError):
    """The state stopped being physical (NaN, inf, nu >= nu_max): the run stops, keeping the last
    good state. The message names the time, the place and the likely cause."""


def check_range(name: str, value, lo=None, hi=None, *, lo_open=False, hi_open=False, unit: str = ""):
    """Return ``float(value)`` if it is finite and inside the interval, else raise InputError.

    The interval is [lo, hi] with either end open (lo_open/hi_open) or absent (None). The message
    names the parameter and the valid range, e.g. ``phi = 95 is out of range: valid 0 < phi < 90 (deg)``.
    """
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number, got {value!r}") from None
    ok = math.isfinite(x)
    if ok and lo is not None:
        ok = x > lo if lo_open else x >= lo
    if ok and hi is not None:
        ok = x < hi if hi_open else x <= hi
    if not ok:
        raise InputError(f"{name} = {value!r} is out of range: valid {describe_range(name, lo, hi, lo_open, hi_open, unit)}")
    return x


def describe_range(name, lo=None, hi=None, lo_open=False, hi_open=False, unit=""):
    """Human-readable interval such as ``0 < phi < 90 (deg)``."""
    parts = []
    if lo is not None:
        parts.append(f"{lo:g} {'<' if lo_open else '<='} ")
    parts.append(name)
    if hi is not None:
        parts.append(f" {'<' if hi_open else '<='} {hi:g}")
    if lo is None and hi is None:
        parts.append(" finite")
    text = "".join(parts)
    return f"{text} ({unit})" if unit else text


def check_choice(name: str, value, options) -> str:
    """Return ``value`` if it is one of ``options``, else raise InputError listing them."""
    if value not in options:
        raise InputError(f"{name} = {value!r} is not valid: choose one of {', '.join(options)}")
    return value
