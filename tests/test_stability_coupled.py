"""The coupled 2 x 2 loop of the 2-DOF rig (rthmt_mj/design/stability_2dof.py): its algebra on
moorings built by hand, and its critical mass against the twin's (tests/reference/
make_2dof_stability.py: the 2-DOF twin's oscillation growth per carriage mass, and the 16-line
mooring's K matrix where the twin's FEM starts)."""
import json
import math
from pathlib import Path

import numpy as np
import pytest

from rthmt_mj.design.check import axis_scenario
from rthmt_mj.design.response import floater
from rthmt_mj.design import stability, stability_2dof as stability_coupled
from rthmt_mj.scenario import load_scenario

from conftest import SCENARIOS

REF = Path(__file__).resolve().parent / "reference"
FREQS = np.asarray(stability.DEFAULT_FREQS_HZ)  # the model's own band: interpolation errors small


def _scenario(*overrides):
    return load_scenario(SCENARIOS / "rthmt_2dof.toml", ["design.band_points=24", *overrides])


def _model(K_axis: np.ndarray, k_wave: complex) -> dict:
    return {"freqs_hz": list(FREQS), "k_real_n_per_m": list(K_axis.real),
            "k_imag_n_per_m": list(K_axis.imag),
            "k_wave_table": {"amplitude_full_m": list(stability.WAVE_AMPLITUDES_FULL_M),
                             "k_real_n_per_m": [k_wave.real] * 5,
                             "k_imag_n_per_m": [k_wave.imag] * 5}}


def _mooring(k: float, mass_kg: float, c: float) -> np.ndarray:
    """K = k - mass w^2 + i w c: a spring, the lines' inertia and their damping (a pure spring
    and dashpot behind the loop's delay hold any carriage; the lines' inertia runs it away)."""
    w = 2 * math.pi * FREQS
    return k - mass_kg * w ** 2 + 1j * w * c


def _branches(s, H, K, yokes=(0.0, 0.0)):
    """The coupled loop's two branch masses on FREQS, both axes with the scenario's actuation."""
    A, B = stability.actuation(s, FREQS, 0)
    terms = stability_coupled.loop_terms(A, B, H)
    return stability_coupled.branch_masses(2 * math.pi * FREQS, [terms, terms], K, [0.0, 0.0],
                                           yokes), (A, B)


def _same_pairs(m, x, y):
    """At every frequency the branches {m0, m1} are {x, y} (in either order)."""
    direct = np.maximum(abs(m[:, 0] - x), abs(m[:, 1] - y))
    swapped = np.maximum(abs(m[:, 0] - y), abs(m[:, 1] - x))
    scale = np.maximum(abs(x), abs(y))
    return np.all(np.minimum(direct, swapped) <= 1e-9 * scale)


def test_without_cross_terms_the_coupled_loop_is_the_heavier_axis():
    """K_xy = 0: the two branches are each axis' own stability.mass_at (less its yoke), so the
    coupled critical mass is the larger per-axis one (friction off)."""
    s = _scenario()
    H = stability.link_response(s, FREQS, s.link.latency_s)
    w = 2 * math.pi * FREQS
    Kx, Ky = _mooring(300.0, 1.0, 5.0), _mooring(1000.0, 10.0, 20.0)
    mx, my = _model(Kx, complex(300, 50)), _model(Ky, complex(700, 80))
    K = np.zeros((len(FREQS), 2, 2), complex)
    K[:, 0, 0], K[:, 1, 1] = Kx, Ky
    for yokes in ((0.0, 0.0), (0.0, 1.0)):
        m, (A, B) = _branches(s, H, K, yokes)
        assert _same_pairs(m, stability.mass_at(w, A, B, Kx, H) - yokes[0],
                           stability.mass_at(w, A, B, Ky, H) - yokes[1])
        got = stability_coupled.critical_mass([s, s], [mx, my], FREQS, K, H, yokes,
                                              friction=False)
        each = [stability.critical_mass(s, mx, link=H, friction=False) - yokes[0],
                stability.critical_mass(s, my, link=H, friction=False) - yokes[1]]
        assert got["critical_mass_kg"] == pytest.approx(max(each), rel=2e-3)


