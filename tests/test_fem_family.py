"""The FEM's dynamic stiffness on the deck family (issue 33): chain-wire-chain at 300, 600 and
1000 m, taut polyester, a shallow chain, a buoyed line; periods 1-100 s, amplitudes 0.1-5 m;
K(iw) within 3 % / 3 deg of MoorDyn at the same mesh and a converged time step.

MoorDyn's side is cached in tests/reference/moordyn_family_<deck>.json, made by
``python -m studies.decks.make_family_references`` (with its dtM, IC and statics checks);
only our side is recomputed here. The bound is the issue's target."""
import json
from pathlib import Path

import numpy as np
import pytest

from rthmt_mj.fem.stiffness import dynamic_stiffness, magnitude_phase

ROOT = Path(__file__).resolve().parents[1]
REFERENCES = sorted((ROOT / "tests" / "reference").glob("moordyn_family_*.json"))
ABS_K_REL = 0.03
PHASE_DEG = 3.0


def test_every_family_deck_has_a_reference():
    decks = sorted(p.stem for p in (ROOT / "studies" / "decks" / "family").glob("*.txt"))
    assert [p.stem.removeprefix("moordyn_family_") for p in REFERENCES] == decks


# open: found by this test, not explained yet (the physics is to be fixed, not the bound)
OPEN = {"moordyn_family_buoyed_300": "the buoyed line at T = 2 s: our |K| +9.3 % (0.1 m) and "
        "+4.3 % (1 m) against MoorDyn's, phase within 2.5 deg; every other period and deck "
        "within 3 % / 3 deg; not the drag and added-mass direction convention (MoorDyn's, "
        "hydro_directions=\"node\": +9.3 % and +4.2 %)"}


def _cases():
    return [pytest.param(p, id=p.stem, marks=pytest.mark.xfail(strict=True, reason=OPEN[p.stem]))
            if p.stem in OPEN else pytest.param(p, id=p.stem) for p in REFERENCES]


@pytest.mark.parametrize("ref_path", _cases())
def test_dynamic_stiffness_matches_moordyn(ref_path):
    ref = json.loads(ref_path.read_text())
    # the reference itself: MoorDyn converged in dtM and started from our equilibrium
    assert ref["dtm_check"]["max_rel_change_abs_K"] < 0.005
    assert ref["dtm_check"]["max_change_phase_deg"] < 0.5
    assert ref["statics_check"]["max_rel_diff"] < 0.01
    deck = ROOT / ref["deck"]
    bad = []
    for amp, md in ref["moordyn"].items():
        ours = dynamic_stiffness(deck, md["period_s"], float(amp), **ref["schedule"])
        mag, ph = magnitude_phase(ours["k_real_N_per_m"], ours["k_imag_N_per_m"])
        for T, m, p, m_ref, p_ref in zip(md["period_s"], mag, ph, md["k_abs_N_per_m"],
                                          md["phase_deg"]):
            dp = (p - p_ref + 180.0) % 360.0 - 180.0
            if not (abs(m / m_ref - 1) < ABS_K_REL and abs(dp) < PHASE_DEG):
                bad.append(f"A={amp} m T={T:g} s: |K| {100 * (m / m_ref - 1):+.2f} %, "
                           f"phase {dp:+.2f} deg")
    assert not bad, "; ".join(bad)
    assert np.isfinite(mag).all()
