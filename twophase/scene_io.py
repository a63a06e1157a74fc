"""Scenes as plain data: Scene <-> dict <-> TOML.

The conversion is driven by the dataclass fields and their type hints alone, so a field added to a
scene class later is read and written with no change here:

=================================  ==========================================================
type hint of the field             in the dict / TOML
=================================  ==========================================================
a dataclass (``Domain``)           a nested table ``[domain]``
``X | None`` with X a dataclass    an optional table; absent (TOML has no null) means None
``tuple[X, ...]``, X a dataclass   an array of tables ``[[blocks]]``
``tuple``                          an array; nested arrays become nested tuples
float, int, str, bool              the TOML value of that type (an integer is accepted as float)
=================================  ==========================================================

Unknown keys are refused with an :class:`InputError` naming the full dotted key (``boundaries.left.kindd``)
and the valid keys; values out of range are refused by the dataclasses themselves, which name the
parameter. Example file::

    name = "demo"
    phases = ["solids"]
    gravity = [0.0, -9.81]

    [domain]
    length_x = 2.0
    length_y = 0.6
    dx = 0.02

    [solids]
    phi_deg = 31.0

    [[blocks]]
    x1 = 2.0
    y1 = 0.5
    nu = 0.53
"""
from __future__ import annotations

import dataclasses
import math
import re
import types
import typing
from pathlib import Path

from .errors import InputError
from .scene import PHASES, Scene, material_class

try:  # Python >= 3.11
    import tomllib as _toml
except ModuleNotFoundError:  # pragma: no cover - Python 3.10 with the tomli backport
    try:
        import tomli as _toml
    except ModuleNotFoundError:
        _toml = None


# --- dataclass -> dict --------------------------------------------------------------------------
def to_dict(obj) -> dict:
    """Any (nested) dataclass as a dict of plain values: tables, lists, str, int, float, bool.
    Fields that are None are left out (TOML has no null; absent means the default None)."""
    out = {}
    for f in dataclasses.fields(obj):
        value = _plain(getattr(obj, f.name))
        if value is not None:
            out[f.name] = value
    return out


def _plain(value):
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return to_dict(value)
    if isinstance(value, (tuple, list)):
        return [_plain(v) for v in value]
    if hasattr(value, "item") and not isinstance(value, (str, bytes)):  # numpy scalar
        return value.item()
    return value


def scene_to_dict(scene: Scene) -> dict:
    """The scene as nested dicts and lists (see the module docstring for the mapping)."""
    return to_dict(scene)


# --- dict -> dataclass --------------------------------------------------------------------------
def from_dict(cls, data, where: str = ""):
    """Build the dataclass ``cls`` from a dict, recursively, refusing unknown keys.

    ``where`` is the dotted path of ``data`` inside the document, used in error messages.
    """
    if not isinstance(data, dict):
        raise InputError(f"{where or 'the scene'} must be a table of keys, got {data!r}")
    hints = typing.get_type_hints(cls)
    names = [f.name for f in dataclasses.fields(cls) if f.init]
    unknown = [k for k in data if k not in names]
    if unknown:
        table = f"[{where}]" if where else "the top level"
        raise InputError(f"unknown key {_join(where, unknown[0])!r}; valid keys in {table}: {', '.join(names)}")
    kwargs = {k: _convert(_field_type(cls, k, hints), v, _join(where, k)) for k, v in data.items()}
    try:
        return cls(**kwargs)
    except InputError as err:
        msg = str(err)
        if where and not msg.startswith(where.split("[")[0]):
            msg = f"{where}: {msg}"
        raise InputError(msg) from None


def _field_type(cls, name: str, hints: dict):
    """The type a field's value is read as: its hint, or for a scene's phase material the class
    that phase's package registers (the kernel does not know it)."""
    if cls is Scene and name in PHASES:
        return material_class(name)
    return hints[name]


def scene_from_dict(data: dict) -> Scene:
    """The validated Scene described by ``data`` (as made by scene_to_dict or read from TOML)."""
    return from_dict(Scene, data)


def _join(where: str, key) -> str:
    return f"{where}.{key}" if where else str(key)


def _convert(hint, value, where: str):
    """Convert one value to the type its field's hint names."""
    origin = typing.get_origin(hint)
    args = typing.get_args(hint)
    if origin in (typing.Union, types.UnionType):  # X | None
        if value is None:
            return None
        options = [a for a in args if a is not type(None)]
        if len(options) == 1:
            return _convert(options[0], value, where)
        return value
    if dataclasses.is_dataclass(hint):
        return from_dict(hint, value, where)
    if hint is tuple or origin is tuple:
        if not isinstance(value, (list, tuple)):
            raise InputError(f"{where} must be an array, got {value!r}")
        if origin is tuple and len(args) == 2 and args[1] is Ellipsis:
            return tuple(_convert(args[0], v, f"{where}[{i}]") for i, v in enumerate(value))
        if origin is tuple and args and args[-1] is not Ellipsis:
            if len(args) != len(value):
                raise InputError(f"{where} must have {len(args)} entries, got {len(value)}")
            return tuple(_convert(a, v, f"{where}[{i}]") for i, (a, v) in enumerate(zip(args, value)))
        return _deep_tuple(value)
    if hint is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise InputError(f"{where} must be a number, got {value!r}")
        return float(value)
    if hint is int:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or value != int(value):
            raise InputError(f"{where} must be a whole number, got {value!r}")
        return int(value)
    if hint is bool:
        if not isinstance(value, bool):
            raise InputError(f"{where} must be true or false, got {value!r}")
        return value
    if hint is str:
        if not isinstance(value, str):
            raise InputError(f"{where} must be a string, got {value!r}")
        return value
    return value


