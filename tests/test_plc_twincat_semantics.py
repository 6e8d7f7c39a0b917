"""Issue 15 item 5: the twin computes as TwinCAT computes."""
import pytest

from rthmt_mj.plc.runtime import PLC
from tests.plc_helpers import plc_from, run


def test_real_arithmetic_is_rounded_after_every_operation(tmp_path):
    plc = run(plc_from(tmp_path, "fR := (a + b) - a; l := (la + lb) - la;",
                       "a : REAL := 16777216.0; b : REAL := 1.0; fR : REAL; "
                       "la : LREAL := 16777216.0; lb : LREAL := 1.0; l : LREAL;"))
    assert plc.read("T.fR") == 0.0  # 2^24 + 1 is not a single: rounded back to 2^24
    assert plc.read("T.l") == 1.0  # LREAL keeps it


def test_lint_and_ulint_wrap_at_64_bits_inside_expressions(tmp_path):
    plc = run(plc_from(tmp_path, "neg := (a + 1) < 0; u := (ub + 1) / 2;",
                       "a : LINT := 9223372036854775807; neg : BOOL; "
                       "ub : ULINT := 18446744073709551615; u : ULINT;"))
    assert plc.read("T.neg") is True and plc.read("T.u") == 0


def test_dint_intermediates_wrap_at_32_bits(tmp_path):
    plc = run(plc_from(tmp_path, "neg := (d + 1) < 0;", "d : DINT := 2147483647; neg : BOOL;"))
    assert plc.read("T.neg") is True


@pytest.mark.parametrize("x, expected", [
    ("0.49999999999999994", 0), ("-0.49999999999999994", 0), ("0.5", 1), ("-0.5", -1),
    ("2.5", 3), ("-2.5", -3), ("4503599627370497.0", 4503599627370497),
])
def test_lreal_to_dint_rounds_exactly_half_away_from_zero(tmp_path, x, expected):
    plc = run(plc_from(tmp_path, f"v := LREAL_TO_LINT({x}); w := LREAL_TO_DINT(y);",
                       f"v : LINT; w : DINT; y : LREAL := {x};"))
    assert plc.read("T.v") == expected
    if abs(expected) < 2**31:
        assert plc.read("T.w") == expected


def test_bit_writes_on_signed_types_stay_in_range(tmp_path):
    plc = run(plc_from(tmp_path, "d.31 := TRUE; i.15 := TRUE; si.7 := TRUE; neg := d < 0; "
                       "m.31 := FALSE;", "d : DINT; i : INT; si : SINT; neg : BOOL; m : DINT := -1;"))
    assert plc.read("T.d") == -2147483648 and plc.read("T.i") == -32768
    assert plc.read("T.si") == -128 and plc.read("T.neg") is True
    assert plc.read("T.m") == 2147483647


@pytest.mark.parametrize("expr, expected", [
    ("SHL(d, 1)", -2), ("SHL(i, 15)", -32768), ("SHR(d, 28)", 15), ("SHR(d, 0)", -1),
    ("ROL(d, 4)", -1), ("ROR(i1, 1)", -32768), ("SHL(i1, 14) < 0", False),
    ("SHL(i1, 15) < 0", True),
])
def test_shifts_and_rotates_on_signed_types(tmp_path, expr, expected):
    plc = run(plc_from(tmp_path, f"v := {expr};",
                       f"d : DINT := -1; i : INT := 1; i1 : INT := 1; v : "
                       f"{'BOOL' if isinstance(expected, bool) else 'DINT'};"))
    assert plc.read("T.v") == expected


VAR_IN_OUT = """FUNCTION_BLOCK FB_Add
VAR_INPUT
    Step : DINT;
END_VAR
VAR_IN_OUT
    Total : DINT;
END_VAR
VAR_OUTPUT
    SeenOther : DINT;
END_VAR
Total := Total + Step;
SeenOther := GVL_R.Mirror;
Total := Total + Step;
END_FUNCTION_BLOCK
VAR_GLOBAL
    Mirror : DINT;
END_VAR
PROGRAM T
VAR
    fbAdd : FB_Add;
    arr : ARRAY[1..3] OF DINT;
    seen : DINT;
END_VAR
fbAdd(Step := 5, Total := GVL_R.Mirror, SeenOther => seen);
fbAdd(Step := 1, Total := arr[2]);
END_PROGRAM
"""


def test_var_in_out_is_a_reference(tmp_path):
    path = tmp_path / "GVL_R.st"
    path.write_text(VAR_IN_OUT)
    plc = run(PLC.from_files([path], ["T"]))
    assert plc.read("GVL_R.Mirror") == 10
    assert plc.read("T.seen") == 5  # the write through the reference showed at once
    assert plc.read("T.arr[2]") == 2 and plc.read("T.arr[1]") == 0


@pytest.mark.parametrize("literal, expected", [
    ("'a$$b'", "a$b"), ("'it$'s'", "it's"), ("'x$Ny'", "x\ny"), ("'$T'", "\t"),
    ("'$41$42'", "AB"), ("'$R$L'", "\r\n"), ("'plain'", "plain"),
])
def test_string_literals_with_dollar_escapes(tmp_path, literal, expected):
    plc = run(plc_from(tmp_path, f"sText := {literal};", "sText : STRING;"))
    assert plc.read("T.sText") == expected
