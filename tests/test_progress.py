"""Progress where a user waits: on a terminal one updating line with done of total and the
time left; nothing off a terminal or under CI."""
import io
import os
import pty
import subprocess
import sys
from pathlib import Path

from rthmt_mj.progress import Progress

ROOT = Path(__file__).resolve().parents[1]


def test_progress_line_counts_and_estimates():
    out = io.StringIO()
    bar = Progress("sweep", 4, stream=out, enabled=True)
    bar.advance()
    bar.advance(reused=True)
    bar.stage("case b")
    bar.close()
    text = out.getvalue()
    assert text.startswith("\rsweep: 1/4") and "\rsweep: 2/4" in text
    assert "left" in text and text.endswith("case b\n")
    quiet = io.StringIO()
    Progress("sweep", 4, stream=quiet, enabled=False).advance()
    assert quiet.getvalue() == ""


def _campaign(tmp_path):
    spec = tmp_path / "c.toml"
    spec.write_text(f'name = "t"\nscenario = "{ROOT / "rthmt_mj" / "scenarios" / "decay.toml"}"\n'
                    'overrides = ["duration_s=0.5"]\nseeds = 1\nmetrics = ["outcome"]\n'
                    '[grid]\n"rig.carriage_mass_kg" = [10.0, 15.0]\n')
    return spec


def test_sweep_shows_progress_on_a_terminal_only(tmp_path):
    env = {k: v for k, v in os.environ.items() if k != "CI"}
    master, slave = pty.openpty()
    proc = subprocess.run([sys.executable, "-m", "rthmt_mj.cli", "sweep", str(_campaign(tmp_path)),
                           "--out", str(tmp_path / "a")], stdout=subprocess.PIPE, stderr=slave,
                          cwd=ROOT, env=env, text=True)
    os.close(slave)
    seen = b""
    while True:
        try:
            chunk = os.read(master, 4096)
        except OSError:
            break
        if not chunk:
            break
        seen += chunk
    os.close(master)
    assert proc.returncode == 0
    text = seen.decode()
    assert "sweep: 1/2" in text and "sweep: 2/2" in text and "left" in text
    off = subprocess.run([sys.executable, "-m", "rthmt_mj.cli", "sweep", str(_campaign(tmp_path)),
                          "--out", str(tmp_path / "b")], capture_output=True, text=True, cwd=ROOT,
                         env=env)
    assert off.returncode == 0 and off.stderr == ""


def test_fem_bench_is_quiet_off_a_terminal():
    proc = subprocess.run([sys.executable, "-m", "rthmt_mj.cli", "fem", "bench",
                           str(ROOT / "rthmt_mj" / "scenarios" / "decks" / "asgard_b_2line.txt"),
                           "--duration", "4", "--json"], capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == "" and proc.stdout.lstrip().startswith("{")
