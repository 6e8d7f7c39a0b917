"""Exit codes say the outcome (issue 19 item 1, docs/reference/exit-codes.md): completed 0, bad
input 2, tripped 6, failed 7, interrupted 130; a campaign records every run's outcome and goes
on; SIGINT stops `rthmt run` and `rthmt sweep` cleanly, keeping what is finished."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from rthmt_mj.cli import main
from rthmt_mj.errors import (EXIT_BAD_INPUT, EXIT_FAILED, EXIT_INTERRUPTED, EXIT_TRIPPED,
                             outcome_exit_code)

ROOT = Path(__file__).resolve().parents[1]
SCEN = ROOT / "rthmt_mj" / "scenarios"
ENV = {**os.environ, "PYTHONPATH": str(ROOT)}


def _summary(folder: Path) -> dict:
    return json.loads((folder / "summary.json").read_text())


def test_the_codes_are_distinct():
    codes = [outcome_exit_code(o) for o in ("completed", "tripped", "failed", "interrupted")]
    assert codes == [0, EXIT_TRIPPED, EXIT_FAILED, EXIT_INTERRUPTED]
    assert len(set(codes + [EXIT_BAD_INPUT])) == 5


def test_completed_is_0(tmp_path):
    assert main(["run", str(SCEN / "drive_step.toml"), "--out", str(tmp_path / "r"),
                 "--no-report", "--set", "duration_s=0.3"]) == 0
    assert _summary(tmp_path / "r")["outcome"] == "completed"


def test_tripped_is_6(tmp_path, capsys):
    """The link lost at 1 s: the PLC's watchdog trips the rig."""
    code = main(["run", str(SCEN / "rthmt_regular.toml"), "--out", str(tmp_path / "r"),
                 "--no-report", "--set", "duration_s=3", "--set", "link.fault=\"lost\"",
                 "--set", "link.fault_time_s=1.0", "--set", "rthmt.stop_after_trip_s=0.2", "--set", "reference.enabled=false"])
    summary = _summary(tmp_path / "r")
    assert (code, summary["outcome"]) == (EXIT_TRIPPED, "tripped")
    assert "watchdog" in summary["trip_cause"]
    assert "cause: " in capsys.readouterr().out


def test_failed_is_7_with_one_line_and_the_summary(tmp_path):
    """A run that starts and cannot go on (here the spring leaves its range at once on a
    coarse physics step): one line on stderr, summary.json says failed and why, the
    traceback is kept in error.txt for a bug report."""
    out = tmp_path / "r"
    proc = subprocess.run([sys.executable, "-m", "rthmt_mj.cli", "run", str(SCEN / "decay.toml"),
                           "--out", str(out), "--no-report", "--set", "rig.physics_step_s=0.01",
                           "--set", "cycle_s=0.01", "--set", "duration_s=0.5"],
                          capture_output=True, text=True, env=ENV, timeout=120)
    assert proc.returncode == EXIT_FAILED, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("rthmt: error: run failed")
    summary = _summary(out)
    assert summary["outcome"] == "failed" and "SpringRangeError" in summary["error"]
    assert "Traceback" in (out / "error.txt").read_text()


def test_bad_input_is_2_and_leaves_nothing(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["run", str(SCEN / "decay.toml"), "--set", "rig.carriage_mass_kg=-1"]) == 2
    assert list(tmp_path.iterdir()) == []


def test_mujoco_warnings_are_recorded_not_printed(tmp_path):
    """A carriage of 0.1 kg on the 15 kg rig's gains: MuJoCo warns (raw, it would print to
    stderr and write MUJOCO_LOG.TXT); the run's one error line and summary.json carry it."""
    out = tmp_path / "r"
    proc = subprocess.run([sys.executable, "-m", "rthmt_mj.cli", "run", str(SCEN / "decay.toml"),
                           "--out", str(out), "--no-report", "--set", "rig.carriage_mass_kg=0.1",
                           "--set", "rig.physics_step_s=0.001", "--set", "duration_s=1",
                           "--set", "drive.kv_per_s=5000"],
                          capture_output=True, text=True, env=ENV, timeout=120, cwd=tmp_path)
    assert "WARNING" not in proc.stderr and "RuntimeWarning" not in proc.stderr
    assert len(proc.stderr.strip().splitlines()) <= 1
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()
    summary = _summary(out)
    if summary["outcome"] == "failed":  # MuJoCo's instability: the run's error and warning
        assert proc.returncode == EXIT_FAILED
        assert any(w.startswith("MuJoCo: ") for w in summary["warnings"])
    else:
        assert proc.returncode == 0


def _wait_for(predicate, timeout_s=120.0):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(0.05)
    return False


