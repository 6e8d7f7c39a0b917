"""Object-oriented parts of function blocks beyond METHODs: PROPERTYs (a GET and a SET
accessor, each compiled as a method of the block) and INTERFACEs with IMPLEMENTS."""
from __future__ import annotations

from .errors import PLCCompileError

ACCESSORS = ("get", "set")


def accessor_key(prop: str, accessor: str) -> str:
    """The method key of a PROPERTY's accessor: 'get__value' for Value.GET (IEC identifiers
    cannot hold a double underscore, so it never meets a METHOD's name)."""
    return f"{accessor.lower()}__{prop.lower()}"


def split_property_name(compiler, item, unit) -> tuple[str | None, str, str]:
    """(owner block, property name as written, 'get'/'set') of a PROPERTY unit: a .TcPOU
    names FB.Prop.Get in its identifier; a .st file writes `PROPERTY Prop.GET : T` after the
    block's END_FUNCTION_BLOCK."""
    line = unit.file_line(item.meta.line)
    ident = (unit.identifier or "").split("/")[0]
    parts = ident.split(".")
    if len(parts) >= 3 and parts[-1].lower() in ACCESSORS:
        return parts[0].lower(), parts[1], parts[-1].lower()
    name_parts = str(item.name).split(".")
    if len(name_parts) != 2 or name_parts[1].lower() not in ACCESSORS:
        raise PLCCompileError(f"PROPERTY {item.name}: write its accessors as "
                              f"'PROPERTY {name_parts[0]}.GET : type' and "
                              f"'PROPERTY {name_parts[0]}.SET : type' (or as Get/Set elements "
                              "of a .TcPOU)", unit.file, line)
    return compiler._last_fb.get(unit.file), name_parts[0], name_parts[1].lower()


def add_property(compiler, item, unit) -> None:
    """A PROPERTY accessor becomes a METHOD of its block: the GET returns the value assigned
    to the property's name; the SET takes the assigned value as its input of that name."""
    from .model import Var
    line = unit.file_line(item.meta.line)
    owner, name, accessor = split_property_name(compiler, item, unit)
    fb = compiler.pous.get(owner) if owner else None
    if fb is None or fb.kind not in ("function_block", "interface"):
        raise PLCCompileError(f"PROPERTY {name} follows no FUNCTION_BLOCK", unit.file, line)
    if item.return_type is None:
        raise PLCCompileError(f"PROPERTY {name} has no type", unit.file, line)
    compiler.check_name(name, "a property name", unit, line)
    if name.lower() in fb.vars:
        raise PLCCompileError(f"PROPERTY {name}: '{name}' is a variable of {fb.display} "
                              "already", unit.file, line)
    key = accessor_key(name, accessor)
    if key in fb.methods:
        raise PLCCompileError(f"PROPERTY {name}.{accessor.upper()} is defined twice",
                              unit.file, line)
    compiler._add_pou(item, unit, owner=owner, kind="method", name=key)
    pou = fb.methods[key]
    pou.display = f"{name}.{accessor.upper()}"
    pou.prop = name.lower()
    if accessor == "set":  # the value assigned: an input named as the property
        pou.vars = {name.lower(): Var(name.lower(), name, pou.return_type, None, "input", None,
                                      line), **pou.vars}
        pou.return_type = None
        pou.prop = None
    fb.properties[name.lower()] = name


def add_interface(compiler, item, unit) -> None:
    """An INTERFACE: a POU of kind 'interface' whose METHODs and PROPERTYs (written after
    END_INTERFACE in a .st file, as blark writes them) are signatures only."""
    from .model import POU
    line = unit.file_line(item.meta.line)
    name = str(item.name)
    key = name.lower()
    if key in compiler.pous or key in compiler.types:
        raise PLCCompileError(f"POU '{name}' is defined twice", unit.file, line)
    if item.extends is not None:
        raise PLCCompileError("INTERFACE EXTENDS is not supported", unit.file, line)
    if item.declarations:
        raise PLCCompileError("an INTERFACE declares METHODs and PROPERTYs only, not variables",
                              unit.file, line)
    compiler.pous[key] = POU("interface", key, name, unit.file, unit, item)
    compiler._last_fb[unit.file] = key


