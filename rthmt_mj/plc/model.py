"""The compiler's model of a PLC project: types, variables and POUs as the runtime needs them
(no blark nodes are needed after compilation, so a cached project loads without blark)."""
from __future__ import annotations

from dataclasses import dataclass, field

from .types import ELEMENTARY

BOOL, LREAL, REAL, TIME, DINT = (ELEMENTARY[n] for n in ("BOOL", "LREAL", "REAL", "TIME", "DINT"))

@dataclass(frozen=True)
class ArrayT:
    elem: object
    lo: int
    hi: int

    def __str__(self) -> str:
        return f"ARRAY[{self.lo}..{self.hi}] OF {self.elem}"


@dataclass(frozen=True)
class RefT:
    """REFERENCE TO elem: the variable is the referenced one (REF= binds it)."""
    elem: object

    def __str__(self) -> str:
        return f"REFERENCE TO {self.elem}"


@dataclass(frozen=True)
class PtrT:
    """POINTER TO elem: a safe pointer, only ever to a whole variable or array element
    (ADR); p^ dereferences; no arithmetic."""
    elem: object

    def __str__(self) -> str:
        return f"POINTER TO {self.elem}"


@dataclass(frozen=True)
class FBT:
    name: str  # lowercase POU name or standard FB name
    display: str = field(default="", compare=False)  # as written in the source

    def __str__(self) -> str:
        return self.display or self.name.upper()


@dataclass
class Var:
    name: str
    display: str
    type: object
    init: object  # blark node or None
    section: str  # var, input, output, in_out, temp, global, stat
    location: str | None
    line: int | None
    constant: bool = False  # VAR CONSTANT / VAR_GLOBAL CONSTANT
    column: int | None = None


@dataclass
class POU:
    kind: str  # program, function_block, function
    name: str
    display: str
    file: str
    unit: object  # frontend.Unit
    decl: object
    vars: dict[str, Var] = field(default_factory=dict)
    return_type: object = None
    body: list = field(default_factory=list)
    body_unit: object = None
    methods: dict = field(default_factory=dict)  # a FUNCTION_BLOCK's METHODs (kind 'method')
    owner: str | None = None  # a METHOD's function block
    extends: str | None = None  # a FUNCTION_BLOCK's base block (lowercase)
    properties: dict = field(default_factory=dict)  # PROPERTY key -> name as written
    implements: list = field(default_factory=list)  # a FUNCTION_BLOCK's INTERFACEs
    prop: str | None = None  # a PROPERTY GET: the property's name (its result variable)


class ProjectSymbols:
    """What the runtime needs of a compiled project (the compile cache stores this, so a
    cache hit imports neither blark nor the compiler's modules)."""
    KEEP = ("pous", "globals", "gvls", "global_file", "global_gvl", "gvl_display", "warnings",
            "qualified_only", "files", "_tmp")

    def __init__(self, **attrs):
        self.__dict__.update(attrs)


class _Lines:
    """Generated source with the ST file:line behind each generated line."""

    def __init__(self):
        self.rows: list[str] = []
        self.origin: list[tuple[str | None, int | None]] = []

    def add(self, indent: int, text: str, origin=(None, None)):
        self.rows.append("    " * indent + text)
        self.origin.append(origin)


def _lower(tok) -> str:
    return str(tok).lower()


def _int_literal(text: str, base: int) -> int:
    return int(str(text).replace("_", ""), base)

