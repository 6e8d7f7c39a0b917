"""TwinCAT 3's file formats: write ST sources as a TwinCAT PLC project.

``export_project(sources, folder)`` writes, as TwinCAT 3 (XAE, 3.1.4024) stores them:
    POUs/NAME.TcPOU   <TcPlcObject><POU Name=..><Declaration> CDATA, <Implementation><ST>
                      CDATA; a function block's METHODs and PROPERTYs as child elements
    GVLs/NAME.TcGVL   <GVL Name=..><Declaration> CDATA (pragmas such as
                      {attribute 'qualified_only'} kept in front of VAR_GLOBAL)
    DUTs/NAME.TcDUT   <DUT Name=..><Declaration> CDATA (TYPE ... END_TYPE)
    PlcTask.TcTTO     the task: cycle time and the PROGRAM it calls
    NAME.plcproj      the MSBuild project listing them (<Compile Include=...>) with the
                      standard library placeholders (Tc2_Standard, Tc2_System, Tc3_Module)
The ST text is copied verbatim, split where TwinCAT splits it: the declaration part (header
and VAR blocks, with the comments before them) and the implementation (the statements, without
the END_PROGRAM / END_FUNCTION_BLOCK / END_FUNCTION line, which TwinCAT does not store).
Ids are name-based UUIDs, so an export of the same sources is the same bytes.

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


def _guid(*parts: str) -> str:
    return "{" + str(uuid.uuid5(_NS, "/".join(parts))) + "}"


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


def _pou_xml(part: Part) -> str:
    rows = ['<?xml version="1.0" encoding="utf-8"?>',
            f'<TcPlcObject Version="1.1.0.1" ProductVersion="{PRODUCT_VERSION}">',
            f'  <POU Name={quoteattr(part.name)} Id="{_guid("pou", part.name)}" '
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
                     f'Id="{_guid("Action", part.name, child.name)}">',
                     "      <Implementation>",
                     f"        <ST>{_cdata(child.implementation or '')}</ST>",
                     "      </Implementation>",
                     "    </Action>"]
            continue
        rows += [f'    <Method Name={quoteattr(child.name)} '
                 f'Id="{_guid("Method", part.name, child.name)}">',
                 f"      <Declaration>{_cdata(child.declaration)}</Declaration>",
                 "      <Implementation>",
                 f"        <ST>{_cdata(child.implementation or '')}</ST>",
                 "      </Implementation>",
                 "    </Method>"]
    for name, accessors in props.items():
        rows += _property_xml(part.name, name, accessors)
    rows += ["  </POU>", "</TcPlcObject>", ""]
    return "\n".join(rows)


def _property_xml(fb: str, name: str, accessors: list[Part]) -> list[str]:
    """A PROPERTY as TwinCAT stores it: its header `PROPERTY Name : type` as the Declaration,
    then a <Get> and/or <Set> with their own variable blocks and implementation."""
    first, _, _ = accessors[0].declaration.partition("\n")
    header = re.sub(r"(?i)(PROPERTY\s+(?:\w+\s+)?\w+)\.(GET|SET)\b", r"\1", first.strip())
    rows = [f'    <Property Name={quoteattr(name)} Id="{_guid("Property", fb, name)}">',
            f"      <Declaration>{_cdata(header + chr(10))}</Declaration>"]
    for acc in accessors:
        tag = acc.name.split(".")[-1].capitalize()
        rest = acc.declaration.partition("\n")[2]
        rows += [f'      <{tag} Name="{tag}" Id="{_guid(tag, fb, name)}">',
                 f"        <Declaration>{_cdata(rest)}</Declaration>",
                 "        <Implementation>",
                 f"          <ST>{_cdata(acc.implementation or '')}</ST>",
                 "        </Implementation>",
                 f"      </{tag}>"]
    return rows + ["    </Property>"]


def _decl_xml(tag: str, part: Part) -> str:
    return "\n".join([
        '<?xml version="1.0" encoding="utf-8"?>',
        f'<TcPlcObject Version="1.1.0.1" ProductVersion="{PRODUCT_VERSION}">',
        f'  <{tag} Name={quoteattr(part.name)} Id="{_guid(tag, part.name)}">',
        f"    <Declaration>{_cdata(part.declaration)}</Declaration>",
        f"  </{tag}>", "</TcPlcObject>", ""])


def _task_xml(programs: list[str], cycle_us: int) -> str:
    calls = "\n".join(f"    <PouCall>\n      <Name>{p}</Name>\n    </PouCall>" for p in programs)
    return "\n".join([
        '<?xml version="1.0" encoding="utf-8"?>',
        f'<TcPlcObject Version="1.1.0.1" ProductVersion="{PRODUCT_VERSION}">',
        f'  <Task Name="PlcTask" Id="{_guid("task", "PlcTask")}">',
        "    <!--CycleTime in micro seconds.-->",
        f"    <CycleTime>{cycle_us}</CycleTime>",
        "    <!--Priority 0..31-->",
        "    <Priority>20</Priority>",
        calls, "  </Task>", "</TcPlcObject>", ""])


_LIBRARIES = ("Tc2_Standard", "Tc2_System", "Tc3_Module")


def _plcproj_xml(name: str, items: list[str]) -> str:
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
        f"    <ProjectGuid>{_guid('project', name)}</ProjectGuid>",
        "    <SubObjectsSortedByName>True</SubObjectsSortedByName>",
        "    <DownloadApplicationInfo>true</DownloadApplicationInfo>",
        "    <WriteProductVersion>true</WriteProductVersion>",
        "    <GenerateTpy>false</GenerateTpy>",
        f"    <Name>{name}</Name>",
        f"    <ProgramVersion>{PRODUCT_VERSION}</ProgramVersion>",
        f"    <Application>{_guid('application', name)}</Application>",
        f"    <TypeSystem>{_guid('typesystem', name)}</TypeSystem>",
        "  </PropertyGroup>",
        "  <ItemGroup>", compile_items, "  </ItemGroup>",
        "  <ItemGroup>",
        *[f'    <Folder Include="{f}" />' for f in folders],
        "  </ItemGroup>",
        "  <ItemGroup>", libs, "  </ItemGroup>",
        "</Project>", ""])


def export_project(sources, folder, name: str = "RigPLC", programs: list[str] | None = None,
                   cycle_s: float = 0.001) -> list[Path]:
    """Write the sources as a TwinCAT 3 PLC project in ``folder``; returns the files written.
    ``programs``: those the task calls (default: MAIN if there is one, else the first)."""
    if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]{0,63}", name):
        raise PLCCompileError(f"'{name}' is not a TwinCAT project name (letters, digits, _)")
    parts: list[Part] = []
    for path in expand_sources(sources):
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
    files: dict[str, str] = {}
    for p in parts:
        if p.kind in ("program", "function_block", "function"):
            files[f"POUs\\{p.name}.TcPOU"] = _pou_xml(p)
        elif p.kind == "gvl":
            files[f"GVLs\\{p.name}.TcGVL"] = _decl_xml("GVL", p)
        elif p.kind == "dut":
            files[f"DUTs\\{p.name}.TcDUT"] = _decl_xml("DUT", p)
    progs = programs or [next((p.name for p in parts if p.kind == "program"
                               and p.name.upper() == "MAIN"),
                              next((p.name for p in parts if p.kind == "program"), None))]
    if progs != [None]:  # a library of blocks alone has no task
        files["PlcTask.TcTTO"] = _task_xml(progs, int(round(cycle_s * 1e6)))
    files[f"{name}.plcproj"] = _plcproj_xml(name, [k for k in files if not k.endswith(".plcproj")])
    written = []
    for rel, text in files.items():
        out = folder / rel.replace("\\", "/")
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(text, encoding="utf-8", newline="\r\n")
        written.append(out)
    return written
