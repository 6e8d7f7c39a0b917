"""Issue 15 item 6 (the part done): TYPE declarations, multi-dimensional arrays, arrays of
structs and of function blocks, FUNCTIONs with VAR (blark 0.8 does not parse VAR_TEMP in a
FUNCTION)."""
import pytest

from rthmt_mj.plc.errors import PLCCompileError
from rthmt_mj.plc.runtime import PLC

TYPES = """TYPE ST_Axis :
STRUCT
    pos : LREAL;
    count : DINT := 3;
    flags : ARRAY[0..1] OF BOOL;
END_STRUCT
END_TYPE
TYPE E_State : (Idle := 0, Running := 5, Tripped) DINT;
END_TYPE
TYPE E_Plain : (Off, On);
END_TYPE
TYPE T_Counts : DINT; END_TYPE
TYPE T_Percent : INT (0..100); END_TYPE
"""

PROG = TYPES + """PROGRAM T
VAR
    a, b : ST_Axis;
    axes : ARRAY[1..2] OF ST_Axis;
    eSt : E_State := E_State.Running;
    p : E_Plain := On;
    c : T_Counts := 2147483647;
    pc : T_Percent := 50;
    m : ARRAY[0..2, 0..3] OF INT;
    tons : ARRAY[0..1] OF TON;
    n : INT;
    f : LREAL;
END_VAR
a.pos := 1.5;
a.flags[1] := TRUE;
axes[2].count := a.count + 1;
m[1, 2] := 7;
m[2][3] := m[1, 2] + 1;
IF eSt = E_State.Running THEN
    eSt := Tripped;
END_IF
c := c + 1;
tons[1](IN := TRUE, PT := T#2MS);
b := a;
a.pos := 2.5;
n := F_Sum3(1, 2, 3);
END_PROGRAM
FUNCTION F_Sum3 : INT
VAR_INPUT
    x, y, z : INT;
END_VAR
VAR
    acc : INT;
    k : INT;
END_VAR
acc := x + y;
k := z;
F_Sum3 := acc + k;
END_FUNCTION
"""


def test_types_arrays_and_structs(tmp_path):
    path = tmp_path / "t.st"
    path.write_text(PROG)
    plc = PLC.from_files([path], ["T"])
    for _ in range(3):
        plc.scan()
    assert not plc.stopped, plc.fault
    assert plc.read("T.a.pos") == 2.5 and plc.read("T.b.pos") == 1.5  # b := a copied
    assert plc.read("T.a.flags[1]") is True and plc.read("T.b.flags[1]") is True
    assert plc.read("T.axes[2].count") == 4 and plc.read("T.axes[1].count") == 3
    assert plc.read("T.m[1, 2]") == 7 and plc.read("T.m[2, 3]") == 8
    assert plc.read("T.eSt") == 6 and plc.read("T.p") == 1  # Tripped follows Running := 5
    assert plc.read("T.c") == 2147483647 + 3 - 2**32  # an ALIAS of DINT wraps as a DINT
    assert plc.read("T.tons[1].Q") is True and plc.read("T.tons[0].Q") is False
    assert plc.read("T.n") == 6


@pytest.mark.parametrize("body, needle", [
    ("E_State.Idle := 1;", "is an ENUM value and cannot be written"),
    ("a.nope := 1.0;", "'ST_Axis' has no member 'nope'"),
    ("n := E_State.Nope;", "ENUM 'E_State' has no value 'Nope'"),
    ("m[1] := 2;", "cannot assign an integer literal to ARRAY[0..3] OF INT"),
    ("m[1, 2, 3] := 2;", "more indices than dimensions"),
    ("m[3, 0] := 1;", None),
])
def test_type_errors_are_named(tmp_path, body, needle):
    path = tmp_path / "t.st"
    path.write_text(PROG.replace("n := F_Sum3(1, 2, 3);", body))
    if needle is None:  # a bound violation at run time: the PLC stops
        plc = PLC.from_files([path], ["T"])
        plc.scan()
        assert plc.stopped and "array bound violation: index 3 outside [0..2]" in str(plc.fault)
        return
    with pytest.raises(PLCCompileError) as info:
        PLC.from_files([path], ["T"])
    assert needle in str(info.value).split("\n")[0]


FB_METHOD = """FUNCTION_BLOCK FB_Gain
VAR_INPUT
    k : LREAL;
END_VAR
VAR_OUTPUT
    y : LREAL;
    calls : INT;
END_VAR
y := k * 2.0;
Bump();
END_FUNCTION_BLOCK

METHOD Scale : LREAL
VAR_INPUT
    f : LREAL;
END_VAR
VAR
    tmp : LREAL;
END_VAR
tmp := THIS^.k * f;
Scale := tmp;
END_METHOD

METHOD Bump : BOOL
calls := calls + 1;
Bump := TRUE;
END_METHOD
"""
MAIN_METHOD = """PROGRAM MAIN
VAR
    g : FB_Gain;
    rOut : LREAL;
END_VAR
g(k := 1.5);
rOut := g.Scale(2.0);
g.Bump();
END_PROGRAM
"""


