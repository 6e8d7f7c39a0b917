"""Issue 15 item 3: TwinCAT's file formats; export -> load scans bit for bit the same."""
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from rthmt_mj.plc.errors import PLCCompileError
from rthmt_mj.plc.iomap import load_iomap
from rthmt_mj.plc.runtime import PLC
from rthmt_mj.plc.twincat_xml import export_project

RIGS_DIR = Path(__file__).resolve().parents[1] / "rthmt_mj" / "rigs"
RIGS = {"1dof": RIGS_DIR / "dry" / "plc", "2dof": RIGS_DIR / "2dof" / "plc"}
SWITCHES = {"1dof": ("GVL.startRHTMT", "GVL.runRHTMT", "EnvironmentalForcing.TurnOnWaves"),
            "2dof": ("GVL.bDrivesOn", "GVL.startRTHMT", "GVL.runRTHMT")}
# the actuation concepts' programs on each rig's PLC (rthmt_mj/rigs/concepts/*/concept*.toml):
# (rig, concept data file); fewer scans than the rigs' own (the suite's time)
CONCEPTS = {"1dof_force": ("1dof", "force/concept"), "1dof_cable": ("1dof", "cable/concept"),
            "2dof_force": ("2dof", "force/concept_2dof"),
            "2dof_cable": ("2dof", "cable/concept_2dof")}


def _bits(v):
    """A value as its exact bits: floats in hex, lists and block instances member by member."""
    if isinstance(v, float):
        return v.hex()
    if isinstance(v, list):
        return [_bits(x) for x in v]
    slots = getattr(type(v), "__slots__", None)
    if slots is not None and not isinstance(v, (bool, int, str)):
        return {s: _bits(getattr(v, s)) for s in slots}
    return repr(v)


def _drive(plc: PLC, cycles: int) -> list:
    """The same inputs every run; every output of every scan, and all PLC state at the end."""
    rows = []
    for k in range(cycles):
        plc.write_inputs({name: (k * 37 + 11 * i) % 4000 - 2000
                          for i, name in enumerate(plc.iomap.inputs.values())})
        out = plc.scan()
        rows.append(_bits(list(out.values())))
    return rows


def _state(plc: PLC) -> dict:
    comp = plc.project.compiler
    out = {}
    for name, pou in comp.pous.items():
        if pou.kind == "program":
            prog = plc.project.program(name)
            out.update({f"{name}.{v}": _bits(getattr(prog, f"v_{v}")) for v in pou.vars})
    out.update({f"G.{v}": _bits(getattr(plc.project.globals, f"v_{v}")) for v in comp.globals})
    return out


def _concept(name):
    """(rig, its sources with the concept's, the concept's I/O map, the tasks)."""
    import tomllib

    rig, data = CONCEPTS[name]
    path = RIGS_DIR / "concepts" / f"{data}.toml"
    t = tomllib.loads(path.read_text())
    files = sorted([*RIGS[rig].glob("*.st"), *((path.parent / f).resolve() for f in t["sources"])],
                   key=lambda p: p.name)  # one folder's order, as the exported project's
    return rig, files, path.parent / t["io_map"], ["MAIN", *t["tasks"]]


