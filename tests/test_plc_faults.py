"""Never unsafe (issue 15 item 4): any fault inside a scan stops the PLC with file:line and
its outputs at their safe values; floating-point faults follow TwinCAT's task option (on:
they stop the PLC, as TwinCAT's default; off: IEEE NaN/inf)."""
import json
import re
import math
import subprocess
import sys

import pytest

from rthmt_mj.plc import stdlib
from rthmt_mj.plc.iomap import IOMap
from rthmt_mj.plc.runtime import PLC

PROG = """PROGRAM T
VAR
    ctrl AT %Q* : UINT;
    target AT %Q* : DINT;
    n : DINT;
    x : LREAL;
    go : BOOL;
    big : DINT := 2000000000;
END_VAR
ctrl := 16#E000;
target := 12345;
{body}
END_PROGRAM
"""


def plc_with(tmp_path, body: str, **kw) -> PLC:
    path = tmp_path / "t.st"
    path.write_text(PROG.format(body=body))
    iomap = IOMap(outputs={"T.ctrl": "ctrl_word", "T.target": "target_counts"},
                  safe={"ctrl_word": 0}, source="test")
    return PLC.from_files([path], ["T"], iomap=iomap, **kw)


# TwinCAT's task option Floating Point Exceptions (Beckhoff Infosys TE1400/TE1420, "Exception
# handling"): on by default, a divide-by-zero or an invalid operation stops the program;
# off, each gives its IEEE value. An overflow is +inf either way.
FP_FAULTS = [  # (expression, its IEEE value when the option is off)
    ("ASIN(2.0)", math.isnan), ("ACOS(-3.0)", math.isnan), ("SQRT(-1.0)", math.isnan),
    ("LN(-1.0)", math.isnan), ("LN(0.0)", lambda v: v == -math.inf),
    ("LOG(0.0)", lambda v: v == -math.inf), ("EXPT(0.0, -1.0)", lambda v: v == math.inf),
    ("EXPT(-8.0, 0.5)", math.isnan), ("SIN(EXP(1000.0))", math.isnan),
    ("1.0 / 0.0", lambda v: v == math.inf), ("-1.0 / 0.0", lambda v: v == -math.inf),
    ("0.0 / 0.0", math.isnan),
]
OVERFLOWS = [("EXP(1000.0)", lambda v: v == math.inf),
             ("EXPT(10.0, 400.0)", lambda v: v == math.inf)]


@pytest.mark.parametrize("expr, check", FP_FAULTS)
def test_with_fp_exceptions_on_an_invalid_operation_stops_the_plc(tmp_path, expr, check):
    plc = plc_with(tmp_path, f"x := {expr};")
    plc.scan()
    _assert_stopped_safe(plc, f"{tmp_path / 't.st'}:12:", "floating")


@pytest.mark.parametrize("expr, check", FP_FAULTS + OVERFLOWS)
def test_with_fp_exceptions_off_every_one_gives_its_ieee_value(tmp_path, expr, check):
    plc = plc_with(tmp_path, f"x := {expr};", fp_exceptions=False)
    plc.scan()
    assert not plc.stopped and check(plc.read("T.x"))


@pytest.mark.parametrize("expr, check", OVERFLOWS)
def test_an_overflow_is_inf_with_fp_exceptions_on(tmp_path, expr, check):
    plc = plc_with(tmp_path, f"x := {expr};")
    plc.scan()
    assert not plc.stopped and check(plc.read("T.x"))


def test_the_st_guards_see_the_nan(tmp_path):
    plc = plc_with(tmp_path, "x := ASIN(2.0); IF x <> x THEN ctrl := 0; END_IF",
                   fp_exceptions=False)
    plc.scan()
    assert not plc.stopped and plc.outputs["ctrl_word"] == 0


def _assert_stopped_safe(plc, file_line, needle):
    assert plc.stopped
    assert isinstance(plc.fault, Exception) and needle in str(plc.fault)
    assert str(plc.fault).startswith(file_line), str(plc.fault)
    assert plc.outputs == {"ctrl_word": 0, "target_counts": 0}
    assert plc.read("T.ctrl") == 0 and plc.read("T.target") == 0  # the %Q* memory too
    before = plc.cycles
    plc.scan()  # a stopped PLC does not scan
    assert plc.cycles == before and plc.outputs["ctrl_word"] == 0


def test_an_endless_loop_is_aborted_by_the_cycle_watchdog(tmp_path):
    plc = plc_with(tmp_path, "go := TRUE;\nWHILE go DO\n    n := n + 1;\nEND_WHILE", watchdog_s=0.02)
    plc.scan()
    _assert_stopped_safe(plc, f"{tmp_path / 't.st'}:13:", "cycle watchdog")
    assert "20 ms" in str(plc.fault)


@pytest.mark.parametrize("body, line", [
    ("FOR n := 0 TO big DO\n    x := x + 1.0;\nEND_FOR", 12),
    ("REPEAT\n    n := n + 1;\nUNTIL FALSE\nEND_REPEAT", 12),
])
def test_long_loops_are_bounded(tmp_path, body, line):
    plc = plc_with(tmp_path, body, watchdog_s=0.02)
    plc.scan()
    _assert_stopped_safe(plc, f"{tmp_path / 't.st'}:{line}:", "cycle watchdog")


