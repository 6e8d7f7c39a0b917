"""The ADS bridge against the twin over loopback TCP: two processes, pyads on one side, the
twin's PLC on the other. The twin runs in real time, so these take seconds each."""
import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from rthmt_mj.run import run_file

ROOT = Path(__file__).resolve().parents[1]
DECK = ROOT / "rthmt_mj" / "scenarios" / "decks" / "asgard_b_2line.txt"
REGULAR = ROOT / "rthmt_mj" / "scenarios" / "rthmt_regular.toml"
CLI = [sys.executable, "-m", "rthmt_mj.cli"]


def _address() -> str:
    """The twin's own loopback address: the bridge's pyads always dials AMS/TCP 48898, so two
    suites (or a twin running beside) on one machine part by address, not by port."""
    from tcp_ports import free_loopback

    return free_loopback(48898)


TWO_DOF = ROOT / "rthmt_mj" / "scenarios" / "rthmt_2dof.toml"
# the 2-DOF runs over ADS on a coarse mesh, twin and in-process alike: the FEM of both sides
# must keep the link step in real time on a shared machine (the comparison is of the
# transport, not of the mesh: rthmt_2dof.toml's 140 a line is for the physics)
COARSE = "fem.elements_per_line=20"


def _twin(out: Path, ip: str, *sets, scenario=REGULAR):
    args = [*CLI, "twin", str(scenario), "--out", str(out), "--no-report", "--ip", ip]
    # two processes in real time on a shared machine: 200 ms of watchdog, not the rig's 50
    for item in ("duration_s=6", "reference.enabled=false", "rthmt.watchdog_cycles=200", *sets):
        args += ["--set", item]
    return subprocess.Popen(args, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)


def _bridge(ip: str, *extra, json_out=None, scenario=None):
    """`rthmt bridge SCENARIO` (the twin's: its package, deck, link and scales), or the old
    form `--deck DECK` (the default scenario: the dry rig) without one."""
    where = [str(scenario)] if scenario is not None else ["--deck", str(DECK)]
    args = [*CLI, "bridge", *where, "--ams-net-id", "127.0.0.1.1.1", "--ip", ip, *extra]
    if json_out:
        args += ["--json-out", str(json_out)]
    return subprocess.Popen(args, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)


def _summary(out: Path) -> dict:
    return json.loads((out / "summary.json").read_text())


def test_bridge_and_twin_complete_rthmt_regular_over_tcp(tmp_path):
    # 10 s: the twin starts RTHMT when the bridge's first force arrives (seconds, on a
    # loaded machine); the comparison uses the last 3 s
    ip = _address()
    twin = _twin(tmp_path / "twin", ip, "duration_s=10")
    bridge = _bridge(ip, json_out=tmp_path / "bridge.json", scenario=REGULAR)
    assert bridge.wait(timeout=120) == 0, bridge.stderr.read()[-2000:]
    code = twin.wait(timeout=60)
    assert code == 0, (twin.stderr.read()[-2000:], {k: v for k, v in _summary(
        tmp_path / "twin").items() if k in ("outcome", "trip_cause", "trip_time_s", "error")})
    stats = json.loads((tmp_path / "bridge.json").read_text())
    assert stats["run_ended_by_plc"] and stats["steps"] > 300
    summary = _summary(tmp_path / "twin")
    assert summary["outcome"] == "completed"
    # the same scenario and seed in one process, with the modelled link
    ref_out = tmp_path / "inproc"
    run_file(REGULAR, ["duration_s=10", "reference.enabled=false"], out_dir=ref_out, report=False)
    a = pd.read_parquet(tmp_path / "twin" / "timeseries")
    b = pd.read_parquet(ref_out / "timeseries")
    late_a, late_b = a["t_s"] > 7.0, b["t_s"] > 7.0
    # The surge and the FEM force follow the same 5 s wave. They cannot match sample by
    # sample: the link latency is real here (the bridge's FEM step, ADS over TCP, two
    # processes on a shared machine pausing now and then) where the in-process link models
    # 2 +- 1 ms. Their RMS over the last 3 s must agree within 3 % (surge) and 5 % (force).
    assert summary["metrics"]["start_up"][3].endswith("startRTHMT")
    assert float(summary["metrics"]["start_up"][3].split()[0]) < 6.0
    for col, tol in (("surge_m", 0.03), ("force_command_n", 0.05)):
        rms_a = float(np.sqrt(np.mean(a.loc[late_a, col] ** 2)))
        rms_b = float(np.sqrt(np.mean(b.loc[late_b, col] ** 2)))
        assert rms_a == pytest.approx(rms_b, rel=tol), col


