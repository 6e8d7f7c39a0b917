"""Issue 34: the compiled PLC path (rthmt_mj/plc/flat.py) equals the interpreter, the
reference, scan by scan on the shipped scenarios; a wrong translation fails that check; a PLC
exception stops the compiled PLC with the interpreter's message and ST file:line; what the
compiled path cannot take is refused with its file:line.

Lock step: the scenario runs its loop on the interpreter; before every scan the compiled
kernel is given the interpreter's whole state (every variable of every program, global list
and block instance, the standard blocks' hidden state) and the same inputs and clock; after
the scan both states are compared, every slot, and both output images.

Tolerance: exact, integers, BOOLs and REAL/LREAL alike. Both paths evaluate the same
expressions (the translation keeps the interpreter's generated expressions and their order)
in IEEE double arithmetic without contraction or fast-math (numba's default), and REAL's
rounding to single is the IEEE cast in both. The one place they could differ is a libm
function (SIN, COS, EXP, EXPT: Python's math calls the C library; numba calls LLVM's
intrinsics, which lower to the same C library on this platform): if a platform's differs,
this test names the slot, and the tolerance must then get its reason here, not be widened.
"""
import ast

import numpy as np
import pytest

from rthmt_mj.loop import hybrid
from rthmt_mj.loop.plc_setup import package_plc
from rthmt_mj.plc import flat
from rthmt_mj.plc.errors import PLCCompileError
from rthmt_mj.plc.flat_runtime import CompiledPLC
from rthmt_mj.scenario import load_scenario
from rthmt_mj.shipped import SCENARIOS_DIR
from tests.plc_helpers import plc_from


class Lockstep:
    """The interpreter PLC (what the loop reads and writes), its compiled twin re-seeded with
    the interpreter's state before every scan and compared after it."""

    def __init__(self, ref, fp_exceptions=True):
        self.ref = ref
        self.comp = CompiledPLC(ref, fp_exceptions)
        self.layout = self.comp.kernel.layout
        self.F = np.zeros_like(self.comp.F)
        self.I = np.zeros_like(self.comp.I)
        self.scans = 0
        self.mismatch = []  # (scan, what)

    def __getattr__(self, name):
        return getattr(self.ref, name)

    def scan(self):
        c, r = self.comp, self.ref
        self.layout.capture(c.F, c.I)
        c.inputs = dict(r.inputs)
        c._clock_ms, c.stopped = r._clock_ms, r.stopped
        out_c = dict(c.scan())
        out_r = r.scan()
        self.layout.capture(self.F, self.I)
        self.scans += 1
        if not self.mismatch:
            bad_f = np.flatnonzero(~((self.F == c.F) | (np.isnan(self.F) & np.isnan(c.F))))
            bad_i = np.flatnonzero(self.I != c.I)
            if len(bad_f) or len(bad_i) or out_c != out_r or c.stopped != r.stopped:
                self.mismatch.append((self.scans, f"F slots {bad_f[:5].tolist()} "
                                      f"{self.F[bad_f[:3]].tolist()} vs {c.F[bad_f[:3]].tolist()}; "
                                      f"I slots {bad_i[:5].tolist()}; outputs equal "
                                      f"{out_c == out_r}"))
        return out_r


def _lockstep_run(monkeypatch, scenario, duration_s):
    made = []

    def plc(*args, **kwargs):
        kwargs.pop("engine", None)
        args = args[:3]
        made.append(Lockstep(package_plc(*args, **kwargs)))
        return made[-1]

    monkeypatch.setattr(hybrid, "package_plc", plc)
    s = load_scenario(SCENARIOS_DIR / scenario, [f"duration_s={duration_s}"])  # or a path
    result = hybrid.HybridRun(s).run()
    return made[0], result


# short runs that pass the whole start-up (drives on, calibration, RTHMT, waves) and the FEM
# coupling: rthmt_regular's waves start at 2 s
CASES = [("rthmt_regular.toml", 3.0), ("rthmt_in_water.toml", 2.0), ("rthmt_2dof.toml", 2.0)]


