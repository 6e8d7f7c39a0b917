"""The twin refuses what TwinCAT 3 refuses (issue 15 item 2, issue 20's ST inputs): each
error names file:line:column, shows the source line with a caret, and the names as written."""
from pathlib import Path

import pytest

from rthmt_mj.plc.errors import PLCCompileError
from rthmt_mj.plc.runtime import PLC

DECLS = """PROGRAM T
VAR
    i : INT; d : DINT; u : UINT; b : BOOL; x : REAL; l : LREAL; str1 : STRING;
    arr : ARRAY[0..3] OF REAL; t1 : TIME;
END_VAR
VAR CONSTANT
    MaxCount : INT := 3;
END_VAR
"""


def compile_body(tmp_path, body, extra=""):
    path = tmp_path / "t.st"
    path.write_text(f"{extra}{DECLS}{body}\nEND_PROGRAM\n")
    return PLC.from_files([path], ["T"])


def compile_error(tmp_path, body, extra="") -> PLCCompileError:
    with pytest.raises(PLCCompileError) as info:
        compile_body(tmp_path, body, extra)
    return info.value


@pytest.mark.parametrize("body, needle", [
    ("b := i;", "cannot convert INT to BOOL"),
    ("b := 5;", "cannot convert an integer literal to BOOL"),
    ("i := TRUE;", "cannot convert BOOL to INT"),
    ("d := b;", "cannot convert BOOL to DINT"),
    ("b := x;", "cannot convert REAL to BOOL"),
    ("str1 := i;", "cannot convert INT to STRING"),
    ("i := str1;", "cannot convert STRING to INT"),
    ("t1 := x;", "cannot convert REAL to TIME"),
    ("x := SIN(str1);", "SIN needs a number as argument 1, not STRING"),
    ("x := str1 + 1;", "'+' needs numbers"),
    ("b := str1 = 1;", "cannot compare STRING with an integer literal"),
    ("IF i THEN x := 1; END_IF", "the condition must be BOOL, not INT"),
    ("WHILE x DO x := 1; END_WHILE", "the condition must be BOOL, not REAL"),
    ("REPEAT x := 1; UNTIL d END_REPEAT", "the condition must be BOOL, not DINT"),
    ("MaxCount := 4;", "'MaxCount' is a VAR CONSTANT and cannot be written"),
    ("i := 40000;", "the literal 40000 is outside the range of INT (-32768..32767)"),
    ("u := -1;", "the literal -1 is outside the range of UINT"),
    ("i := INT#40000;", "the literal 40000 is outside the range of INT"),
    ("x := REAL#1e39;", "outside the range of REAL"),
    ("l := 1e400;", "the literal 1e400 is outside the range of LREAL"),
    ("x := arr[x];", "an array index must be an integer, not REAL"),
])
def test_twincat_compile_errors(tmp_path, body, needle):
    err = compile_error(tmp_path, body)
    first, source, caret = str(err).split("\n")
    assert needle in first, first
    assert first.startswith(f"{tmp_path / 't.st'}:9:")
    assert source.strip() == body.strip()
    assert caret.strip() == "^" and len(caret) - 4 <= len(source) - 4


def test_the_caret_points_at_the_column(tmp_path):
    err = compile_error(tmp_path, "x := SIN(str1);")
    assert (err.line, err.column) == (9, 6)
    lines = str(err).split("\n")
    assert lines[2].index("^") == lines[1].index("SIN")


def test_no_internal_names_in_errors(tmp_path):
    for body in ("b := i;", "x := arr[x];", "i := str1;"):
        text = str(compile_error(tmp_path, body))
        for internal in ("Elementary", "v_", "self.", "PB_", "FBT", "ArrayT"):
            assert internal not in text, text


def test_rig_values_that_twincat_accepts_still_compile(tmp_path):
    plc = compile_body(tmp_path, "d := i; l := d; x := l; d := x; i := DINT_TO_INT(d); "
                       "u := 65535; t1 := T#1S; d := TIME_TO_DINT(t1); b := i > 0 AND x < 1;")
    plc.scan()
    assert not plc.stopped