def test_sigint_stops_a_run_and_keeps_its_recording(tmp_path):
    out = tmp_path / "r"
    proc = subprocess.Popen([sys.executable, "-m", "rthmt_mj.cli", "run",
                             str(SCEN / "decay.toml"), "--out", str(out), "--no-report",
                             "--set", "duration_s=600"], stderr=subprocess.PIPE, text=True,
                            env=ENV)
    assert _wait_for(lambda: len(list(out.glob("timeseries/part-*.parquet"))) >= 2)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == EXIT_INTERRUPTED
    assert err.strip().splitlines() == ["rthmt: interrupted"]
    summary = _summary(out)
    assert summary["outcome"] == "interrupted"
    import pandas as pd

    assert len(pd.read_parquet(out / "timeseries")) == summary["rows"] > 0


def test_a_run_stopped_in_start_up_leaves_no_empty_timeseries(tmp_path):
    """SIGTERM before the first part is written: no timeseries/ folder that readers choke
    on; the summary says interrupted."""
    out = tmp_path / "r"
    proc = subprocess.Popen([sys.executable, "-m", "rthmt_mj.cli", "run",
                             str(SCEN / "decay.toml"), "--out", str(out), "--no-report",
                             "--set", "duration_s=600"], stderr=subprocess.PIPE, text=True,
                            env=ENV)
    assert _wait_for(lambda: (out / "timeseries").is_dir(), 60)
    proc.send_signal(signal.SIGTERM)
    proc.communicate(timeout=60)
    assert proc.returncode == EXIT_INTERRUPTED
    parts = list(out.glob("timeseries/part-*.parquet"))
    assert parts or not (out / "timeseries").exists()
    assert _summary(out)["outcome"] == "interrupted"


CAMPAIGN = """name = "codes"
scenario = "{scenario}"
overrides = ["duration_s=0.5"]
seeds = 1
metrics = ["outcome", "nope"]
[grid]
"rig.carriage_mass_kg" = [15.0, 14.0, 13.0]
"""


def test_sweep_records_failures_goes_on_and_exits_7(tmp_path, capsys):
    """The middle run fails (its scenario gets a coarse physics step, found at run time);
    the other two are done; the exit is 7; an unknown metric is warned about."""
    spec = tmp_path / "c.toml"
    spec.write_text(CAMPAIGN.format(scenario=SCEN / "decay.toml").replace(
        "[15.0, 14.0, 13.0]", "[0.0005, 0.01, 0.0005]").replace(
        "rig.carriage_mass_kg", "rig.physics_step_s").replace(
        '"duration_s=0.5"', '"duration_s=0.5", "cycle_s=0.01"'))
    code = main(["sweep", str(spec), "--out", str(tmp_path / "out")])
    captured = capsys.readouterr()
    assert code == EXIT_FAILED
    assert "3 of 3 runs, 1 failed" in captured.out
    assert "'nope' is in no run's summary.json" in captured.err
    import pandas as pd

    frame = pd.read_parquet(tmp_path / "out" / "campaign.parquet")
    assert list(frame["metric:outcome"]) == ["completed", "failed", "completed"]


def test_sigint_stops_a_sweep_and_it_resumes(tmp_path):
    spec = tmp_path / "c.toml"
    spec.write_text(CAMPAIGN.format(scenario=SCEN / "decay.toml").replace(
        "[15.0, 14.0, 13.0]", "[15.0, 14.0, 13.0, 12.0, 11.0, 10.0]").replace(
        '["outcome", "nope"]', '["outcome"]').replace("duration_s=0.5", "duration_s=3"))
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "rthmt_mj.cli", "sweep", str(spec), "--out",
                             str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env=ENV)
    assert _wait_for(lambda: len(list(out.glob("runs/*/summary.json"))) >= 2)
    proc.send_signal(signal.SIGINT)
    stdout, err = proc.communicate(timeout=120)
    assert proc.returncode == EXIT_INTERRUPTED, err
    assert "interrupted" in err and "Traceback" not in err
    import pandas as pd

    finished = pd.read_parquet(out / "campaign.parquet")
    assert 2 <= len(finished) < 6 and set(finished["status"]) == {"done"}
    outcomes = {p.parent.name: _summary(p.parent)["outcome"]
                for p in out.glob("runs/*/summary.json")}
    assert set(outcomes.values()) <= {"completed", "interrupted"}
    # the same command resumes: finished runs reused, the interrupted one run again
    assert main(["sweep", str(spec), "--out", str(out)]) == 0
    frame = pd.read_parquet(out / "campaign.parquet")
    assert len(frame) == 6 and set(frame["metric:outcome"]) == {"completed"}
    assert frame["reused"].map(str).eq("True").sum() == len(finished)