def test_a_plc_exception_stops_safely(tmp_path):
    plc = plc_with(tmp_path, "n := n / 0;")
    plc.scan()
    _assert_stopped_safe(plc, f"{tmp_path / 't.st'}:12:", "division by zero")


def test_recursion_stops_safely(tmp_path):
    path = tmp_path / "t.st"
    path.write_text("FUNCTION F_Deep : DINT\nVAR_INPUT\n    k : DINT;\nEND_VAR\n"
                    "F_Deep := F_Deep(k + 1);\nEND_FUNCTION\n" + PROG.format(body="n := F_Deep(0);"))
    plc = PLC.from_files([path], ["T"], iomap=IOMap(outputs={"T.ctrl": "ctrl_word", "T.target":
                                                             "target_counts"}, source="t"))
    plc.scan()
    assert plc.stopped and "stack overflow" in str(plc.fault)
    assert str(plc.fault).startswith(f"{path}:5:")
    assert plc.outputs == {"ctrl_word": 0, "target_counts": 0}


def test_any_python_error_inside_a_scan_stops_safely(tmp_path, monkeypatch):
    plc = plc_with(tmp_path, "x := LIMIT(0.0, x, 1.0);")
    plc.scan()
    assert not plc.stopped and plc.outputs["ctrl_word"] == 0xE000

    def broken(*_):
        raise KeyError("boom")
    monkeypatch.setattr(plc.project.namespace["STD"], "limit", broken)  # this PLC's library
    plc.scan()
    _assert_stopped_safe(plc, f"{tmp_path / 't.st'}:12:", "internal error in the scan (KeyError")


def test_plc_run_reports_the_stop_in_json_and_exits_non_zero(tmp_path):
    path = tmp_path / "t.st"
    path.write_text(PROG.format(body="WHILE TRUE DO\n    n := n + 1;\nEND_WHILE"))
    proc = subprocess.run([sys.executable, "-m", "rthmt_mj.cli", "plc", "run", str(path),
                           "--cycles", "5", "--watch", "T.ctrl", "--watchdog-ms", "20", "--json"],
                          capture_output=True, text=True, timeout=60)
    from rthmt_mj import errors as rthmt_errors
    assert proc.returncode == getattr(rthmt_errors, "EXIT_FAILED", 1), proc.stderr
    assert proc.returncode != 0
    data = json.loads(proc.stdout)
    assert data["stopped"] is True and data["cycles"] == 0
    assert data["fault"].startswith(f"{path}:12:") and "cycle watchdog" in data["fault"]
    assert data["values"] == {"T.ctrl": 0}


@pytest.mark.parametrize("args, needle", [
    (["--cycle-ms", "nan"], "--cycle-ms must be a positive number"),
    (["--cycle-ms", "-1"], "--cycle-ms must be a positive number"),
    (["--watch", "T.n[abc]"], "'T.n[abc]': the index must be an integer"),
    (["--watch", "T.n[1]"], "'T.n[1]' is not an array"),
    (["--set", "T.go=abc"], "--set T.go: 'T.go' is a BOOL: cannot write 'abc'"),
    (["--set", "T.n=TRUE"], "--set T.n: 'T.n' is a DINT: cannot write True"),
    (["--set", "T.n=nan"], "--set T.n: 'T.n' is a DINT: cannot write nan"),
    (["--set", "T=1"], "unknown symbol 'T'"),
    (["--watchdog-ms", "0"], "--watchdog-ms must be a positive number"),
])
def test_plc_run_bad_options_are_one_clear_line(tmp_path, args, needle):
    path = tmp_path / "t.st"
    path.write_text(PROG.format(body=""))
    proc = subprocess.run([sys.executable, "-m", "rthmt_mj.cli", "plc", "run", str(path),
                           "--cycles", "1", *args], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert proc.stderr.count("\n") == 1 and needle in proc.stderr, proc.stderr


def test_whole_arrays_and_instances_cannot_be_written(tmp_path):
    path = tmp_path / "t.st"
    path.write_text("PROGRAM T\nVAR\n a : ARRAY[0..2] OF INT;\n e : R_TRIG;\nEND_VAR\n"
                    "END_PROGRAM\n")
    plc = PLC.from_files([path])
    for name, value in (("T.a", 1), ("T.e", True)):
        with pytest.raises(Exception, match="one by one"):
            plc.write(name, value)


def test_a_fault_in_the_hybrid_loop_ends_the_run_as_a_failure_with_its_recording(monkeypatch):
    """The loop's trip path: the PLC stops (here a Python error inside MAIN's EXPT after 1 s),
    the run ends 'failed' with the PLC's file:line, and the rows up to the stop are kept."""
    from tests.rthmt_helpers import hybrid

    calls = {"n": 0}
    real = stdlib.expt

    def expt(a, b):
        calls["n"] += 1
        if calls["n"] > 1000:
            raise ValueError("injected")
        return real(a, b)
    monkeypatch.setattr(stdlib, "expt", expt)
    result, data, _ = hybrid({"duration_s": 3.0})
    assert result.outcome == "failed"
    assert re.search(r"^PLC stopped: .*/rigs/dry/plc/\w+\.st:\d+: ", result.trip_cause)
    assert "injected" in result.trip_cause
    assert len(result.rows) > 900 and data["trip"][-1]
