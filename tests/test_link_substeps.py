"""The FEM's sub-steps inside a link step (rthmt_mj/link/coupling.py, link.substep_prediction)
must not put a force of their own into the loop: the mooring drive chattered at 125 Hz
(+-900 N, its I2t at 1.0 after 40 s of rthmt_regular) while the link's "linear" predictor
made the coupled points' path jump at every link step (docs/explanation/design-check.md)."""
import math
from types import SimpleNamespace

import numpy as np
import pytest

from rthmt_mj.fem.system import MooringSystem, translate
from rthmt_mj.link.coupling import FemCoupling
from rthmt_mj.loop.hybrid import HybridRun
from rthmt_mj.link.model import LinkConfig
from rthmt_mj.scaling import RIG
from rthmt_mj.scenario import load_scenario
from tests.fem_helpers import ROOT

DECK = ROOT / "rthmt_mj" / "scenarios" / "decks" / "asgard_b_2line.txt"


class _Symbol:
    def __init__(self, value=0.0):
        self.value = value

    def get(self):
        return self.value

    def set(self, value):
        self.value = value


class _Recorder:
    """A link that keeps what the FEM publishes."""

    def __init__(self):
        self.values = []

    def publish(self, value, sent_s):
        self.values.append(value)

    def reset(self, value):
        pass


def _alternation_n(forces_full_n):
    """RMS of the sub-step to sub-step alternation (the second difference's half), model
    scale: a force that changes smoothly has next to none."""
    f = np.asarray(forces_full_n) / RIG.force ** 3
    return float(np.std(f[1:-1] - 0.5 * (f[:-2] + f[2:])))


# the regular sea's surge (5 s, 5 cm model scale), full scale; 300 sub-steps (2.4 s model) to
# settle, 400 (3.2 s) recorded
AMP_M, PERIOD_S, SETTLE, N = 1.5, 5.0 * RIG.time, 300, 700


def _surge(t_full_s):
    return AMP_M * math.sin(2 * math.pi * t_full_s / PERIOD_S)


def _exact_path_alternation():
    """The FEM stepped along the surge itself, each sub-step at its own position and velocity."""
    fem = MooringSystem.from_moordyn(DECK)
    x0 = fem.coupled_x0.reshape(-1, 3)
    fem.initialize(x0.ravel())
    h = RIG.time_to_full(LinkConfig().step_s / LinkConfig().substeps)
    w = 2 * math.pi / PERIOD_S
    out = []
    for k in range(N):
        p, v = translate(x0, _surge(k * h), AMP_M * w * math.cos(w * k * h))
        out.append(fem.step(p.ravel(), v.ravel(), k * h, h).reshape(-1, 3)[:, 0].sum())
    return _alternation_n(out[SETTLE:])


def _link_alternation(prediction):
    """The FEM stepped through FemCoupling with the surge the PLC sends once per link step."""
    cfg = LinkConfig()
    fem = MooringSystem.from_moordyn(DECK)
    sent, link = _Symbol(0.0), _Recorder()
    coupling = FemCoupling(fem, fem.coupled_x0.reshape(-1, 3), [0], link, RIG, cfg.step_s,
                           cfg.substeps, [sent], [_Symbol()], _Symbol(), _Symbol(),
                           substep_prediction=prediction)
    coupling.start(0.0)
    result = SimpleNamespace(fem_steps=0, fem_error=None)
    for k in range(N // cfg.substeps):
        t = k * cfg.step_s
        sent.value = _surge(RIG.time_to_full(t))
        coupling.exchange(t, result)
    return _alternation_n(link.values[SETTLE:])


def test_the_default_sub_steps_publish_a_force_as_smooth_as_the_surge():
    # the bound is the FEM's own: stepped along the exact surge its force alternates by
    # 0.0011 N rms; with the default path through the sub-steps within 3 times that (when
    # written 0.0014 N; "linear": 0.15 N rms, 140 times, the +-4 mm set-point square wave the
    # mooring drive chattered on)
    exact = _exact_path_alternation()
    assert exact < 0.005
    assert _link_alternation(LinkConfig().substep_prediction) < 3 * exact


def test_linear_prediction_still_alternates():
    # the mechanism the default avoids, kept as an option: linear's path jumps by 4 a h^2 at
    # each link step into the top element's EA / L
    assert _link_alternation("linear") > 50 * _exact_path_alternation()


def test_mooring_drive_does_not_chatter_at_the_link_rate():
    # rthmt_regular's first 4 s (the FEM from 0.6 s, the sine from 2 s): the mooring drive's
    # motor force in 100-150 Hz (the link's 125 Hz and its neighbours) after 1.5 s. Bound
    # from the motor's rating: that band alone may take at most 1 % of its I2t in 60 s,
    # (F / 287 N)^2 (1 - exp(-60 s / 71 s)) <= 0.01, F <= 38 N. When written 15 N; with
    # "linear" 390 N.
    s = load_scenario(ROOT / "rthmt_mj" / "scenarios" / "rthmt_regular.toml", ["duration_s=4"])
    run = HybridRun(s)
    d, a = run.rig.model.data, run.rig.model.act_left
    forces = []
    run.cycle_hook = lambda k, t: forces.append(float(d.actuator_force[a]))
    run.run()
    f = np.asarray(forces[1500:])
    f = f - f.mean()
    spectrum = np.abs(np.fft.rfft(f)) ** 2
    freq = np.fft.rfftfreq(len(f), s.cycle_s)
    band = (freq >= 100.0) & (freq <= 150.0)
    band_rms = math.sqrt(2.0 * spectrum[band].sum()) / len(f)
    cfg = s.drive
    limit = cfg.continuous_force_n * math.sqrt(
        0.01 / (1.0 - math.exp(-60.0 / cfg.thermal_time_constant_s)))
    assert limit == pytest.approx(38.0, abs=1.0)
    assert band_rms < limit
