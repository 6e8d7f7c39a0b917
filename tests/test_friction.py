"""Friction of the carriage against thesis table 8.1, measured as 8.2.1 and 8.2.2 did."""
import pytest

from tests.helpers import run_kind

FRICTION_TOL = 0.05  # issue: within 5 %
NO_SPRINGS = {"springs_attached": False}


def test_static_friction_is_2_81_n():
    result, _ = run_kind("friction_static", rig=NO_SPRINGS)
    assert result["static_friction_n"] == pytest.approx(2.81, rel=FRICTION_TOL)
    assert result["static_friction_backward_n"] == pytest.approx(2.81, rel=FRICTION_TOL)


def test_kinetic_friction_is_3_40_n():
    result, _ = run_kind("friction_kinetic", rig=NO_SPRINGS)
    assert result["kinetic_friction_n"] == pytest.approx(3.40, rel=FRICTION_TOL)


def test_no_creep_below_static_friction():
    from rthmt_mj.config import build
    from rthmt_mj.procedures.dry_bench import DryBench
    from rthmt_mj.scenario import Scenario

    bench = DryBench(build(Scenario, {"kind": "friction_static", "rig": NO_SPRINGS}), None)
    x0 = bench.rig.model.carriage_position_m()
    bench.rig.external_force_n = 0.97 * 2.81
    bench.run_for(5.0)
    moved = abs(bench.rig.model.carriage_position_m() - x0)
    assert moved < 2e-5  # only the 10 um pre-sliding displacement


def test_static_friction_follows_its_parameter():
    result, _ = run_kind("friction_static", rig={**NO_SPRINGS, "friction_static_n": 1.5,
                                                 "friction_kinetic_n": 1.2})
    assert result["static_friction_n"] == pytest.approx(1.5, rel=FRICTION_TOL)
