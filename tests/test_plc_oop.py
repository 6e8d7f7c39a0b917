"""Issue 15 item 6: PROPERTYs (GET/SET) and INTERFACEs with IMPLEMENTS, as TwinCAT runs them."""
import xml.etree.ElementTree as ET

import pytest

from rthmt_mj.plc.errors import PLCCompileError
from rthmt_mj.plc.runtime import PLC
from rthmt_mj.plc.twincat_xml import export_project

FB_PROP = """FUNCTION_BLOCK FB_Tank
VAR
    level_mm : INT;
    count : INT;
END_VAR
level_mm := level_mm + 1;
END_FUNCTION_BLOCK

PROPERTY Level.GET : INT
VAR
    half : INT;
END_VAR
half := level_mm / 2;
Level := half * 2 + 1;
END_PROPERTY

PROPERTY Level.SET : INT
level_mm := Level;
count := count + 1;
END_PROPERTY

PROPERTY Sets.GET : INT
Sets := THIS^.count;
END_PROPERTY
"""
MAIN_PROP = """PROGRAM MAIN
VAR
    t : FB_Tank;
    before : INT;
    after : INT;
    nSets : INT;
END_VAR
t.Level := 10;
before := t.Level;
t();
after := t.Level;
nSets := t.Sets;
END_PROGRAM
"""


def _files(tmp_path, **texts):
    out = []
    for name, text in texts.items():
        (tmp_path / f"{name}.st").write_text(text)
        out.append(tmp_path / f"{name}.st")
    return out


def _run(sources, scans=1, program="MAIN"):
    plc = PLC.from_files(sources, [program])
    for _ in range(scans):
        plc.scan()
    return plc


def test_property_get_and_set_run_their_bodies(tmp_path):
    plc = _run(_files(tmp_path, FB_Tank=FB_PROP, MAIN=MAIN_PROP), scans=2)
    # SET stores 10; GET computes (10/2)*2+1 = 11; the body adds 1: (11/2)*2+1 = 11
    assert plc.read("MAIN.before") == 11 and plc.read("MAIN.after") == 11
    assert plc.read("MAIN.nSets") == 2  # one SET a scan, read through THIS^ in a GET
    assert plc.read("MAIN.t.level_mm") == 11


def test_property_inside_its_block_and_inherited(tmp_path):
    fb = FB_PROP + """
FUNCTION_BLOCK FB_Big EXTENDS FB_Tank
VAR_OUTPUT
    seen : INT;
END_VAR
Level := 100;
seen := Level;
END_FUNCTION_BLOCK
"""
    main = """PROGRAM MAIN
VAR
    b : FB_Big;
    rLevel : INT;
END_VAR
b();
rLevel := b.Level;
END_PROGRAM
"""
    plc = _run(_files(tmp_path, FB=fb, MAIN=main))
    assert plc.read("MAIN.b.seen") == 101 and plc.read("MAIN.rLevel") == 101


def test_property_round_trip_through_a_twincat_project(tmp_path):
    sources = _files(tmp_path, FB_Tank=FB_PROP, MAIN=MAIN_PROP)
    export_project(sources, tmp_path / "proj")
    pou = ET.parse(tmp_path / "proj" / "POUs" / "FB_Tank.TcPOU").getroot().find("POU")
    props = {p.get("Name"): p for p in pou.findall("Property")}
    assert set(props) == {"Level", "Sets"}
    assert props["Level"].find("Declaration").text.strip() == "PROPERTY Level : INT"
    assert props["Level"].find("Get/Implementation/ST").text.startswith("half := level_mm / 2;")
    assert props["Level"].find("Set/Implementation/ST").text.startswith("level_mm := Level;")
    assert props["Sets"].find("Set") is None
    a = _run(sources, scans=3)
    b = _run([tmp_path / "proj" / "RigPLC.plcproj"], scans=3)
    for name in ("MAIN.before", "MAIN.after", "MAIN.nSets", "MAIN.t.level_mm"):
        assert a.read(name) == b.read(name)
    assert sorted(a.project.source.splitlines()) == sorted(b.project.source.splitlines())


@pytest.mark.parametrize("main_body, needle", [
    ("t.Sets := 3;", "PROPERTY 't.Sets' of FB_Tank has no SET"),
    ("before := t.Nope;", "'FB_Tank' has no member 'Nope'"),
    ("before := t.Level.x;", "selected from a value that has no members"),
    ("before := ADR(t.Level) <> 0;", "PROPERTY 't.Level' has no address"),
])
def test_property_misuse_is_refused(tmp_path, main_body, needle):
    main = MAIN_PROP.replace("t.Level := 10;", main_body)
    with pytest.raises(PLCCompileError) as info:
        PLC.from_files(_files(tmp_path, FB_Tank=FB_PROP, MAIN=main), ["MAIN"])
    first = str(info.value).split("\n")
    assert needle in first[0] and "MAIN.st:" in first[0]
    assert "^" in str(info.value)  # the caret under the column