@pytest.mark.skipif(sys.platform != "linux", reason="ports and process groups")
def test_twin_with_no_bridge_is_failed_not_completed(tmp_path):
    """`rthmt twin` that no `rthmt bridge` ever reached: RTHMT never started, so the run is
    failed (exit 7) and says why."""
    from tcp_ports import free_port

    out = tmp_path / "t"
    proc = subprocess.run([sys.executable, "-m", "rthmt_mj.cli", "twin",
                           str(SCEN / "rthmt_regular.toml"), "--out", str(out), "--no-report",
                           "--ads-port", str(free_port()), "--set", "duration_s=1.5",
                           "--set", "reference.enabled=false"],
                          capture_output=True, text=True, env=ENV, timeout=180)
    assert proc.returncode == EXIT_FAILED, proc.stderr
    summary = _summary(out)
    assert summary["outcome"] == "failed"
    assert "no numerical side connected" in summary["trip_cause"]


def test_twin_refuses_a_binding_beyond_loopback_without_an_allow_list(tmp_path, capsys):
    code = main(["twin", str(SCEN / "rthmt_regular.toml"), "--ip", "0.0.0.0", "--out",
                 str(tmp_path / "t")])
    assert code == EXIT_BAD_INPUT
    assert "--ads-allow" in capsys.readouterr().err
    assert not (tmp_path / "t").exists()


def test_twin_refuses_a_force_symbol_of_the_wrong_type(tmp_path, capsys):
    sym = tmp_path / "sym.toml"
    sym.write_text('force = "MAIN.bDelayComp"\n')  # a BOOL of MAIN
    code = main(["twin", str(SCEN / "rthmt_regular.toml"), "--symbols", str(sym), "--out",
                 str(tmp_path / "t"), "--set", "duration_s=1"])
    err = capsys.readouterr().err
    assert code == EXIT_BAD_INPUT, err
    assert "key 'force'" in err and "BOOL" in err
    assert not (tmp_path / "t").exists()


def _children(pid: int) -> list[int]:
    try:
        text = Path(f"/proc/{pid}/task/{pid}/children").read_text()
    except OSError:
        return []
    return [int(p) for p in text.split()]


@pytest.mark.skipif(sys.platform != "linux", reason="/proc")
def test_twin_says_why_when_its_ads_server_dies(tmp_path):
    """The ADS server process killed under the running twin: the twin notices within 50
    cycles, and the run ends failed with the server's end as its cause (with a bridge
    attached, the PLC's link fault trips the rig: drives off)."""
    from tcp_ports import free_port

    out, port = tmp_path / "t", free_port()
    proc = subprocess.Popen([sys.executable, "-m", "rthmt_mj.cli", "twin",
                             str(SCEN / "rthmt_regular.toml"), "--out", str(out), "--no-report",
                             "--ads-port", str(port), "--set", "duration_s=3",
                             "--set", "reference.enabled=false"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=ENV)
    from ads_fuzz import alive

    assert _wait_for(lambda: alive(port), 120)
    servers = _children(proc.pid)
    assert servers
    for pid in servers:
        os.kill(pid, signal.SIGKILL)
    proc.communicate(timeout=120)
    assert proc.returncode == EXIT_FAILED
    summary = _summary(out)
    assert summary["outcome"] == "failed"
    assert "the ADS server process ended" in summary["trip_cause"]


def test_compare_records_a_failed_case_and_goes_on(tmp_path, capsys):
    spec = tmp_path / "cmp.toml"
    spec.write_text(f'''name = "codes"
metrics = ["outcome"]
[[case]]
label = "fails"
scenario = "{SCEN / 'decay.toml'}"
overrides = ["rig.physics_step_s=0.01", "cycle_s=0.01", "duration_s=0.5"]
[[case]]
label = "completes"
scenario = "{SCEN / 'drive_step.toml'}"
overrides = ["duration_s=0.3"]
''')
    code = main(["compare", str(spec), "--out", str(tmp_path / "out")])
    captured = capsys.readouterr()
    assert code == EXIT_FAILED
    assert "failed fails: SpringRangeError" in captured.out
    rows = json.loads((tmp_path / "out" / "comparison.json").read_text())["rows"]
    assert [r["outcome"] for r in rows] == ["failed", "completed"]


def test_sigterm_is_not_swallowed_by_an_except_exception_on_the_way():
    """A SIGTERM that arrives inside code catching Exception (the PLC cache rebuilding what
    it cannot read, say) still stops the run: seen once as a run that went on to exit 0."""
    from rthmt_mj import guard

    with pytest.raises(guard.Terminated):
        with guard.RunGuard():
            try:
                os.kill(os.getpid(), signal.SIGTERM)
                time.sleep(1.0)
            except Exception:  # noqa: BLE001 - what the test is about
                pass
