"""The hull in water (rthmt_mj/rigs/hull/model/hull_in_water.xml, rthmt_mj.water): hydrostatics, heave period,
light damping in water against the dry rig, and an RTHMT run in waves."""
import math

import mujoco
import numpy as np
import pytest

from rthmt_mj.errors import ConfigError
from rthmt_mj.procedures.dry import _series, run_decay
from rthmt_mj.procedures.dry_bench import DryBench
from rthmt_mj.record.timeseries import read_timeseries
from rthmt_mj.run import run_scenario
from rthmt_mj.scaling import froude
from rthmt_mj.scenario import load_scenario
from rthmt_mj.water.waves import WaveField, wavenumber

from conftest import ROOT, SCENARIOS
from rthmt_helpers import hybrid_file

RHO = 1000.0
G = 9.81
DESIGN_DRAUGHT_M = 25.0 / 60.0  # Asgard B draught 25 m [table B.1] at lambda 60


def hull_bench(*overrides):
    return DryBench(load_scenario(SCENARIOS / "decay_in_water.toml", list(overrides)), None)


def xml_geometry():
    """Waterplane area and pontoon volume straight from the MJCF, not through rthmt_mj."""
    m = mujoco.MjModel.from_xml_path(str(ROOT / "rthmt_mj" / "rigs" / "hull" / "model" / "hull_in_water.xml"))
    awp = v_pontoon = keel = 0.0
    for g in range(m.ngeom):
        name = m.geom(g).name
        if name.startswith("column_"):
            awp += math.pi * m.geom_size[g][0] ** 2
        elif name.startswith("pontoon_"):
            v_pontoon += 8 * np.prod(m.geom_size[g])
            keel = max(keel, -(m.geom_pos[g][2] - m.geom_size[g][2]))
            height = 2 * m.geom_size[g][2]
    return awp, v_pontoon, float(m.body("hull").mass[0]), keel, height


def test_froude_force_scale_carries_the_density_ratio():
    s = froude(60.0, 1025 / 1000)
    assert s.force_to_full(1.0) == pytest.approx(1.025 * 60 ** 3)
    assert load_scenario(SCENARIOS / "rthmt_in_water.toml").scale.force == pytest.approx(s.force, rel=1e-5)


def test_dispersion_relation_limits():
    omega = np.array([0.5, 2.0, 8.0])
    deep = wavenumber(omega, 1000.0)
    assert deep == pytest.approx(omega ** 2 / G, rel=1e-9)
    shallow = wavenumber(np.array([0.01]), 1.0)
    assert shallow[0] == pytest.approx(0.01 / math.sqrt(G * 1.0), rel=1e-3)


def test_hull_kinematics_equal_the_airy_sums():
    """The hull's per-step phasor sums are the Airy formulas rearranged."""
    b = hull_bench("water.waves=\"jonswap\"")
    h = b.rig.model.hydro
    mb = h.members
    f0 = mb.submerged_fraction(mb.bottom[:, 2], mb.top[:, 2])
    px = 0.5 * (mb.bottom[:, 0] + mb.top[:, 0]) + 0.05
    pz = np.where(mb.is_column, mb.bottom[:, 2] + 0.5 * f0 * (mb.top[:, 2] - mb.bottom[:, 2]),
                  0.5 * (mb.bottom[:, 2] + mb.top[:, 2]))
    t = 30.0
    u, w, du, dw = h.waves.kinematics(t, px, pz)
    k = h.kinematics(t, 0.05)
    n = len(px)
    for i, ref in enumerate((u, w, du, dw, h.waves.elevation(t, px))):
        assert np.abs(k[i * n:(i + 1) * n] - ref).max() < 1e-9 * max(1.0, np.abs(ref).max())
    assert k[5 * n] == pytest.approx(h.waves.envelope2(t, 0.05))
    assert np.abs(u).max() > 0.01  # the sea is there


def test_jonswap_sea_has_its_significant_height():
    scales = froude(60.0, 1.025)
    w = WaveField.jonswap(6.0, 12.0, 3.3, 200, 1, scales, 5.0, 0.0, 0.0)
    eta = np.array([w.elevation(t, 0.0) for t in np.arange(0.0, 600.0, 0.05)])
    assert 4 * eta.std() == pytest.approx(6.0 / 60.0, rel=0.1)


def test_hull_floats_at_its_design_draught():
    b = hull_bench()
    b.set_targets(0.0, 0.0)
    b.run_for(60.0)
    data = _series(b, read_timeseries)
    heave = data["heave_m"][data["t_s"] > 30.0].mean()  # its light heave swing averaged out
    awp, v_pontoon, mass, keel, pontoon_height = xml_geometry()
    draught = keel - heave  # keel below the body origin, heave up
    assert abs(draught - DESIGN_DRAUGHT_M) / DESIGN_DRAUGHT_M < 0.02
    # and where Archimedes puts it, from the MJCF's numbers
    expected = pontoon_height + (mass / RHO - v_pontoon) / awp
    assert draught == pytest.approx(expected, abs=2e-4)


