"""The force concept on the hull in water (issue 18): with the hull package's force-loop gains
(rigs/hull/rig.toml [defaults.actuation], a design choice, docs/explanation/actuation.md) the load link
stays quiet under the disturbance rejection test's large motion; with the dry rig's
calibrated Ki 20 1/s it rings at the link's 46 Hz resonance (the regression). One period of
the 0.15 m, 2 s motion after its ramp: about 6 s simulated each."""
from __future__ import annotations

import functools
from pathlib import Path

import numpy as np

from rthmt_mj.procedures.qualification import _after_start, run_disturbance_rejection
from rthmt_mj.scenario import load_scenario
from studies import hull_overrides

ROOT = Path(__file__).resolve().parents[1]
HULL = hull_overrides()  # the hull as the actuation studies run it (studies/hull.toml)

SHORT = ["qualification.motion_periods=1"]


@functools.lru_cache(maxsize=None)
def run(*extra: str):
    s = load_scenario(ROOT / "rthmt_mj" / "scenarios" / "disturbance_rejection.toml",
                      ['rig.actuation="force"', *HULL, *SHORT, *extra])
    m, data = run_disturbance_rejection(s)
    d = _after_start(data)
    win = d["t_s"] >= s.qualification.motion_period_s
    err = d["true_n"][win] - d["command_n"][win]
    spec = np.abs(np.fft.rfft(err - err.mean())) * 2 / len(err)
    f = np.fft.rfftfreq(len(err), s.cycle_s)
    band = (f > 30.0) & (f < 70.0)
    return s, m, float(spec[band].max()), float(f[band][np.argmax(spec[band])])


def test_the_hull_with_its_gains_stays_bounded_under_the_large_motion():
    s, m, line_n, _ = run()
    assert s.actuation.force_ki_per_s < 10.0  # the package's, not the dry rig's 20
    assert m["outcome"] == "completed"
    assert m["surge_amplitude_m"] > 0.14  # the motion was large
    # the error is the forcer's rail friction flipping at the reversals (~16 N spikes), no
    # ringing: the link's band below 2 N
    assert m["true_error_rms_n"] < 6.0
    assert line_n < 2.0


def test_the_dry_rigs_gain_rings_at_the_link_resonance_on_the_hull():
    s, m, line_n, f_hz = run("actuation.force_ki_per_s=20.0")
    assert s.actuation.force_ki_per_s == 20.0
    assert m["true_error_rms_n"] > 100.0
    assert line_n > 100.0
    assert 43.0 < f_hz < 49.0
