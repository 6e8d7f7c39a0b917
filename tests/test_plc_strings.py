"""Tc2_Standard's string functions and the STRING conversions as TwinCAT documents them
(issue 35 item 2); each expected value is the documentation's own example, its page named
beside it (rthmt_mj/plc/strings.py lists the sources and the twin's choices where they are
silent)."""
import pytest

from rthmt_mj.plc.errors import PLCCompileError
from rthmt_mj.plc.runtime import PLC


def run(tmp_path, decls, stmts):
    path = tmp_path / "s.st"
    path.write_text(f"PROGRAM T\nVAR\n{decls}\nEND_VAR\n{stmts}\nEND_PROGRAM\n")
    plc = PLC.from_files([path])
    plc.scan()
    return plc


@pytest.mark.parametrize("expr, expected", [
    # CODESYS Standard / Infosys tcplclibstandard examples
    ("MID('SUSI', 2, 2)", "US"),               # MID: 'US'
    ("CONCAT('SUSI', 'WILLI')", "SUSIWILLI"),  # CONCAT
    ("INSERT('SUSI', 'XY', 2)", "SUXYSI"),     # INSERT
    ("DELETE('SUXYSI', 2, 3)", "SUSI"),        # DELETE
    ("REPLACE('SUXYSI', 'K', 2, 2)", "SKYSI"),  # REPLACE
    ("LEFT('SUSI', 3)", "SUS"),                # LEFT
    ("RIGHT('SUSI', 3)", "USI"),               # RIGHT
    ("BOOL_TO_STRING(TRUE)", "TRUE"),          # tc3_plc_intro BOOL_TO_<type>
    ("LREAL_TO_STRING(1.4)", "1.4"),           # tcplccontrol REAL_TO-/LREAL_TO conversions
    ("REAL_TO_STRING(REAL#1.4)", "1.4"),
    ("INT_TO_STRING(-123)", "-123"),
    ("TIME_TO_STRING(T#12ms)", "T#12ms"),      # tc3_plc_intro TIME_TO_<type>
    ("TIME_TO_STRING(T#1s500ms)", "T#1s500ms"),
])
def test_string_results(tmp_path, expr, expected):
    plc = run(tmp_path, "sOut : STRING;", f"sOut := {expr};")
    assert plc.read("T.sOut") == expected


@pytest.mark.parametrize("expr, expected", [
    ("LEN('SUSI')", 4),                # LEN: 4
    ("FIND('abcdef', 'de')", 4),       # FIND: 4 (1-based)
    ("FIND('abcdef', 'xy')", 0),       # FIND: 0, not found
    ("FIND('abcdef', 'a')", 1),        # the first character is position 1
    ("STRING_TO_INT('123')", 123),     # tc3_plc_intro STRING_TO_<type>
    ("STRING_TO_WORD('16#00AC')", 0xAC),
    ("STRING_TO_TIME('T#127ms')", 127),
    ("STRING_TO_BOOL('TRUE')", True),
])
def test_integer_results(tmp_path, expr, expected):
    typ = {"STRING_TO_WORD": "WORD", "STRING_TO_TIME": "TIME",
           "STRING_TO_BOOL": "BOOL"}.get(expr.split("(")[0], "INT")
    plc = run(tmp_path, f"nOut : {typ};", f"nOut := {expr};")
    assert plc.read("T.nOut") == expected


def test_string_sizes_80_by_default_and_as_declared(tmp_path):
    """Infosys "STRING": 80 characters unless declared; a literal too long is truncated from
    the right; so is an assignment (TwinCAT copies at most the declared size)."""
    long_text = "x" * 100
    plc = run(tmp_path, f"sDefault : STRING := '{long_text}';\n sTen : STRING(10);\n"
              " sBr : STRING[5];", "sTen := 'ABCDEFGHIJKLMNO';\nsBr := sTen;")
    assert len(plc.read("T.sDefault")) == 80
    assert plc.read("T.sTen") == "ABCDEFGHIJ" and plc.read("T.sBr") == "ABCDE"


def test_the_functions_work_on_255_characters(tmp_path):
    """Tc2_Standard: inputs and results STRING(255), a longer result "silently truncated"."""
    plc = run(tmp_path, "sA, sB, sOut : STRING(200);\n nLen : INT;\n sMax : STRING(300);",
              "sA := LEFT(CONCAT(CONCAT('" + "a" * 100 + "', '" + "b" * 100 + "'), 'c'), 200);\n"
              "sB := sA;\nsMax := CONCAT(sA, sB);\nnLen := LEN(sMax);")
    assert plc.read("T.nLen") == 255 and len(plc.read("T.sMax")) == 255


def test_wrong_argument_types_are_compile_errors(tmp_path):
    with pytest.raises(PLCCompileError, match="LEN needs a STRING as argument 1, not INT"):
        run(tmp_path, "n : INT;", "n := LEN(n);")
    with pytest.raises(PLCCompileError, match="MID takes 3 arguments"):
        run(tmp_path, "sOut : STRING;", "sOut := MID('abc', 1);")
    with pytest.raises(PLCCompileError, match="LEFT needs an integer as argument 2"):
        run(tmp_path, "sOut : STRING;", "sOut := LEFT('abc', 1.5);")