def test_a_mooring_at_45_degrees_runs_away_along_its_stiff_principal_axis():
    """K = R diag(k_stiff, k_soft) R^T with R 45 degrees: neither rig axis sees the stiff
    direction alone. The coupled loop, with equal axes, is the two loops along the principal
    axes (its branches the 1-DOF masses at k_stiff and k_soft); the cross terms removed, both
    branches are the 1-DOF one at K_xx = (k_stiff + k_soft) / 2. Friction off."""
    s = _scenario()
    H = stability.link_response(s, FREQS, s.link.latency_s)
    w = 2 * math.pi * FREQS
    stiff, soft = _mooring(1000.0, 10.0, 20.0), _mooring(300.0, 1.0, 5.0)
    K = np.empty((len(FREQS), 2, 2), complex)
    K[:, 0, 0] = K[:, 1, 1] = 0.5 * (stiff + soft)
    K[:, 0, 1] = K[:, 1, 0] = 0.5 * (stiff - soft)
    m, (A, B) = _branches(s, H, K)
    assert _same_pairs(m, stability.mass_at(w, A, B, stiff, H), stability.mass_at(w, A, B, soft, H))
    apart = K.copy()
    apart[:, 0, 1] = apart[:, 1, 0] = 0.0
    diagonal = stability.mass_at(w, A, B, K[:, 0, 0], H)
    assert _same_pairs(_branches(s, H, apart)[0], diagonal, diagonal)
    model = _model(K[:, 0, 0], complex(500, 50))
    coupled = stability_coupled.critical_mass([s, s], [model, model], FREQS, K, H,
                                              friction=False)
    principal = max(stability.critical_mass(s, _model(k, complex(500, 50)), link=H,
                                            friction=False) for k in (stiff, soft))
    assert coupled["critical_mass_kg"] == pytest.approx(principal, rel=5e-3)


# ----------------------------------------------------------------------- against the twin
def _recorded():
    k = json.loads((REF / "k_2dof_matrix.json").read_text())
    twin = json.loads((REF / "twin_2dof_growth.json").read_text())
    return k, twin


def _coupled_from_reference(cross=True):
    k, _ = _recorded()
    s = _scenario()
    assert s.map.stiffness_amplitude_full_m == k["amplitude_full_m"]
    f = np.asarray(k["freqs_hz"])
    K = np.empty((len(f), 2, 2), complex)
    for i, a in enumerate("xy"):
        for j, b in enumerate("xy"):
            K[:, i, j] = [complex(*z) for z in k["K_n_per_m"][a + b]]
    sas, models, yokes = [], [], []
    for i, a in enumerate("xy"):
        fl = floater(s, a)
        sas.append(axis_scenario(s, fl, a))
        models.append({"freqs_hz": list(f), "k_real_n_per_m": list(K[:, i, i].real),
                       "k_imag_n_per_m": list(K[:, i, i].imag),
                       "k_wave_table": k["k_wave_table"][a]})
        yokes.append(fl.yoke_mass_kg)
    H = stability.link_response(s, f, s.link.latency_s)
    surge = stability.critical_mass(sas[0], models[0], link=H) - yokes[0]
    return stability_coupled.critical_mass(sas, models, f, K, H, yokes, cross=cross), K, surge


# A growing oscillation: faster than 0.02 /s, the threshold set before the data of the
# smooth sub-step path (af99717); it had been raised to 0.03 in the commit that brought that
# data. The test asserts the bracket it gives along x is the same for any threshold from
# 0.01 to 0.03 /s, so the result does not hang on the choice.
GROWTH_THRESHOLD_PER_S = 0.02
GROWTH_THRESHOLD_RANGE_PER_S = (0.01, 0.03)


def twin_bracket(axis: str, min_rate: float = GROWTH_THRESHOLD_PER_S) -> tuple[float, float]:
    """The twin's boundary along ``axis``: the heaviest carriage whose small oscillation
    grows faster than ``min_rate`` (1/s) and the next heavier one measured."""
    _, twin = _recorded()
    probes = sorted(twin["probes"], key=lambda p: p["mass_kg"])
    growing = [p["mass_kg"] for p in probes if p[axis]["growth_per_s"] > min_rate]
    lo = max(growing)
    hi = min(p["mass_kg"] for p in probes if p["mass_kg"] > lo)
    return lo, hi


