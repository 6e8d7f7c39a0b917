"""``rthmt fem bench --vs-moordyn``'s comparison (rthmt_mj/fem/versus_moordyn.py): accuracy
against MoorDyn's finest stable dtM, speed against its largest stable dtM within the 0.5 %
peak-tension target (issue 33), on made-up runs (no MoorDyn needed)."""
import pytest

from rthmt_mj.fem.versus_moordyn import PEAK_TENSION_TARGET, compare


def _run(dtm, peaks, rtf_cpu, stable=True):
    return {"dtM_s": dtm, "stable": stable, "fairlead_tension_max_N": peaks,
            "real_time_factor": rtf_cpu / 2, "real_time_factor_cpu": rtf_cpu}


def test_equal_accuracy_is_the_largest_stable_step_within_the_target():
    ref = [1000.0, 2000.0]
    runs = [_run(0.004, None, 9.0, stable=False),          # diverged: never a reference
            _run(0.003, [1008.0, 2000.0], 8.0),            # 0.8 % off: too coarse
            _run(0.002, [1004.0, 2001.0], 6.0),            # 0.4 %: within
            _run(0.001, ref, 3.0)]                          # the finest: the reference
    ours = {"fairlead_tension_max_N_dynamic": [1000.0, 2006.0], "real_time_factor": 30.0,
            "real_time_factor_cpu": 60.0}
    out = compare(ours, runs)
    assert PEAK_TENSION_TARGET == 0.005  # the target
    assert out["reference_dtM_s"] == 0.001
    assert out["fem_peak_deviation_vs_reference"] == pytest.approx(0.003)
    assert out["fem_within_target"]
    assert out["reference_convergence"]["dtM_s"] == 0.002
    assert out["largest_stable_dtM_s"] == 0.003
    assert out["equal_accuracy_dtM_s"] == 0.002
    assert out["ratio_at_equal_accuracy_cpu"] == pytest.approx(10.0)
    assert out["ratio_at_equal_accuracy_wall"] == pytest.approx(10.0)
    assert out["ratio_vs_moordyn_largest_stable_dtM_cpu"] == pytest.approx(7.5)


def test_a_fem_off_the_target_is_said_so():
    runs = [_run(0.001, [1000.0], 3.0), _run(0.002, [1001.0], 6.0)]
    ours = {"fairlead_tension_max_N_dynamic": [1010.0], "real_time_factor": 1.0,
            "real_time_factor_cpu": 1.0}
    out = compare(ours, runs)
    assert not out["fem_within_target"]
    assert out["equal_accuracy_dtM_s"] == 0.002


def test_no_stable_moordyn_run_gives_no_ratio():
    out = compare({"fairlead_tension_max_N_dynamic": [1.0]}, [_run(0.004, None, 1.0, False)])
    assert "ratio_at_equal_accuracy_cpu" not in out