def test_heave_period_matches_hydrostatics():
    b = hull_bench()
    mdl = b.rig.model
    b.set_targets(0.0, 0.0)
    b.run_for(5.0)
    mdl.data.qpos[mdl.q_heave] += 0.02
    mdl.data.qvel[:] = 0.0
    mujoco.mj_forward(mdl.model, mdl.data)
    t0 = mdl.data.time
    b.run_for(20.0)
    data = _series(b, read_timeseries)
    keep = data["t_s"] > t0
    t, z = data["t_s"][keep], data["heave_m"][keep]
    zc = t[np.flatnonzero(np.diff(np.sign(z - z.mean())) != 0)]
    period = 2 * np.diff(zc).mean()
    awp, v_pontoon, mass, _, _ = xml_geometry()
    a33 = 1.6 * RHO * v_pontoon  # pontoon heave Ca on its volume (rthmt_mj.water.params)
    expected = 2 * math.pi * math.sqrt((mass + a33) / (RHO * G * awp))
    assert len(zc) >= 8
    assert period == pytest.approx(expected, rel=0.05)
    # the water model's own period against the simulated one, not against its formula
    assert mdl.hydro.heave_period_s() == pytest.approx(period, rel=0.05)


def test_decay_in_water_keeps_oscillating_where_the_dry_rig_stops():
    """Thesis fig 8.5: the dry rig is at rest after about three periods; a floating hull
    swings on for many. (By the first overshoot both lose a like share in the first half
    swing from 0.25 m: dry friction takes a constant 2 F / k per swing, quadratic drag less
    and less as the swing shrinks.)"""
    water = hull_bench()
    m = run_decay(water, read_timeseries)
    big = [e for e in m["extremes_m"] if abs(e) > 0.01]
    assert len(big) >= 10
    ext = np.abs(np.asarray(m["extremes_m"]) - (-m["rest_position_m"]))
    assert ext[1] / ext[0] < ext[-1] / ext[-2]  # relative loss per swing falls with amplitude
    assert m["natural_period_s"] == pytest.approx(m["analytic_period_s"], rel=0.03)
    dry = DryBench(load_scenario(SCENARIOS / "decay.toml"), None)
    d = run_decay(dry, read_timeseries)
    assert d["periods_to_rest"] <= 3.0
    assert math.isnan(m["periods_to_rest"]) or m["periods_to_rest"] > 6


def test_rthmt_decay_damping_in_water_and_on_the_dry_rig():
    """The same RTHMT decay (pulled 0.15 m, held, released, the FEM's restoring) and the same
    measure: near critical on the dry rig, light in water."""
    decay = ["rthmt.waves=\"none\"", "rthmt.decay_release_m=0.15"]
    dry = hybrid_file(SCENARIOS / "rthmt_regular.toml", decay + ["duration_s=16",
                                                                  "rthmt.rampstep_cycles=200"])[2]
    # the hull's surge through the encoder, as this test was made: optical tracking's own
    # effect on the decay is measured in docs/explanation/optical-tracking.md (tests/test_optical.py)
    water = hybrid_file(SCENARIOS / "rthmt_in_water.toml",
                        decay + ["water.waves=\"none\"", "duration_s=100",
                                 "tracking.sensor=\"encoder\""])[2]
    assert dry["damping_ratio"] > 0.3
    assert water["damping_ratio"] < 0.1
    assert water["outcome"] == "completed"
    # in water the rig reproduces the numerical reference's damping
    assert water["damping_ratio"] == pytest.approx(water["reference_damping_ratio"], abs=0.02)


def test_rthmt_in_water_runs_in_waves_and_follows_the_reference():
    # the encoder, as this test was made (tracking: docs/explanation/optical-tracking.md)
    result, data, m = hybrid_file(SCENARIOS / "rthmt_in_water.toml", ["tracking.sensor=\"encoder\""])
    assert m["outcome"] == "completed", m["trip_cause"]
    assert np.abs(data["water_surge_n"]).max() > 50.0  # the sea pushes the hull
    assert np.abs(data["heave_m"]).max() < 0.1
    assert m["J4_pct"] < 10.0  # without dry friction the hybrid hull follows the reference


def test_bad_water_input_names_the_key(tmp_path):
    with pytest.raises(ConfigError, match="water.waves"):
        load_scenario(SCENARIOS / "decay.toml", ["water.waves=\"regular\""])
    out = tmp_path / "run"
    with pytest.raises(ConfigError, match="rig.carriage_mass_kg"):
        scenario = load_scenario(SCENARIOS / "decay_in_water.toml", ["rig.carriage_mass_kg=600"])
        run_scenario(scenario, out_dir=out)
    assert not out.exists()


def test_recording_draws_the_hull_from_its_model(tmp_path):
    from rerun.chunk import RrdReader

    from rthmt_mj.run import Viewer

    s = load_scenario(SCENARIOS / "decay_in_water.toml", ["duration_s=2"])
    run_scenario(s, out_dir=tmp_path / "run", report=False, viewer=Viewer(save=True))
    counts = {}
    for chunk in RrdReader(tmp_path / "run" / "recording.rrd").stream():
        counts[chunk.entity_path] = counts.get(chunk.entity_path, 0) + chunk.num_rows
    assert counts["/rig/model/hull"] == 2 * 50  # its pose at 50 Hz
    assert counts["/rig/model/springs"] == 2 * 50
    for geom in ("column_fl", "pontoon_port", "deck"):
        assert counts[f"/rig/model/hull/{geom}"] == 1  # drawn once, in the hull's frame
    assert "/rig/wagons" not in counts  # not rig.xml's three wagons