def _deep_tuple(value):
    if isinstance(value, (list, tuple)):
        return tuple(_deep_tuple(v) for v in value)
    return value


# --- TOML ---------------------------------------------------------------------------------------
def parse_toml(text: str, source: str = "TOML") -> dict:
    """Parse TOML text; a syntax error becomes a one-line InputError naming ``source``."""
    if _toml is None:  # pragma: no cover
        raise InputError("reading TOML needs Python >= 3.11 or the tomli package")
    try:
        return _toml.loads(text)
    except _toml.TOMLDecodeError as err:
        raise InputError(f"{source}: invalid TOML: {str(err).splitlines()[0]}") from None


def read_toml(path) -> dict:
    """The TOML file at ``path`` as a dict; a missing or malformed file raises InputError."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(f"no such file: {path}") from None
    except (OSError, UnicodeDecodeError) as err:
        raise InputError(f"cannot read {path}: {err}") from None
    return parse_toml(text, str(path))


def load_scene(path) -> Scene:
    """The validated Scene in the TOML file at ``path``."""
    data = read_toml(path)
    try:
        return scene_from_dict(data)
    except InputError as err:
        raise InputError(f"{path}: {err}") from None


def scene_from_toml(text: str) -> Scene:
    """The validated Scene in TOML ``text``."""
    return scene_from_dict(parse_toml(text))


_BARE_KEY = re.compile(r"^[A-Za-z0-9_-]+$")
_ESCAPES = {"\\": "\\\\", '"': '\\"', "\b": "\\b", "\t": "\\t", "\n": "\\n", "\f": "\\f", "\r": "\\r"}


def _string(text: str) -> str:
    """A TOML basic string: backslash, quote and control characters escaped, the rest as is."""
    out = []
    for ch in text:
        if ch in _ESCAPES:
            out.append(_ESCAPES[ch])
        elif ord(ch) < 0x20 or ord(ch) == 0x7F:
            out.append(f"\\u{ord(ch):04X}")
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


def _key(k) -> str:
    k = str(k)
    return k if _BARE_KEY.match(k) else _string(k)


def _value(v) -> str:
    """One TOML value, written inline."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)  # shortest text that reads back to the same double
    if isinstance(v, str):
        return _string(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_key(k)} = {_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(f"cannot write {v!r} ({type(v).__name__}) as TOML")


def _is_table_array(v) -> bool:
    return isinstance(v, list) and len(v) > 0 and all(isinstance(x, dict) for x in v)


def dict_to_toml(data: dict) -> str:
    """A dict of plain values as TOML text: keys first, then [tables], then [[arrays of tables]]."""
    lines: list[str] = []
    _emit(data, "", lines)
    return "\n".join(lines).strip() + "\n"


def _emit(table: dict, path: str, lines: list):
    tables = {k: v for k, v in table.items() if isinstance(v, dict)}
    arrays = {k: v for k, v in table.items() if _is_table_array(v)}
    for k, v in table.items():
        if k not in tables and k not in arrays:
            lines.append(f"{_key(k)} = {_value(v)}")
    for k, v in tables.items():
        sub = f"{path}.{_key(k)}" if path else _key(k)
        lines.extend(["", f"[{sub}]"])
        _emit(v, sub, lines)
    for k, v in arrays.items():
        sub = f"{path}.{_key(k)}" if path else _key(k)
        for item in v:
            lines.extend(["", f"[[{sub}]]"])
            _emit(item, sub, lines)


def dump_scene_toml(scene: Scene, path=None) -> str:
    """The scene as TOML text (every field, defaults included); also written to ``path`` if given."""
    text = dict_to_toml(scene_to_dict(scene))
    if path is not None:
        Path(path).write_text(text, encoding="utf-8")
    return text


def flatten(data: dict, prefix: str = "") -> dict:
    """Nested dicts as one dict with dotted keys; an array of tables gets ``[i]`` indices:
    ``{"domain": {"dx": 0.1}, "blocks": [{"nu": 0.5}]}`` -> ``{"domain.dx": 0.1, "blocks[0].nu": 0.5}``."""
    out = {}
    for k, v in data.items():
        key = f"{prefix}.{k}" if prefix else str(k)
        if isinstance(v, dict):
            out.update(flatten(v, key))
        elif _is_table_array(v):
            for i, item in enumerate(v):
                out.update(flatten(item, f"{key}[{i}]"))
        else:
            out[key] = v
    return out
