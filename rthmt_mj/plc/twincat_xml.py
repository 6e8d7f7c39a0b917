"""TwinCAT 3's file formats: write ST sources as a TwinCAT PLC project.

``export_project(sources, folder)`` writes, as TwinCAT 3 (XAE, 3.1.4024) stores them:
    POUs/NAME.TcPOU   <TcPlcObject><POU Name=..><Declaration> CDATA, <Implementation><ST>
                      CDATA; a function block's METHODs and PROPERTYs as child elements
    GVLs/NAME.TcGVL   <GVL Name=..><Declaration> CDATA (pragmas such as
                      {attribute 'qualified_only'} kept in front of VAR_GLOBAL)
    DUTs/NAME.TcDUT   <DUT Name=..><Declaration> CDATA (TYPE ... END_TYPE)
    PlcTask.TcTTO     the task: cycle time, the PROGRAMs it calls in order (a rig package's
                      [plc] tasks), its implicit objects' Ids (TaskFBGuid, Fb_init, ...)
    NAME.plcproj      the MSBuild project listing them (<Compile Include=...>) with the
                      standard library placeholders (Tc2_Standard, Tc2_System, Tc3_Module)
                      and the PropertyGroup's Ids (Implicit_Task_Info, ..., LibraryReferences)
    NAME_io_links.csv with an I/O map: each %I*/%Q* variable as the task's process image
                      names it (PlcTask Inputs^GVL.x) and the twin signal it carries, for the
                      link step in XAE (docs/twincat-import.md)
tests/reference/twincat_xae_structure.toml describes the elements and attributes of real XAE
files (public projects, cited there); tests/test_plc_twincat_structure.py holds every export
of the shipped rigs to it.
The ST text is copied verbatim, split where TwinCAT splits it: the declaration part (header
and VAR blocks, with the comments before them) and the implementation (the statements, without
the END_PROGRAM / END_FUNCTION_BLOCK / END_FUNCTION line, which TwinCAT does not store).
Ids are name-based UUIDs of the project's name, the sources' digest and the object, so an
export of the same sources is the same bytes and two projects share no Id.

Reading them back is the front end's job (blark reads .TcPOU/.TcGVL/.TcDUT; project.py reads
a .plcproj); the round trip compiles to the same program (tests/test_plc_twincat.py).
"""
from __future__ import annotations

import re
import uuid
from dataclasses import dataclass, field
from pathlib import Path
from xml.sax.saxutils import quoteattr

from .errors import PLCCompileError
from .project import expand_sources

PRODUCT_VERSION = "3.1.4024.0"
_NS = uuid.UUID("6f6e2a3c-1b7e-4b8e-9d0a-2f3c4d5e6f70")
_END = re.compile(r"END_(PROGRAM|FUNCTION_BLOCK|FUNCTION|METHOD|PROPERTY|ACTION)\s*;?\s*$",
                  re.IGNORECASE)


class _Ids:
    """Object Ids unique per project: name-based UUIDs of the project's name and the digest of
    its sources, so that two projects (another name or other sources) never share an Id, and
    an export of the same sources under the same name is the same bytes."""

    def __init__(self, project: str, digest: str):
        self.seed = f"{project}/{digest}"

    def __call__(self, *parts: str) -> str:
        return "{" + str(uuid.uuid5(_NS, "/".join((self.seed, *parts)))) + "}"



def _cdata(text: str) -> str:
    return "<![CDATA[" + text.replace("]]>", "]]]]><![CDATA[>") + "]]>"


@dataclass
class Part:
    kind: str  # program, function_block, function, gvl, dut, method, property
    name: str
    declaration: str
    implementation: str | None = None
    children: list = field(default_factory=list)
    source: str = ""


def _split_pou(text: str, decl_end: int) -> tuple[str, str]:
    decl = text[:decl_end].rstrip() + "\n"
    impl = text[decl_end:]
    impl = _END.sub("", impl.rstrip()).strip("\n")
    return decl, impl + "\n" if impl.strip() else ""