@pytest.mark.parametrize("rig", sorted(RIGS) + sorted(CONCEPTS))
def test_rig_programs_export_and_load_back_identically(tmp_path, rig):
    cycles, tasks = 3000, ["MAIN"]
    if rig in CONCEPTS:
        rig, files, io_map, tasks = _concept(rig)
        cycles = 300
    else:
        files = sorted(RIGS[rig].glob("*.st"))
        io_map = RIGS[rig] / "rig_io.toml"
    written = export_project(files, tmp_path / "proj", name="RigPLC")
    names = {p.name for p in written}
    assert "RigPLC.plcproj" in names and "PlcTask.TcTTO" in names
    assert {f"{p.stem}.TcPOU" for p in files if p.stem != "GVL"} <= names
    for path in written:  # well-formed XML, TwinCAT's root element
        root = ET.parse(path).getroot()
        assert root.tag in ("TcPlcObject", "{http://schemas.microsoft.com/developer/msbuild/"
                            "2003}Project")
    iomap = load_iomap(io_map)
    runs = {}
    for label, sources in (("st", files), ("plcproj", [tmp_path / "proj" / "RigPLC.plcproj"]),
                           ("folder", [tmp_path / "proj"])):
        plc = PLC.from_files(sources, tasks, iomap=iomap)
        for name in SWITCHES[rig]:
            plc.write(name, True)
        runs[label] = (_drive(plc, cycles), _state(plc), plc.project.source)
    assert runs["st"][2] == runs["plcproj"][2] == runs["folder"][2]  # the same program
    assert runs["st"][0] == runs["plcproj"][0] == runs["folder"][0]  # every scan's outputs
    assert runs["st"][1] == runs["plcproj"][1] == runs["folder"][1]  # all state at the end


FB_WITH_METHOD = """FUNCTION_BLOCK FB_Gain
VAR_INPUT
    k : LREAL;
END_VAR
VAR_OUTPUT
    y : LREAL;
END_VAR
y := k * 2.0;
END_FUNCTION_BLOCK

METHOD Reset : BOOL
VAR_INPUT
    hard : BOOL;
END_VAR
Reset := hard;
END_METHOD
"""
GVL_Q = """// the rig's switches
{attribute 'qualified_only'}
VAR_GLOBAL
    bOn : BOOL;
END_VAR
"""


def test_twincat_layout_of_the_exported_files(tmp_path):
    (tmp_path / "FB_Gain.st").write_text(FB_WITH_METHOD)
    (tmp_path / "GVL_Rig.st").write_text(GVL_Q)
    (tmp_path / "MAIN.st").write_text("PROGRAM MAIN\nVAR\n g : FB_Gain;\nEND_VAR\n"
                                      "g(k := 1.5);\nGVL_Rig.bOn := g.y > 2.0;\nEND_PROGRAM\n")
    export_project(sorted(tmp_path.glob("*.st")), tmp_path / "out")
    pou = ET.parse(tmp_path / "out" / "POUs" / "FB_Gain.TcPOU").getroot().find("POU")
    assert pou.get("Name") == "FB_Gain"
    assert pou.find("Declaration").text.startswith("FUNCTION_BLOCK FB_Gain\nVAR_INPUT")
    assert pou.find("Implementation/ST").text == "y := k * 2.0;\n"
    method = pou.find("Method")
    assert method.get("Name") == "Reset"
    assert method.find("Declaration").text.startswith("METHOD Reset : BOOL")
    assert method.find("Implementation/ST").text == "Reset := hard;\n"
    gvl = ET.parse(tmp_path / "out" / "GVLs" / "GVL_Rig.TcGVL").getroot().find("GVL")
    assert "{attribute 'qualified_only'}\nVAR_GLOBAL" in gvl.find("Declaration").text
    task = ET.parse(tmp_path / "out" / "PlcTask.TcTTO").getroot().find("Task")
    assert task.find("CycleTime").text == "1000" and task.find("PouCall/Name").text == "MAIN"
    ns = "{http://schemas.microsoft.com/developer/msbuild/2003}"
    proj = ET.parse(tmp_path / "out" / "RigPLC.plcproj").getroot()
    listed = {c.get("Include") for c in proj.iter(f"{ns}Compile")}
    assert listed == {"POUs\\FB_Gain.TcPOU", "POUs\\MAIN.TcPOU", "GVLs\\GVL_Rig.TcGVL",
                      "PlcTask.TcTTO"}
    again = tmp_path / "again"
    export_project(sorted(tmp_path.glob("*.st")), again)
    assert (again / "POUs" / "MAIN.TcPOU").read_bytes() == \
        (tmp_path / "out" / "POUs" / "MAIN.TcPOU").read_bytes()  # reproducible ids


