"""`rthmt warm` (issue 34): after it, a run of a shipped scenario compiles nothing. Checked by
the caches' contents, not by time: a run after warm adds no compiled PLC program and no numba
kernel to the caches (a hit only touches an entry), so its start-up is cache reads."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from rthmt_mj import warm

CLI = [sys.executable, "-m", "rthmt_mj.cli"]


def _env(tmp: Path) -> dict:
    env = dict(os.environ)
    env.update(RTHMT_PLC_CACHE=str(tmp / "plc"), NUMBA_CACHE_DIR=str(tmp / "numba"),
               RTHMT_FILTER_CACHE=str(tmp / "filter"), RTHMT_CATENARY_CACHE=str(tmp / "cat"),
               RTHMT_WARM_CACHE=str(tmp / "warm"), RTHMT_NO_WARM="1")
    return env


def _compiled(tmp: Path) -> set:
    """The compiled entries: PLC programs and numba kernels (the catenary entries are keyed
    on a run's own start, which a run may add)."""
    return {p.relative_to(tmp) for d in ("plc", "numba") for p in (tmp / d).rglob("*")
            if p.is_file()}


def test_after_warm_a_run_compiles_nothing(tmp_path):
    env = _env(tmp_path)
    r = subprocess.run([*CLI, "warm", "--quiet"], env=env, capture_output=True, text=True,
                       timeout=900)
    assert r.returncode == 0, r.stderr[-2000:]
    assert "steps" in r.stdout
    warmed = _compiled(tmp_path)
    assert any(p.parts[0] == "plc" for p in warmed) and any(p.parts[0] == "numba" for p in warmed)
    assert list((tmp_path / "warm").glob("*.json"))  # the install's marker
    for name in ("rthmt_regular", "rthmt_in_water"):
        r = subprocess.run([*CLI, "run", name, "--set", "duration_s=0.7", "--set",
                            "reference.enabled=false", "--no-report", "--out",
                            str(tmp_path / "runs" / name)], env=env, capture_output=True,
                           text=True, timeout=600)
        assert r.returncode == 0, r.stderr[-2000:]
        assert _compiled(tmp_path) == warmed, name


def test_a_first_run_starts_warm_in_the_background_once(tmp_path, monkeypatch):
    started = []
    monkeypatch.setattr(warm.subprocess, "Popen", lambda cmd, **kw: started.append(cmd))
    monkeypatch.setenv("RTHMT_WARM_CACHE", str(tmp_path / "warm"))
    monkeypatch.setenv("RTHMT_NO_WARM", "1")
    assert warm.warm_in_background() is None and not started  # turned off (the suite)
    monkeypatch.setenv("RTHMT_NO_WARM", "")
    log = warm.warm_in_background()
    assert log is not None and started and started[0][-3:] == ["-m", "rthmt_mj.cli", "warm"]
    # once warm (the marker written by a finished warm), no second one
    warm.marker_path().write_text("{}")
    started.clear()
    assert warm.warm_in_background() is None and not started
