"""The time series survives SIGKILL: every part on disk is complete and readable."""
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pyarrow.parquet as pq

from rthmt_mj.record.timeseries import read_timeseries

ROOT = Path(__file__).resolve().parents[1]


def test_sigkill_keeps_the_data_up_to_the_last_second(tmp_path):
    out = tmp_path / "run"
    proc = subprocess.Popen([sys.executable, "-m", "rthmt_mj.cli", "run",
                             str(ROOT / "rthmt_mj" / "scenarios" / "decay.toml"), "--out", str(out),
                             "--set", "duration_s=600", "--no-report"], cwd=ROOT,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    parts = out / "timeseries"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        if parts.is_dir() and len(list(parts.glob("part-*.parquet"))) >= 3:
            break
        time.sleep(0.05)
    time.sleep(0.3)
    killed_at = time.monotonic()
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    files = sorted(parts.glob("part-*.parquet"))
    assert len(files) >= 3
    newest = max(f.stat().st_mtime for f in files)
    # parts are flushed at least every 0.5 s of wall time: nothing older than 1 s is lost
    assert time.time() - newest < 1.0 + (time.monotonic() - killed_at)
    for f in files:
        pq.read_table(f)  # each part is complete
    table = read_timeseries(out)
    t = table.column("t_s").to_numpy()
    assert (t[1:] > t[:-1]).all()
    assert not (out / "summary.json").exists()