def test_qualified_only_survives_the_round_trip(tmp_path):
    (tmp_path / "GVL_Rig.st").write_text(GVL_Q)
    (tmp_path / "MAIN.st").write_text("PROGRAM MAIN\nbOn := TRUE;\nEND_PROGRAM\n")
    export_project([tmp_path / "GVL_Rig.st"], tmp_path / "out")
    with pytest.raises(PLCCompileError, match="qualified_only"):
        PLC.from_files([tmp_path / "out" / "GVLs" / "GVL_Rig.TcGVL", tmp_path / "MAIN.st"])


def test_plc_export_command(tmp_path):
    src = tmp_path / "MAIN.st"
    src.write_text("PROGRAM MAIN\nVAR\n n : INT;\nEND_VAR\nn := n + 1;\nEND_PROGRAM\n")
    cli = [sys.executable, "-m", "rthmt_mj.cli", "plc"]
    proc = subprocess.run([*cli, "export", str(src), "--to", str(tmp_path / "p")],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "p" / "POUs" / "MAIN.TcPOU").is_file()
    proc = subprocess.run([*cli, "run", str(tmp_path / "p" / "RigPLC.plcproj"), "--cycles", "3",
                           "--watch", "MAIN.n"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0 and "MAIN.n = 3" in proc.stdout, proc.stderr
    proc = subprocess.run([*cli, "export", str(tmp_path / "nope.st"), "--to", str(tmp_path / "q")],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and "nope.st: file not found" in proc.stderr
    assert "Traceback" not in proc.stderr and not (tmp_path / "q").exists()


def test_a_broken_plcproj_is_a_clear_error(tmp_path):
    bad = tmp_path / "x.plcproj"
    bad.write_text("<Project><ItemGroup><Compile Include=\"POUs\\MAIN.TcPOU\"/></ItemGroup>"
                   "</Project>")
    with pytest.raises(PLCCompileError, match="lists 'POUs.MAIN.TcPOU', which is not there"):
        PLC.from_files([bad])
    bad.write_text("<Project")
    with pytest.raises(PLCCompileError, match="cannot read the PLC project"):
        PLC.from_files([bad])


def test_type_declarations_go_to_tcdut_and_back(tmp_path):
    from tests.test_plc_language import PROG

    src = tmp_path / "t.st"
    src.write_text(PROG)
    written = export_project([src], tmp_path / "out")
    assert {"ST_Axis.TcDUT", "E_State.TcDUT", "T_Counts.TcDUT"} <= {p.name for p in written}
    dut = ET.parse(tmp_path / "out" / "DUTs" / "ST_Axis.TcDUT").getroot().find("DUT")
    assert dut.find("Declaration").text.startswith("TYPE ST_Axis :\nSTRUCT")
    a = PLC.from_files([src], ["T"])
    b = PLC.from_files([tmp_path / "out"], ["T"])
    for plc in (a, b):
        for _ in range(3):
            plc.scan()
    # (the POUs come in another order from the folder, so the generated module differs in
    # order only; what it computes is compared)
    assert sorted(a.project.source.splitlines()) == sorted(b.project.source.splitlines())
    assert _bits(a.read("T.axes[2].count")) == _bits(b.read("T.axes[2].count"))
    assert _state(a) == _state(b)


def test_the_hybrid_loop_runs_a_twincat_project_identically(tmp_path):
    """rthmt.plc_sources: the loop with the exported project records what it records with
    the rig's .st files, bit for bit."""
    import numpy as np

    from tests.rthmt_helpers import hybrid

    export_project(sorted(RIGS["1dof"].glob("*.st")), tmp_path / "proj")
    r1, d1, _ = hybrid({"duration_s": 1.5,
                        "rthmt": {"plc_sources": str(tmp_path / "proj" / "RigPLC.plcproj")}})
    r2, d2, _ = hybrid({"duration_s": 1.5})
    assert r1.outcome == r2.outcome and len(r1.rows) == len(r2.rows) > 1000
    for key in d2:
        assert np.array_equal(d1[key], d2[key], equal_nan=True), key