def is_interface(compiler, typ) -> bool:
    pou = compiler.pous.get(getattr(typ, "name", None))
    return pou is not None and pou.kind == "interface"


def implements(compiler, fb_name: str, itf: str) -> bool:
    """Whether the block (or a base it EXTENDS) IMPLEMENTS the interface."""
    pou = compiler.pous.get(fb_name)
    while pou is not None:
        if itf in pou.implements:
            return True
        pou = compiler.pous.get(pou.extends) if pou.extends else None
    return False


def _signature(m) -> tuple:
    return (tuple(str(v.type) for v in m.vars.values() if v.section == "input"),
            str(m.return_type))


def _column(file: str, line: int | None, word: str) -> int:
    """The column of ``word`` on the source line (1 if not found): where the caret points."""
    import linecache
    text = linecache.getline(file, line or 0).lower()
    at = text.find(word.lower())
    return at + 1 if at >= 0 else 1


def check_implements(compiler) -> None:
    """Every METHOD and PROPERTY accessor of each INTERFACE a block IMPLEMENTS is in the block
    (its own or its base's), with the same inputs and result type, as TwinCAT requires."""
    for fb in compiler.pous.values():
        if fb.kind != "function_block":
            continue
        line = fb.unit.file_line(fb.decl.meta.line)
        for key in fb.implements:
            itf = compiler.pous.get(key)
            col = _column(fb.file, line, key)
            if itf is None or itf.kind != "interface":
                shown = itf.display if itf is not None else next(
                    (str(i) for i in fb.decl.implements.interfaces if str(i).lower() == key), key)
                raise PLCCompileError(f"FUNCTION_BLOCK {fb.display} implements '{shown}', which "
                                      "is not an INTERFACE", fb.file, line, col)
            for mkey, sig in itf.methods.items():
                what = f"PROPERTY {sig.display}" if "__" in mkey else f"METHOD {sig.display}"
                own = fb.methods.get(mkey)
                if own is None:
                    raise PLCCompileError(f"FUNCTION_BLOCK {fb.display} does not implement "
                                          f"{what} of INTERFACE {itf.display}", fb.file, line, col)
                if _signature(own) != _signature(sig):
                    raise PLCCompileError(f"{what} of FUNCTION_BLOCK {fb.display} differs from "
                                          f"its declaration in INTERFACE {itf.display} (inputs "
                                          "and result type must be the same)", own.file,
                                          own.unit.file_line(own.decl.meta.line), 1)


def add_action(compiler, name: str, owner: str | None, body, decl, unit, line) -> None:
    """An ACTION of a function block: a METHOD without variables or result (it works on the
    block's own variables), called `inst.A()` or `A()` inside the block. In a .st file it
    follows END_FUNCTION_BLOCK; in a .TcPOU it is an <Action> child (only an implementation)."""
    from .model import POU
    fb = compiler.pous.get(owner) if owner else None
    if fb is None or fb.kind != "function_block":
        what = f"{fb.kind.upper()} {fb.display}" if fb is not None else "no FUNCTION_BLOCK"
        raise PLCCompileError(f"ACTION {name} belongs to {what}: only ACTIONs of function "
                              "blocks are supported", unit.file, line)
    key = name.lower()
    if key in fb.methods or key in fb.vars:
        raise PLCCompileError(f"ACTION {name}: '{name}' is defined in {fb.display} already",
                              unit.file, line)
    pou = POU("method", key, name, unit.file, unit, decl, owner=owner)
    pou.body = list(body.statements) if body is not None else []
    pou.body_unit = unit
    fb.methods[key] = pou
