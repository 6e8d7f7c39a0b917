"""Dynamic stiffness K(iw) against MoorDyn (reference files written by
scenarios/decks/make_moordyn_references.py), against the static restoring slope, and the CLI."""
import json
import math
import subprocess
import sys

import numpy as np
import pytest

from rthmt_mj.errors import RthmtError
from rthmt_mj.fem.analysis import restoring
from rthmt_mj.fem.stiffness import dynamic_stiffness, first_harmonic, magnitude_phase
from tests.fem_helpers import ROOT, SIXTEEN_LINE, TWO_LINE

REF_DIR = ROOT / "tests" / "reference"
ABS_TOL = 0.05  # issue 14 item 3: |K| within 5 % of MoorDyn's
PHASE_TOL_DEG = 5.0  # and its phase within 5 degrees, at every period


def _ref(name):
    return json.loads((REF_DIR / f"moordyn_stiffness_{name}.json").read_text())


def _compare(ours, mag_ref, ph_ref):
    mag, ph = magnitude_phase(ours["k_real_N_per_m"], ours["k_imag_N_per_m"])
    rel = np.abs(mag - np.asarray(mag_ref)) / np.asarray(mag_ref)
    dph = np.abs(ph - np.asarray(ph_ref))
    return rel, dph


@pytest.mark.parametrize("amplitude", ["0.1", "1", "2"])
def test_two_line_stiffness_matches_moordyn_at_every_period(amplitude):
    refs = _ref("asgard_b_2line")["moordyn"]
    if amplitude not in refs:
        pytest.skip(f"the reference has no A = {amplitude} m: run "
                    "studies/decks/make_moordyn_references.py")
    ref = refs[amplitude]
    ours = dynamic_stiffness(TWO_LINE, ref["period_s"], float(amplitude))
    rel, dph = _compare(ours, ref["k_abs_N_per_m"], ref["phase_deg"])
    table = "\n".join(f"T={p:g}: |K| {r:.2%}, phase {d:.2f} deg"
                      for p, r, d in zip(ref["period_s"], rel, dph))
    assert rel.max() < ABS_TOL, table
    assert dph.max() < PHASE_TOL_DEG, table


def test_two_line_reference_covers_the_loops_band_with_a_converged_coupling_step():
    """Issue 14 item 3: full-scale periods 1-100 s at amplitudes 0.1 to 2 m, MoorDyn driven
    with coupling steps of at most 0.05 s (longer steps raise its |K| by up to 4 % at 50 s)."""
    from rthmt_mj.fem.moordyn_ref import MAX_COUPLING_DT_S

    refs = _ref("asgard_b_2line")["moordyn"]
    assert {"0.1", "1", "2"} <= set(refs)
    for amplitude, ref in refs.items():
        assert min(ref["period_s"]) <= 1.0 and max(ref["period_s"]) >= 100.0
        assert max(ref["dt_s"]) <= MAX_COUPLING_DT_S + 1e-12, amplitude


def test_sixteen_line_stiffness_matches_moordyn():
    ref = _ref("asgard_b_16line")["moordyn"]["1"]
    ours = dynamic_stiffness(SIXTEEN_LINE, ref["period_s"], 1.0)
    rel, dph = _compare(ours, ref["k_abs_N_per_m"], ref["phase_deg"])
    assert rel.max() < ABS_TOL, rel
    assert dph.max() < PHASE_TOL_DEG, dph


def test_moordyn_reference_is_converged_and_started_from_equilibrium():
    """The reference is only a reference if MoorDyn's step is converged and its
    initial-condition solve reached our statics (it can fail silently)."""
    ref = _ref("asgard_b_2line")
    assert ref["dtm_check"]["max_rel_change_abs_K"] < 0.005
    assert ref["dtm_check"]["max_change_phase_deg"] < 0.5
    assert ref["statics_check"]["max_rel_diff"] < 0.005


def test_mesh_convergence_follows_moordyn():
    """At twice the deck's segments both models move the same way: ours at 2x against
    MoorDyn at 2x within the same tolerance."""
    ref = _ref("asgard_b_2line")["mesh_check"]
    ours = dynamic_stiffness(TWO_LINE, ref["periods_s"], 1.0, segments_scale=2.0)
    rel, dph = _compare(ours, ref["k_abs_N_per_m"], ref["phase_deg"])
    assert rel.max() < ABS_TOL, rel
    assert dph.max() < PHASE_TOL_DEG, dph


def test_long_period_limit_is_the_static_restoring_slope():
    """Quasi-static motion: k_real tends to the slope of the static restoring curve and
    k_imag is small (friction off, so no hysteresis)."""
    slope = restoring(str(TWO_LINE), "x", [-0.5, 0.5])
    fx = [f[0] for f in slope["force_N"]]
    k_static = -(fx[1] - fx[0]) / 1.0
    ours = dynamic_stiffness(TWO_LINE, [400.0], 0.5, friction=False)
    assert ours["k_real_N_per_m"][0] == pytest.approx(k_static, rel=0.01)
    assert abs(ours["k_imag_N_per_m"][0]) < 0.02 * k_static


def test_first_harmonic_recovers_a_known_spring_and_damper():
    w, A, k, c = 2 * math.pi / 7.0, 0.3, 4.0e5, 2.0e5
    t = np.arange(1, 301) * (3 * 7.0 / 300)
    x, v = A * np.sin(w * t), A * w * np.cos(w * t)
    kr, ki = first_harmonic(t, 1e6 - k * x - c * v, w, A)
    assert kr == pytest.approx(k, rel=1e-9)
    assert ki == pytest.approx(c * w, rel=1e-9)


@pytest.mark.parametrize("kwargs", [dict(periods_s=[float("nan")], amplitude_m=1.0),
                                    dict(periods_s=[10.0], amplitude_m=0.0),
                                    dict(periods_s=[], amplitude_m=1.0),
                                    dict(periods_s=[10.0], amplitude_m=1.0, ramp_periods=2)])
def test_bad_input_is_a_clear_error(kwargs):
    with pytest.raises(RthmtError):
        dynamic_stiffness(TWO_LINE, **kwargs)


def test_cli_json_has_named_fields():
    out = subprocess.run([sys.executable, "-m", "rthmt_mj.cli", "fem", "stiffness", str(TWO_LINE),
                          "--axis", "x", "--periods", "20", "50", "--amplitude", "1", "--json"],
                         capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert data["period_s"] == [20.0, 50.0] and data["amplitude_m"] == 1.0
    assert len(data["k_real_N_per_m"]) == len(data["k_imag_N_per_m"]) == 2
    assert all(k > 0 for k in data["k_real_N_per_m"])  # restoring at long periods
    bad = subprocess.run([sys.executable, "-m", "rthmt_mj.cli", "fem", "stiffness", str(TWO_LINE),
                          "--periods", "0", "--amplitude", "1"],
                         capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert bad.returncode != 0
    assert "Traceback" not in bad.stderr and len(bad.stderr.strip().splitlines()) == 1
