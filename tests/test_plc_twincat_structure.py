"""Issue 35 item 5: every file `rthmt plc export` writes for the shipped rigs and concepts
against a description of what real XAE files carry (tests/reference/twincat_xae_structure.toml,
read from public projects, each item cited there), blark parsing every exported ST file, and
the round trip: the exported project compiles to the program the .st sources compile to, and
an export again is the same bytes.

How each check could fail on a wrong export: a missing element or attribute of the
description, an Id that is not a GUID or is shared with another project, a Property whose
Declaration holds `Name.GET` or whose pragma went to its Get, a task that leaves out a program
the package runs, a file blark cannot parse, or an export whose compiled program differs."""
import re
import tomllib
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from rthmt_mj.plc.runtime import PLC
from rthmt_mj.plc.twincat_xml import export_project

REFERENCE = tomllib.loads((Path(__file__).parent / "reference" /
                           "twincat_xae_structure.toml").read_text())
GUID = re.compile(REFERENCE["guid"]["pattern"])
KINDS = {".TcTTO": "TcTTO", ".plcproj": "plcproj", ".TcPOU": "TcPOU", ".TcGVL": "TcGVL",
         ".TcDUT": "TcDUT"}
MSBUILD = "{http://schemas.microsoft.com/developer/msbuild/2003}"


def _packages():
    from rthmt_mj.rig.concept_package import with_actuation
    from rthmt_mj.rig.package import find_package, load_package

    def pkg(name):
        return load_package(find_package(name, Path.cwd(), "--rig", key="--rig"))
    out = {n: pkg(n) for n in ("dry", "2dof", "hull", "force", "cable")}
    for concept in ("force", "cable"):
        out[f"2dof+{concept}"] = with_actuation(pkg("2dof"), concept)
    return out


PACKAGES = _packages()


def _find(root, path: str, ns: str):
    return root.findall("/".join(ns + p for p in path.split("/")))


def structure_problems(path: Path) -> list[str]:
    """What ``path`` lacks of the description of its kind (empty: it matches)."""
    desc = REFERENCE[KINDS[path.suffix]]
    root = ET.parse(path).getroot()
    ns = MSBUILD if path.suffix == ".plcproj" else ""
    out = []
    if root.tag != desc["root"]:
        out.append(f"root element {root.tag}, not {desc['root']}")
    for attr in desc.get("root_attributes", ()):
        if root.get(attr) is None:
            out.append(f"root without {attr}")
    if "version" in desc and root.get("Version") != desc["version"]:
        out.append(f"Version {root.get('Version')}")
    for el in desc["element"]:
        found = _find(root, el["path"], ns)
        if not found and not el.get("optional"):
            out.append(f"no {el['path']}")
        for node in found:
            for attr in el.get("attributes", ()):
                if not node.get(attr):
                    out.append(f"{el['path']} without {attr}")
            if el.get("guid") and not (node.text and GUID.fullmatch(node.text)):
                out.append(f"{el['path']} is not a GUID: {node.text!r}")
            if "Id" in el.get("attributes", ()) and not GUID.fullmatch(node.get("Id") or ""):
                out.append(f"{el['path']} Id {node.get('Id')!r} is not a GUID")
            if "text" in el and not re.fullmatch(el["text"], (node.text or "").strip()):
                out.append(f"{el['path']} text {node.text!r}")
            for child in el.get("children", ()):
                if node.find(ns + child) is None:
                    out.append(f"{el['path']} without {child}")
            for child in el.get("guid_children", ()):
                c = node.find(ns + child)
                if c is None or not GUID.fullmatch(c.text or ""):
                    out.append(f"{el['path']}/{child} is not a GUID")
            if "declaration" in el:
                text = node.find("Declaration").text or ""
                if not re.search(el["declaration"], text) or \
                        re.search(r"(?i)PROPERTY\s+\S+\.(GET|SET)\b", text):
                    out.append(f"{el['path']} Declaration {text!r}")
    return out


def _ids(folder: Path) -> set[str]:
    out = set()
    for f in folder.rglob("*"):
        if f.suffix in KINDS:
            out |= set(GUID.findall(f.read_text(encoding="utf-8")))
    return out


@pytest.fixture(scope="module")
def exports(tmp_path_factory):
    out = {}
    for label, pkg in PACKAGES.items():
        folder = tmp_path_factory.mktemp(label.replace("+", "_"))
        from rthmt_mj.loop.plc_setup import package_iomap

        written = export_project([pkg.plc_sources, *pkg.extra_sources], folder,
                                 programs=list(pkg.plc_tasks), iomap=package_iomap(pkg))
        out[label] = (pkg, folder, written)
    return out


@pytest.mark.parametrize("label", sorted(PACKAGES))
def test_every_exported_file_has_what_xae_files_carry(exports, label):
    _, folder, written = exports[label]
    checked = [p for p in written if p.suffix in KINDS]
    assert {p.suffix for p in checked} >= {".TcTTO", ".plcproj", ".TcPOU", ".TcGVL"}
    problems = {p.name: structure_problems(p) for p in checked}
    assert all(not v for v in problems.values()), {k: v for k, v in problems.items() if v}


