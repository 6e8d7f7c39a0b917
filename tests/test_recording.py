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


def test_sigkill_before_the_first_part_leaves_no_empty_timeseries(tmp_path):
    """Killed as soon as its run folder exists (before the first part, while the PLC and the
    FEM start): no timeseries/ folder that polars or pandas would fail on (issue 36)."""
    import polars as pl

    out = tmp_path / "run"
    proc = subprocess.Popen([sys.executable, "-m", "rthmt_mj.cli", "run",
                             str(ROOT / "rthmt_mj" / "scenarios" / "rthmt_regular.toml"), "--out",
                             str(out), "--no-report"], cwd=ROOT,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not out.is_dir():
        time.sleep(0.01)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert out.is_dir()
    parts = out / "timeseries"
    if parts.exists():  # the kill came after the first part: it must then be readable
        assert list(parts.glob("part-*.parquet"))
        assert pl.read_parquet(parts / "*.parquet").height > 0
    assert not [p for p in parts.glob(".*")] if parts.exists() else True


def test_the_first_part_appears_whole_with_its_folder(tmp_path):
    from rthmt_mj.record.timeseries import TimeSeriesWriter

    folder = tmp_path / "timeseries"
    writer = TimeSeriesWriter(folder, {"t_s": "f8"})
    writer.append((0.0,))
    assert not folder.exists()  # nothing on disk before the first part
    writer.flush()
    assert sorted(p.name for p in folder.iterdir()) == ["part-000000.parquet"]
    writer.append((0.001,))
    writer.close()
    assert sorted(p.name for p in folder.iterdir()) == ["part-000000.parquet",
                                                         "part-000001.parquet"]
    assert not list(tmp_path.glob(".*"))


def test_a_write_interrupted_mid_part_keeps_its_rows_for_the_close(tmp_path, monkeypatch):
    """SIGINT during a part's write (KeyboardInterrupt inside pyarrow): the rows stay in the
    writer and its count is unchanged, so the close writes them and the count matches the
    rows on disk (a .ci/lowest run found the count ahead of the files)."""
    import pyarrow.parquet as pq_module

    from rthmt_mj.record import timeseries as ts

    writer = ts.TimeSeriesWriter(tmp_path / "timeseries", {"t_s": "f8"})
    writer.append((0.0,))
    writer.flush()
    writer.append((0.001,))
    real = pq_module.write_table
    calls = {"n": 0}

    def interrupted(*a, **k):
        calls["n"] += 1
        if calls["n"] == 1:
            raise KeyboardInterrupt
        return real(*a, **k)

    monkeypatch.setattr(ts.pq, "write_table", interrupted)
    try:
        writer.flush()
    except KeyboardInterrupt:
        pass
    assert writer.rows_written == 1
    writer.close()
    assert writer.rows_written == 2
    assert len(read_timeseries(tmp_path)) == 2