def _parts_of(path: Path) -> list[Part]:
    import blark.transform as T
    from blark.parse import parse

    from .frontend import check_readable

    check_readable(path)
    src = path.read_text(encoding="utf-8-sig").replace("\r\n", "\n")
    parts: list[Part] = []
    prev_end = 0
    results = list(parse(str(path)))
    for res in results:
        if res.exception is not None:
            from .frontend import parse_file
            parse_file(path)  # raises the front end's located syntax error
        for item in res.transform().items:
            start, end = item.meta.start_pos, item.meta.end_pos
            text = src[prev_end:end]
            lead = len(src[prev_end:start]) - len(src[prev_end:start].lstrip("\n"))
            text = text[lead:]
            offset = prev_end + lead
            prev_end = end
            if isinstance(item, T.GlobalVariableDeclarations):
                name = str(item.name) if item.name else path.stem
                parts.append(Part("gvl", name, text.strip("\n") + "\n", source=str(path)))
            elif isinstance(item, T.DataTypeDeclaration):
                decl = item.declaration
                name = str(getattr(decl, "name", None) or path.stem)
                parts.append(Part("dut", name, text.strip("\n") + "\n", source=str(path)))
            elif isinstance(item, (T.Program, T.FunctionBlock, T.Function, T.Method,
                                   T.Property, T.Action)):
                kind = {T.Program: "program", T.FunctionBlock: "function_block",
                        T.Function: "function", T.Method: "method",
                        T.Property: "property", T.Action: "action"}[type(item)]
                blocks = list(getattr(item, "declarations", ()))
                if blocks:
                    decl_end = max(b.meta.end_pos for b in blocks) - offset
                else:  # no VAR block: the header line
                    body_start = item.body.meta.start_pos if item.body is not None and \
                        item.body.meta and not item.body.meta.empty else end
                    decl_end = src.rfind("\n", start, body_start) + 1 - offset
                    if decl_end <= start - offset:
                        decl_end = src.find("\n", start) + 1 - offset
                decl, impl = _split_pou(text, decl_end)
                part = Part(kind, str(item.name), decl, impl, source=str(path))
                if kind in ("method", "property", "action"):
                    owner = next((p for p in reversed(parts) if p.kind == "function_block"),
                                 None)
                    if owner is None:
                        raise PLCCompileError(f"{kind.upper()} {item.name} follows no "
                                              "FUNCTION_BLOCK", str(path))
                    owner.children.append(part)
                else:
                    parts.append(part)
            else:
                raise PLCCompileError(f"{type(item).__name__} cannot be exported", str(path))
    return parts


def _pou_xml(part: Part, ids: _Ids) -> str:
    rows = ['<?xml version="1.0" encoding="utf-8"?>',
            f'<TcPlcObject Version="1.1.0.1" ProductVersion="{PRODUCT_VERSION}">',
            f'  <POU Name={quoteattr(part.name)} Id="{ids("pou", part.name)}" '
            'SpecialFunc="None">',
            f"    <Declaration>{_cdata(part.declaration)}</Declaration>",
            "    <Implementation>",
            f"      <ST>{_cdata(part.implementation or '')}</ST>",
            "    </Implementation>"]
    props: dict[str, list[Part]] = {}
    for child in part.children:
        if child.kind == "property":  # Value.GET, Value.SET: one <Property> with Get/Set
            props.setdefault(child.name.split(".")[0], []).append(child)
            continue
        if child.kind == "action":  # an implementation only
            rows += [f'    <Action Name={quoteattr(child.name)} '
                     f'Id="{ids("Action", part.name, child.name)}">',
                     "      <Implementation>",
                     f"        <ST>{_cdata(child.implementation or '')}</ST>",
                     "      </Implementation>",
                     "    </Action>"]
            continue
        rows += [f'    <Method Name={quoteattr(child.name)} '
                 f'Id="{ids("Method", part.name, child.name)}">',
                 f"      <Declaration>{_cdata(child.declaration)}</Declaration>",
                 "      <Implementation>",
                 f"        <ST>{_cdata(child.implementation or '')}</ST>",
                 "      </Implementation>",
                 "    </Method>"]
    for name, accessors in props.items():
        rows += _property_xml(part.name, name, accessors, ids)
    rows += ["  </POU>", "</TcPlcObject>", ""]
    return "\n".join(rows)


def _property_xml(fb: str, name: str, accessors: list[Part], ids: _Ids) -> list[str]:
    """A PROPERTY as TwinCAT stores it: its header `PROPERTY Name : type` as the Declaration,
    then a <Get> and/or <Set> with their own variable blocks and implementation."""
    header, _ = _property_header(accessors[0].declaration)
    rows = [f'    <Property Name={quoteattr(name)} Id="{ids("Property", fb, name)}">',
            f"      <Declaration>{_cdata(header)}</Declaration>"]
    for k, acc in enumerate(accessors):
        tag = acc.name.split(".")[-1].capitalize()
        lead, rest = _property_header(acc.declaration, lead_apart=True)[1:]
        if k:  # a later accessor's own comments stay with it, before its VAR blocks
            rest = lead + rest
        rows += [f'      <{tag} Name="{tag}" Id="{ids(tag, fb, name)}">',
                 f"        <Declaration>{_cdata(rest)}</Declaration>",
                 "        <Implementation>",
                 f"          <ST>{_cdata(acc.implementation or '')}</ST>",
                 "        </Implementation>",
                 f"      </{tag}>"]
    return rows + ["    </Property>"]