# The 2-DOF run over ADS against the same scenario in one process. They differ in the
# transport only: the loop's link model delays each sub-step's force by 2 +- 1 ms; over ADS
# the bridge's poll (every 4 ms sub-step of wall time: 0-4 ms after a force is due), ADS over
# loopback TCP, and a shared machine's pauses (the twin's late cycles) set the delay. The
# reference for what a different delay does to this run is the loop's own: in process,
# link.latency_s = 0 against 0.005 (no jitter; 12 s, the same coarse mesh, 2026-12-22) moved
# the RMS of surge, sway and both force commands over 9-12 s by 0.4-0.7 % and kept their
# correlation above 0.9997. The bounds allow three times that for the machine: 2 % RMS and
# a correlation of 0.99 per channel; a bridge that couples surge only, or runs another
# sub-step path, misses them by far (no sway force at all; tests/test_bridge_coupling.py).
RMS_REL_2DOF = 0.02
CORR_2DOF = 0.99


def _rms_and_corr(a, b, col, t0_s, t1_s):
    ma = (a["t_s"] > t0_s) & (a["t_s"] <= t1_s)
    mb = (b["t_s"] > t0_s) & (b["t_s"] <= t1_s)
    both = a[ma].merge(b[mb], on="t_s")
    rms = [float(np.sqrt(np.mean(x ** 2))) for x in (a.loc[ma, col], b.loc[mb, col])]
    return rms, float(np.corrcoef(both[col + "_x"], both[col + "_y"])[0, 1])


def test_twin_and_bridge_on_the_2dof_package_equal_the_loop_over_tcp(tmp_path):
    """Twin + bridge on the 2-DOF package (issue 29 item 4): the bridge configured by the
    scenario (its package's [[coupled]] surge and sway, its [link]) delivers the sway force
    the PLC commands, and the run equals the in-process loop within RMS_REL_2DOF and
    CORR_2DOF (see above) on surge, sway and both forces."""
    ip = _address()
    sets = (COARSE, "duration_s=12")
    twin = _twin(tmp_path / "twin", ip, *sets, scenario=TWO_DOF)
    bridge = _bridge(ip, "--set", COARSE, json_out=tmp_path / "bridge.json", scenario=TWO_DOF)
    assert bridge.wait(timeout=180) == 0, bridge.stderr.read()[-2000:]
    code = twin.wait(timeout=60)
    summary = _summary(tmp_path / "twin")
    assert code == 0 and summary["outcome"] == "completed", (twin.stderr.read()[-2000:], {
        k: v for k, v in summary.items() if k in ("outcome", "trip_cause", "trip_time_s")})
    stats = json.loads((tmp_path / "bridge.json").read_text())
    assert stats["dofs"] == 2 and stats["run_ended_by_plc"] and stats["steps"] > 1000
    ref_out = tmp_path / "inproc"
    run_file(TWO_DOF, [*sets, "reference.enabled=false", "rthmt.watchdog_cycles=200"],
             out_dir=ref_out, report=False)
    a = pd.read_parquet(tmp_path / "twin" / "timeseries")
    b = pd.read_parquet(ref_out / "timeseries")
    # sway force over ADS: the FEM's (the bridge's write) and the PLC's command from it
    waves = a["t_s"] > 9.0
    assert a.loc[waves, "fem_force_y_full_n"].abs().max() > 1e4
    assert a.loc[waves, "force_command_y_n"].abs().max() > 1.0
    for col in ("surge_m", "sway_m", "force_command_x_n", "force_command_y_n",
                "fem_force_y_full_n"):
        (rms_twin, rms_loop), corr = _rms_and_corr(a, b, col, 9.0, 12.0)
        print(f"{col}: RMS over ADS {rms_twin:.5g}, in process {rms_loop:.5g}, corr {corr:.5f}")
        assert rms_twin == pytest.approx(rms_loop, rel=RMS_REL_2DOF), col
        assert corr > CORR_2DOF, col


