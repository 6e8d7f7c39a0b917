"""Issue 18: each actuation concept put onto the rig package (rig.actuation = force, cable;
rthmt_mj/rig/concept_package.py) runs every 1-DOF RTHMT scenario (the dry rig's and the hull
in water's) and the stability map's probe, short: completed, on the concept's rig class and
floater, and the mooring force on the floater follows the FEM's force (the PLC's command):
on the dry rig correlated with gain near one, in water its mean the command's; both fail for
a wrong sign (correlation -1, the mean's sign) or a disconnected actuator (0, the environmental
spring's pull alone). A few simulated seconds each, the FEM's ramp and the waves brought
forward so that there is a force to follow."""
from __future__ import annotations

import functools
from pathlib import Path

import numpy as np
import pytest

from rthmt_mj.loop.hybrid import CHANNELS, HybridRun
from rthmt_mj.loop.runs import probe_stable
from rthmt_mj.rig.concepts import CableRig, ForceRig
from rthmt_mj.scenario import load_scenario

SC = Path(__file__).resolve().parents[1] / "scenarios"
COMMON = ["reference.enabled=false", "rthmt.rampstep_cycles=200"]
# per scenario: what makes it short and gives the FEM a force to follow early
SHORT = {
    "rthmt_regular": ["duration_s=3.0", "rthmt.waves_s=0.6"],
    "rthmt_irregular": ["duration_s=3.0"],
    "instability": ["duration_s=3.0", "rthmt.waves_s=0.6"],  # the 2 kg carriage
    # the hull pulled out 5 cm by hand (held, then let go) in the sea: a force to apply
    "rthmt_in_water": ["duration_s=4.0", "water.waves_start_s=0.6", "water.ramp_s=1.0",
                       "rthmt.decay_release_m=0.05", "rthmt.decay_pull_s=1.0"],
    "rthmt_decay_in_water": ["duration_s=4.0", "rthmt.decay_pull_s=1.5"],
}
RIG = {"force": ForceRig, "cable": CableRig}
AFTER_S = 1.0  # the FEM starts at 0.5 s, its force ramps in over 0.2 s


@functools.lru_cache(maxsize=None)
def run(name: str, concept: str):
    s = load_scenario(SC / f"{name}.toml",
                      [f'rig.actuation="{concept}"', *COMMON, *SHORT[name]])
    hybrid = HybridRun(s)
    result = hybrid.run()
    rows = np.array(result.rows, dtype=float)
    cols = {k: rows[:, j] for j, k in enumerate(CHANNELS)}
    return hybrid, result, cols


def smooth(x: np.ndarray, n: int = 50) -> np.ndarray:
    """A 50 ms moving average: the force's content below ~10 Hz, without the load link's
    46 Hz ringing of the force concept on the hull (docs/actuation.md)."""
    return np.convolve(x, np.ones(n) / n, mode="valid")


@pytest.mark.parametrize("concept", ["force", "cable"])
@pytest.mark.parametrize("name", list(SHORT))
def test_concept_runs_the_rthmt_scenario_and_applies_the_fem_force(name, concept):
    hybrid, result, c = run(name, concept)
    assert isinstance(hybrid.rig, RIG[concept])
    water = "water" in name
    assert hybrid.rig.model.floater_body == ("hull" if water else "carriage")
    assert result.outcome == "completed", result.trip_cause
    w = c["t_s"] > AFTER_S
    cmd, got = smooth(c["force_command_n"][w]), smooth(c["force_achieved_n"][w])
    if water:
        # in water the FEM's force is mostly the hull's held offset: its mean is applied
        # (the force concept's loop rings at its load link's resonance on the hull and the
        # optical tracker's 25 Hz frames step the FEM's force, so the dynamics are in the
        # comparison, docs/actuation.md, not asserted here)
        assert abs(cmd.mean()) > 1.0
        assert abs(got.mean() - cmd.mean()) < 0.25 * abs(cmd.mean()), (cmd.mean(), got.mean())
        return
    assert np.ptp(cmd) > 2.0  # the FEM pulls: a force to follow
    corr = float(np.corrcoef(cmd, got)[0, 1])
    slope = float(np.polyfit(cmd, got, 1)[0])
    assert corr > 0.8 and 0.8 < slope < 1.25, (corr, slope)
    if name == "rthmt_regular":  # the regular sine: within a quarter of its RMS, unsmoothed
        err = c["force_achieved_n"][w] - c["force_command_n"][w]
        assert np.sqrt(np.mean(err ** 2)) < 0.25 * np.sqrt(np.mean(c["force_command_n"][w] ** 2))


@pytest.mark.parametrize("concept", ["force", "cable"])
def test_concept_stability_map_probe(concept):
    """The stability map's probe (scenarios/stability_map.toml) at the thesis' carriage and
    link latency (15 kg, 8 ms) and at 2 kg, where the springs' loop runs away (critical mass
    6.6 kg at 0 ms, scenarios/instability.toml): each concept's loop stays stable at both."""
    s = load_scenario(SC / "stability_map.toml", [f'rig.actuation="{concept}"'])
    for mass in (15.0, 2.0):
        p = probe_stable(s, mass, 0.008, 3.0)
        assert p["completed"] and p["stable"], p