_PROPERTY_LINE = re.compile(r"(?im)^[ \t]*PROPERTY\s+(?:\w+\s+)?\w+\.(?:GET|SET)\b.*$")


def _property_header(declaration: str, lead_apart: bool = False):
    """(the Property's own Declaration, the accessor's): the comments and pragmas in front of
    `PROPERTY Name.GET : T` and that line without `.GET` go to the Property (as XAE keeps
    `{attribute 'monitoring' := 'call'}` there: XTS_Base Zone.TcPOU), the VAR blocks after it
    to the Get/Set."""
    m = _PROPERTY_LINE.search(declaration)
    if m is None:
        raise PLCCompileError("a PROPERTY accessor without its 'PROPERTY Name.GET : type' "
                              "line")
    line = re.sub(r"(?i)(PROPERTY\s+(?:\w+\s+)?\w+)\.(GET|SET)\b", r"\1", m.group(0))
    lead = declaration[:m.start()]
    rest = declaration[m.end():].lstrip("\n")
    if lead_apart:
        return line.strip() + "\n", lead, rest
    return lead + line.strip() + "\n", rest


def _decl_xml(tag: str, part: Part, ids: _Ids) -> str:
    return "\n".join([
        '<?xml version="1.0" encoding="utf-8"?>',
        f'<TcPlcObject Version="1.1.0.1" ProductVersion="{PRODUCT_VERSION}">',
        f'  <{tag} Name={quoteattr(part.name)} Id="{ids(tag, part.name)}">',
        f"    <Declaration>{_cdata(part.declaration)}</Declaration>",
        f"  </{tag}>", "</TcPlcObject>", ""])


def _task_xml(programs: list[str], cycle_us: int, ids: _Ids) -> str:
    calls = "\n".join(f"    <PouCall>\n      <Name>{p}</Name>\n    </PouCall>" for p in programs)
    return "\n".join([
        '<?xml version="1.0" encoding="utf-8"?>',
        f'<TcPlcObject Version="1.1.0.1" ProductVersion="{PRODUCT_VERSION}">',
        f'  <Task Name="PlcTask" Id="{ids("task", "PlcTask")}">',
        "    <!--CycleTime in micro seconds.-->",
        f"    <CycleTime>{cycle_us}</CycleTime>",
        "    <!--Priority 0..31-->",
        "    <Priority>20</Priority>",
        calls,
        # the task's implicit objects, as every XAE task file carries them (TcUnit,
        # XTS_Base PlcTask.TcTTO): their Ids, unique per project
        *[f"    <{tag}>{ids('task', 'PlcTask', tag)}</{tag}>" for tag in TASK_IDS],
        "  </Task>", "</TcPlcObject>", ""])


_LIBRARIES = ("Tc2_Standard", "Tc2_System", "Tc3_Module")
TASK_IDS = ("TaskFBGuid", "Fb_init", "Fb_exit", "CycleUpdate", "PostCycleUpdate")
# the PropertyGroup's Ids after TypeSystem, in XAE's order (XTS_Base PLC1.plcproj, TcUnit
# TcUnitVerifier.plcproj)
PROJECT_IDS = ("Implicit_Task_Info", "Implicit_KindOfTask", "Implicit_Jitter_Distribution",
               "LibraryReferences")


def _plcproj_xml(name: str, items: list[str], ids: _Ids) -> str:
    compile_items = "\n".join(
        f'    <Compile Include="{i}">\n      <SubType>Code</SubType>\n    </Compile>'
        for i in items)
    folders = sorted({i.split("\\")[0] for i in items if "\\" in i})
    libs = "\n".join(
        f'    <PlaceholderReference Include="{lib}">\n'
        f"      <DefaultResolution>{lib}, * (Beckhoff Automation GmbH)</DefaultResolution>\n"
        f"      <Namespace>{lib}</Namespace>\n    </PlaceholderReference>" for lib in _LIBRARIES)
    return "\n".join([
        '<?xml version="1.0" encoding="utf-8"?>',
        '<Project DefaultTargets="Build" '
        'xmlns="http://schemas.microsoft.com/developer/msbuild/2003">',
        "  <PropertyGroup>",
        "    <FileVersion>1.0.0.0</FileVersion>",
        "    <SchemaVersion>2.0</SchemaVersion>",
        f"    <ProjectGuid>{ids('project', name)}</ProjectGuid>",
        "    <SubObjectsSortedByName>True</SubObjectsSortedByName>",
        "    <DownloadApplicationInfo>true</DownloadApplicationInfo>",
        "    <WriteProductVersion>true</WriteProductVersion>",
        "    <GenerateTpy>false</GenerateTpy>",
        f"    <Name>{name}</Name>",
        f"    <ProgramVersion>{PRODUCT_VERSION}</ProgramVersion>",
        f"    <Application>{ids('application', name)}</Application>",
        f"    <TypeSystem>{ids('typesystem', name)}</TypeSystem>",
        *[f"    <{tag}>{ids('project', name, tag)}</{tag}>" for tag in PROJECT_IDS],
        "  </PropertyGroup>",
        "  <ItemGroup>", compile_items, "  </ItemGroup>",
        "  <ItemGroup>",
        *[f'    <Folder Include="{f}" />' for f in folders],
        "  </ItemGroup>",
        "  <ItemGroup>", libs, "  </ItemGroup>",
        "</Project>", ""])