@pytest.mark.parametrize("scenario,duration_s", CASES)
def test_compiled_equals_interpreter_scan_by_scan(monkeypatch, scenario, duration_s):
    step, result = _lockstep_run(monkeypatch, scenario, duration_s)
    assert step.scans >= duration_s * 1000 - 1
    assert not step.mismatch, step.mismatch
    assert result.outcome == "completed"


def test_compiled_equals_interpreter_on_the_gantry_package(monkeypatch, tmp_path):
    """A package of its own ST (tests/packages/gantry: FB_CoilServo, a 2-DOF gantry with
    coils), its decay: released from the hand's pull."""
    from tests.test_gantry import gantry_scenario

    step, result = _lockstep_run(monkeypatch, gantry_scenario(tmp_path), 2.0)
    assert step.scans >= 1999
    assert not step.mismatch, step.mismatch


def test_a_flipped_operator_fails_the_equality(monkeypatch):
    """A translation with one operator wrong ('-' compiled as '+') must not pass."""
    monkeypatch.setitem(flat._BINOPS, ast.Sub, "+")
    step, _ = _lockstep_run(monkeypatch, "rthmt_regular.toml", 1.0)
    assert step.mismatch


def test_a_flipped_comparison_fails_the_equality(monkeypatch):
    """Subtler: '>' compiled as '>=' (differs only where both sides are equal)."""
    monkeypatch.setitem(flat._CMPOPS, ast.Gt, ">=")
    step, _ = _lockstep_run(monkeypatch, "rthmt_regular.toml", 1.0)
    assert step.mismatch


def test_the_free_running_compiled_loop_equals_the_interpreted_one():
    """The whole loop on either engine (the key rthmt.plc_engine): the same rows."""
    rows = {}
    for engine in ("interpreted", "compiled"):
        s = load_scenario(SCENARIOS_DIR / "rthmt_regular.toml",
                          ["duration_s=2.5", f"rthmt.plc_engine={engine}"])
        run = hybrid.HybridRun(s)
        assert type(run.plc).__name__ == ("CompiledPLC" if engine == "compiled" else "PLC")
        rows[engine] = run.run().rows
    assert len(rows["compiled"]) == len(rows["interpreted"]) > 2000
    assert rows["compiled"] == rows["interpreted"]


# ------------------------------------------------------------------ faults and refusals
def _both(tmp_path, body, decls):
    ref = plc_from(tmp_path, body, decls)
    return ref, CompiledPLC(plc_from(tmp_path, body, decls))


def test_a_division_by_zero_stops_the_compiled_plc_as_the_interpreter(tmp_path):
    body = "n := n + 1;\nIF n > 3 THEN\n  y := x / d;\nEND_IF\nq := n;"
    decls = "n : INT; x : REAL := 1.0; d : REAL; y : REAL; q AT %Q* : INT;"
    ref, comp = _both(tmp_path, body, decls)
    for _ in range(6):
        ref.scan()
        comp.scan()
    assert comp.stopped and ref.stopped
    assert str(comp.fault) == str(ref.fault)
    assert "t.st:8:" in str(comp.fault)  # y := x / d (line 1 empty, 2 PROGRAM, 3-5 VAR)
    assert comp.read("T.n") == ref.read("T.n") == 4
    assert comp.read("T.q") == ref.read("T.q") == 0  # an AT %Q* output zeroed at the stop


def test_an_array_bound_violation_names_its_index_and_line(tmp_path):
    body = "i := i + 1;\na[i] := 2.0 * i;"
    decls = "i : INT; a : ARRAY[0..3] OF LREAL;"
    ref, comp = _both(tmp_path, body, decls)
    for _ in range(6):
        ref.scan()
        comp.scan()
    assert comp.stopped and str(comp.fault) == str(ref.fault)
    assert "index 4 outside [0..3]" in str(comp.fault)
    assert [comp.read(f"T.a[{k}]") for k in range(4)] == [0.0, 2.0, 4.0, 6.0]


STRUCT_A = "TYPE ST_A :\nSTRUCT\n  x : INT;\nEND_STRUCT\nEND_TYPE\n"
FUNC_SQ = "FUNCTION F_Sq : LREAL\nVAR_INPUT\n  x : LREAL;\nEND_VAR\nF_Sq := x * x;\nEND_FUNCTION\n"
FB_BUMP = ("FUNCTION_BLOCK FB_A\nVAR\n  n : INT;\nEND_VAR\nn := n + 1;\nEND_FUNCTION_BLOCK\n"
           "METHOD Bump : INT\nVAR_INPUT\n  k : INT;\nEND_VAR\nn := n + k;\nBump := n;\n"
           "END_METHOD\n")


