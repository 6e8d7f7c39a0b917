"""A wheel works from any folder (issue 28): the package is built as a wheel, installed into a
fresh virtual environment of its own, and every command a lab starts with runs from an empty
folder, finding the shipped rigs, models, ST, I/O maps, decks and scenarios inside the
installed package (rthmt_mj/shipped.py), never in this checkout.

The new environment takes the wheel's dependencies from the one running the suite (a .pth
line to its site-packages: a path there is read, its own .pth files are not, so the suite's
editable install of this checkout is not seen) so that the test installs nothing from the
network but the wheel's build backend."""
import json
import os
import shutil
import subprocess
import sys
import sysconfig
import venv
from pathlib import Path

import pytest

from tcp_ports import free_loopback

ROOT = Path(__file__).resolve().parents[1]
# a wheel's build and a 2 s run from a cold cache (numba's and the PLC's compiles) take a
# minute on the 2 shared cores; twice that is a hang
TIMEOUT_S = 300


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """(the new environment's python, an empty working folder, its environment variables)."""
    base = tmp_path_factory.mktemp("wheel")
    dist = base / "dist"
    # built from a copy of the sources: setuptools' build/ in the checkout may hold files a
    # move left behind, which a wheel built there would carry
    src = base / "src"
    shutil.copytree(ROOT, src, ignore=shutil.ignore_patterns(
        ".git", "build", "dist", ".venv*", "runs", "*.egg-info", "__pycache__", ".pytest_cache"))
    build = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w",
                            str(dist), str(src)], capture_output=True, text=True,
                           timeout=TIMEOUT_S)
    assert build.returncode == 0, build.stderr[-3000:]
    wheel = next(dist.glob("rthmt_mj-*.whl"))
    env_dir = base / "venv"
    venv.EnvBuilder(with_pip=True).create(env_dir)
    python = env_dir / "bin" / "python"
    site = subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()"
                           "['purelib'])"], capture_output=True, text=True, check=True)
    Path(site.stdout.strip(), "suite-deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    install = subprocess.run([str(python), "-m", "pip", "install", "--no-deps", "-q", str(wheel)],
                             capture_output=True, text=True, timeout=TIMEOUT_S)
    assert install.returncode == 0, install.stderr[-3000:]
    work = base / "empty"
    work.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env["PATH"] = f"{env_dir / 'bin'}{os.pathsep}{env.get('PATH', '')}"
    return python, work, env


def _rthmt(installed, *args, timeout=TIMEOUT_S):
    python, work, env = installed
    rthmt = python.parent / "rthmt"
    return subprocess.run([str(rthmt), *map(str, args)], cwd=work, env=env, capture_output=True,
                          text=True, timeout=timeout)


def test_the_wheel_carries_the_package_not_this_checkout(installed):
    python, work, env = installed
    where = subprocess.run([str(python), "-c", "import rthmt_mj, rthmt_mj.rig.package as p; "
                            "print(rthmt_mj.__file__); print(p.RIGS_DIR)"], cwd=work, env=env,
                           capture_output=True, text=True, check=True).stdout.split()
    assert all(str(python.parents[1]) in w and str(ROOT) not in w for w in where), where


def test_a_shipped_scenario_runs_by_name_from_an_empty_folder(installed):
    python, work, _ = installed
    out = work / "run"
    proc = _rthmt(installed, "run", "rthmt_regular", "--set", "duration_s=2", "--out", out,
                  "--no-report")
    assert proc.returncode == 0, proc.stderr[-3000:]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["outcome"] == "completed"
    assert summary["metrics"]["fem_steps"] > 0  # the shipped deck was found and run


def test_examples_rig_new_check_export_and_design_from_an_empty_folder(installed):
    _, work, _ = installed
    proc = _rthmt(installed, "examples", "mine")
    assert proc.returncode == 0, proc.stderr
    assert (work / "mine" / "rthmt_regular.toml").is_file()
    assert (work / "mine" / "decks" / "asgard_b_2line.txt").is_file()
    again = _rthmt(installed, "examples", "mine")  # never overwrites a lab's edits
    assert again.returncode == 2 and "exists already" in again.stderr

    proc = _rthmt(installed, "rig", "new", "myrig", "--from", "dry")
    assert proc.returncode == 0, proc.stderr
    assert (work / "myrig" / "model" / "common" / "rig_defaults.xml").is_file()
    proc = _rthmt(installed, "rig", "check", "myrig")
    assert proc.returncode == 0, proc.stdout + proc.stderr

    proc = _rthmt(installed, "plc", "export", "--rig", "dry", "--to", "tc")
    assert proc.returncode == 0, proc.stderr
    assert list((work / "tc").rglob("MAIN.TcPOU"))

    proc = _rthmt(installed, "design", "mine/rthmt_regular.toml")
    assert proc.returncode in (0, 8), proc.stderr  # 8: a line failed, still a design check
    assert "critical" in proc.stdout


def test_twin_and_bridge_from_an_empty_folder(installed):
    python, work, env = installed
    ip = free_loopback(48898)
    twin = subprocess.Popen([str(python.parent / "rthmt"), "twin", "rthmt_regular", "--out",
                             "twin", "--no-report", "--ip", ip, "--set", "duration_s=4",
                             "--set", "reference.enabled=false",
                             "--set", "rthmt.watchdog_cycles=200"],
                            cwd=work, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    bridge = _rthmt(installed, "bridge", "--ams-net-id", "127.0.0.1.1.1", "--ip", ip,
                    "--deck", "asgard_b_2line")
    code = twin.wait(timeout=TIMEOUT_S)
    assert bridge.returncode == 0, bridge.stderr[-2000:]
    assert code == 0, twin.stderr.read()[-2000:]
    assert json.loads((work / "twin" / "summary.json").read_text())["outcome"] == "completed"


def test_a_closed_pipe_ends_quietly(installed):
    python, work, env = installed
    proc = subprocess.run(f"'{python.parent / 'rthmt'}' fem restoring asgard_b_2line --axis x "
                          "--offsets=-40:40:0.5 --json | head -1", shell=True, cwd=work, env=env,
                          capture_output=True, text=True, timeout=TIMEOUT_S,
                          executable="/bin/bash")
    assert proc.stdout.strip() == "{"
    assert "Traceback" not in proc.stderr and "BrokenPipe" not in proc.stderr, proc.stderr