def test_the_bridge_on_the_2dof_package_writes_both_forces(monkeypatch, tmp_path):
    """`rthmt bridge --package 2dof` (no scenario): the package's two coupled DOFs, each with
    its own force; a sway that moves the lines moves the sway force (the old bridge wrote the
    summed x force only)."""
    plc = _FakePLC(amplitude_m=0.5, more_m=(1.0,), samples=200)
    writes, stats = _bridge_in_process(
        monkeypatch, tmp_path, "rthmt", plc,
        where=("--package", "2dof", "--deck", "asgard_b_16line", "--set", COARSE))
    assert stats["dofs"] == 2 and stats["run_ended_by_plc"]
    assert writes.shape[1] == 4  # k, force x, force y, FEM time
    fy = writes[:, 2]
    assert np.isfinite(writes).all() and np.ptp(fy) > 1e5


def _wait_for_forces(folder: Path, seconds_after_start: float, timeout_s: float = 90) -> bool:
    """True once the twin's recording shows new forces arriving for ``seconds_after_start``."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        parts = sorted(folder.glob("part-*.parquet"))
        if parts:
            try:
                data = pd.concat([pd.read_parquet(p) for p in parts])
            except Exception:  # noqa: BLE001 - a part being renamed into place
                time.sleep(0.1)
                continue
            arrived = data.loc[data["link_new"].astype(bool), "t_s"]
            if len(arrived) and data["t_s"].iloc[-1] - arrived.iloc[0] >= seconds_after_start:
                return True
        time.sleep(0.1)
    return False


def test_lost_connection_trips_the_watchdog_and_keeps_the_recording(tmp_path):
    ip = _address()
    twin = _twin(tmp_path / "twin", ip, "duration_s=12")
    bridge = _bridge(ip)
    # wait until the bridge's forces arrive and RTHMT runs, then kill the numerical side
    assert _wait_for_forces(tmp_path / "twin" / "timeseries", seconds_after_start=1.0)
    bridge.send_signal(signal.SIGKILL)
    bridge.wait()
    twin.wait(timeout=60)
    summary = _summary(tmp_path / "twin")
    assert summary["outcome"] == "tripped"
    assert "watchdog" in summary["trip_cause"]
    m = summary["metrics"]
    trip_s = summary["trip_time_s"]  # the run's status, beside the outcome
    assert m["drives_off_time_s"] is not None and m["drives_off_time_s"] - trip_s < 0.005
    data = pd.read_parquet(tmp_path / "twin" / "timeseries")
    assert data["t_s"].iloc[-1] >= trip_s + 0.9  # recorded past the trip
    assert (data["trip"].astype(bool) == (data["t_s"] >= trip_s - 1e-9)).all()


@pytest.mark.parametrize("flag, code, cause", [("--inject-nan-at", 4, "link fault"),
                                               ("--inject-late-at", 5, "link fault")])
def test_fem_faults_write_the_safe_value_and_the_fault_symbol(tmp_path, flag, code, cause):
    ip = _address()
    twin = _twin(tmp_path / "twin", ip, "duration_s=10")
    bridge = _bridge(ip, flag, "200", json_out=tmp_path / "bridge.json")
    assert bridge.wait(timeout=120) == code
    twin.wait(timeout=60)
    summary = _summary(tmp_path / "twin")
    assert summary["outcome"] == "tripped" and cause in summary["trip_cause"]
    assert summary["metrics"]["drives_off_time_s"] is not None
    data = pd.read_parquet(tmp_path / "twin" / "timeseries")
    tripped = data[data["t_s"] >= summary["trip_time_s"]]
    # the safe force (0 N) is what the PLC holds after the fault
    assert (tripped["force_command_n"].iloc[5:] == 0.0).all()
    assert "fault" in json.loads((tmp_path / "bridge.json").read_text())


def test_a_symbol_the_plc_lacks_is_bad_input_at_once(monkeypatch):
    """The PLC answers 'symbol not found' (0x710): a wrong name in --symbols, refused at
    once with the name, not retried for connect_timeout_s as a PLC still starting is."""
    import pyads

    from rthmt_mj.bridge import client
    from rthmt_mj.errors import ConfigError

    class FakeConnection:
        def __init__(self, *args):
            pass

        def open(self):
            pass

        def get_handle(self, name):
            if name == "MAIN.NoSuchForce":
                raise pyads.ADSError(err_code=client.ADSERR_SYMBOL_NOT_FOUND)
            return 1

        def release_handle(self, handle):
            pass

        def close(self):
            pass

    for name in ("open_port", "set_local_address", "add_route"):
        monkeypatch.setattr(pyads, name, lambda *a, **k: None)
    monkeypatch.setattr(pyads, "Connection", FakeConnection)
    cfg = client.BridgeConfig("127.0.0.1.1.1", ip="127.0.0.1", port=851, connect_timeout_s=30.0)
    start = time.monotonic()
    with pytest.raises(ConfigError, match="no symbol 'MAIN.NoSuchForce'"):
        client.connect(cfg, client.Symbols(force="MAIN.NoSuchForce"))
    assert time.monotonic() - start < 1.0


class _FakePLC:
    """The PLC side of the bridge without ADS: each read is the next 8 ms PLC sample of a
    full-scale sine per coupled DOF (the first ``amplitude_m``, the others ``more_m``); the
    forces the bridge writes are kept."""

    def __init__(self, amplitude_m=2.0, freq_hz=2.0, step_s=0.008, samples=300, more_m=()):
        self.a, self.f, self.step, self.n = amplitude_m, freq_hz, step_s, samples
        self.more = tuple(more_m)
        self.w = 2 * np.pi * freq_hz
        self.k = 0
        self.writes = []
        self.pyads = type("P", (), {"ADSError": RuntimeError})

    def read_sample(self):
        clock = self.k * self.step
        self.k += 1
        ramp = min(1.0, clock * self.w / (2 * np.pi))  # one period of ramp
        wave = ramp * np.sin(self.w * clock)
        return clock, self.k > self.n, (self.a * wave, *(a * wave for a in self.more))

    def write(self, forces, fem_time):
        self.writes.append((self.k, *forces, fem_time))

    def fault(self, safe_force):
        raise AssertionError("the bridge faulted")

    def close(self):
        pass


def _bridge_in_process(monkeypatch, tmp_path, backend, plc=None, where=("--deck", str(DECK))):
    from rthmt_mj import cli
    from rthmt_mj.bridge import client

    plc = plc or _FakePLC()
    monkeypatch.setattr(client, "connect", lambda cfg, symbols: plc)
    out = tmp_path / f"{backend}.json"
    code = cli.main(["bridge", *where, "--ams-net-id", "127.0.0.1.1.1",
                     "--backend", backend, "--steps", "0", "--max-late-steps", "100000",
                     "--json-out", str(out)])
    assert code == 0, out.read_text() if out.exists() else code
    return np.array(plc.writes, float), json.loads(out.read_text())


@pytest.fixture(scope="module")
def ours_and_moordyn(tmp_path_factory):
    """The same PLC samples through `rthmt bridge` with our FEM and with `--backend moordyn`
    (issue 14 item 6): the forces each wrote, and MoorDyn's statistics."""
    with pytest.MonkeyPatch.context() as mp:
        tmp = tmp_path_factory.mktemp("moordyn")
        ours, _ = _bridge_in_process(mp, tmp, "rthmt")
        md, s_md = _bridge_in_process(mp, tmp, "moordyn")
    return ours, md, s_md


