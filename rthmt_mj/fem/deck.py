"""Reader for MoorDyn v2 input files (the subset a mooring FEM needs).

Sections: LINE TYPES (or LINE DICTIONARY), POINTS (or CONNECTION PROPERTIES / NODE PROPERTIES),
LINES (or LINE PROPERTIES), OPTIONS, and the closing dashed line. Each section has a header line
with column names and a units line, then rows. Every fault raises DeckError naming the file,
the line number and the reason; nothing here can crash on a malformed deck.

Our own OPTIONS, beside MoorDyn's (WtrDpth, dtM, kBot, cBot, FrictionCoefficient, rho, g):
  ``0:1.0;90:0.9;100:0  CurrentProfile`` depth (m, positive down) : speed (m/s) pairs, linear
  between them, zero below the last; ``210  CurrentHeading`` direction the current flows to,
  degrees from +x towards +y.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import RthmtError
from ..inputs import InputError, read_text


class DeckError(RthmtError):
    def __init__(self, path: str, line: int | None, reason: str):
        self.path, self.line, self.reason = path, line, reason
        where = f"{path}:{line}" if line else path
        super().__init__(f"{where}: {reason}")


@dataclass(frozen=True)
class LineType:
    name: str
    diameter_m: float
    mass_per_m_kg: float
    ea_n: float
    ba_n_s: float  # negative: minus the damping ratio (MoorDyn convention)
    cdn: float
    can: float
    cdt: float
    cat: float


@dataclass(frozen=True)
class Point:
    id: int
    kind: str  # "fixed", "coupled", "free"
    position_m: tuple[float, float, float]
    mass_kg: float
    volume_m3: float
    cda_m2: float
    ca: float
    source_line: int
    body: int | None = None  # id of the body it moves with (position_m is then global at t=0)
    relative_m: tuple[float, float, float] | None = None  # in the body frame


@dataclass(frozen=True)
class Body:
    id: int
    kind: str  # "coupled" or "fixed"
    r6: tuple[float, float, float, float, float, float]  # x, y, z (m), roll, pitch, yaw (rad)
    source_line: int


@dataclass(frozen=True)
class Line:
    id: int
    line_type: str
    point_a: int
    point_b: int
    length_m: float
    segments: int
    source_line: int


@dataclass
class Deck:
    path: str
    line_types: dict[str, LineType] = field(default_factory=dict)
    points: dict[int, Point] = field(default_factory=dict)
    lines: list[Line] = field(default_factory=list)
    options: dict[str, object] = field(default_factory=dict)
    bodies: dict[int, Body] = field(default_factory=dict)
    outputs: list[tuple[str, int]] = field(default_factory=list)  # OUTPUTS channels, file line

    # options with MoorDyn's defaults
    @property
    def depth_m(self) -> float:
        return float(self.options.get("wtrdpth", 0.0) or 0.0)

    @property
    def rho_kg_m3(self) -> float:
        return float(self.options.get("rho", 1025.0))

    @property
    def g_m_s2(self) -> float:
        return float(self.options.get("g", 9.80665))

    @property
    def kbot_pa_per_m(self) -> float:
        return float(self.options.get("kbot", 3.0e6))

    @property
    def cbot_pa_s_per_m(self) -> float:
        return float(self.options.get("cbot", 3.0e5))

    @property
    def friction_coefficient(self) -> float:
        return float(self.options.get("frictioncoefficient", 0.0))

    @property
    def dtm_s(self) -> float | None:
        value = self.options.get("dtm")
        return float(value) if value is not None else None

    @property
    def current_profile(self) -> list[tuple[float, float]]:
        return list(self.options.get("currentprofile", []))

    @property
    def current_heading_deg(self) -> float:
        return float(self.options.get("currentheading", 0.0))


SECTION_ALIASES = {
    "line types": "types", "line dictionary": "types",
    "points": "points", "connection properties": "points", "node properties": "points",
    "connections": "points",
    "lines": "lines", "line properties": "lines",
    "options": "options", "solver options": "options",
    "bodies": "bodies", "body properties": "bodies",
    "outputs": "outputs", "output": "outputs",
}
KNOWN_SECTIONS = ("rod types", "rod properties", "rods", "failure", "control")
POINT_KINDS = {"fixed": "fixed", "anchor": "fixed", "coupled": "coupled", "vessel": "coupled",
               "fairlead": "coupled", "free": "free", "connect": "free"}


# Physical ranges of the deck's numbers [choice: an order of magnitude or more beyond any
# mooring line or point in use, so only absurd input is refused; the bounds keep every product
# the FEM forms (d^2, EA / L, m g L) finite]
TYPE_RANGES = {"Diam": (0.0, 10.0), "Mass/m": (0.0, 1.0e5), "EA": (0.0, 1.0e13),
               "BA/-zeta": (-100.0, 1.0e13), "EI": (0.0, 1.0e13), "Cd": (0.0, 100.0),
               "Ca": (0.0, 100.0), "CdAx": (0.0, 100.0), "CaAx": (0.0, 100.0)}
COORDINATE_LIMIT_M = 1.0e5  # 100 km
POINT_RANGES = {"Mass": (0.0, 1.0e9), "Volume": (0.0, 1.0e7), "CdA": (0.0, 1.0e5),
                "Ca": (0.0, 100.0)}
# Segments: NumSegs above MAX_SEGMENTS per line (an element of 1.3 m on the 1340 m thesis
# line, where 70 are converged) or MAX_ELEMENTS in all would make a step take seconds and
# MoorDyn need a time step of microseconds; nobody's deck has them.
MAX_SEGMENTS = 2000
MAX_ELEMENTS = 50000
LENGTH_LIMIT_M = 1.0e5
# Physical plausibility of a line in its water (issue 36) [choice: each far beyond any real
# mooring, so only a typo or absurd input is refused]: an element shorter than a centimetre
# (a chain link is 0.1-0.5 m; EA / L then makes the step's matrix singular to round-off);
# more line between two fixed ends than ten times their distance plus the depth (a slack
# catenary or a buoyed line uses 1-3); a line stretched by more than half its length by its
# own weight hanging over the water depth (beyond the break of any steel or fibre line)
MIN_ELEMENT_M = 0.01
MAX_LINE_PER_SPAN = 10.0
MAX_SELF_WEIGHT_STRAIN = 0.5
# numeric OPTIONS: (low, high, low inclusive)
OPTION_RANGES = {"wtrdpth": (0.0, 1.2e4, False), "dtm": (0.0, 10.0, False),
                 "kbot": (0.0, 1.0e12, True), "cbot": (0.0, 1.0e12, True),
                 "frictioncoefficient": (0.0, 10.0, True), "fricdamp": (0.0, 1.0e12, True),
                 "statdynfricscale": (0.0, 100.0, True), "rho": (0.0, 1.0e5, False),
                 "g": (0.0, 1.0e3, False), "currentheading": (-3600.0, 3600.0, True),
                 "dtout": (0.0, 1.0e6, True), "tmaxic": (0.0, 1.0e6, True),
                 "cdscaleic": (0.0, 1.0e6, True), "threshic": (0.0, 1.0, True),
                 "dtic": (0.0, 1.0e3, True)}


def _number(text: str, path: str, lineno: int, what: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise DeckError(path, lineno, f"{what}: '{text}' is not a number") from None
    if not math.isfinite(value):
        raise DeckError(path, lineno, f"{what}: '{text}' is not finite")
    return value


def _int(text: str, path: str, lineno: int, what: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise DeckError(path, lineno, f"{what}: '{text}' is not an integer") from None


def _section_of(line: str) -> str | None:
    if not line.lstrip().startswith("--"):
        return None
    title = re.sub(r"[-=]+", " ", line).strip().lower()
    title = re.sub(r"\(.*?\)", "", title).strip()
    for key, name in SECTION_ALIASES.items():
        if title.startswith(key):
            return name
    for key in KNOWN_SECTIONS:
        if title.startswith(key):
            return "ignored"
    return "end" if title else "end"


def read_deck(path: str | Path) -> Deck:
    path = Path(path)
    spath = str(path)
    try:
        text = read_text(path, what="deck")  # the inputs' limits: 16 MB, UTF-8, no NUL
    except InputError as exc:
        if not path.exists():
            raise DeckError(spath, None, "deck file not found") from None
        raise DeckError(spath, None, " ".join(str(exc).split(": ", 1)[-1].split())) from None
    lines = text.splitlines()
    deck = Deck(spath)
    section = None
    header_left = 0
    closed = False
    seen: set[str] = set()
    for lineno, raw in enumerate(lines, start=1):
        stripped = raw.strip()
        if not stripped:
            continue
        new = _section_of(raw)
        if new is not None:
            if new == "end":
                if "lines" in seen or "types" in seen:
                    closed = True
                    break
                section = None
                continue
            section = new
            seen.add(new)
            header_left = 2 if new not in ("options", "outputs") else 0
            continue
        if section is None or section == "ignored":
            continue
        if header_left:
            header_left -= 1
            # the units line starts with '(' ; a header line starts with a letter
            continue
        fields = stripped.split()
        if section == "types":
            _type_row(deck, fields, spath, lineno)
        elif section == "points":
            _point_row(deck, fields, spath, lineno)
        elif section == "lines":
            _line_row(deck, fields, spath, lineno)
        elif section == "options":
            _option_row(deck, fields, spath, lineno)
        elif section == "bodies":
            _body_row(deck, fields, spath, lineno)
        elif section == "outputs":
            deck.outputs.extend((name, lineno) for name in fields
                                if not name.startswith("-") and name.upper() != "END")
    if not closed:
        raise DeckError(spath, len(lines), "the deck ends without its closing dashed line "
                        "(truncated?)")
    _check(deck)
    return deck


def _type_row(deck: Deck, f: list[str], path: str, n: int) -> None:
    if len(f) < 10:
        raise DeckError(path, n, f"LINE TYPES row has {len(f)} columns, expected 10 "
                        "(Name Diam Mass/m EA BA/-zeta EI Cd Ca CdAx CaAx)")
    name = f[0]
    if name in deck.line_types:
        raise DeckError(path, n, f"line type '{name}' is defined twice")
    num = [_number(v, path, n, col) for v, col in zip(
        f[1:10], ("Diam", "Mass/m", "EA", "BA/-zeta", "EI", "Cd", "Ca", "CdAx", "CaAx"))]
    diam, mass, ea, ba, _ei, cd, ca, cdax, caax = num
    for value, col in ((diam, "Diam"), (mass, "Mass/m"), (ea, "EA")):
        if value <= 0:
            raise DeckError(path, n, f"{col} of line type '{name}' must be > 0")
    for value, col in zip(num, ("Diam", "Mass/m", "EA", "BA/-zeta", "EI", "Cd", "Ca", "CdAx",
                                "CaAx")):
        low, high = TYPE_RANGES[col]
        if not low <= value <= high:
            raise DeckError(path, n, f"{col} of line type '{name}' is {value:g}, outside "
                            f"{low:g}..{high:g}")
    deck.line_types[name] = LineType(name, diam, mass, ea, ba, cd, ca, cdax, caax)


def _point_row(deck: Deck, f: list[str], path: str, n: int) -> None:
    if len(f) < 9:
        raise DeckError(path, n, f"POINTS row has {len(f)} columns, expected 9 "
                        "(ID Attachment X Y Z Mass Volume CdA Ca)")
    pid = _int(f[0], path, n, "point ID")
    body = None
    match = re.fullmatch(r"(?:body|turbine)(\d+)", f[1].lower())
    if match:
        body = int(match.group(1))
        if body not in deck.bodies:
            raise DeckError(path, n, f"point {pid}: {f[1]} is not defined in BODIES (the BODIES "
                            "section must come before POINTS)")
        kind = deck.bodies[body].kind
    else:
        kind = POINT_KINDS.get(f[1].lower())
    if kind is None:
        raise DeckError(path, n, f"point {pid}: attachment '{f[1]}' is not Fixed, Coupled, Free "
                        "or BodyN")
    x, y, z, mass, vol, cda, ca = (_number(v, path, n, col) for v, col in zip(
        f[2:9], ("X", "Y", "Z", "Mass", "Volume", "CdA", "Ca")))
    for value, col in ((x, "X"), (y, "Y"), (z, "Z")):
        if abs(value) > COORDINATE_LIMIT_M:
            raise DeckError(path, n, f"point {pid}: {col} = {value:g} m is beyond "
                            f"{COORDINATE_LIMIT_M:g} m")
    for value, col in ((mass, "Mass"), (vol, "Volume"), (cda, "CdA"), (ca, "Ca")):
        low, high = POINT_RANGES[col]
        if not low <= value <= high:
            raise DeckError(path, n, f"point {pid}: {col} = {value:g} is outside {low:g}..{high:g}")
    if pid in deck.points:
        raise DeckError(path, n, f"point {pid} is defined twice")
    rel = None
    if body is not None:
        from .bodies import point_kinematics

        rel = (x, y, z)
        pos, _ = point_kinematics(deck.bodies[body].r6, [0.0] * 6, np.array([rel]))
        x, y, z = (float(v) for v in pos[0])
    deck.points[pid] = Point(pid, kind, (x, y, z), mass, vol, cda, ca, n, body, rel)


def _body_row(deck: Deck, f: list[str], path: str, n: int) -> None:
    if len(f) < 8:
        raise DeckError(path, n, f"BODIES row has {len(f)} columns, expected at least 8 "
                        "(ID Attachment X0 Y0 Z0 r0 p0 y0 ...)")
    bid = _int(f[0], path, n, "body ID")
    kind = f[1].lower()
    kind = {"vessel": "coupled", "coupled": "coupled", "fixed": "fixed"}.get(kind, kind)
    if kind not in ("coupled", "fixed"):
        raise DeckError(path, n, f"body {bid}: attachment '{f[1]}' is not supported (Coupled or "
                        "Fixed; a free body needs the body's own dynamics)")
    vals = [_number(v, path, n, col) for v, col in zip(f[2:8], ("X0", "Y0", "Z0", "r0", "p0", "y0"))]
    if bid in deck.bodies:
        raise DeckError(path, n, f"body {bid} is defined twice")
    r6 = tuple(vals[:3]) + tuple(math.radians(v) for v in vals[3:])
    deck.bodies[bid] = Body(bid, kind, r6, n)


def _line_row(deck: Deck, f: list[str], path: str, n: int) -> None:
    if len(f) < 6:
        raise DeckError(path, n, f"LINES row has {len(f)} columns, expected 7 "
                        "(ID LineType AttachA AttachB UnstrLen NumSegs Outputs)")
    lid = _int(f[0], path, n, "line ID")
    a = _int(f[2], path, n, "AttachA")
    b = _int(f[3], path, n, "AttachB")
    length = _number(f[4], path, n, "UnstrLen")
    segs = _int(f[5], path, n, "NumSegs")
    if not 0 < length <= LENGTH_LIMIT_M:
        raise DeckError(path, n, f"line {lid}: UnstrLen must be > 0 and at most "
                        f"{LENGTH_LIMIT_M:g} m, got {length:g}")
    if not 1 <= segs <= MAX_SEGMENTS:
        raise DeckError(path, n, f"line {lid}: NumSegs must be 1..{MAX_SEGMENTS} (finer meshes "
                        f"take seconds per step; 70 converge a 1340 m line), got {segs}")
    if any(line.id == lid for line in deck.lines):
        raise DeckError(path, n, f"line {lid} is defined twice")
    deck.lines.append(Line(lid, f[1], a, b, length, segs, n))


def _option_row(deck: Deck, f: list[str], path: str, n: int) -> None:
    if len(f) < 2:
        raise DeckError(path, n, "OPTIONS row needs a value and a name")
    value, name = f[0], f[1].lower()
    if name == "currentprofile":
        pairs = []
        for item in value.split(";"):
            if ":" not in item:
                raise DeckError(path, n, f"CurrentProfile item '{item}' is not depth:speed")
            d, s = item.split(":", 1)
            pairs.append((_number(d, path, n, "CurrentProfile depth"),
                          _number(s, path, n, "CurrentProfile speed")))
        depths = [p[0] for p in pairs]
        if depths != sorted(depths):
            raise DeckError(path, n, "CurrentProfile depths must increase")
        deck.options[name] = pairs
    elif name in OPTION_RANGES:
        number = _number(value, path, n, f"option {f[1]}")
        low, high, inclusive = OPTION_RANGES[name]
        if not ((low <= number) if inclusive else (low < number)) or number > high:
            raise DeckError(path, n, f"option {f[1]} = {number:g} is outside "
                            f"{'[' if inclusive else '('}{low:g}, {high:g}]")
        deck.options[name] = number
    else:
        try:
            deck.options[name] = float(value)
        except ValueError:
            deck.options[name] = value


def _check(deck: Deck) -> None:
    p = deck.path
    if not deck.lines:
        raise DeckError(p, None, "the deck has no LINES")
    for line in deck.lines:
        if line.line_type not in deck.line_types:
            raise DeckError(p, line.source_line, f"line {line.id}: unknown line type "
                            f"'{line.line_type}'")
        for end in (line.point_a, line.point_b):
            if end not in deck.points:
                raise DeckError(p, line.source_line, f"line {line.id}: point {end} is not "
                                "defined in POINTS")
    coupled = [pid for pid, pt in deck.points.items() if pt.kind == "coupled"]
    if not coupled:
        raise DeckError(p, None, "the deck has no Coupled point (or coupled body): nothing "
                        "drives the lines")
    for line in deck.lines:
        a, b = deck.points[line.point_a], deck.points[line.point_b]
        if a.kind == "coupled" and b.kind == "coupled":
            raise DeckError(p, line.source_line, f"line {line.id} is coupled at both ends "
                            f"(points {a.id} and {b.id}); one end must be an anchor or a free "
                            "connection")
        if line.point_a == line.point_b:
            raise DeckError(p, line.source_line, f"line {line.id} starts and ends at point {a.id}")
    total = sum(line.segments for line in deck.lines)
    if total > MAX_ELEMENTS:
        raise DeckError(p, None, f"{total} segments in all, more than {MAX_ELEMENTS}")
    depth = deck.depth_m
    if depth > 0:
        for pt in deck.points.values():
            if pt.position_m[2] < -depth - 1e-6:
                what = "fairlead" if pt.kind == "coupled" else "point"
                raise DeckError(p, pt.source_line, f"{what} {pt.id} is below the seabed "
                                f"(Z = {pt.position_m[2]:g} m, WtrDpth {depth:g} m)")
    for pt in deck.points.values():
        if pt.kind == "fixed" and pt.position_m[2] > 0.0:
            raise DeckError(p, pt.source_line, f"anchor {pt.id} is above the water surface "
                            f"(Z = {pt.position_m[2]:g} m; Z is 0 at the surface, negative down)")
    for line in deck.lines:
        element = line.length_m / line.segments
        if element < MIN_ELEMENT_M:
            raise DeckError(p, line.source_line, f"line {line.id}: elements of {element:.3g} m "
                            f"(UnstrLen {line.length_m:g} m / NumSegs {line.segments}), shorter "
                            f"than {MIN_ELEMENT_M:g} m: check UnstrLen and NumSegs")
        lt = deck.line_types[line.line_type]
        wet = (lt.mass_per_m_kg - deck.rho_kg_m3 * math.pi * lt.diameter_m ** 2 / 4.0) * \
            deck.g_m_s2
        hanging = min(line.length_m, depth) if depth > 0 else line.length_m
        strain = abs(wet) * hanging / lt.ea_n
        if strain > MAX_SELF_WEIGHT_STRAIN:
            raise DeckError(p, line.source_line, f"line type '{lt.name}': EA {lt.ea_n:g} N "
                            f"against its wet weight {abs(wet):.4g} N/m: {hanging:g} m of it "
                            f"hanging stretches by {strain:.3g} of its length (line {line.id}); "
                            "check EA")
    _check_spans(deck)



def _check_spans(deck: Deck) -> None:
    """Each chain of lines between two non-free points must reach: a span more than 1.5 times
    the unstretched length is a 50 % strain, beyond the break of any steel or fibre line."""
    attached: dict[int, list[Line]] = {}
    for line in deck.lines:
        attached.setdefault(line.point_a, []).append(line)
        attached.setdefault(line.point_b, []).append(line)
    seen: set[int] = set()
    for line in deck.lines:
        if line.id in seen:
            continue
        # walk both ways through free points of degree 2
        members, ends = [line], []
        for start, nxt in ((line.point_a, line), (line.point_b, line)):
            pid, cur = start, nxt
            while deck.points[pid].kind == "free" and len(attached.get(pid, [])) == 2:
                cur = next(x for x in attached[pid] if x is not cur)
                if cur in members:
                    break
                members.append(cur)
                pid = cur.point_b if cur.point_a == pid else cur.point_a
            ends.append(pid)
        seen.update(m.id for m in members)
        if any(deck.points[e].kind == "free" for e in ends):
            continue
        if len(members) > 1 and all(deck.points[e].kind == "coupled" for e in ends):
            raise DeckError(deck.path, line.source_line,
                            f"lines {', '.join(str(m.id) for m in members)} are coupled at both "
                            f"ends (points {ends[0]} and {ends[1]}) through free points; one "
                            "end must be an anchor")
        length = sum(m.length_m for m in members)
        span = math.dist(deck.points[ends[0]].position_m, deck.points[ends[1]].position_m)
        if length > MAX_LINE_PER_SPAN * (span + deck.depth_m):
            raise DeckError(deck.path, line.source_line,
                            f"line {line.id}: {length:g} m of line between points {ends[0]} and "
                            f"{ends[1]}, {span:g} m apart in {deck.depth_m:g} m of water (more "
                            f"than {MAX_LINE_PER_SPAN:g} times their distance plus the depth); "
                            "check UnstrLen")
        if span > 1.5 * length:
            raise DeckError(deck.path, line.source_line,
                            f"line {line.id}: its {length:g} m of line span {span:g} m between "
                            f"points {ends[0]} and {ends[1]} (a strain of "
                            f"{span / length - 1:.0%}); check UnstrLen")
