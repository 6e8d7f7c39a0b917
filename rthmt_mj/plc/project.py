"""What the PLC twin accepts as its sources: .st files, TwinCAT's .TcPOU/.TcGVL/.TcDUT files,
a TwinCAT PLC project (.plcproj: the files its <Compile Include=...> items name) or a folder
of any of these (searched recursively, in name order)."""
from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from .errors import PLCCompileError

SOURCE_SUFFIXES = (".st", ".tcpou", ".tcgvl", ".tcdut")


def _plcproj_items(path: Path) -> list[Path]:
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError, UnicodeDecodeError) as exc:
        raise PLCCompileError(f"cannot read the PLC project: {exc}", str(path)) from None
    out = []
    for el in root.iter():
        if el.tag.split("}")[-1] == "Compile" and el.get("Include"):
            rel = el.get("Include").replace("\\", "/")
            if Path(rel).suffix.lower() in SOURCE_SUFFIXES:
                item = path.parent / rel
                if not item.is_file():
                    raise PLCCompileError(f"the project lists '{el.get('Include')}', which is "
                                          "not there", str(path))
                out.append(item)
    if not out:
        raise PLCCompileError("the PLC project lists no .TcPOU, .TcGVL or .TcDUT file",
                              str(path))
    return out


def expand_sources(paths) -> list[Path]:
    out: list[Path] = []
    for p in paths:
        p = Path(p)
        if p.is_dir():
            found = sorted(f for f in p.rglob("*") if f.is_file()
                           and f.suffix.lower() in SOURCE_SUFFIXES)
            if not found:
                projects = sorted(p.glob("*.plcproj"))
                if projects:
                    out.extend(_plcproj_items(projects[0]))
                    continue
                raise PLCCompileError("no .st, .TcPOU, .TcGVL or .TcDUT file in the folder",
                                      str(p))
            out.extend(found)
        elif p.suffix.lower() == ".plcproj":
            if not p.is_file():
                raise PLCCompileError("file not found", str(p))
            out.extend(_plcproj_items(p))
        else:
            out.append(p)
    return out