def test_a_property_without_get_is_refused_on_read(tmp_path):
    fb = FB_PROP.replace("PROPERTY Sets.GET : INT\nSets := THIS^.count;\nEND_PROPERTY\n",
                         "PROPERTY Sets.SET : INT\ncount := Sets;\nEND_PROPERTY\n")
    with pytest.raises(PLCCompileError, match="PROPERTY 't.Sets' of FB_Tank has no GET"):
        PLC.from_files(_files(tmp_path, FB_Tank=fb, MAIN=MAIN_PROP), ["MAIN"])


@pytest.mark.parametrize("decl, needle", [
    ("PROPERTY Level : INT", "write its accessors as 'PROPERTY Level.GET : type'"),
    ("PROPERTY level_mm.GET : INT", "'level_mm' is a variable of FB_Tank already"),
    ("PROPERTY Sets.GET : INT", "PROPERTY Sets.GET is defined twice"),
])
def test_property_declaration_errors(tmp_path, decl, needle):
    fb = FB_PROP + f"\n{decl}\nlevel_mm := 1;\nEND_PROPERTY\n"
    with pytest.raises(PLCCompileError, match=needle):
        PLC.from_files(_files(tmp_path, FB_Tank=fb, MAIN=MAIN_PROP), ["MAIN"])


ITF = """INTERFACE I_Sensor
END_INTERFACE

METHOD Read : INT
VAR_INPUT
    k : INT;
END_VAR
END_METHOD

PROPERTY Ok.GET : BOOL
END_PROPERTY

FUNCTION_BLOCK FB_S IMPLEMENTS I_Sensor
VAR
    n : INT;
END_VAR
n := n + 1;
END_FUNCTION_BLOCK

METHOD Read : INT
VAR_INPUT
    k : INT;
END_VAR
Read := n * k;
END_METHOD

PROPERTY Ok.GET : BOOL
Ok := n > 1;
END_PROPERTY

FUNCTION_BLOCK FB_T IMPLEMENTS I_Sensor
END_FUNCTION_BLOCK

METHOD Read : INT
VAR_INPUT
    k : INT;
END_VAR
Read := -k;
END_METHOD

PROPERTY Ok.GET : BOOL
Ok := TRUE;
END_PROPERTY

FUNCTION_BLOCK FB_U EXTENDS FB_T
END_FUNCTION_BLOCK

METHOD Read : INT
VAR_INPUT
    k : INT;
END_VAR
Read := 100 + k;
END_METHOD
"""
MAIN_ITF = """PROGRAM MAIN
VAR
    sens : FB_S;
    t : FB_T;
    u : FB_U;
    itf : I_Sensor;
    r1 : INT;
    r2 : INT;
    r3 : INT;
    b1 : BOOL;
    b2 : BOOL;
END_VAR
sens();
itf := sens;
r1 := itf.Read(3);
b1 := itf.Ok;
itf := t;
r2 := itf.Read(3);
itf := u;
r3 := itf.Read(k := 3);
b2 := itf.Ok;
END_PROGRAM
"""


def test_an_interface_variable_calls_the_instance_it_holds(tmp_path):
    plc = _run(_files(tmp_path, ITF=ITF, MAIN=MAIN_ITF), scans=2)
    assert plc.read("MAIN.r1") == 6  # FB_S after 2 calls: n = 2, 2 * 3
    assert plc.read("MAIN.b1") is True
    assert plc.read("MAIN.r2") == -3  # FB_T's Read
    assert plc.read("MAIN.r3") == 103 and plc.read("MAIN.b2") is True  # FB_U overrides Read
    # the interface holds a reference, not a copy: a later call of sens shows through it
    main = MAIN_ITF.replace("b2 : BOOL;", "b2 : BOOL;\n    r4 : INT;").replace(
        "itf := t;", "sens();\nr4 := itf.Read(1);\nitf := t;")
    plc = _run(_files(tmp_path, ITF=ITF, MAIN=main))
    assert plc.read("MAIN.r4") == 2  # sens called twice in this scan (a copy would give 1)


@pytest.mark.parametrize("change, needle, where", [
    (("Read : INT\nVAR_INPUT\n    k : INT;\nEND_VAR\nRead := -k;",
      "Rd : INT\nVAR_INPUT\n    k : INT;\nEND_VAR\nRd := -k;"),
     "FUNCTION_BLOCK FB_T does not implement METHOD Read of INTERFACE I_Sensor", "ITF.st:31:32:"),
    (("PROPERTY Ok.GET : BOOL\nOk := TRUE;", "PROPERTY Okay.GET : BOOL\nOkay := TRUE;"),
     "FUNCTION_BLOCK FB_T does not implement PROPERTY Ok.GET of INTERFACE I_Sensor",
     "ITF.st:31:32:"),
    (("Read : INT\nVAR_INPUT\n    k : INT;\nEND_VAR\nRead := -k;",
      "Read : INT\nVAR_INPUT\n    k : LREAL;\nEND_VAR\nRead := 1;"),
     "METHOD Read of FUNCTION_BLOCK FB_T differs from its declaration in INTERFACE I_Sensor",
     "ITF.st:34:1:"),
    (("FB_T IMPLEMENTS I_Sensor", "FB_T IMPLEMENTS FB_S"),
     "FUNCTION_BLOCK FB_T implements 'FB_S', which is not an INTERFACE", "ITF.st:31:32:"),
])
def test_a_missing_or_different_implementation_is_a_compile_error(tmp_path, change, needle,
                                                                   where):
    itf = ITF.replace(*change)
    with pytest.raises(PLCCompileError) as info:
        PLC.from_files(_files(tmp_path, ITF=itf, MAIN=MAIN_ITF), ["MAIN"])
    text = str(info.value)
    assert needle in text.split("\n")[0] and where in text.split("\n")[0]
    assert "^" in text


