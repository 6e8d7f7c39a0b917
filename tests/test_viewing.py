"""Rerun recording read back with Rerun's own reader, report.html in headless Chromium,
report regeneration, quiet progress off a terminal."""
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from rthmt_mj.run import Viewer, run_file

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def rthmt_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("view") / "run"
    run_file(ROOT / "scenarios" / "rthmt_regular.toml", ["duration_s=6"], out_dir=out,
             viewer=Viewer(save=True))
    return out


def _counts(rrd: Path) -> dict:
    from rerun.chunk import RrdReader

    counts = {}
    for chunk in RrdReader(rrd).stream():
        counts[chunk.entity_path] = counts.get(chunk.entity_path, 0) + chunk.num_rows
    return counts


def test_recording_has_the_rig_the_lines_and_the_series(rthmt_run):
    counts = _counts(rthmt_run / "recording.rrd")
    # time series at 200 Hz (plus one static row naming the series)
    for entity in ("/series/surge/carriage", "/series/force/fem_command",
                   "/series/force/springs_rings", "/series/drive/mooring_set_point",
                   "/series/drive/mooring_actual", "/series/link/delay_ms"):
        assert counts[entity] == 6 * 200 + 1, entity
    # the rig in 3D at 50 Hz, the mooring lines at 25 Hz once the FEM runs (from 0.5 s)
    assert counts["/rig/wagons"] == counts["/rig/springs"] == 6 * 50
    assert counts["/mooring/line_1"] == counts["/mooring/line_2"] == pytest.approx(5.5 * 25, abs=2)
    assert counts["/mooring/seabed"] == counts["/rig/rail"] == 1
    # and the full 1 ms series is still in the Parquet parts
    import pandas as pd

    assert len(pd.read_parquet(rthmt_run / "timeseries")) == 6000


def test_a_trip_is_an_event(tmp_path):
    out = tmp_path / "run"
    run_file(ROOT / "scenarios" / "instability.toml", ["duration_s=8", "reference.enabled=false"],
             out_dir=out, viewer=Viewer(save=True), report=False)
    assert _counts(out / "recording.rrd")["/events/trip"] == 1


def _chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


def test_report_html_loads_without_console_errors_and_shows_its_plots(rthmt_run):
    exe = _chromium()
    if exe is None:
        if os.environ.get("CI"):
            pytest.fail("chromium is missing; .ci/run installs Debian's chromium")
        pytest.skip("chromium not installed here (.ci/run installs it)")
    page = rthmt_run / "report.html"
    proc = subprocess.run([exe, "--headless", "--no-sandbox", "--disable-gpu",
                           "--disable-background-networking", "--disable-component-update",
                           "--disable-sync", "--no-first-run", "--enable-logging=stderr", "--v=0",
                           f"--user-data-dir={rthmt_run / 'chrome-profile'}", "--dump-dom",
                           page.as_uri()], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert 'data-plots-shown="1"' in proc.stdout
    console_errors = [line for line in proc.stderr.splitlines()
                      if "CONSOLE" in line and ("Error" in line or "Uncaught" in line)]
    assert not console_errors, console_errors


def test_report_command_remakes_png_and_html(rthmt_run):
    for name in ("report.png", "report.html"):
        (rthmt_run / name).unlink()
    proc = subprocess.run([sys.executable, "-m", "rthmt_mj.cli", "report", str(rthmt_run)],
                          capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    assert (rthmt_run / "report.png").stat().st_size > 20_000
    html = (rthmt_run / "report.html").read_text()
    assert "J2" in html and "data:image/png;base64," in html


def test_view_without_a_recording_is_a_clear_error(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "rthmt_mj.cli", "view", str(tmp_path)],
                          capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode != 0 and "no recording" in proc.stderr


def test_progress_stays_quiet_off_a_terminal(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "rthmt_mj.cli", "run",
                           str(ROOT / "scenarios" / "rthmt_regular.toml"), "--set", "duration_s=2",
                           "--set", "reference.enabled=false", "--no-report", "--out",
                           str(tmp_path / "r")], capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    assert "real time" not in proc.stderr and "\r" not in proc.stderr
    summary = json.loads((tmp_path / "r" / "summary.json").read_text())
    assert summary["outcome"] == "completed"