@pytest.mark.parametrize("label", sorted(PACKAGES))
def test_blark_parses_every_exported_st_file(exports, label):
    from blark.parse import parse

    _, _, written = exports[label]
    for path in written:
        if path.suffix in (".TcPOU", ".TcGVL", ".TcDUT"):
            results = list(parse(str(path)))
            assert results and all(r.exception is None for r in results), path.name


@pytest.mark.parametrize("label", sorted(PACKAGES))
def test_the_task_calls_every_program_the_package_runs(exports, label):
    pkg, folder, _ = exports[label]
    task = ET.parse(folder / "PlcTask.TcTTO").getroot().find("Task")
    assert [c.find("Name").text for c in task.findall("PouCall")] == list(pkg.plc_tasks)


@pytest.mark.parametrize("label", sorted(PACKAGES))
def test_the_export_round_trips(exports, label, tmp_path):
    """The exported project compiles to the same program as the sources; exported again it
    is the same bytes, file by file."""
    pkg, folder, written = exports[label]
    sources = [pkg.plc_sources, *pkg.extra_sources]
    from_st = PLC.from_files(sources, list(pkg.plc_tasks))
    from_xae = PLC.from_files([folder / "RigPLC.plcproj"], list(pkg.plc_tasks))
    assert from_st.project.source == from_xae.project.source
    again = export_project(sources, tmp_path, programs=list(pkg.plc_tasks))
    for path in again:
        assert path.read_bytes() == (folder / path.relative_to(tmp_path)).read_bytes(), path


def test_two_projects_share_no_id(exports):
    """The issue's finding: Ids from names alone made every project's ProjectGuid, MAIN's and
    GVL's Ids the same."""
    dry, two = _ids(exports["dry"][1]), _ids(exports["2dof"][1])
    force = _ids(exports["force"][1])
    assert dry and not dry & two and not dry & force
    for label in ("dry", "2dof"):  # and unique inside one project
        folder = exports[label][1]
        found = []
        for f in folder.rglob("*"):
            if f.suffix in KINDS:
                found += GUID.findall(f.read_text(encoding="utf-8"))
        assert len(found) == len(set(found)), label


def test_the_io_links_name_every_mapped_variable(exports):
    """NAME_io_links.csv: each I/O map entry as the task's process image names it."""
    from rthmt_mj.loop.plc_setup import package_iomap

    pkg, folder, _ = exports["force"]
    rows = (folder / "RigPLC_io_links.csv").read_text().splitlines()
    assert rows[0] == "direction,plc_variable,type,twin_signal"
    iomap = package_iomap(pkg)
    expected = {f"input,PlcTask Inputs^{s}" for s in iomap.inputs} | \
        {f"output,PlcTask Outputs^{s}" for s in iomap.outputs}
    assert {",".join(r.split(",")[:2]) for r in rows[1:]} == expected
    assert "input,PlcTask Inputs^GVL.diPosActualValue2,DINT,diPosActualValue2" in rows


PROPERTY_FB = """FUNCTION_BLOCK FB_P
VAR
    _x : LREAL;
END_VAR
_x := _x + 1.0;
END_FUNCTION_BLOCK

// the value, doubled
{attribute 'monitoring' := 'call'}
PROPERTY Value.GET : LREAL
VAR
END_VAR
Value := 2.0 * _x;
END_PROPERTY

(* sets it *)
PROPERTY Value.SET : LREAL
_x := Value;
END_PROPERTY
"""


def test_a_property_with_a_pragma_and_comments_round_trips(tmp_path):
    """The issue's finding: with a comment or pragma in front, `PROPERTY X.GET : T` went into
    the Get's Declaration, where the loader and blark failed."""
    (tmp_path / "FB_P.st").write_text(PROPERTY_FB)
    (tmp_path / "MAIN.st").write_text("PROGRAM MAIN\nVAR\n p : FB_P;\n y : LREAL;\nEND_VAR\n"
                                      "p();\nIF p.Value > 3.0 THEN p.Value := 0.0; END_IF\n"
                                      "y := p.Value;\nEND_PROGRAM\n")
    st = sorted(tmp_path.glob("*.st"))
    export_project(st, tmp_path / "out")
    pou = tmp_path / "out" / "POUs" / "FB_P.TcPOU"
    assert structure_problems(pou) == []
    prop = ET.parse(pou).getroot().find("POU/Property")
    assert prop.find("Declaration").text == ("// the value, doubled\n"
                                             "{attribute 'monitoring' := 'call'}\n"
                                             "PROPERTY Value : LREAL\n")
    assert prop.find("Get/Declaration").text == "VAR\nEND_VAR\n"
    assert prop.find("Set/Declaration").text == "(* sets it *)\n"
    a, b = PLC.from_files(st), PLC.from_files([tmp_path / "out"])
    values = []
    for _ in range(5):
        a.scan()
        b.scan()
        values.append((a.read("MAIN.y"), b.read("MAIN.y")))
    # by hand: _x counts 1, 2 -> Value 2, 4; at 4 (> 3) the SET writes _x := 0, Value reads 0
    assert values == [(2.0, 2.0), (0.0, 0.0), (2.0, 2.0), (0.0, 0.0), (2.0, 2.0)]