def test_bridge_with_the_moordyn_backend_follows_our_fem(ours_and_moordyn):
    """MoorDyn in its worker process answers the same PLC samples as our FEM: the same
    static force at the start (its initial-condition solve did not fail) and the same force
    history within 5 % of its range."""
    ours, md, s_md = ours_and_moordyn
    assert s_md["run_ended_by_plc"] and s_md["steps"] > 250
    assert md[0, 1] == pytest.approx(ours[0, 1], rel=0.005)
    n = min(len(ours), len(md))
    assert np.array_equal(ours[:n, 0], md[:n, 0]) and np.allclose(ours[:n, -1], md[:n, -1])
    fo, fm = ours[:n, 1] - ours[0, 1], md[:n, 1] - md[0, 1]
    span = fo.max() - fo.min()
    assert span > 1e5  # the sine moved the lines
    assert np.abs(fm - fo).max() < 0.05 * span


@pytest.mark.xfail(strict=True, reason=(
    "issue 29 item 4: the bridge now runs the loop's sub-step path (link.substep_prediction, "
    "default smooth); through it MoorDyn lags our FEM by 1.4 deg at 2 Hz (11 deg with "
    "'linear', 4.6 deg with 'hold'), the in-process loop with fem.backend = moordyn alike. "
    "The 1 deg bound held for the old bridge's own path (the sample extrapolated to each "
    "sub-step's end); the loop's lag with MoorDyn is docs/criteria.md's open item; no "
    "independent reason to move the bound: open"))
