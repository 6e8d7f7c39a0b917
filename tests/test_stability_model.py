"""The linear stability model's pieces against the twin's own loop (docs/VALIDATION.md, L-18..L-20)."""
import numpy as np
import pytest

from rthmt_mj.config import build
from rthmt_mj.design.stability import (fem_stiffness, link_response, loop_fem_response, wave_velocity_m_per_s)
from rthmt_mj.scenario import Scenario

RUNAWAY_HZ = 3.4  # the band where the twin runs away (2.7-4.5 Hz)


def _no_waves():
    return build(Scenario, {"kind": "rthmt", "rthmt": {"waves": "none"}})


def test_loop_fem_response_is_the_fems_k_through_the_link():
    """loop_fem_response (the run's FEM at the loop's step behind the run's link, driven as
    HybridRun drives it) is K(iw) of rthmt_mj.fem.stiffness (converged step) times the link
    chain H(iw) in the runaway band; a link 4 ms later than configured is caught."""
    s = _no_waves()
    f = [RUNAWAY_HZ]
    m = fem_stiffness(s, f)
    kh = (m["k_real_n_per_m"][0] + 1j * m["k_imag_n_per_m"][0]) * link_response(s, f)[0]
    loop = loop_fem_response(s, f)[0]
    # measured 2026-12-17: |ratio| 1.0034, phase -0.27 deg
    assert abs(loop / kh) == pytest.approx(1.0, abs=0.03)
    assert abs(np.degrees(np.angle(loop / kh))) < 2.0
    # a wrong model: the link 4 ms late (measured -5.1 deg) or the FEM's force 10 % low
    late = loop_fem_response(s, f, latency_s=s.link.latency_s + 0.004)[0]
    assert abs(np.degrees(np.angle(late / kh))) > 4.0
    assert abs(0.9 * loop / kh) < 0.97


def test_wave_velocity_is_the_twins_carriage_velocity():
    """The friction's equivalent damping rests on the carriage's wave velocity V0: the model's
    (K at the wave period at the carriage's own amplitude) against a 10 s run of the twin,
    RTHMT tuning, 15 kg, the C.7 sine."""
    from rthmt_mj.loop.hybrid import CHANNELS, HybridRun

    s = build(Scenario, {"kind": "rthmt", "duration_s": 10.0, "drive": {"tuning": "rthmt"},
                         "rthmt": {"waves": "sine", "rampstep_cycles": 1000},
                         "reference": {"enabled": False}})
    model = fem_stiffness(s, [RUNAWAY_HZ])
    v_model = wave_velocity_m_per_s(s, model)
    result = HybridRun(s).run()
    assert result.outcome == "completed"
    rows = np.asarray(result.rows, float)
    t = rows[:, list(CHANNELS).index("t_s")]
    v = rows[:, list(CHANNELS).index("carriage_velocity_m_per_s")]
    last = t > t[-1] - s.rthmt.wave_period_s  # the last wave period
    # first harmonic at the wave period over the last period
    w = 2 * np.pi / s.rthmt.wave_period_s
    basis = np.column_stack([np.sin(w * t[last]), np.cos(w * t[last]), np.ones(last.sum())])
    a, b, _ = np.linalg.lstsq(basis, v[last], rcond=None)[0]
    v_twin = float(np.hypot(a, b))
    print("V0 model", v_model, "twin", v_twin)
    # measured 2026-12-17: model 0.248 m/s; at K of 0.1 m (the former model) 0.658 m/s
    assert v_model == pytest.approx(v_twin, rel=0.15)
    # the amplitude dependence is what makes it: K at 0.1 m alone is far off
    k01 = {"k_wave_n_per_m": [model["k_wave_table"]["k_real_n_per_m"][0],
                              model["k_wave_table"]["k_imag_n_per_m"][0]]}
    assert wave_velocity_m_per_s(s, k01) > 1.5 * v_twin


def test_loop_band_rms_sees_the_runaway_not_the_waves():
    """The stability map's oscillation criterion (map.oscillation_limit_n): the command's RMS in
    2-8 Hz over the last wave period, up to a trip; the 5 s wave itself does not count."""
    from rthmt_mj.loop.hybrid import CHANNELS
    from rthmt_mj.procedures.rthmt import loop_band_rms

    t = np.arange(0, 10, 0.001)
    cmd = 18.0 * np.sin(2 * np.pi * t / 5.0) + 3.0 * np.sin(2 * np.pi * 3.3 * t) * (t > 5)
    cols = list(CHANNELS)

    def rows(trip_at=None):
        out = []
        for ti, ci in zip(t, cmd):
            r = [0.0] * len(cols)
            r[cols.index("t_s")], r[cols.index("force_command_n")] = ti, ci
            r[cols.index("trip")] = 1.0 if trip_at is not None and ti >= trip_at else 0.0
            out.append(r)
        return out

    assert loop_band_rms(rows(), [2.0, 8.0], 5.0) == pytest.approx(3.0 / np.sqrt(2), rel=0.02)
    # a trip at 5 s: the window ends there, before the oscillation began
    assert loop_band_rms(rows(trip_at=5.0), [2.0, 8.0], 5.0) < 0.1


@pytest.mark.parametrize("link", [{}, {"latency_s": 0.016, "substeps": 3},
                                  {"drop_probability": 0.05, "late_probability": 0.1},
                                  {"fault": "nan", "fault_time_s": 2.0}])
def test_link_response_is_the_exchange_scan_by_scan(link):
    """link_response looks the sub-step positions up in one delivery schedule of the link:
    the same H, bit for bit, as driving each frequency's surge through the link model and
    HybridRun's exchange scan by scan (_held_through_link, as loop_fem_response does)."""
    import math

    from rthmt_mj.design.stability import _first_harmonic, _held_through_link

    s = build(Scenario, {"kind": "rthmt", "rthmt": {"waves": "none"}, "link": link})
    cfg, dt = s.link, s.cycle_s
    h = cfg.step_s / cfg.substeps
    freqs = [0.5, RUNAWAY_HZ, 11.0]
    expected = []
    for f in freqs:
        n = max(int(12 / f / dt), 4000)
        t, w = np.arange(n) * dt, 2 * math.pi * f
        held = _held_through_link(cfg, dt, t, np.sin(w * t), 0, 0.0,
                                  lambda xs, v: [xs + v * (j + 1) * h for j in range(cfg.substeps)])
        keep = t > 0.25 * t[-1]
        expected.append(_first_harmonic(t[keep], held[keep], w))
    got = link_response(s, freqs)
    assert np.array_equal(got, np.array(expected), equal_nan=True)
    assert np.isfinite(got).all() == (cfg.fault != "nan")
