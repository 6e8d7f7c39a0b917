"""The ADS bridge runs the loop's own FEM coupling (issue 29 item 4): built from the scenario
and its rig package as loop/hybrid.py builds it, every [[coupled]] DOF, the same sub-step
path and scales. In process, no ADS: the transport is tests/test_bridge.py's."""
import math

import numpy as np
import pytest

from rthmt_mj.bridge.client import BridgeCoupling
from rthmt_mj.errors import ConfigError
from rthmt_mj.loop.hybrid import HybridRun
from rthmt_mj.scenario import load_scenario
from rthmt_mj.shipped import SCENARIOS_DIR

# The 2-DOF rig with a coarse mesh: the comparison is of two couplings of one FEM, not of the
# FEM's convergence (rthmt_2dof.toml says 140 a line for that)
TWO_DOF = (SCENARIOS_DIR / "rthmt_2dof.toml", ["fem.elements_per_line=20"])
CYCLE_S = 0.001
# Same arithmetic on the same inputs: only the floating-point order may differ between the
# two objects' calls (none today). 1e-9 of the largest force, far below any physical effect:
# a different sub-step path ("linear" against "smooth") moves them by percent (test below).
SAME_REL = 1e-9


def _x(k):
    """Full-scale surge and sway the PLC sends after scan k: slow sines of 2 m and 1 m, out
    of phase (of the scan's index, so that a shifted read is the same float)."""
    t = k * CYCLE_S
    return (2.0 * math.sin(2 * math.pi * 0.4 * t), 1.0 * math.sin(2 * math.pi * 0.3 * t + 1.0))


class _Recorder:
    """Stands for the loop's link model: keeps what the coupling publishes, undelayed."""

    def __init__(self):
        self.pubs = []

    def publish(self, value, sent_s):
        self.pubs.append((sent_s, *(value if isinstance(value, tuple) else (value,))))

    def reset(self, value):
        pass


class _Result:
    fem_steps, fem_error = 0, None


def _loop_publications(scenario, k0, n, x_of=None):
    """What the in-process loop's coupling publishes from startRTHMT at cycle k0 over n
    cycles: the PLC's displacements set, exchange on every k % link_cycles == 0 (hybrid.py);
    ``x_of(k)``: the displacements exchanged at scan k (``_x`` itself by default)."""
    x_of = x_of or _x
    run = HybridRun(scenario)
    rec = _Recorder()
    run.coupling.link = rec
    for sym, xi in zip(run.sym_to_fem, _x(k0)):
        sym.set(xi)
    run.coupling.start(k0 * CYCLE_S)
    for k in range(k0, k0 + n):
        if k % run.link_cycles == 0:
            for sym, xi in zip(run.sym_to_fem, x_of(k)):
                sym.set(xi)
            run.coupling.exchange(k * CYCLE_S, _Result())
    return np.array(rec.pubs)


def _bridge_publications(scenario, k0, n, every=1):
    """What the bridge's coupling publishes when it reads the PLC every ``every`` scans: the
    PLC's clock after scan k is (k + 1) ms (PlcTime += 0.001 in the scan)."""
    bc = BridgeCoupling(scenario)
    bc.start((k0 + 1) * CYCLE_S, _x(k0))
    pubs = []
    for k in range(k0, k0 + n, every):
        bc.follow((k + 1) * CYCLE_S, _x(k))
        while bc.outbox.queue:
            sent_s, forces = bc.outbox.queue.popleft()
            pubs.append((sent_s, *forces))
    return np.array(pubs), bc


@pytest.fixture(scope="module")
def two_dof():
    return load_scenario(*TWO_DOF)


def test_the_bridge_publishes_what_the_loop_publishes_on_the_2dof_rig(two_dof):
    """Read every scan, the bridge's coupling publishes the loop's forces, surge and sway,
    at the loop's times. A bridge of its own (its FEM, its sub-step path, surge only) fails:
    no sway column, or forces that differ (the path test below shows by how much)."""
    k0, n = 1003, 2000  # startRTHMT off the link-step grid, 250 link steps
    loop = _loop_publications(two_dof, k0, n)
    bridge, bc = _bridge_publications(two_dof, k0, n)
    assert bridge.shape == loop.shape == (2 * 250, 3)  # 2 sub-steps a link step, 2 DOFs
    np.testing.assert_allclose(bridge[:, 0], loop[:, 0], rtol=0, atol=1e-12)
    scale = np.abs(loop[:, 1:]).max(axis=0)
    assert np.all(scale > 1e5)  # both axes carry force: the sines moved the lines
    np.testing.assert_allclose(bridge[:, 1:], loop[:, 1:], rtol=0, atol=SAME_REL * scale.max())
    assert bc.result.fem_steps == 500 and bc.result.fem_error is None


