"""Opening a run's recording.rrd: Rerun's native viewer where there is a display, its web
viewer served over HTTP where there is none (a lab's headless simulation machine)."""
from __future__ import annotations

import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.parse
import urllib.request
from pathlib import Path

from ..errors import RthmtError

START_TIMEOUT_S = 30.0  # the viewer's HTTP server answers within a second or two


def _rerun() -> str:
    exe = shutil.which("rerun")
    if exe is None:
        raise RthmtError("the Rerun viewer ('rerun', from rerun-sdk) is not on PATH")
    return exe


def no_display_hint() -> str | None:
    """Why the native viewer cannot open here, and what to do instead; None when it can."""
    if sys.platform.startswith("linux") and not (os.environ.get("DISPLAY")
                                                 or os.environ.get("WAYLAND_DISPLAY")):
        return ("no display found (DISPLAY and WAYLAND_DISPLAY are unset): serve the "
                "recording to a browser with `rthmt view RUN --web` (on a remote machine: "
                "`ssh -L 9090:localhost:9090 -L 9876:localhost:9876 HOST` first)")
    return None


def open_native(rrd: Path) -> int:
    return subprocess.call([_rerun(), str(rrd)])


def viewer_url(host: str, web_port: int, grpc_port: int) -> str:
    proxy = f"rerun+http://{host}:{grpc_port}/proxy"
    return f"http://{host}:{web_port}/?url={urllib.parse.quote(proxy, safe='')}"


def _answers(url: str) -> bool:
    try:
        with urllib.request.urlopen(url, timeout=1.0) as reply:
            return reply.status == 200
    except OSError:
        return False


def serve_web(rrd: Path, bind: str = "127.0.0.1", web_port: int = 9090,
              grpc_port: int = 9876, ready=None) -> int:
    """Serve ``rrd`` in Rerun's web viewer until interrupted: Rerun's gRPC server holds the
    recording, its HTTP server the viewer. Prints the address to open. ``ready(url)``, if
    given, is called once the page answers (tests)."""
    host = "127.0.0.1" if bind in ("127.0.0.1", "localhost") else (
        socket.gethostname() if bind in ("0.0.0.0", "::") else bind)
    log = tempfile.TemporaryFile(mode="w+")
    # its own process group: `rerun` is a launcher with the viewer binary as its child, and
    # both must go when we do
    proc = subprocess.Popen([_rerun(), "--serve-web", "--bind", bind, "--port", str(grpc_port),
                             "--web-viewer-port", str(web_port), str(rrd)],
                            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=log,
                            start_new_session=True)
    previous = signal.signal(signal.SIGTERM, _exit_on_sigterm)
    page = f"http://{'127.0.0.1' if bind in ('0.0.0.0', '::') else host}:{web_port}/"
    deadline = time.monotonic() + START_TIMEOUT_S
    try:
        while not _answers(page):
            if proc.poll() is not None or time.monotonic() > deadline:
                log.seek(0)
                tail = [line for line in log.read().splitlines() if line.strip()][-1:]
                raise RthmtError(f"the Rerun web viewer did not start on port {web_port}"
                                 + (f": {tail[0]}" if tail else ""))
            time.sleep(0.2)
        url = viewer_url(host, web_port, grpc_port)
        print(f"serving {rrd} in Rerun's web viewer: open {url}", flush=True)
        if bind in ("127.0.0.1", "localhost"):
            print(f"  from another machine: ssh -L {web_port}:localhost:{web_port} "
                  f"-L {grpc_port}:localhost:{grpc_port} {socket.gethostname()}, then open "
                  "the same address there", flush=True)
        print("  Ctrl-C stops the server", flush=True)
        if ready is not None:
            ready(url)
        return proc.wait()
    except KeyboardInterrupt:
        return 0
    finally:
        signal.signal(signal.SIGTERM, previous)
        _stop_group(proc)
        log.close()


def _exit_on_sigterm(signum, frame):
    raise SystemExit(0)  # runs the clean-up above


def _stop_group(proc: subprocess.Popen) -> None:
    """SIGTERM to the group, then SIGKILL to whatever of it is left."""
    try:
        os.killpg(proc.pid, signal.SIGTERM)
        proc.wait(timeout=10)
    except ProcessLookupError:
        return
    except subprocess.TimeoutExpired:
        pass
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    proc.wait()
