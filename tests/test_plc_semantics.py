"""IEC 61131-3 / TwinCAT semantics of the compiled Structured Text."""
import struct

import pytest

from rthmt_mj.plc.errors import PLCCompileError
from rthmt_mj.plc.runtime import PLC
from tests.plc_helpers import plc_from, run


@pytest.mark.parametrize("typ, start, step, expected", [
    ("UINT", 65535, 1, 0), ("UINT", 0, -1, 65535),
    ("INT", 32767, 1, -32768), ("INT", -32768, -1, 32767),
    ("DINT", 2**31 - 1, 1, -2**31), ("UDINT", 2**32 - 1, 1, 0),
    ("SINT", 127, 1, -128), ("USINT", 255, 1, 0), ("BYTE", 255, 1, 0),
    ("LINT", 2**63 - 1, 1, -2**63), ("ULINT", 0, -1, 2**64 - 1),
])
def test_integer_overflow_wraps(tmp_path, typ, start, step, expected):
    plc = run(plc_from(tmp_path, f"v := v + {step};", f"v : {typ} := {start};"))
    assert plc.read("T.v") == expected


def test_real_is_single_precision_and_lreal_double(tmp_path):
    plc = run(plc_from(tmp_path, "fR := 1.0 / 3.0; l := 1.0 / 3.0; big := 16777216.0 + 1.0;",
                       "fR : REAL; l : LREAL; big : REAL;"))
    single = struct.unpack("f", struct.pack("f", 1 / 3))[0]
    assert plc.read("T.fR") == single != 1 / 3
    assert plc.read("T.l") == 1 / 3
    assert plc.read("T.big") == 16777216.0  # 2^24 + 1 is not a single


@pytest.mark.parametrize("expr, expected", [
    ("REAL_TO_INT(2.5)", 3), ("REAL_TO_INT(-2.5)", -3), ("REAL_TO_INT(2.4999)", 2),
    ("LREAL_TO_DINT(-0.5)", -1), ("REAL_TO_DINT(1.5)", 2), ("TRUNC(-2.7)", -2),
    ("TRUNC(2.7)", 2), ("REAL_TO_UINT(-1.0)", 65535), ("DINT_TO_INT(70000)", 4464),
    ("INT_TO_UINT(-1)", 65535), ("BOOL_TO_INT(TRUE)", 1),
])
def test_conversions_follow_twincat(tmp_path, expr, expected):
    plc = run(plc_from(tmp_path, f"v := {expr};", "v : DINT;"))
    assert plc.read("T.v") == expected


def test_literals(tmp_path):
    plc = run(plc_from(tmp_path, "", "a : WORD := 2#0010_0000; b : WORD := 16#FF; "
                       "c : LREAL := LREAL#1.5; d : TIME := T#1S50MS; e : INT := INT#-7;"
                       " f : BYTE := 8#17; g : BOOL := TRUE;"))
    values = [plc.read(f"T.{n}") for n in "abcdefg"]
    assert values == [32, 255, 1.5, 1050, -7, 15, True]


def test_bit_access_read_and_write(tmp_path):
    plc = run(plc_from(tmp_path, "b3 := w.3; b4 := w.4; w.0 := TRUE; w.3 := FALSE;",
                       "w : WORD := 2#1000; b3, b4 : BOOL;"))
    assert plc.read("T.b3") is True and plc.read("T.b4") is False
    assert plc.read("T.w") == 1


@pytest.mark.parametrize("expr, expected", [
    ("SHL(b, 1)", 0b01011010), ("SHR(b, 2)", 0b00101011), ("ROL(b, 1)", 0b01011011),
    ("ROR(b, 1)", 0b11010110), ("b AND 16#0F", 0x0D), ("b OR 16#0F", 0xAF),
    ("b XOR 16#FF", 0x52), ("NOT b", 0x52),
])
def test_bit_string_operators_on_a_byte(tmp_path, expr, expected):
    plc = run(plc_from(tmp_path, f"nRes := {expr};", "b : BYTE := 2#1010_1101; nRes : BYTE;"))
    assert plc.read("T.nRes") == expected


def test_shr_of_a_negative_dint_is_logical(tmp_path):
    # Beckhoff documents SHR of bit strings ("filled with zeros on the left"); of a DINT the
    # twin shifts its bit pattern the same way and warns (SA0052, test_plc_static_analysis)
    plc = run(plc_from(tmp_path, "nRes := SHR(v, 12);", "v : DINT := -4096; nRes : DINT;"))
    assert plc.read("T.nRes") == (2**32 - 4096) >> 12
    assert [w.code for w in plc.warnings] == ["SA0052"]


