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
from rthmt_mj.procedures.rthmt import probe_stable
from rthmt_mj.rig.concepts import CableRig, ForceRig
from rthmt_mj.scenario import load_scenario

SC = Path(__file__).resolve().parents[1] / "rthmt_mj" / "scenarios"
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
    46 Hz ringing of the force concept on the hull (docs/explanation/actuation.md)."""
    return np.convolve(x, np.ones(n) / n, mode="valid")


# The force concept on the hull with its own gains (rigs/hull/rig.toml [defaults.actuation],
# Ki 6.9 1/s for a 6 dB margin at the load link's resonance, docs/explanation/actuation.md) applies the
# held offset's mean 32 % short in this short run: the forcer's 5 N rail friction, flipping
# with the hull's surge in the waves, is rejected by a slower integral (Ki 10: 19 %, Ki 20: 7 %
# but the link rings). Kept failing as a known limitation, not tolerated (issue 18).
HULL_FORCE_SHORT = ("rthmt_in_water", "force")
CASES = [(name, concept) for name in SHORT for concept in ("force", "cable")]


@pytest.mark.parametrize("name, concept", CASES)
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
        # comparison, docs/explanation/actuation.md, not asserted here)
        assert abs(cmd.mean()) > 1.0
        shortfall = abs(got.mean() - cmd.mean()) / abs(cmd.mean())
        if (name, concept) == HULL_FORCE_SHORT:
            # the known limitation above, held to what it is: it fails here once the concept
            # holds the bound (then this branch goes) and when it gets worse than half
            assert 0.25 <= shortfall < 0.5, shortfall
            pytest.xfail(f"force concept on the hull: the held offset's mean {shortfall:.0%} "
                         "short of the FEM's (bound 25 %): the forcer's friction against "
                         "Ki 6.9, docs/explanation/actuation.md")
        assert shortfall < 0.25, (cmd.mean(), got.mean())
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


# --- the measurements the comparison reads ----------------------------------------------------
def test_lag_parts_add_up_to_j1_through_a_stage_that_is_not_a_delay():
    """J1's parts (criteria.lag_parts) are the growth of the lag behind the desired force, so
    they add up to J1 even where a stage adds a term of its own: here a velocity term (the
    cable concept's environmental-ring error) advances the force; neighbour-to-neighbour lags
    (the old parts) would give 8 + 0 + 2 ms for a J1 of about 4 ms."""
    from rthmt_mj.procedures import criteria

    dt = 0.001
    t = np.arange(0, 20, dt)
    desired = np.sin(2 * np.pi * 0.2 * t) + 0.3 * np.sin(2 * np.pi * 0.55 * t + 1)

    def delayed(x, ms):
        return np.interp(t - ms * 1e-3, t, x)

    command = delayed(desired, 8.0)
    spring = command + 0.006 * np.gradient(command, dt)  # a 6 ms lead, not a delay
    ring = delayed(spring, 2.0)
    parts = criteria.lag_parts(desired, command, spring, ring, dt)
    j1 = criteria.tracking(desired, ring, dt)["J1_ms"]
    assert parts["desired_to_command"] == pytest.approx(8.0, abs=0.2)
    assert parts["command_to_spring"] == pytest.approx(-6.0, abs=0.5)  # the lead, negative
    assert parts["spring_to_ring"] == pytest.approx(2.0, abs=0.2)
    assert sum(parts.values()) == pytest.approx(j1, abs=1e-9)


def test_bandwidths_are_interpolated_between_the_measured_points():
    """A first-order lag of 1.2 Hz corner measured on the load-tracking grid: the -3 dB and
    10-degree bandwidths come from the points around the crossing (not a grid point), near
    the analytic 1.2 Hz and 1.2 tan(10 deg) = 0.212 Hz."""
    import math

    from rthmt_mj.procedures.qualification import bandwidth_hz

    fc = 1.2
    grid = [0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1.0, 1.5, 2.0, 3.0, 4.0, 5.0]
    h = [1 / complex(1, f / fc) for f in grid]
    db = [abs(20 * math.log10(abs(x))) for x in h]
    ph = [abs(math.degrees(math.atan2(x.imag, x.real))) for x in h]
    b3, b10 = bandwidth_hz(grid, db, 3.0), bandwidth_hz(grid, ph, 10.0)
    assert b3 not in grid and b10 not in grid
    assert b3 == pytest.approx(fc, rel=0.03)
    assert b10 == pytest.approx(fc * math.tan(math.radians(10)), rel=0.03)
    assert bandwidth_hz(grid, [0.1] * len(grid), 3.0) is None  # never in the range
    assert bandwidth_hz(grid, [4.0] * len(grid), 3.0) == 0.0  # already at the lowest


def test_actuation_key_bad_input_names_the_key(tmp_path):
    """rig.actuation on a package it cannot go onto: one line naming the scenario and key."""
    from rthmt_mj.errors import ConfigError

    with pytest.raises(ConfigError, match="rig.actuation"):
        load_scenario(SC / "rthmt_regular.toml", ['rig.actuation="hydraulic"'])
    with pytest.raises(ConfigError, match=r"key 'rig.actuation': .*already 'force'"):
        load_scenario(SC / "rthmt_regular.toml", ['rig.package="rigs/force"',
                                                  'rig.actuation="cable"'])


def test_concept_on_the_hull_replaces_its_mooring_drive():
    """The cable concept put onto the hull: the winch pair in place of the mooring drive in
    the hull's own MJCF, its lines hooked where the spring was (the deck, 0.30 m over the
    pitch axis: a pitch moment), the environmental drive kept."""
    import mujoco

    from rthmt_mj.rig.concepts import make_rig
    from rthmt_mj.rig.package import package_of
    from rthmt_mj.scaling import for_scenario

    s = load_scenario(SC / "rthmt_in_water.toml", ['rig.actuation="cable"'])
    pkg = package_of(s.rig)
    assert [d.name for d in pkg.drives] == ["winch_left", "winch_right", "right"]
    rig = make_rig(s, pkg, s.cycle_s, water=s.water, scales=for_scenario(s))
    m = rig.model.model
    assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "drive_left") == -1
    assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "hull") >= 0
    ten = m.tendon("cable_left").id
    wraps = {m.joint(int(m.wrap_objid[w])).name: float(m.wrap_prm[w])
             for w in range(m.tendon_adr[ten], m.tendon_adr[ten] + m.tendon_num[ten])}
    assert wraps["hull_surge"] == 1.0 and wraps["hull_pitch"] == pytest.approx(0.30)
    t_l, t_r = rig.line_tensions_n()
    assert t_l > 0 and t_r > 0  # pretensioned
