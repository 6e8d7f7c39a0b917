import json
import subprocess
import sys

from tests.plc_helpers import ST_DIR

ROOT = ST_DIR.parents[3]


def _run(*args):
    return subprocess.run([sys.executable, "-m", "rthmt_mj.cli", "plc", "run", *args],
                          capture_output=True, text=True, cwd=ROOT)


def test_plc_run_json(tmp_path):
    path = tmp_path / "count.st"
    path.write_text("PROGRAM Count\nVAR\n u : UINT := 65534;\n n : INT;\nEND_VAR\n"
                    "u := u + 1;\nn := n + step;\nEND_PROGRAM\n"
                    "PROGRAM Other\nVAR\n step : INT := 2;\nEND_VAR\nEND_PROGRAM\n")
    path.write_text(path.read_text().replace("n := n + step;", "n := n + Other.step;"))
    proc = _run(str(path), "--cycles", "5", "--watch", "u", "--watch", "Count.n",
                "--set", "Other.step=3", "--json")
    assert proc.returncode == 0, proc.stderr
    data = json.loads(proc.stdout)
    assert data == {"cycles": 5, "values": {"u": 3, "Count.n": 15}}


def test_plc_run_rig_programs():
    files = [str(p) for p in sorted(ST_DIR.glob("*.st"))]
    proc = _run(*files, "--program", "MAIN", "--cycles", "100", "--set",
                "EnvironmentalForcing.TurnOnWaves=TRUE", "--watch", "GVL.motorpos2", "--json")
    assert proc.returncode == 0, proc.stderr
    data = json.loads(proc.stdout)
    assert data["cycles"] == 100 and data["values"]["GVL.motorpos2"] > 0


def test_plc_errors_are_one_line(tmp_path):
    path = tmp_path / "bad.st"
    path.write_text("PROGRAM B\nVAR\n a : INT;\nEND_VAR\na := a + ;\nEND_PROGRAM\n")
    proc = _run(str(path), "--cycles", "1")
    assert proc.returncode != 0
    assert "bad.st:5:" in proc.stderr and "Traceback" not in proc.stderr
    proc = _run(str(tmp_path / "none.st"), "--cycles", "1")
    assert proc.returncode != 0 and "not found" in proc.stderr