@pytest.mark.parametrize("body,decls,extra,what", [
    ("FOR i := 0 TO 3 DO\n  x := x + 1;\nEND_FOR", "i : INT; x : INT;", "", "a loop"),
    ("sName := CONCAT(sName, 'a');", "sName : STRING;", "", "STRING"),
    ("p := ADR(x);\np^ := 3;", "x : INT; p : POINTER TO INT;", "", "POINTER"),
    ("a.x := a.x + 1;\nb := a;", "a : ST_A; b : ST_A;", STRUCT_A, "memory copy"),
    ("y := F_Sq(2.0);", "y : LREAL;", FUNC_SQ, "FUNCTION call"),
    ("nRes := a.Bump(2);", "a : FB_A; nRes : INT;", FB_BUMP, "METHOD"),
    ("x := x + 1;", "x : LINT;", "", "64-bit integer"),
])
def test_what_the_compiled_path_cannot_take_is_refused_with_its_line(tmp_path, body, decls,
                                                                      extra, what):
    ref = plc_from(tmp_path, body, decls, extra=extra)
    with pytest.raises(PLCCompileError, match=what) as err:
        CompiledPLC(ref)
    assert "t.st:" in str(err.value) and "rthmt.plc_engine" in str(err.value)


def test_a_run_on_the_compiled_engine_refuses_a_loop_with_its_file_and_line(tmp_path, capsys):
    """`rthmt run` with rthmt.plc_engine = compiled on a copy of the dry rig's ST with a FOR
    loop in MAIN: the run fails (exit 7, as any PLC compile error found while the run is
    built) naming MAIN.st and the loop's line and the key to change, with no traceback."""
    import shutil

    from rthmt_mj.cli import main
    from rthmt_mj.errors import EXIT_FAILED

    src = SCENARIOS_DIR.parent / "rigs" / "dry" / "plc"
    st = tmp_path / "plc"
    shutil.copytree(src, st)
    lines = (st / "MAIN.st").read_text().splitlines()
    end_var = lines.index("END_VAR")
    lines[end_var:end_var] = ["    k34 : INT;"]
    lines[end_var + 2:end_var + 2] = ["FOR k34 := 1 TO 2 DO", "    k34 := k34;", "END_FOR"]
    (st / "MAIN.st").write_text("\n".join(lines) + "\n")
    code = main(["run", str(SCENARIOS_DIR / "rthmt_regular.toml"), "--no-report",
                 "--out", str(tmp_path / "r"), "--set", "duration_s=0.3",
                 "--set", f"rthmt.plc_sources={st}", "--set", "rthmt.plc_engine=compiled"])
    err = capsys.readouterr().err
    assert code == EXIT_FAILED, err
    assert f"MAIN.st:{end_var + 3}" in err and "does not take a loop" in err
    assert 'rthmt.plc_engine = "interpreted"' in err
    assert "Traceback" not in err


STD_BODY = """
fbT1(IN := bX, PT := T#5MS); fbT2(IN := bX, PT := T#3MS); fbT3(IN := bX, PT := T#4MS);
fbR(CLK := bX); fbF(CLK := bX);
fbC(CU := bX, RESET := bRs, PV := 3); fbD(CD := bX, LOAD := bRs, PV := 2);
bQ := fbT1.Q AND NOT fbT2.Q OR fbT3.Q OR fbR.Q OR fbF.Q OR fbC.Q OR fbD.Q;
tEt := fbT1.ET + fbT2.ET + fbT3.ET;
fY := SQRT(fA) + EXPT(fA, 1.5) + SIN(fA) + COS(fA) + EXP(fA) + LN(fA + 1.0) + ATAN(fA)
     + LIMIT(0.0, fA, 1.0) + SEL(bX, fA, 2.0 * fA) + ABS(-fA) + LOG(fA + 2.0) + ASIN(fA / 10.0);
fR32 := LREAL_TO_REAL(fY / 3.0);
nN := REAL_TO_DINT(fA * 1000.0);
nM := nN MOD 7;
nK := nN / 3;
nI16 := DINT_TO_INT(nN * 40000);
wW := DINT_TO_WORD(nN);
wSh := SHL(wW, 3); wSr := SHR(wW, 2); wRo := ROL(wW, 5); wRr := ROR(wW, 3);
wZ := (wW AND 16#0F0F) OR (wW XOR 16#00FF);
"""
STD_DECLS = """fbT1 : TON; fbT2 : TOF; fbT3 : TP; fbR : R_TRIG; fbF : F_TRIG; fbC : CTU; fbD : CTD;
bX : BOOL; bRs : BOOL; bQ : BOOL; tEt : TIME; fA : LREAL; fY : LREAL; fR32 : REAL;
nN : DINT; nM : DINT; nK : DINT; nI16 : INT; wW : WORD; wSh : WORD; wSr : WORD; wRo : WORD;
wRr : WORD; wZ : WORD;"""


