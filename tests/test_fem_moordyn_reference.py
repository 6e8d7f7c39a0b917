"""MoorDyn as a reference (issue 33): a failed initial condition is refused, not used, and our
nodal forces and masses equal MoorDyn's for the same state on the deep chain-wire-chain deck."""
from pathlib import Path

import pytest

from rthmt_mj.errors import RthmtError
from rthmt_mj.fem import moordyn_ref
from rthmt_mj.fem.system import MooringSystem

ROOT = Path(__file__).resolve().parents[1]
DEEP = ROOT / "studies" / "decks" / "family" / "cwc_deep_600.txt"


def test_ic_residual_is_read_from_both_of_moordyns_solvers():
    static = "Finalizing ICs using static solve\nRemaining error after 9 s = 5.68719 m/s2\n"
    dynamic = "Fairlead tensions converged\nRemaining error after 14.33 s = 0.0826059% on line 2\n"
    assert moordyn_ref.ic_residual(static) == (5.68719, "m/s2")
    assert moordyn_ref.ic_residual(dynamic) == (0.0826059, "%")
    assert moordyn_ref.ic_residual("no such line") is None


def _straight(tmp_path: Path) -> Path:
    """The deep deck with its free points on the anchor-fairlead straight line (as users place
    them): MoorDyn 2.7's static IC solve stops far from the equilibrium there."""
    from studies.decks.make_family_decks import FAMILY, deck_text

    path = tmp_path / "straight.txt"
    path.write_text(deck_text("cwc_deep_600", FAMILY["cwc_deep_600"]))
    return path


def test_a_failed_moordyn_initial_condition_is_refused(tmp_path):
    pytest.importorskip("moordyn")
    path = _straight(tmp_path)
    ms = MooringSystem.from_moordyn(path)
    task = {"deck": str(path), "x0": ms.coupled_x0.tolist(), "axis": "x", "amplitude_m": 1.0,
            "periods_s": [2.0], "ramp_periods": 3, "settle_periods": 1, "measure_periods": 3}
    with pytest.raises(RthmtError, match="initial condition failed"):
        moordyn_ref.stiffness(task)


def test_nodal_forces_and_masses_are_moordyns_for_the_same_state():
    """MoorDyn's state mid-way through a forced sine put into our mesh: weight, axial
    (tension + internal damping with BA = -zeta), drag, seabed and mass per node. The same
    formulas up to where the direction of a node is taken (MoorDyn: the chord of its two
    neighbours; ours: each element half's own) and our C1 blends of the slack and seabed
    kinks [bounds: axial 0.1 %, drag 1 %, mass 0.5 % of MoorDyn's largest; a wrong
    coefficient convention (pi d for the axial drag area, d for the normal, BA per metre
    instead of per segment) is off by far more: BA doubled and the axial drag area d instead
    of pi d give axial 4.9 % and drag 5.5 % here]."""
    pytest.importorskip("moordyn")
    from studies.fem_node_compare import compare

    rows = compare(str(DEEP), period_s=2.0, amplitude_m=1.0, stop_periods=5.25)
    # the generator writes the free points at our static equilibrium: MoorDyn's IC converges
    # and its coupled forces at t = 0 are ours [bound: 0.5 %, twice what our statics and
    # MoorPy's differ by on coarse meshes (test_fem_statics_robust: 1 % with slack, else less)]
    assert rows["ic_residual_m_s2"] < moordyn_ref.MAX_IC_RESIDUAL_M_S2
    assert rows["statics_rel_diff"] < 0.005
    assert rows["weight"]["rel"] < 1e-9
    assert rows["axial"]["rel"] < 1e-3
    assert rows["drag"]["rel"] < 1e-2
    assert rows["seabed"]["rel"] < 1e-3
    assert rows["mass"]["rel"] < 5e-3
    # the drag is not zero at that instant (the test compares something)
    assert rows["drag"]["moordyn_max_N"] > 1e3


def test_node_direction_option_is_moordyns_added_mass_node_by_node():
    """``hydro_directions="node"`` (rthmt_mj.fem.model.hydro_direction_ends) takes MoorDyn's
    node tangent for drag and added mass: for the same state the line nodes' mass matrices
    (structural plus added) are MoorDyn's to round-off, where each half's own direction (the
    default, "element") is off by the directions' difference [bounds: 1e-6 of MoorDyn's
    largest, the same formula in both codes up to float round-off of the state passed over;
    "element" measured 8e-5 here, so a convention that is not MoorDyn's fails]. Drag comes
    nearer too (its rest is not the direction: 0.2 % here, within the 1 % above)."""
    pytest.importorskip("moordyn")
    from studies.fem_node_compare import compare

    node = compare(str(DEEP), period_s=2.0, amplitude_m=1.0, stop_periods=5.25,
                   hydro_directions="node")
    element = compare(str(DEEP), period_s=2.0, amplitude_m=1.0, stop_periods=5.25)
    assert node["mass_inner"]["rel"] < 1e-6 < 1e-5 < element["mass_inner"]["rel"]
    assert node["drag"]["rel"] < element["drag"]["rel"]
    assert node["weight"]["rel"] < 1e-9 and node["axial"]["rel"] < 1e-3
