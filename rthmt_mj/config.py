"""Frozen-dataclass configuration: build from TOML tables, validate, apply ``--set`` overrides.

Each config section is a frozen dataclass whose fields carry SI units in their names. A field's
``metadata`` may hold ``check``: a callable returning an error string or None, and ``doc``.
"""
from __future__ import annotations

import dataclasses
import math
import tomllib
import types
import typing
from pathlib import Path
from typing import Any

from .errors import ConfigError


# No parameter of the rig exceeds this in SI units (the largest, encoder counts, are ~1e7;
# 1e9 s is "never" in pullout.toml): beyond it a value is a typo and would overflow the
# cycle counts it is divided into. rthmt_mj.scenario.RANGES bounds each parameter closer.
MAX_ABS = 1e9


def positive(value: float) -> str | None:
    return None if value > 0 else "must be > 0"


def non_negative(value: float) -> str | None:
    return None if value >= 0 else "must be >= 0"


def one_of(*choices: str):
    def check(value: str) -> str | None:
        return None if value in choices else f"must be one of {', '.join(map(repr, choices))}"
    return check


def field(default: Any, *, check=None, doc: str = ""):
    """A dataclass field with an optional validity check; mutable defaults are copied."""
    meta = {"check": check, "doc": doc}
    if isinstance(default, (list, dict)) or dataclasses.is_dataclass(default):
        return dataclasses.field(default_factory=lambda d=default: _copy(d), metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def _copy(value):
    if dataclasses.is_dataclass(value):
        return dataclasses.replace(value)
    return type(value)(value)


def _type_name(tp) -> str:
    return getattr(tp, "__name__", str(tp))


def _coerce(value: Any, tp, key: str, source: str | None, allow_inf: bool = False):
    """Check ``value`` against the annotation ``tp``; ints are accepted for floats. A float
    must be finite (NaN never; an infinity only where the default is one, ``allow_inf``)."""
    origin = typing.get_origin(tp)
    if origin in (typing.Union, types.UnionType):
        args = typing.get_args(tp)
        if value is None and type(None) in args:
            return None
        errors = []
        for arg in args:
            if arg is type(None):
                continue
            try:
                return _coerce(value, arg, key, source, allow_inf)
            except ConfigError as exc:
                errors.append(str(exc))
        raise ConfigError(f"expected {' or '.join(_type_name(a) for a in args)}, got {value!r}",
                          source, key)
    if origin in (list, tuple):
        (item_tp, *_) = typing.get_args(tp) or (Any,)
        if not isinstance(value, list):
            raise ConfigError(f"expected a list, got {type(value).__name__} {value!r}", source, key)
        items = [_coerce(v, item_tp, f"{key}[{i}]", source) for i, v in enumerate(value)]
        return tuple(items) if origin is tuple else items
    if origin is dict:
        (_, item_tp) = typing.get_args(tp) or (str, Any)
        if not isinstance(value, dict):
            raise ConfigError(f"expected a table, got {type(value).__name__} {value!r}", source, key)
        return {str(k): _coerce(v, item_tp, f"{key}.{k}", source) for k, v in value.items()}
    if dataclasses.is_dataclass(tp):
        if not isinstance(value, dict):
            raise ConfigError(f"expected a table, got {type(value).__name__} {value!r}", source, key)
        return build(tp, value, source=source, prefix=key)
    if tp is Any:
        return value
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"expected a number, got {type(value).__name__} {value!r}", source, key)
        value = float(value)
        if math.isnan(value) or (math.isinf(value) and not allow_inf):
            raise ConfigError(f"must be a finite number, got {value!r}", source, key)
        if abs(value) > MAX_ABS and not math.isinf(value):
            raise ConfigError(f"must be within +-{MAX_ABS:g}, got {value!r}", source, key)
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"expected an integer, got {type(value).__name__} {value!r}",
                              source, key)
        return value
    if tp is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"expected true or false, got {value!r}", source, key)
        return value
    if tp is str:
        if not isinstance(value, str):
            raise ConfigError(f"expected a string, got {type(value).__name__} {value!r}", source, key)
        return value
    raise ConfigError(f"unsupported type {tp}", source, key)


def build(cls, table: dict, *, source: str | None = None, prefix: str = ""):
    """Make ``cls`` from a TOML table: unknown keys, wrong types and failed checks raise
    ConfigError naming ``source`` and the dotted key."""
    hints = typing.get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    kwargs = {}
    for name, value in table.items():
        key = f"{prefix}.{name}" if prefix else name
        if name not in fields:
            known = ", ".join(sorted(fields))
            raise ConfigError(f"unknown key (known here: {known})", source, key)
        default = fields[name].default
        allow_inf = isinstance(default, float) and math.isinf(default)
        kwargs[name] = _coerce(value, hints[name], key, source, allow_inf)
    obj = cls(**kwargs)
    for name, f in fields.items():
        check = f.metadata.get("check")
        if check is not None:
            message = check(getattr(obj, name))
            if message:
                key = f"{prefix}.{name}" if prefix else name
                raise ConfigError(message, source, key)
    return obj


def to_dict(obj) -> dict:
    return dataclasses.asdict(obj)


def load_toml(path: str | Path, what: str = "scenario file") -> dict:
    """Read a TOML file through rthmt_mj.inputs: a missing, unreadable, binary, non-UTF-8,
    too large or too deep file, or a syntax error, names the file (and line)."""
    from .inputs import read_toml

    return read_toml(path, what)


def check_keys(table: dict, known, source: str, prefix: str = "") -> None:
    """Every key of ``table`` is one of ``known``, or a ConfigError names it."""
    for key in table:
        if key not in known:
            raise ConfigError(f"unknown key (known: {', '.join(sorted(known))})", source,
                              f"{prefix}{key}")


def parse_value(text: str) -> Any:
    """Parse an override's value as TOML (numbers, booleans, quoted strings, arrays); a bare
    word that is no TOML value is taken as a string (``drive.tuning=rthmt``)."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text
    except RecursionError:
        raise ConfigError("value nested too deeply", "--set") from None


def apply_overrides(table: dict, overrides: list[str], source: str = "--set") -> dict:
    """Return a copy of ``table`` with ``key.sub=value`` overrides applied."""
    import copy

    result = copy.deepcopy(table)
    for item in overrides:
        if "=" not in item:
            raise ConfigError(f"expected KEY=VALUE, got {item!r}", source)
        key, text = item.split("=", 1)
        key = key.strip()
        parts = key.split(".")
        if not all(parts):
            raise ConfigError("empty key part", source, key)
        node = result
        for part in parts[:-1]:
            child = node.setdefault(part, {})
            if not isinstance(child, dict):
                raise ConfigError(f"'{part}' is a value, not a table", source, key)
            node = child
        node[parts[-1]] = parse_value(text.strip())
    return result