@pytest.mark.parametrize("fp_exceptions", [True, False])
def test_the_standard_blocks_and_functions_equal_the_interpreter(tmp_path, fp_exceptions):
    """The timers, edges, counters and the standard functions the shipped ST does not all
    use, in lock step over 200 scans of a pattern of inputs, with the task's floating-point
    exceptions on and off."""
    from rthmt_mj.plc.runtime import PLC

    path = tmp_path / "t.st"
    path.write_text(f"PROGRAM T\nVAR\n{STD_DECLS}\nEND_VAR\n{STD_BODY}\nEND_PROGRAM\n")
    ref = PLC.from_files([path], ["T"], fp_exceptions=fp_exceptions)
    step = Lockstep(ref, fp_exceptions)
    for k in range(200):
        ref.write("T.bX", (k // 3) % 2 == 0 or k % 11 == 0)
        ref.write("T.bRs", k % 37 == 0)
        # exceptions off: negative values too (SQRT, LN, EXPT give NaN); on: one at scan 150
        # stops the PLC (SQRT of a negative number)
        negative = (k % 2) * 0.5 if not fp_exceptions else (10.0 if k == 149 else 0.0)
        ref.write("T.fA", 0.37 * (k % 23) - negative)
        step.scan()
        if ref.stopped:
            break
    assert not step.mismatch, step.mismatch
    assert step.comp.stopped == ref.stopped == fp_exceptions
    assert step.scans == (150 if fp_exceptions else 200)
    if fp_exceptions:
        assert str(step.comp.fault) == str(ref.fault) and "SQRT(" in str(ref.fault)


def test_the_kernel_folder_keeps_the_newest(tmp_path, monkeypatch):
    """Generated kernels are kept as the PLC cache keeps its entries: the newest used, each
    with its numba cache files, the older ones removed."""
    import os

    (tmp_path / "__pycache__").mkdir()
    for k in range(5):
        (tmp_path / f"plc_{k}.py").write_text("")
        (tmp_path / "__pycache__" / f"plc_{k}.scan-1.py311.nbi").write_text("")
        os.utime(tmp_path / f"plc_{k}.py", (1000 + k, 1000 + k))
    monkeypatch.setattr(flat, "MAX_KERNELS", 2)
    flat._prune(tmp_path)
    assert sorted(p.name for p in tmp_path.rglob("*") if p.is_file()) == [
        "plc_3.py", "plc_3.scan-1.py311.nbi", "plc_4.py", "plc_4.scan-1.py311.nbi"]


def test_a_value_beyond_int64_is_refused_not_wrapped(tmp_path):
    """A ULINT whose code needs no wrap compiles, but a value int64 cannot hold is refused
    (initial or written), never stored modulo 2**64."""
    comp = CompiledPLC(plc_from(tmp_path, "y := x;", "x : ULINT; y : ULINT;"))
    comp.write("T.x", 2**63 - 1)
    comp.scan()
    assert comp.read("T.y") == 2**63 - 1
    with pytest.raises(PLCCompileError, match="int64"):
        comp.write("T.x", 2**64 - 1)
    with pytest.raises(PLCCompileError, match="int64"):
        CompiledPLC(plc_from(tmp_path, "y := x;",
                             "x : ULINT := 18446744073709551615; y : ULINT;", name="u.st"))
