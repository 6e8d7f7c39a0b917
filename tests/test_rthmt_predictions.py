"""The RTHMT run against the thesis' measurements of the rig in RTHMT (issue 13 item 7), and
the one analytic check of the drive model it needs. The drive tuning was calibrated on the
step tests [8.0.1, 8.1.1] and the link on the 3-6 ms holds [8.2.3] (`rthmt keys
--calibrated`): those targets are no prediction, and are not tested as one here."""
import math

import numpy as np
import pytest

from rthmt_mj.procedures.dry_metrics import lag_ms
from rthmt_mj.rig.params import TUNINGS
from tests.rthmt_helpers import hybrid_file

from conftest import SCENARIOS

# a first-order position loop lags a smooth path by 1/Kv; the stepwise set point (the link's
# 3-6 ms holds) adds up to about half a 4 ms hold
DRIVE_LAG_TOL_MS = 2.5
# thesis fig. 8.7: set point and actual position ~30 ms apart during RTHMT [choice: +-30 %,
# a value read off a figure]
FIG_8_7_LAG_MS, FIG_8_7_TOL = 30.0, 0.3


@pytest.fixture(scope="module")
def regular():
    return hybrid_file(SCENARIOS / "rthmt_regular.toml", ["duration_s=12"])


def test_the_drive_model_lags_as_a_first_order_loop_of_its_kv(regular):
    """Not a prediction: the drive model's own consistency (analytic: a first-order position
    loop with gain Kv lags a smooth path by 1/Kv; one that reaches 90 % of a step in 50 ms
    cannot lag by more than 50 ms / ln 10)."""
    result, data, m = regular
    assert result.outcome == "completed"
    kv = TUNINGS["rthmt"]["kv_per_s"]
    assert m["drive_lag_ms"] == pytest.approx(1e3 / kv, abs=DRIVE_LAG_TOL_MS)
    assert m["drive_lag_ms"] < 50.0 / np.log(10.0)


def test_drive_lag_during_rthmt_against_fig_8_7(regular):
    """The prediction: fig. 8.7 compares the mooring drive's set point with its actual position
    during RTHMT and sees ~30 ms; nothing of the twin was calibrated on it. The twin's drive
    lags about half that (docs/VALIDATION.md L-28): a known shortfall, reported as xfail only
    after the run itself passed its checks."""
    result, data, m = regular
    assert result.outcome == "completed"
    lag = m["drive_lag_ms"]
    assert lag is not None and math.isfinite(lag) and lag > 0
    if abs(lag - FIG_8_7_LAG_MS) > FIG_8_7_TOL * FIG_8_7_LAG_MS:
        pytest.xfail(f"the twin's drive lags {lag:.1f} ms, fig. 8.7 ~30 ms (L-28)")


def test_set_point_steps_with_the_force_as_in_fig_8_8(regular):
    """Fig. 8.8: the force in the PLC is stepwise, and the drive's set point shows the same
    periodicity. In the twin the set point jumps in the cycles a new force arrives and
    hardly moves between them."""
    result, data, m = regular
    t = data["t_s"]
    w = t > 4.0
    force_step = np.diff(data["force_command_n"][w]) != 0
    dset = np.abs(np.diff(data["target_left_m"][w]))
    big = dset > 3.0 * np.median(dset)
    assert big.sum() > 100
    # the big set-point moves come with a new force (same cycle or the next)
    with_force = force_step | np.roll(force_step, 1)
    assert (big & with_force).sum() / big.sum() > 0.9
    # holds of 3-6 ms, 4 on average [8.2.3]: the set point's steps follow that rhythm
    gaps = np.diff(np.flatnonzero(big))
    assert np.median(gaps) == pytest.approx(4, abs=1)
    assert lag_ms(data["force_command_n"][w], data["force_achieved_n"][w], 0.001) > 0