def test_the_coupled_model_is_on_the_safe_side_of_the_twins_sway_runaway():
    """The sway loop runs away first in the twin (its trips are of the sway mooring drive):
    the model's critical carriage mass must not lie below the heaviest carriage that trips
    in the recorded 20 s runs (a design check that errs that way would pass a carriage that
    runs away). Since the link's sub-step path was corrected (link.substep_prediction =
    "smooth") the twin's sway has no clean boundary above that: 40 kg trips, 45-55 kg decay,
    60-80 kg grow slowly at the noise floor (0.03-0.05 /s at 1-3 N), so the model's 76.5 kg is
    conservative by up to 1.9x and this test does not claim it finds the boundary."""
    got, _, surge = _coupled_from_reference()
    _, twin = _recorded()
    tripped = [p["mass_kg"] for p in twin["probes"] if p["outcome"] == "tripped"]
    assert tripped, "the recorded probes must bracket a runaway"
    assert got["critical_mass_kg"] >= max(tripped)
    # surge's oscillation grows monotonically lighter: the per-axis model finds its bracket
    lo_x, hi_x = twin_bracket("x")
    assert all(twin_bracket("x", rate) == (lo_x, hi_x) for rate in GROWTH_THRESHOLD_RANGE_PER_S)
    assert 0.9 * lo_x <= surge <= 1.1 * hi_x
    # and the twin's shipped carriage is heavier than both
    s = _scenario()
    assert s.rig.carriage_mass_kg > 1.3 * max(max(tripped), got["critical_mass_kg"])


def test_the_mooring_couples_surge_and_sway_only_weakly():
    """The 16-line mooring's cross terms are a few per cent of its diagonal where the loop runs
    away, and the critical mass moves by less than 1 % without them: the per-axis model's gap
    to the twin was not the coupling (it was K's amplitude, docs/explanation/design-check.md)."""
    with_cross, K, _ = _coupled_from_reference()
    apart, _, _ = _coupled_from_reference(cross=False)
    f = np.asarray(json.loads((REF / "k_2dof_matrix.json").read_text())["freqs_hz"])
    band = (f > 1.5) & (f < 4.5)
    ratio = np.abs(K[band, 0, 1] * K[band, 1, 0]) / np.abs(K[band, 0, 0] * K[band, 1, 1])
    assert 0 < ratio.max() < 1e-3  # 1.8e-4 recorded
    assert with_cross["critical_mass_kg"] == pytest.approx(apart["critical_mass_kg"], rel=0.01)


# ----------------------------------------------------------------------- the shipped rig
def test_the_shipped_2dof_scenario_was_recorded_holding_its_whole_run():
    """The twin's record of scenarios/rthmt_2dof.toml as shipped (its carriage, its 40 s):
    completed, no growing oscillation on either axis. A change of the shipped carriage or
    duration must record it again (make_2dof_stability.py shipped)."""
    _, twin = _recorded()
    s = _scenario()
    rec = twin["shipped"]
    assert (rec["mass_kg"], rec["duration_s"]) == (s.rig.carriage_mass_kg, s.duration_s)
    assert rec["outcome"] == "completed" and rec["map_stable"]
    for axis in "xy":
        assert rec[axis]["growth_per_s"] < 0.01
        assert max(rec[axis]["window_rms_n"]) < s.map.oscillation_limit_n


def test_the_shipped_2dof_scenario_outlasts_the_old_carriages_trip():
    """A short run of the shipped scenario (140 elements a line, its carriage) past the 10.0 s
    at which the 40 kg carriage tripped: it completes and its small oscillation does not grow."""
    from rthmt_mj.loop.hybrid import HybridRun
    from rthmt_mj.procedures.rthmt import loop_band_growth

    s = _scenario("duration_s=11", "reference.enabled=false")
    run = HybridRun(s)
    result = run.run()
    assert result.outcome == "completed", result.trip_cause
    rows = np.asarray(result.rows, float)
    names = list(run.channels)
    t = rows[:, names.index("t_s")]
    for axis in "xy":
        osc = loop_band_growth(t, rows[:, names.index(f"force_command_{axis}_n")], t[-1],
                               s.map.oscillation_band_hz, s.rthmt.wave_period_s)
        assert osc["growth_per_s"] < 0.02, (axis, osc)