def _digest(parts: list[Part]) -> str:
    import hashlib

    h = hashlib.sha256()
    for p in parts:
        for text in (p.kind, p.name, p.declaration, p.implementation or ""):
            h.update(text.encode() + b"\0")
        for c in p.children:
            h.update((c.name + c.declaration + (c.implementation or "")).encode() + b"\0")
    return h.hexdigest()


def _io_links_csv(project: str, iomap, symbols) -> str:
    """The I/O mapping as XAE names the PLC side of each link: the task's process image
    ('PlcTask Inputs^GVL.x', as the .tsproj <Link VarA=...> and XAE's "Export Variable
    Mapping" write it), its type, and the twin signal (what the terminal channel carries);
    docs/twincat-import.md: linking them in XAE."""
    rows = ["direction,plc_variable,type,twin_signal"]
    for direction, table, group in (("input", iomap.inputs, "PlcTask Inputs"),
                                    ("output", iomap.outputs, "PlcTask Outputs")):
        for symbol, signal in table.items():
            rows.append(f"{direction},{group}^{symbol},{symbols(symbol)},{signal}")
    return "\n".join(rows) + "\n"


def export_project(sources, folder, name: str = "RigPLC", programs: list[str] | None = None,
                   cycle_s: float = 0.001, iomap=None) -> list[Path]:
    """Write the sources as a TwinCAT 3 PLC project in ``folder``; returns the files written.
    ``programs``: those the task calls, in order (default: MAIN if there is one, else the
    first); ``iomap``: the I/O mapping (plc/iomap.py), written as NAME_io_links.csv beside
    the project."""
    if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]{0,63}", name):
        raise PLCCompileError(f"'{name}' is not a TwinCAT project name (letters, digits, _)")
    if not (cycle_s > 0 and round(cycle_s * 1e6) >= 1):
        raise PLCCompileError(f"the task's cycle time must be at least 1 us, not {cycle_s} s")
    parts: list[Part] = []
    paths = expand_sources(sources)
    for path in paths:
        if path.suffix.lower() != ".st":
            raise PLCCompileError("export reads .st sources (TwinCAT files are a project "
                                  "already)", str(path))
        parts.extend(_parts_of(path))
    seen: dict[str, str] = {}
    for p in parts:
        if p.name.lower() in seen:
            raise PLCCompileError(f"'{p.name}' is defined twice ({seen[p.name.lower()]} and "
                                  f"{p.source})")
        seen[p.name.lower()] = p.source
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise PLCCompileError("not a folder", str(folder))
    ids = _Ids(name, _digest(parts))
    files: dict[str, str] = {}
    for p in parts:
        if p.kind in ("program", "function_block", "function"):
            files[f"POUs\\{p.name}.TcPOU"] = _pou_xml(p, ids)
        elif p.kind == "gvl":
            files[f"GVLs\\{p.name}.TcGVL"] = _decl_xml("GVL", p, ids)
        elif p.kind == "dut":
            files[f"DUTs\\{p.name}.TcDUT"] = _decl_xml("DUT", p, ids)
    names = {p.name.lower(): p.name for p in parts if p.kind == "program"}
    if programs:
        missing = [q for q in programs if q.lower() not in names]
        if missing:
            raise PLCCompileError(f"the task calls '{missing[0]}', which is no PROGRAM of the "
                                  f"sources ({', '.join(names.values()) or 'none'})")
        progs = [names[q.lower()] for q in programs]
    else:
        progs = [names.get("main", next(iter(names.values()), None))]
    if progs != [None]:  # a library of blocks alone has no task
        files["PlcTask.TcTTO"] = _task_xml(progs, int(round(cycle_s * 1e6)), ids)
    files[f"{name}.plcproj"] = _plcproj_xml(name, [k for k in files if not k.endswith(".plcproj")],
                                            ids)
    if iomap is not None:
        from .runtime import PLC

        plc = PLC.from_files(paths, progs if progs != [None] else None)
        files[f"{name}_io_links.csv"] = _io_links_csv(name, iomap,
                                                      lambda sym: plc.symbol(sym).type)
    written = []
    for rel, text in files.items():
        out = folder / rel.replace("\\", "/")
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(text, encoding="utf-8", newline="\r\n")
        written.append(out)
    return written
