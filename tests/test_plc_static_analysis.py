"""TwinCAT's static-analysis warnings (issue 35 item 3): SA0102 reads of another program's
locals, SA0052 shifts of signed operands, SA0131/SA0132 implicit narrowing and signed/unsigned
conversions; each with file:line:column, printed by `plc run`, errors with --strict; the
shipped ST has none (so it is clean under --strict).

The rules' definitions: Beckhoff Infosys, TE1200 PLC Static Analysis, "SA0102: Access to
program/FB variables from the outside", "SA0052: Unusual shift operation", "SA0131: Implicit
narrowing conversions", "SA0132: Implicit signed/unsigned conversions"; SHR: Infosys
tc3_plc_intro/2528939915 and tcplccontrol/925530507 ("IN, N should be BYTE, WORD or DWORD ...
filled with zeros on the left"): of a signed operand the result is not documented."""
import subprocess
import sys
from pathlib import Path

import pytest

from rthmt_mj.plc.errors import PLCCompileError
from rthmt_mj.plc.runtime import PLC

TWO_PROGRAMS = """PROGRAM A
VAR
    nLocal : INT := 5;
END_VAR
VAR_OUTPUT
    nOut : INT := 7;
END_VAR
END_PROGRAM
PROGRAM B
VAR
    n, m : INT;
END_VAR
n := A.nLocal;
m := A.nOut;
END_PROGRAM
"""


def plc_of(tmp_path, text, strict=False, programs=None):
    path = tmp_path / "sa.st"
    path.write_text(text)
    return PLC.from_files([path], programs, strict=strict)


def body(decls, stmts):
    return f"PROGRAM T\nVAR\n{decls}\nEND_VAR\n{stmts}\nEND_PROGRAM\n"


def test_sa0102_a_read_of_another_programs_var_not_of_its_output(tmp_path):
    plc = plc_of(tmp_path, TWO_PROGRAMS, programs=["A", "B"])
    [w] = plc.warnings
    assert (w.code, w.line, w.column) == ("SA0102", 13, 6)
    assert "'A.nLocal'" in w.message and "PROGRAM B" in w.message
    plc.scan()
    assert (plc.read("B.n"), plc.read("B.m")) == (5, 7)  # a warning: it still runs


def test_strict_makes_the_warning_an_error_at_its_place(tmp_path):
    with pytest.raises(PLCCompileError) as info:
        plc_of(tmp_path, TWO_PROGRAMS, strict=True, programs=["A", "B"])
    assert (info.value.line, info.value.column) == (13, 6)
    assert info.value.message.startswith("SA0102")


def test_sa0052_shr_of_a_dint_warns_and_shifts_the_bit_pattern(tmp_path):
    """The twin's choice, stated with the warning: SHR of a DINT shifts its 32-bit pattern
    in with zeros, as Infosys documents SHR of a DWORD; -4096 is 16#FFFFF000, shifted by 12
    16#000FFFFF = 1 048 575 (an arithmetic shift would give -1)."""
    plc = plc_of(tmp_path, body("d : DINT := -4096;\n r1 : DINT; w : DWORD := 16#FFFFF000;\n"
                                " r2 : DWORD;", "r1 := SHR(d, 12);\nr2 := SHR(w, 12);"))
    assert [(w.code, w.line) for w in plc.warnings] == [("SA0052", 7)]
    plc.scan()
    assert plc.read("T.r1") == 0x000FFFFF == plc.read("T.r2")
    with pytest.raises(PLCCompileError, match="SA0052"):
        plc_of(tmp_path, body("d : DINT;", "d := SHL(d, 1);"), strict=True)


@pytest.mark.parametrize("decls, stmt, code", [
    ("x : REAL; l : LREAL;", "x := l;", "SA0131"),
    ("i : INT; d : DINT;", "i := d;", "SA0131"),
    ("i : DINT; l : LREAL;", "i := l;", "SA0131"),
    ("u : UINT; i : INT;", "u := i;", "SA0132"),
    ("w : DWORD; d : DINT;", "d := w;", "SA0132"),
    # SA0132's definition: any implicit conversion between signed and unsigned types, also
    # where the value always fits (UINT into DINT)
    ("u : UINT; d : DINT;", "d := u;", "SA0132"),
])
def test_implicit_conversions_that_may_lose_information_warn(tmp_path, decls, stmt, code):
    plc = plc_of(tmp_path, body(decls, stmt))
    assert [(w.code, w.line, w.column) for w in plc.warnings] == [(code, 5, 1)], plc.warnings


@pytest.mark.parametrize("decls, stmt", [
    ("x : REAL; l : LREAL;", "l := x;"),          # widening
    ("i : INT; d : DINT;", "d := i;"),
    ("x : REAL; l : LREAL;", "x := LREAL_TO_REAL(l);"),  # explicit
    ("x : REAL;", "x := 1.5;"),                   # a literal that fits
    ("i : INT;", "i := 300;"),
])
def test_widening_explicit_and_literal_conversions_do_not(tmp_path, decls, stmt):
    assert plc_of(tmp_path, body(decls, stmt)).warnings == []


def _shipped_packages():
    from rthmt_mj.rig.concept_package import with_actuation
    from rthmt_mj.rig.package import find_package, load_package

    def pkg(name):
        return load_package(find_package(name, Path.cwd(), "--rig", key="--rig"))
    out = {n: pkg(n) for n in ("dry", "2dof", "hull", "force", "cable")}
    for concept in ("force", "cable"):
        out[f"2dof+{concept}"] = with_actuation(pkg("2dof"), concept)
        out[f"hull+{concept}"] = with_actuation(pkg("hull"), concept)
    return out


@pytest.mark.parametrize("name, package", list(_shipped_packages().items()))
def test_the_shipped_st_is_clean_under_strict(name, package):
    plc = PLC.from_files([package.plc_sources, *package.extra_sources], package.plc_tasks,
                         strict=True)
    assert plc.warnings == []


def test_plc_run_prints_warnings_and_strict_fails(tmp_path):
    path = tmp_path / "sa.st"
    path.write_text(TWO_PROGRAMS)
    cmd = [sys.executable, "-m", "rthmt_mj.cli", "plc", "run", str(path), "--program", "B",
           "--cycles", "1", "--watch", "B.n"]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert f"{path}:13:6: warning SA0102:" in proc.stderr and "B.n = 5" in proc.stdout
    proc = subprocess.run(cmd + ["--strict"], capture_output=True, text=True)
    assert proc.returncode != 0 and "Traceback" not in proc.stderr
    assert f"{path}:13:6: SA0102" in proc.stderr