@pytest.mark.parametrize("main_change, needle", [
    (("itf := sens;", "itf := 5;"), "cannot assign an integer literal to I_Sensor"),
    (("sens : FB_S;", "sens : TON;"), "cannot assign TON to I_Sensor"),
    (("r1 := itf.Read(3);", "r1 := itf.n;"), "'I_Sensor' has no member 'n'"),
])
def test_interface_misuse_is_refused(tmp_path, main_change, needle):
    main = MAIN_ITF.replace(*main_change)
    with pytest.raises(PLCCompileError) as info:
        PLC.from_files(_files(tmp_path, ITF=ITF, MAIN=main), ["MAIN"])
    assert needle in str(info.value).split("\n")[0] and "MAIN.st:" in str(info.value)


def test_a_null_interface_call_stops_the_plc(tmp_path):
    main = MAIN_ITF.replace("itf := sens;\n", "")
    plc = _run(_files(tmp_path, ITF=ITF, MAIN=main))
    assert plc.stopped


def test_an_interface_as_an_input_of_another_block(tmp_path):
    user = """FUNCTION_BLOCK FB_User
VAR_INPUT
    src : I_Sensor;
END_VAR
VAR_OUTPUT
    y : INT;
END_VAR
y := src.Read(2);
END_FUNCTION_BLOCK

PROGRAM P2
VAR
    sens : FB_S;
    u : FB_User;
    rOut : INT;
END_VAR
sens();
u(src := sens);
rOut := u.y;
END_PROGRAM
"""
    plc = _run(_files(tmp_path, ITF=ITF, USER=user), scans=3, program="P2")
    assert plc.read("P2.rOut") == 6  # n = 3 after three scans, times 2


def test_interface_comparisons_are_refused(tmp_path):
    main = MAIN_ITF.replace("b1 := itf.Ok;", "b1 := itf = 0;")
    with pytest.raises(PLCCompileError, match="cannot compare I_Sensor with an integer literal"):
        PLC.from_files(_files(tmp_path, ITF=ITF, MAIN=main), ["MAIN"])


FB_ACT = """FUNCTION_BLOCK FB_Count
VAR_OUTPUT
    n : INT;
END_VAR
Bump();
END_FUNCTION_BLOCK

ACTION Bump:
n := n + 1;
END_ACTION

ACTION Reset:
n := 0;
END_ACTION
"""
MAIN_ACT = """PROGRAM MAIN
VAR
    c : FB_Count;
    seen : INT;
END_VAR
c();
c.Bump();
seen := c.n;
IF c.n >= 5 THEN
    c.Reset();
END_IF
END_PROGRAM
"""


def test_actions_of_a_block_in_st_and_through_a_twincat_project(tmp_path):
    sources = _files(tmp_path, FB_Count=FB_ACT, MAIN=MAIN_ACT)
    export_project(sources, tmp_path / "proj")
    pou = ET.parse(tmp_path / "proj" / "POUs" / "FB_Count.TcPOU").getroot().find("POU")
    assert [a.get("Name") for a in pou.findall("Action")] == ["Bump", "Reset"]
    assert pou.find("Action/Implementation/ST").text.strip() == "n := n + 1;"
    for src in (sources, [tmp_path / "proj" / "RigPLC.plcproj"]):
        plc = PLC.from_files(src, ["MAIN"])
        seen = []
        for _ in range(4):
            plc.scan()
            seen.append(plc.read("MAIN.seen"))
        assert seen == [2, 4, 6, 2]  # two Bumps a scan (body and MAIN); Reset at 6


@pytest.mark.parametrize("extra, needle", [
    ("PROGRAM P\nEND_PROGRAM\nACTION A:\nEND_ACTION\n",
     "ACTION A belongs to PROGRAM P: only ACTIONs of function blocks are supported"),
    ("ACTION n:\nEND_ACTION\n", "ACTION n: 'n' is defined in FB_Count already"),
])
def test_action_refusals(tmp_path, extra, needle):
    with pytest.raises(PLCCompileError, match=needle):
        PLC.from_files(_files(tmp_path, FB_Count=FB_ACT + extra, MAIN=MAIN_ACT), ["MAIN"])