FB = """FUNCTION_BLOCK FB_Counter
VAR_INPUT
    Step : INT;
END_VAR
VAR_OUTPUT
    Count : INT;
END_VAR
VAR_IN_OUT
    Total : DINT;
END_VAR
VAR
    hidden : INT;
END_VAR
hidden := hidden + 1;
Count := Count + Step;
Total := Total + Step;
END_FUNCTION_BLOCK
"""


@pytest.mark.parametrize("body, needle", [
    ("c(Step := 1);", "misses the VAR_IN_OUT argument 'Total' of FB_Counter"),
    ("c(Step := 1, Total := 5);", "VAR_IN_OUT 'Total' needs a variable"),
    ("i := c.hidden;", "cannot access 'c.hidden' from outside: it is a VAR of FUNCTION_BLOCK "
                       "FB_Counter"),
    ("i := c.Total;", "cannot access 'c.Total' from outside: it is a VAR_IN_OUT"),
    ("c.Count := 3;", "cannot write 'c.Count': it is a VAR_OUTPUT of FUNCTION_BLOCK FB_Counter"),
    ("edge.Q := TRUE;", "cannot write 'edge.Q': it is an output of R_TRIG"),
])
def test_function_block_interface_is_enforced(tmp_path, body, needle):
    path = tmp_path / "t.st"
    path.write_text(FB + "PROGRAM T\nVAR\n c : FB_Counter; edge : R_TRIG; i : INT; "
                    "tot : DINT;\nEND_VAR\n" + body + "\nEND_PROGRAM\n")
    with pytest.raises(PLCCompileError) as info:
        PLC.from_files([path], ["T"])
    assert needle in str(info.value).split("\n")[0]


def test_function_block_inputs_outputs_and_in_out_are_allowed(tmp_path):
    path = tmp_path / "t.st"
    path.write_text(FB + "PROGRAM T\nVAR\n c : FB_Counter; i : INT; tot : DINT;\nEND_VAR\n"
                    "c.Step := 2; c(Total := tot); i := c.Count;\nEND_PROGRAM\n")
    plc = PLC.from_files([path], ["T"])
    plc.scan()
    plc.scan()
    assert plc.read("T.i") == 4 and plc.read("T.tot") == 4


TWO_PROGRAMS = """PROGRAM A
VAR_INPUT
    cmd : INT;
END_VAR
VAR
    wOut AT %Q* : UINT;
END_VAR
wOut := INT_TO_UINT(cmd);
END_PROGRAM
PROGRAM B
{body}
END_PROGRAM
"""


def test_a_write_to_another_programs_local_is_refused(tmp_path):
    path = tmp_path / "p.st"
    path.write_text(TWO_PROGRAMS.format(body="A.wOut := 0;"))
    with pytest.raises(PLCCompileError) as info:
        PLC.from_files([path], ["B"])
    first = str(info.value).split("\n")[0]
    assert f"{path}:11:1: cannot write 'A.wOut' from PROGRAM B: it is a VAR of PROGRAM A" in first
    path.write_text(TWO_PROGRAMS.format(body="A.cmd := 3; A();"))  # inputs may be written
    plc = PLC.from_files([path], ["B"])
    plc.scan()
    assert plc.read("A.wOut") == 3


GVL_Q = """{attribute 'qualified_only'}
VAR_GLOBAL
    bTrip : BOOL;
END_VAR
"""
GVL_CONST = """VAR_GLOBAL CONSTANT
    Limit : LREAL := 0.4;
END_VAR
"""