def test_bridge_with_the_moordyn_backend_does_not_lag_our_fem(ours_and_moordyn):
    """No lag between the two: the first harmonics at the surge's 2 Hz (model scale) over
    the last 3 periods differ by less than 1 deg (one 4 ms FEM sub-step is 2.9 deg)."""
    ours, md, _ = ours_and_moordyn
    n = min(len(ours), len(md))
    fo, fm = ours[:n, 1] - ours[0, 1], md[:n, 1] - md[0, 1]
    # the sample k's force answers the surge read at k - 1 (the write follows the read)
    t = (ours[:n, 0] - 1) * _FakePLC().step
    w = 2 * np.pi * _FakePLC().f
    last = t > t[-1] - 3 / _FakePLC().f
    basis = np.column_stack([np.sin(w * t[last]), np.cos(w * t[last]), np.ones(last.sum())])
    ho, hm = (complex(*np.linalg.lstsq(basis, f[last], rcond=None)[0][:2]) for f in (fo, fm))
    dphase = np.degrees(np.angle(hm / ho))
    print("MoorDyn - ours: |F1| ratio", abs(hm / ho), "phase", dphase, "deg")
    assert abs(dphase) < 1.0


def test_a_refused_symbol_file_leaves_no_shared_memory(tmp_path):
    """`rthmt twin --symbols` with a name the PLC lacks: one line, exit 2, and no
    shared-memory segment left behind (the image is made only after the symbols pass)."""
    shm = Path("/dev/shm")
    before = set(shm.iterdir()) if shm.is_dir() else set()
    symbols = tmp_path / "symbols.toml"
    symbols.write_text('force = "MAIN.NoSuchForce"\n')
    proc = subprocess.run([*CLI, "twin", str(REGULAR), "--out", str(tmp_path / "twin"),
                           "--symbols", str(symbols), "--ip", "127.0.0.1", "--set",
                           "duration_s=1"], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2, proc.stderr
    assert "NoSuchForce" in proc.stderr and "leaked" not in proc.stderr, proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    if shm.is_dir():
        assert not [p for p in set(shm.iterdir()) - before if p.name.startswith("psm_")]
