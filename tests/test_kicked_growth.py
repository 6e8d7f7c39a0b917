"""The stability map's kicked-growth probe (map.criterion = "growth", rigs without a wave
maker; rthmt_mj.procedures.rthmt.kicked_growth, kick_force) on signals of known growth: a
ring-down, a slow growth, a limit cycle the loop sits in before the kick, a decay that jumps
into a limit cycle, a beating envelope, the noise floor."""
import math

import numpy as np
import pytest

from rthmt_mj.config import build
from rthmt_mj.errors import ConfigError
from rthmt_mj.procedures.rthmt import kick_force, kicked_growth, probe_stable, release_s
from rthmt_mj.scenario import Scenario

DT = 0.001
T = np.arange(0.0, 24.0, DT)
KICK_S = 3.0
BAND = [1.0, 30.0]
F_HZ = 2.5


def _osc(envelope, f_hz=F_HZ):
    return envelope * np.sin(2 * math.pi * f_hz * T)


def _after(rate):
    """An oscillation kicked at KICK_S to 5 N, e^{rate (t - kick)} after it, none before."""
    return np.where(T >= KICK_S, 5.0 * np.exp(rate * (T - KICK_S)), 0.0)


@pytest.mark.parametrize("rate", [-0.3, -0.1, 0.05, 0.2])
def test_a_clean_exponential_is_measured_at_its_rate(rate):
    # the windows' RMS weights an exponential towards its larger end: +0.017 /s at -0.3 /s
    g = kicked_growth(T, _osc(_after(rate)), T[-1], BAND, KICK_S)
    assert g["growth_per_s"] == pytest.approx(rate, abs=0.02)


def test_a_limit_cycle_held_from_before_the_kick_does_not_ring_down():
    # 40 N from the start (grown from the noise before the kick): neither grows nor decays;
    # a measure that fits the first windows calls it 0 growth, this one too, and the map's
    # stable limit is below 0 (studies/sled_map.toml)
    g = kicked_growth(T, _osc(np.full_like(T, 40.0)), T[-1], BAND, KICK_S)
    assert abs(g["growth_per_s"]) < 0.005


def test_a_decay_that_jumps_into_a_limit_cycle_is_judged_by_its_end():
    env = np.where(T < 9.0, _after(-0.3), 50.0)
    g = kicked_growth(T, _osc(env), T[-1], BAND, KICK_S)
    assert g["growth_per_s"] > 0.1


def test_a_beating_envelope_is_judged_over_whole_beats():
    # two close modes (2.5 and 2.7 Hz, a 5 s beat), both decaying at 0.1 /s
    env = _after(-0.1)
    sig = 0.5 * env * (np.sin(2 * math.pi * 2.5 * T) + np.sin(2 * math.pi * 2.7 * T))
    g = kicked_growth(T, sig, T[-1], BAND, KICK_S)
    assert g["growth_per_s"] == pytest.approx(-0.1, abs=0.04)


def test_the_slow_mode_below_the_band_does_not_count():
    sig = _osc(_after(-0.2)) + _osc(np.full_like(T, 30.0), f_hz=0.24)
    g = kicked_growth(T, sig, T[-1], BAND, KICK_S)
    assert g["growth_per_s"] < -0.1


def test_too_short_a_run_has_no_rate():
    assert kicked_growth(T, _osc(_after(0.0)), 7.0, BAND, KICK_S)["growth_per_s"] is None


def _kicked(**rthmt):
    return build(Scenario, {"kind": "stability_map", "rthmt": {"waves": "none", **rthmt},
                            "map": {"criterion": "growth", "kick_m_per_s": 0.02,
                                    "kick_s": 3.0, "kick_gap_s": 0.2}})


def test_the_kick_is_two_opposite_pushes_of_the_stated_velocity_step():
    s = _kicked()
    m = 30.0
    f = np.array([kick_force(s, m, t) for t in T])
    assert f.sum() * DT == pytest.approx(0.0, abs=1e-9)  # no net impulse
    first = f[(T >= 3.0) & (T < 3.1)]
    assert first.sum() * DT / m == pytest.approx(0.02, rel=0.02)  # the velocity step
    assert f[T < 3.0].max() == 0.0 and f[T >= 3.3].max() == 0.0


def test_a_kick_before_the_release_is_refused_by_key():
    s = _kicked(decay_release_m=0.02, decay_pull_s=3.0)
    assert release_s(s) > s.map.kick_s
    with pytest.raises(ConfigError) as e:
        probe_stable(s, 20.0, 0.0, 10.0)
    assert e.value.key == "map.kick_s"


def test_the_kick_leaves_the_decays_hand_alone_and_pushes_after_the_release():
    """A short run with a decay pull and a kick after its release: the hand pulls the floater
    out as without a kick, and the kick moves it after the release."""
    import dataclasses

    from rthmt_mj.loop.hybrid import CHANNELS, HybridRun  # noqa: F401  (the probe's loop)
    from rthmt_mj.procedures import rthmt as procedures

    s = build(Scenario, {"kind": "stability_map", "rthmt": {"waves": "none",
                                                            "decay_release_m": 0.02,
                                                            "decay_pull_s": 1.0},
                         "map": {"criterion": "growth", "kick_m_per_s": 0.05, "kick_s": 3.0,
                                 "kick_gap_s": 0.2}})
    seen = {}
    real = procedures.HybridRun

    class Spy(real):
        def run(self):
            out = super().run()
            seen["rows"] = out.rows
            return out
    procedures.HybridRun = Spy
    try:
        procedures.probe_stable(s, 15.0, 0.0, 4.0)
        with_kick = np.asarray(seen["rows"], float)
        procedures.probe_stable(dataclasses.replace(
            s, map=dataclasses.replace(s.map, kick_m_per_s=0.0)), 15.0, 0.0, 4.0)
        without = np.asarray(seen["rows"], float)
    finally:
        procedures.HybridRun = real
    t = with_kick[:, list(CHANNELS).index("t_s")]
    x_kick = with_kick[:, list(CHANNELS).index("surge_true_m")]
    x_free = without[:, list(CHANNELS).index("surge_true_m")]
    before = t < 3.0
    assert np.max(np.abs(x_kick[before])) > 0.01  # the hand pulled the floater out
    np.testing.assert_allclose(x_kick[before], x_free[before], atol=1e-9)
    assert np.max(np.abs(x_kick[~before] - x_free[~before])) > 1e-4  # the kick moved it