def test_qualified_only_global_lists_need_qualified_names(tmp_path):
    (tmp_path / "GVL.st").write_text(GVL_Q)
    prog = tmp_path / "T.st"
    prog.write_text("PROGRAM T\nbTrip := TRUE;\nEND_PROGRAM\n")
    with pytest.raises(PLCCompileError) as info:
        PLC.from_files([tmp_path / "GVL.st", prog], ["T"])
    assert ("'bTrip' is in the global list GVL, which has {attribute 'qualified_only'}: "
            "write GVL.bTrip") in str(info.value)
    prog.write_text("PROGRAM T\nGVL.bTrip := TRUE;\nEND_PROGRAM\n")
    plc = PLC.from_files([tmp_path / "GVL.st", prog], ["T"])
    plc.scan()
    assert plc.read("GVL.bTrip") is True


def test_a_global_constant_cannot_be_written(tmp_path):
    (tmp_path / "GVL_Const.st").write_text(GVL_CONST)
    prog = tmp_path / "T.st"
    prog.write_text("PROGRAM T\nGVL_Const.Limit := 1.0;\nEND_PROGRAM\n")
    with pytest.raises(PLCCompileError) as info:
        PLC.from_files([tmp_path / "GVL_Const.st", prog], ["T"])
    assert "'GVL_Const.Limit' is a VAR CONSTANT and cannot be written" in str(info.value)


FAULTY = Path(__file__).parent / "plc_fixtures" / "rig_st_before_h13"


def test_the_rigs_former_fault_is_flagged():
    """DriveCommandsRight.st as it was before issue 15 wrote DriveCommandsLeft's locals."""
    with pytest.raises(PLCCompileError) as info:
        PLC.from_files(sorted(FAULTY.glob("*.st")), ["MAIN"])
    first = str(info.value).split("\n")[0]
    assert "DriveCommandsRight.st:69:5: cannot write 'DriveCommandsLeft.wCtrlWord1' from " \
           "PROGRAM DriveCommandsRight: it is a VAR of PROGRAM DriveCommandsLeft" in first


def test_huge_arrays_and_deep_expressions_are_refused_quickly(tmp_path):
    path = tmp_path / "a.st"
    path.write_text("PROGRAM T\nVAR\n a : ARRAY[0..2000000000] OF LREAL;\nEND_VAR\nEND_PROGRAM\n")
    with pytest.raises(PLCCompileError, match="array of 2000000001 elements: the twin's bound"):
        PLC.from_files([path])
    path.write_text("PROGRAM T\nVAR\n x : DINT;\nEND_VAR\nx := " + " + ".join(["x"] * 200)
                    + ";\nEND_PROGRAM\n")
    with pytest.raises(PLCCompileError, match="expression nested more than"):
        PLC.from_files([path])
    # longer ones are refused on the text, before the parser spends seconds on them
    path.write_text("PROGRAM T\nVAR\n x : DINT;\nEND_VAR\nx := " + " + ".join(["x"] * 300)
                    + ";\nEND_PROGRAM\n")
    with pytest.raises(PLCCompileError, match=r"a.st:5: more than 240 operators"):
        PLC.from_files([path])
    path.write_text("PROGRAM T\nVAR\n x : DINT;\nEND_VAR\nx := " + "(" * 45 + "x"
                    + ")" * 45 + ";\nEND_PROGRAM\n")
    with pytest.raises(PLCCompileError, match=r"a.st:5: parentheses nested more than 40"):
        PLC.from_files([path])


def test_oversized_and_non_utf8_sources_are_refused(tmp_path):
    path = tmp_path / "big.st"
    path.write_text("PROGRAM T\n" + "\n" * 6000 + "END_PROGRAM\n")
    with pytest.raises(PLCCompileError, match="lines: the twin's parser"):
        PLC.from_files([path])
    path.write_bytes(b"PROGRAM T\n\xff\xfe\nEND_PROGRAM\n")
    with pytest.raises(PLCCompileError, match="not UTF-8"):
        PLC.from_files([path])
    (tmp_path / "empty").mkdir()
    with pytest.raises(PLCCompileError, match="no .st, .TcPOU, .TcGVL or .TcDUT file"):
        PLC.from_files([tmp_path / "empty"])