@pytest.mark.parametrize("expr, expected", [
    ("7 / 2", 3), ("-7 / 2", -3), ("7 MOD 3", 1), ("-7 MOD 3", -1), ("EXPT(2, 10)", 1024),
    ("ABS(-5)", 5), ("MIN(3, 1, 2)", 1), ("MAX(3, 1, 2)", 3), ("LIMIT(0, 12, 10)", 10),
    ("SEL(TRUE, 4, 9)", 9), ("MUX(2, 4, 5, 6)", 6), ("REAL_TO_INT(SQRT(16.0))", 4),
    ("REAL_TO_INT(100.0 * SIN(0.5))", 48), ("REAL_TO_INT(100.0 * COS(0.5))", 88),
])
def test_arithmetic_and_standard_functions(tmp_path, expr, expected):
    plc = run(plc_from(tmp_path, f"v := {expr};", "v : DINT;"))
    assert plc.read("T.v") == expected


def test_control_flow(tmp_path):
    body = """
    n := 0;
    FOR i := 1 TO 10 BY 2 DO n := n + i; END_FOR
    WHILE w < 5 DO w := w + 1; IF w = 3 THEN EXIT; END_IF END_WHILE
    REPEAT q := q + 1; UNTIL q >= 4 END_REPEAT
    CASE n OF 1..9: c := 1; 25, 26: c := 2; ELSE c := 3; END_CASE
    IF n > 100 THEN e := 1; ELSIF n > 20 THEN e := 2; ELSE e := 3; END_IF
    """
    plc = run(plc_from(tmp_path, body, "i, n, w, q, c, e : INT;"))
    values = [plc.read(f"T.{k}") for k in "nwqce"]
    assert values == [25, 3, 4, 2, 2]


def test_state_is_kept_across_cycles_and_temps_are_not(tmp_path):
    body = "k := k + 1; tmp := tmp + 1; last := tmp;"
    src_decl = "k : INT;"
    path = tmp_path / "t.st"
    path.write_text(f"PROGRAM T\nVAR\n{src_decl}\nlast : INT;\nEND_VAR\nVAR_TEMP\ntmp : INT;\n"
                    f"END_VAR\n{body}\nEND_PROGRAM\n")
    plc = run(PLC.from_files([path], ["T"]), 5)
    assert plc.read("T.k") == 5 and plc.read("T.last") == 1


EXTRA = """
FUNCTION_BLOCK FB_Acc
VAR_INPUT
    x : INT;
END_VAR
VAR_OUTPUT
    total : INT;
END_VAR
VAR_IN_OUT
    io : INT;
END_VAR
total := total + x;
io := io * 2;
END_FUNCTION_BLOCK

FUNCTION Twice : INT
VAR_INPUT
    a : INT;
    b : INT := 1;
END_VAR
Twice := a * 2 + b;
END_FUNCTION

VAR_GLOBAL
    g : INT := 7;
END_VAR
"""


def test_function_blocks_functions_and_globals(tmp_path):
    body = "acc1(x := 2, io := v); acc2(x := 5, total => o, io := v); f := Twice(3); " \
           "f2 := Twice(a := 3, b := 0); g := g + 1;"
    plc = run(plc_from(tmp_path, body, "acc1, acc2 : FB_Acc; v : INT := 1; o, f, f2 : INT;",
                       EXTRA), 3)
    assert plc.read("T.acc1.total") == 6 and plc.read("T.acc2.total") == 15
    assert plc.read("T.o") == 15
    assert plc.read("T.v") == 2 ** 6  # doubled by both instances, 3 cycles
    assert (plc.read("T.f"), plc.read("T.f2")) == (7, 6)
    assert plc.read("GVL.g") == 10 == plc.read("g")


def test_timers_and_edges_across_cycles(tmp_path):
    body = """
    ton1(IN := go, PT := T#5MS);
    tof1(IN := go, PT := T#3MS);
    rt(CLK := go); ft(CLK := go);
    IF rt.Q THEN rises := rises + 1; END_IF
    IF ft.Q THEN falls := falls + 1; END_IF
    """
    plc = plc_from(tmp_path, body, "ton1 : TON; tof1 : TOF; rt : R_TRIG; ft : F_TRIG; "
                   "go : BOOL; rises, falls : INT;")
    plc.write("T.go", True)
    q = []
    for _ in range(7):
        plc.scan()
        q.append(plc.read("T.ton1.Q"))
    assert q == [False, False, False, False, False, True, True]  # Q after 5 ms of IN
    assert plc.read("T.ton1.ET") == 5
    plc.write("T.go", False)
    off = []
    for _ in range(5):
        plc.scan()
        off.append(plc.read("T.tof1.Q"))
    assert off == [True, True, True, False, False]  # falls 3 ms after IN
    assert (plc.read("T.rises"), plc.read("T.falls")) == (1, 1)