def _read_every(every, k0):
    """The displacements a bridge reading every ``every`` scans from k0 gives a grid scan k:
    interpolated between the reads around it (bridge/client.py follow)."""
    step_s = 0.008  # the scenario's link step (8 scans)

    def x_of(k):
        before = k0 + (k - k0) // every * every
        if before == k:
            return _x(k)
        # the times as the bridge has them (its PLC clock after the scan, less a cycle), so
        # that the weights are the same floats: the FEM carries a difference of one ulp in
        # its input into 5e-4 of the force in 250 link steps
        t0, t1 = (before + 1) * CYCLE_S - CYCLE_S, (before + every + 1) * CYCLE_S - CYCLE_S
        w = (k // 8 * step_s - t0) / (t1 - t0)
        return tuple(a + w * (b - a) for a, b in zip(_x(before), _x(before + every)))
    return x_of


def test_a_late_read_keeps_the_fem_on_the_plc_clock(two_dof):
    """Reads 3 ms after each link step (every 8th scan from k0 = 1003) or every 3rd scan (two
    link steps caught up at times): every link step is still stepped once, at the loop's
    times, in the same sub-steps, from the displacements at the grid's time interpolated
    between the reads; the loop exchanging those publishes the same forces. A bridge that
    used a late read's displacement as the grid's (held 3 ms) differs by 40 % of the force
    range here: the last assert."""
    k0, n = 1003, 2000
    for every in (8, 3):
        loop = _loop_publications(two_dof, k0, n, _read_every(every, k0))
        bridge, bc = _bridge_publications(two_dof, k0, n + every, every)
        assert bc.result.fem_steps >= 500 and bc.result.fem_error is None
        np.testing.assert_allclose(bridge[:500, 0], loop[:, 0], rtol=0, atol=1e-12)
        scale = np.abs(loop[:, 1:]).max()
        np.testing.assert_allclose(bridge[:500, 1:], loop[:, 1:], rtol=0,
                                   atol=SAME_REL * scale)
    held = _loop_publications(two_dof, k0, n, lambda k: _x(k + 3))
    assert np.abs(held[:, 1:] - loop[:, 1:]).max() > 0.1 * np.ptp(loop[:, 1:])


def test_the_bridge_takes_the_scenarios_sub_step_path(two_dof):
    """link.substep_prediction reaches the bridge as it reaches the loop: with "linear" both
    agree with each other and differ from "smooth" (so the two tests above can tell a bridge
    with a path of its own)."""
    import dataclasses

    k0, n = 1000, 800
    linear = dataclasses.replace(two_dof, link=dataclasses.replace(
        two_dof.link, substep_prediction="linear"))
    loop_lin = _loop_publications(linear, k0, n)
    bridge_lin, _ = _bridge_publications(linear, k0, n)
    bridge_smooth, _ = _bridge_publications(two_dof, k0, n)
    scale = np.abs(loop_lin[:, 1:]).max()
    np.testing.assert_allclose(bridge_lin[:, 1:], loop_lin[:, 1:], rtol=0, atol=SAME_REL * scale)
    assert np.abs(bridge_smooth[:, 1:] - bridge_lin[:, 1:]).max() > 1e-4 * scale


def test_a_package_without_the_plc_clock_cannot_be_bridged(tmp_path):
    """The bridge reads the PLC's clock and end flag ([link] clock, run_ended): a package
    without them is refused, naming its rig.toml and the key."""
    from rthmt_mj.bridge.symbols import symbols_of
    from rthmt_mj.rig.package import load_package, shipped

    src = (shipped("2dof") / "rig.toml").read_text()
    folder = tmp_path / "rig"
    import shutil

    shutil.copytree(shipped("2dof"), folder)
    (folder / "rig.toml").write_text(src.replace('clock = "MAIN.PlcTime"', ""))
    with pytest.raises(ConfigError) as err:
        symbols_of(load_package(folder))
    assert "link.clock" in str(err.value) and "rig.toml" in str(err.value)


def test_the_package_names_every_dofs_symbols():
    """symbols_of the 2-DOF package: surge and sway out, both forces in, its [link] time and
    fault: the names its ST declares (rigs/2dof/plc/MAIN.st), not the 1-DOF rig's."""
    from rthmt_mj.bridge.symbols import slots, symbols_of
    from rthmt_mj.rig.package import load_package, shipped

    sym = symbols_of(load_package(shipped("2dof")))
    assert sym.to_fem == ("MAIN.SurgeFromPLC", "MAIN.SwayFromPLC")
    assert sym.from_fem == ("MAIN.ForceXFromFEM", "MAIN.ForceYFromFEM")
    assert (sym.time, sym.fault, sym.clock, sym.end) == (
        "MAIN.FEMTime", "MAIN.bLinkFault", "MAIN.PlcTime", "MAIN.bRunEnded")
    assert slots(sym)["surge_1"] == "MAIN.SwayFromPLC"
    assert slots(sym)["force_1"] == "MAIN.ForceYFromFEM"
