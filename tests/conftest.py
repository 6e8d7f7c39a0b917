import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
# no `rthmt warm` behind the suite's runs (an install's first run starts one: rthmt_mj/warm.py);
# set here so that every run's subprocess inherits it
os.environ.setdefault("RTHMT_NO_WARM", "1")
SCENARIOS = ROOT / "rthmt_mj" / "scenarios"


def pytest_sessionstart(session):
    """In a parallel session's controller, before its workers start (xdist starts them last):
    the caches the runs read filled once (tests/warm_caches.py), not by every worker at once."""
    workers = getattr(session.config.option, "numprocesses", None) or 0
    if os.environ.get("PYTEST_XDIST_WORKER") or not isinstance(workers, int) or workers < 2:
        return
    from tests.warm_caches import GROUPS

    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(ROOT), *filter(None, [os.environ.get("PYTHONPATH")])])}
    procs = [subprocess.Popen([sys.executable, str(ROOT / "tests" / "warm_caches.py"), group],
                              cwd=ROOT, env=env, stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL) for group in GROUPS]
    for proc in procs:  # a failure here is the tests' to report
        try:
            proc.wait(timeout=600)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


@pytest.fixture
def scenarios_dir() -> Path:
    return SCENARIOS
