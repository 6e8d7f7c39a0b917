"""Every scenario key, as ``rthmt keys [SECTION]`` lists it: the dotted key ``--set`` takes,
its type, default, unit (read from the SI suffix of its name) and its documentation (the
field's ``doc`` and the comment above it in the source), and where its default comes from
(scenario/provenance.py: [thesis ...], [calibration: target], [assumption], [choice],
[source: ...])."""
from __future__ import annotations

import dataclasses
import inspect
import re
import typing

from ..errors import RthmtError
from .provenance import CALIBRATIONS, provenance
from .schema import Scenario

# The sections each kind reads; the other sections keep their defaults.

# name suffix -> unit, longest first
UNITS = [("_m_per_s_per_n", "(m/s)/N"), ("_n_s_per_m", "N s/m"), ("_a_per_m_per_s", "A/(m/s)"), ("_n_per_a", "N/A"),
         ("_n_per_m", "N/m"), ("_n_per_s", "N/s"), ("_m_per_s", "m/s"),
         ("_kg_per_m3", "kg/m^3"), ("_per_s", "1/s"), ("_counts", "counts"),
         ("_cycles", "PLC cycles"), ("_mm", "mm"), ("_deg", "deg"), ("_rad", "rad"), ("_ms", "ms"),
         ("_kg", "kg"), ("_hz", "Hz"), ("_m", "m"), ("_s", "s"), ("_n", "N")]
FIELD_LINE = re.compile(r"^\s+(\w+)\s*:\s*[^=]+=\s*field\(")


def unit_of(name: str) -> str:
    for suffix, unit in UNITS:
        if name.endswith(suffix):
            return unit
    return ""


def _comments(cls) -> dict[str, str]:
    """The comment lines just above each field in the class source."""
    try:
        source = inspect.getsource(cls)
    except (OSError, TypeError):
        return {}
    notes, pending = {}, []
    for line in source.splitlines():
        stripped = line.strip()
        if stripped.startswith("#"):
            pending.append(stripped.lstrip("# ").rstrip())
            continue
        match = FIELD_LINE.match(line)
        if match:
            if pending:
                notes[match.group(1)] = " ".join(pending)
            pending = []
        elif not stripped.startswith(("doc=", "check=")) and not stripped.endswith(","):
            pending = []
    return notes


def _type_name(tp) -> str:
    origin = typing.get_origin(tp)
    if origin is not None:
        args = [a for a in typing.get_args(tp)]
        if origin in (list, tuple):
            return f"list of {_type_name(args[0])}" if args else "list"
        return " or ".join("none" if a is type(None) else _type_name(a) for a in args)
    return {float: "number", int: "integer", bool: "true/false", str: "string"}.get(
        tp, getattr(tp, "__name__", str(tp)))


def keys(section: str | None = None, kind: str | None = None,
         sections_by_kind: dict | None = None) -> list[dict]:
    """Rows (key, type, default, unit, doc) of the top-level keys and every section, or of
    one section ("top" for the top-level keys), or of the sections a kind reads
    (``sections_by_kind``: {kind: sections}, the procedures' registry's)."""
    hints = typing.get_type_hints(Scenario)
    sections = [f.name for f in dataclasses.fields(Scenario) if dataclasses.is_dataclass(hints[f.name])]
    if section is not None and section not in sections and section != "top":
        raise RthmtError(f"no section {section!r} (sections: top, {', '.join(sections)})")
    if kind is not None:
        by_kind = sections_by_kind or {}
        if kind not in by_kind:
            raise RthmtError(f"no kind {kind!r} (kinds: {', '.join(by_kind)})")
        wanted = [s for s in sections if s in by_kind[kind] + ("water",)]
    else:
        wanted = sections if section is None else [s for s in sections if s == section]
    rows = []
    top = [f for f in dataclasses.fields(Scenario) if f.name not in sections]
    if section in (None, "top"):
        rows += _rows(Scenario, top, "")
    for name in wanted:
        cls = hints[name]
        rows += _rows(cls, dataclasses.fields(cls), f"{name}.")
    return rows


def _rows(cls, fields, prefix: str) -> list[dict]:
    hints = typing.get_type_hints(cls)
    notes = _comments(cls)
    out = []
    for f in fields:
        default = f.default if f.default is not dataclasses.MISSING else f.default_factory()
        parts = [x.rstrip(".") for x in (f.metadata.get("doc", ""), notes.get(f.name, "")) if x]
        doc = ". ".join(parts) + ("." if parts else "")
        source = provenance(prefix + f.name, doc)
        out.append({"key": prefix + f.name, "type": _type_name(hints[f.name]),
                    "default": default, "unit": unit_of(f.name), "doc": doc,
                    "allowed": _allowed(f, hints[f.name]),
                    "source": f"[{source[0]}: {source[1]}]" if source else "[unknown]"})
    return out


def _allowed(f, tp) -> str:
    """What the field's check accepts, in its own words ("must be > 0", "must be one of
    'sine', ...") as it says when it refuses a value."""
    check = f.metadata.get("check")
    if check is None:
        return ""
    probe = {float: -1.0, int: -1, str: "\x00"}.get(tp)
    if probe is None:
        return ""
    try:
        return check(probe) or ""
    except Exception:  # noqa: BLE001 - a check that cannot judge the probe says nothing
        return ""


def format_keys(rows: list[dict], width: int = 100) -> str:
    import textwrap

    lines = []
    for r in rows:
        default = "none" if r["default"] is None else (
            str(r["default"]).lower() if isinstance(r["default"], bool) else repr(r["default"])
            if isinstance(r["default"], str) else str(r["default"]))
        unit = f" [{r['unit']}]" if r["unit"] else ""
        allowed = f", {r['allowed']}" if r.get("allowed") else ""
        lines.append(f"{r['key']} = {default}{unit}  ({r['type']}{allowed})")
        if r.get("source"):
            lines += textwrap.wrap("from: " + r["source"], width, initial_indent="    ",
                                   subsequent_indent="      ")
        if r["doc"]:
            lines += textwrap.wrap(r["doc"], width, initial_indent="    ",
                                   subsequent_indent="    ")
    return "\n".join(lines) + "\n"


def calibrated(rows: list[dict] | None = None) -> list[dict]:
    """The calibrated keys: key, default, unit, the target each was calibrated on and where
    that is done (scenario/provenance.py CALIBRATIONS)."""
    by_key = {r["key"]: r for r in (rows if rows is not None else keys())}
    out = []
    for key, (target, where) in CALIBRATIONS.items():
        if key not in by_key:
            raise RthmtError(f"scenario/provenance.py: CALIBRATIONS names {key!r}, no such key")
        r = by_key[key]
        out.append({"key": key, "default": r["default"], "unit": r["unit"], "target": target,
                    "where": where})
    return out


def format_calibrated(rows: list[dict], width: int = 100) -> str:
    import textwrap

    lines = []
    for r in rows:
        unit = f" [{r['unit']}]" if r["unit"] else ""
        lines.append(f"{r['key']} = {r['default']!r}{unit}")
        lines += textwrap.wrap("target: " + r["target"], width, initial_indent="    ",
                               subsequent_indent="      ")
        lines += textwrap.wrap("where: " + r["where"], width, initial_indent="    ",
                               subsequent_indent="      ")
    return "\n".join(lines) + "\n"
