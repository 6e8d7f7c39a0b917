"""Predictions of the RTHMT run against the thesis' second, independent measurements (issue 13
item 7). Nothing here was tuned on these numbers: the drive tuning comes from the step tests
[8.0.1, 8.1.1], the link from the 3-6 ms holds [8.2.3]."""
import numpy as np
import pytest

from rthmt_mj.procedures.dry_metrics import lag_ms
from rthmt_mj.rig.params import TUNINGS
from tests.rthmt_helpers import hybrid_file

from conftest import SCENARIOS

DRIVE_LAG_TOL_MS = 2.5  # the hold of a stepwise set point adds about half a 4 ms hold


@pytest.fixture(scope="module")
def regular():
    return hybrid_file(SCENARIOS / "rthmt_regular.toml", ["duration_s=12"])


def test_drive_follows_its_set_point_one_position_loop_time_late(regular):
    """Fig. 8.7 compares the mooring drive's set point with its actual position during RTHMT
    and sees ~30 ms. The twin's drive, tuned on the 50 ms step of 8.1.1, lags by its position
    loop's 1/Kv (14.3 ms) plus part of a hold: this is the twin's prediction, and it is not
    the thesis' 30 ms (README, 'Drive lag during RTHMT'). A first-order position loop that
    reaches 90 % of a step in 50 ms cannot lag a smooth path by more than 50 ms / ln 10."""
    result, data, m = regular
    assert result.outcome == "completed"
    kv = TUNINGS["rthmt"]["kv_per_s"]
    assert m["drive_lag_ms"] == pytest.approx(1e3 / kv, abs=DRIVE_LAG_TOL_MS)
    assert m["drive_lag_ms"] < 50.0 / np.log(10.0)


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