def test_methods_of_function_blocks_in_st_and_in_tcpou(tmp_path):
    from rthmt_mj.plc.twincat_xml import export_project

    (tmp_path / "FB_Gain.st").write_text(FB_METHOD)
    (tmp_path / "MAIN.st").write_text(MAIN_METHOD)
    sources = [tmp_path / "FB_Gain.st", tmp_path / "MAIN.st"]
    export_project(sources, tmp_path / "proj")
    for src in (sources, [tmp_path / "proj" / "RigPLC.plcproj"]):
        plc = PLC.from_files(src, ["MAIN"])
        plc.scan()
        plc.scan()
        assert plc.read("MAIN.rOut") == 3.0 and plc.read("MAIN.g.y") == 3.0
        assert plc.read("MAIN.g.calls") == 4  # Bump from the body and from MAIN, each scan


def test_a_method_without_its_block_is_an_error(tmp_path):
    path = tmp_path / "m.st"
    path.write_text("METHOD Lost : BOOL\nLost := TRUE;\nEND_METHOD\n")
    with pytest.raises(PLCCompileError, match="METHOD Lost follows no FUNCTION_BLOCK"):
        PLC.from_files([path])


EXTENDS = """FUNCTION_BLOCK FB_Base
VAR_INPUT
    k : INT;
END_VAR
VAR_OUTPUT
    y : INT;
END_VAR
y := y + k;
END_FUNCTION_BLOCK

METHOD Twice : INT
Twice := 2 * k;
END_METHOD

FUNCTION_BLOCK FB_Child EXTENDS FB_Base
VAR_OUTPUT
    z : INT;
END_VAR
SUPER^();
z := Twice() + SUPER^.Twice();
END_FUNCTION_BLOCK

METHOD Twice : INT
Twice := 20 * k;
END_METHOD

PROGRAM MAIN
VAR
    c : FB_Child;
    b : FB_Base;
END_VAR
c(k := 1);
b(k := 3);
END_PROGRAM
"""


def test_extends_super_and_virtual_methods(tmp_path):
    path = tmp_path / "e.st"
    path.write_text(EXTENDS)
    plc = PLC.from_files([path], ["MAIN"])
    plc.scan()
    plc.scan()
    assert plc.read("MAIN.c.y") == 2  # the base's body through SUPER^(), each scan
    assert plc.read("MAIN.c.z") == 22  # the override (20) + the base's version (2)
    assert plc.read("MAIN.b.y") == 6 and plc.read("MAIN.c.k") == 1


REFS = """PROGRAM T
VAR
    x : INT;
    arr : ARRAY[0..2] OF INT;
    rRef : REFERENCE TO INT;
    p : POINTER TO INT;
    y : INT;
    ok, was_valid : BOOL;
END_VAR
was_valid := __ISVALIDREF(rRef);
rRef REF= x;
rRef := 5;
p := ADR(arr[1]);
p^ := 7;
y := p^ + rRef;
ok := __ISVALIDREF(rRef);
{extra}
END_PROGRAM
"""


def test_reference_to_and_safe_pointers(tmp_path):
    path = tmp_path / "r.st"
    path.write_text(REFS.format(extra=""))
    plc = PLC.from_files([path])
    plc.scan()
    assert (plc.read("T.x"), plc.read("T.arr[1]"), plc.read("T.y")) == (5, 7, 12)
    assert plc.read("T.ok") is True and plc.read("T.was_valid") is False


def test_a_null_pointer_stops_the_plc(tmp_path):
    path = tmp_path / "r.st"
    path.write_text("PROGRAM T\nVAR\n p : POINTER TO INT;\n y : INT;\nEND_VAR\ny := p^;\n"
                    "END_PROGRAM\n")
    plc = PLC.from_files([path])
    plc.scan()
    assert plc.stopped and str(plc.fault).startswith(f"{path}:6:")


@pytest.mark.parametrize("extra, needle", [
    ("p := p + 2;", "'+' needs numbers, not POINTER TO INT"),
    ("y := x^;", "'^' needs a POINTER, not INT"),
    ("p := ADR(5);", "ADR takes one variable"),
])
def test_pointer_misuse_is_refused(tmp_path, extra, needle):
    path = tmp_path / "r.st"
    path.write_text(REFS.format(extra=extra))
    with pytest.raises(PLCCompileError) as info:
        PLC.from_files([path])
    assert needle in str(info.value).split("\n")[0]


def test_a_byte_order_mark_is_read_as_windows_editors_write_it(tmp_path):
    """A UTF-8 BOM before PROGRAM (TwinCAT and Windows editors write one) is not part of the
    source: the program compiles and runs as without it (issue 36)."""
    from rthmt_mj.plc.runtime import PLC

    text = "PROGRAM MAIN\nVAR\n    x : INT;\nEND_VAR\nx := x + 1;\nEND_PROGRAM\n"
    plain, bom = tmp_path / "plain" / "MAIN.st", tmp_path / "bom" / "MAIN.st"
    for path, data in ((plain, text.encode()), (bom, b"\xef\xbb\xbf" + text.encode())):
        path.parent.mkdir()
        path.write_bytes(data)
    runs = []
    for path in (plain, bom):
        plc = PLC.from_files([path])
        for _ in range(3):
            plc.scan()
        runs.append(plc.read("MAIN.x"))
    assert runs == [3, 3]