def test_division_by_zero_stops_the_plc_and_names_the_line(tmp_path):
    plc = plc_from(tmp_path, "k := k + 1;\nIF k > 2 THEN\n  q := 10 / z;\nEND_IF", "k, z, q : INT;")
    run(plc, 5)
    assert plc.stopped and plc.cycles == 2
    assert "division by zero" in str(plc.fault)
    text = (tmp_path / "t.st").read_text().splitlines()
    line = next(i for i, row in enumerate(text, 1) if "10 / z" in row)
    assert f"t.st:{line}:" in str(plc.fault)
    assert plc.read("T.k") == 3  # nothing runs after the stop


def test_array_bound_violation_stops_the_plc(tmp_path):
    plc = run(plc_from(tmp_path, "i := i + 1; a[i] := i;", "a : ARRAY[1..3] OF INT; i : INT;"), 5)
    assert plc.stopped and "array bound violation" in str(plc.fault)
    assert plc.read("T.a") == [1, 2, 3]


def test_real_division_by_zero_stops_the_plc(tmp_path):
    plc = run(plc_from(tmp_path, "fR := 1.0 / x;", "fR, x : LREAL;"))
    assert plc.stopped and "division by zero" in str(plc.fault)


@pytest.mark.parametrize("src, needle", [
    ("PROGRAM T\nVAR\n a : INT;\nEND_VAR\na := a + ;\nEND_PROGRAM\n", "t.st:5:"),
    ("PROGRAM T\nVAR\n a : INT\nEND_VAR\nEND_PROGRAM\n", "t.st:4:"),
])
def test_syntax_errors_give_file_line_column(tmp_path, src, needle):
    path = tmp_path / "t.st"
    path.write_text(src)
    with pytest.raises(PLCCompileError) as info:
        PLC.from_files([path])
    assert needle in str(info.value) and "syntax error" in str(info.value)


@pytest.mark.parametrize("src, needle", [
    ("FUNCTION_BLOCK B EXTENDS A\nEND_FUNCTION_BLOCK\n", "FUNCTION_BLOCK B extends 'A', which is not a function block"),
    ("FUNCTION_BLOCK B IMPLEMENTS I_X\nEND_FUNCTION_BLOCK\n", "implements 'I_X', which is not an INTERFACE"),
    ("PROGRAM T\nVAR\n p : POINTER TO POINTER TO INT;\nEND_VAR\nEND_PROGRAM\n",
     "pointers to pointers"),
    ("PROGRAM T\nVAR\n x : INT;\nEND_VAR\nx := y;\nEND_PROGRAM\n", "unknown name 'y'"),
    ("PROGRAM T\nVAR\n x : FB_Nope;\nEND_VAR\nEND_PROGRAM\n", "unknown type 'FB_Nope'"),
])
def test_unsupported_or_wrong_constructs_are_named(tmp_path, src, needle):
    path = tmp_path / "t.st"
    path.write_text(src)
    with pytest.raises(PLCCompileError) as info:
        PLC.from_files([path])
    assert needle in str(info.value)


TCPOU = """<?xml version="1.0" encoding="utf-8"?>
<TcPlcObject Version="1.1.0.1" ProductVersion="3.1.4024.12">
  <POU Name="P_Count" Id="{5f2c5c3e-1111-2222-3333-444455556666}" SpecialFunc="None">
    <Declaration><![CDATA[PROGRAM P_Count
VAR
    n : INT;
END_VAR
]]></Declaration>
    <Implementation>
      <ST><![CDATA[n := n + G_Step;]]></ST>
    </Implementation>
  </POU>
</TcPlcObject>
"""
TCGVL = """<?xml version="1.0" encoding="utf-8"?>
<TcPlcObject Version="1.1.0.1" ProductVersion="3.1.4024.12">
  <GVL Name="GVL_Rig" Id="{5f2c5c3e-1111-2222-3333-444455556667}">
    <Declaration><![CDATA[VAR_GLOBAL
    G_Step : INT := 3;
END_VAR]]></Declaration>
  </GVL>
</TcPlcObject>
"""


def test_twincat_xml_files(tmp_path):
    (tmp_path / "P_Count.TcPOU").write_text(TCPOU)
    (tmp_path / "GVL_Rig.TcGVL").write_text(TCGVL)
    plc = PLC.from_files([tmp_path / "GVL_Rig.TcGVL", tmp_path / "P_Count.TcPOU"])
    run(plc, 4)
    assert plc.read("P_Count.n") == 12
    assert plc.read("GVL_Rig.G_Step") == 3


def test_identifiers_are_case_insensitive(tmp_path):
    plc = run(plc_from(tmp_path, "FromPLC := fromplc + 1;", "FromPlc : INT;"), 2)
    assert plc.read("T.FROMPLC") == 2


def test_symbol_writes_wrap_to_the_type(tmp_path):
    plc = plc_from(tmp_path, "", "u : UINT;")
    plc.write("T.u", 70000)
    assert plc.read("T.u") == 70000 - 65536
