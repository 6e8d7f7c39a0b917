"""Rerun recording read back with Rerun's own reader, report.html in headless Chromium,
report regeneration, quiet progress off a terminal."""
import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

from rthmt_mj.run import Viewer, run_file

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def rthmt_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("view") / "run"
    run_file(ROOT / "rthmt_mj" / "scenarios" / "rthmt_regular.toml", ["duration_s=6"], out_dir=out,
             viewer=Viewer(save=True))
    return out


def _counts(rrd: Path) -> dict:
    import warnings

    from rerun.chunk import RrdReader

    warnings.filterwarnings("ignore", "RRD file has no footer")  # a saved stream has none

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
    run_file(ROOT / "rthmt_mj" / "scenarios" / "instability.toml", ["duration_s=8", "reference.enabled=false"],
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
    for name in ("report.png", "report.svg", "report.html"):
        (rthmt_run / name).unlink()
    proc = subprocess.run([sys.executable, "-m", "rthmt_mj.cli", "report", str(rthmt_run)],
                          capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    assert (rthmt_run / "report.png").stat().st_size > 20_000
    assert "<svg" in (rthmt_run / "report.svg").read_text()[:2000]
    html = (rthmt_run / "report.html").read_text()
    assert "J2" in html and "data:image/png;base64," in html


def test_view_without_a_recording_is_a_clear_error(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "rthmt_mj.cli", "view", str(tmp_path)],
                          capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode != 0 and "no recording" in proc.stderr


def test_progress_stays_quiet_off_a_terminal(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "rthmt_mj.cli", "run",
                           str(ROOT / "rthmt_mj" / "scenarios" / "rthmt_regular.toml"), "--set", "duration_s=2",
                           "--set", "reference.enabled=false", "--no-report", "--out",
                           str(tmp_path / "r")], capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    assert "real time" not in proc.stderr and "\r" not in proc.stderr
    summary = json.loads((tmp_path / "r" / "summary.json").read_text())
    assert summary["outcome"] == "completed"


def test_view_without_a_display_points_to_the_web_viewer(rthmt_run):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    proc = subprocess.run([sys.executable, "-m", "rthmt_mj.cli", "view", str(rthmt_run)],
                          capture_output=True, text=True, cwd=ROOT, env=env)
    assert proc.returncode == 2
    assert "no display found" in proc.stderr and "rthmt view RUN --web" in proc.stderr


def _free_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _pull(proxy: str, path: Path, timeout_s: float = 60.0) -> Path:
    """Save what a Rerun gRPC server streams (`rerun --connect URL --save FILE`), until the
    file stops growing."""
    import signal

    proc = subprocess.Popen(["rerun", "--connect", proxy, "--save", str(path)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    deadline, size, still = time.monotonic() + timeout_s, -1, 0
    try:
        while time.monotonic() < deadline and still < 4:
            time.sleep(0.5)
            now = path.stat().st_size if path.exists() else -1
            still = still + 1 if now == size and now > 0 else 0
            size = now
    finally:
        os.killpg(proc.pid, signal.SIGINT)
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    return path


def _browser_console(exe: str, url: str, profile: Path, until: str, timeout_s: float = 150.0):
    """The console lines of a headless Chromium showing ``url``, read as they come until one
    contains ``until`` (the viewer's Wasm takes seconds to compile on a loaded machine, which
    --dump-dom's virtual time does not wait for)."""
    import signal
    import threading

    browser = subprocess.Popen([exe, "--headless", "--no-sandbox", "--enable-unsafe-swiftshader",
                                "--use-angle=swiftshader", "--enable-logging=stderr", "--v=0",
                                "--disable-background-networking", "--no-first-run",
                                "--remote-debugging-port=0", f"--user-data-dir={profile}", url],
                               stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                               start_new_session=True)
    lines, found = [], threading.Event()

    def read():
        for line in browser.stderr:
            if "CONSOLE" in line:
                lines.append(line.strip())
                if until in line:
                    found.set()
        found.set()

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    try:
        found.wait(timeout_s)
    finally:
        os.killpg(browser.pid, signal.SIGKILL)
        browser.wait()
    return lines


def test_view_web_serves_the_recording_to_a_headless_browser(rthmt_run, tmp_path):
    """The page serves, the viewer starts in Chromium and streams the recording from the
    gRPC server that `rthmt view --web` started (the viewer draws on a WebGL canvas, so the
    browser's console is what says it got the data)."""
    import signal
    import urllib.request

    exe = _chromium()
    web, grpc = _free_port(), _free_port()
    proc = subprocess.Popen([sys.executable, "-m", "rthmt_mj.cli", "view", str(rthmt_run),
                             "--web", "--web-port", str(web), "--grpc-port", str(grpc)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)
    try:
        line = proc.stdout.readline()
        assert line.startswith("serving") and f":{web}/?url=" in line, proc.stderr.read()
        url = line.split("open ", 1)[1].strip()
        with urllib.request.urlopen(url, timeout=10) as reply:
            assert reply.status == 200 and "<title>Rerun Viewer</title>" in reply.read().decode()
        # what the server streams to a viewer is the run's recording, chunk for chunk
        copy = _pull(f"rerun+http://127.0.0.1:{grpc}/proxy", tmp_path / "copy.rrd")
        assert _counts(copy) == _counts(rthmt_run / "recording.rrd")
        if exe is None:
            if os.environ.get("CI"):
                pytest.fail("chromium is missing; .ci/run installs Debian's chromium")
            pytest.skip("chromium not installed here (.ci/run installs it)")
        console = _browser_console(exe, url, tmp_path / "chrome",
                                   until="Streaming messages from gRPC endpoint")
        assert any("Wasm loaded. Starting app" in ln for ln in console), console[-20:]
        assert any("Streaming messages from gRPC endpoint" in ln and f"port: {grpc}" in ln
                   for ln in console), console[-20:]
        assert not any("Rerun has crashed" in ln or "Failed to start" in ln for ln in console)
    finally:
        proc.send_signal(signal.SIGINT)
        proc.wait(timeout=30)
    # the server and the viewer binary under it are gone
    time.sleep(0.5)
    with pytest.raises(OSError):
        urllib.request.urlopen(f"http://127.0.0.1:{web}/", timeout=2)
