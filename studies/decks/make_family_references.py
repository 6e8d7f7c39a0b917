"""MoorDyn's dynamic stiffness of the FEM deck family (issue 33), cached for the tests.

    python -m studies.decks.make_family_references [--deck NAME ...]   # tens of minutes

For each deck of studies/decks/family/ (studies/decks/make_family_decks.py writes them):
MoorDyn's K(iw) with the ramped sine, end-of-step path and first-harmonic projection of
``rthmt fem stiffness`` (rthmt_mj.fem.moordyn_ref.stiffness), on the deck's own mesh, written
to tests/reference/moordyn_family_<deck>.json with its checks:

* time step: dtM = DTM_S against DTM_S / 2 at CHECK_PERIODS_S (``dtm_check``); the script
  stops if |K| moves by more than 0.5 % or the phase by more than 0.5 deg;
* initial condition: MoorDyn's IC residual (refused above moordyn_ref.MAX_IC_RESIDUAL_M_S2)
  and its coupled forces at t = 0 against our statics (``statics_check``). Where MoorDyn's
  static IC solve fails (the shallow chain: it stops at 0.6 m/s2), its dynamic relaxation
  with a tight threshold (IC_FALLBACK, recorded as ``ic_options``) is used instead: with
  MoorDyn's default threshold (1 % change of the fairlead tension) it stopped 3 % short;
* the grid: GRID (amplitude -> periods), 3 ramp, 1 settling and 3 measured periods.

tests/test_fem_family.py recomputes only our side against these files.
"""
from __future__ import annotations

import argparse
import json
import math
import tempfile
from pathlib import Path

from rthmt_mj.errors import RthmtError
from rthmt_mj.fem import moordyn_ref
from rthmt_mj.fem.stiffness import magnitude_phase
from rthmt_mj.fem.system import MooringSystem
from rthmt_mj.fem.variants import write_variant

ROOT = Path(__file__).resolve().parents[2]
DECKS = ROOT / "studies" / "decks" / "family"
OUT = ROOT / "tests" / "reference"
DTM_S = 0.001
CHECK_PERIODS_S = [2.0, 20.0]
SCHEDULE = {"ramp_periods": 3, "settle_periods": 1, "measure_periods": 3}
# amplitude (m) -> periods (s): the wave band at small and unit amplitude, the slow drift band
# at unit and large amplitude
IC_FALLBACK = {"ICgenDynamic": 1, "threshIC": 1e-5, "TmaxIC": 2000}
GRID = {0.1: [2.0], 1.0: [1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0], 5.0: [50.0]}


def _md(deck: Path, ms: MooringSystem, tmp: Path, dtm: float, periods, amplitude,
        options: dict | None = None) -> dict:
    variant = write_variant(deck, tmp / f"{deck.stem}_{dtm:g}.txt", dtm_s=dtm, options=options)
    task = {"deck": str(variant), "x0": ms.coupled_x0.tolist(), "axis": "x",
            "amplitude_m": amplitude, "periods_s": list(periods), **SCHEDULE}
    r = moordyn_ref.stiffness(task, timeout_s=7200.0)
    mag, ph = magnitude_phase(r["k_real_N_per_m"], r["k_imag_N_per_m"])
    r["k_abs_N_per_m"] = mag.tolist()
    r["phase_deg"] = ph.tolist()
    print(f"  dtM {dtm:g} A {amplitude:g}: " + ", ".join(
        f"T={p:g}: {m:.4g} N/m {a:.2f} deg" for p, m, a in zip(periods, mag, ph)), flush=True)
    return r


def make(name: str) -> Path:
    deck = DECKS / f"{name}.txt"
    ms = MooringSystem.from_moordyn(deck)
    ours0 = ms.initialize().reshape(-1, 3)
    out = {"deck": f"studies/decks/family/{name}.txt", "dtM_s": DTM_S, "schedule": SCHEDULE,
           "axis": "x", "generated_by": "studies/decks/make_family_references.py",
           "moordyn_version": _version(), "moordyn": {}}
    print(name, flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        options = None
        try:
            coarse = _md(deck, ms, tmp, DTM_S, CHECK_PERIODS_S, 1.0)
        except RthmtError as exc:
            if "initial condition failed" not in str(exc):
                raise
            print(f"  {exc}: MoorDyn's dynamic IC instead", flush=True)
            options = IC_FALLBACK
            coarse = _md(deck, ms, tmp, DTM_S, CHECK_PERIODS_S, 1.0, options)
        out["ic_options"] = options
        fine = _md(deck, ms, tmp, DTM_S / 2, CHECK_PERIODS_S, 1.0, options)
        rel = max(abs(a - b) / b for a, b in zip(coarse["k_abs_N_per_m"], fine["k_abs_N_per_m"]))
        dph = max(abs(a - b) for a, b in zip(coarse["phase_deg"], fine["phase_deg"]))
        out["dtm_check"] = {"periods_s": CHECK_PERIODS_S, "dtM_s": [DTM_S, DTM_S / 2],
                            "max_rel_change_abs_K": rel, "max_change_phase_deg": dph}
        if rel > 0.005 or dph > 0.5:
            raise SystemExit(f"{name}: MoorDyn not converged at dtM = {DTM_S}: {rel:.4f}, "
                             f"{dph:.3f} deg")
        md0 = coarse["force0_N"]
        worst = max(math.dist(a, b) / math.hypot(*b) for a, b in zip(md0, ours0.tolist()))
        if worst > 0.01:
            raise SystemExit(f"{name}: MoorDyn's coupled forces at t = 0 are {100 * worst:.2f} % "
                             "from our statics: its IC did not reach the equilibrium")
        out["statics_check"] = {
            "moordyn_ic_residual_m_s2": coarse.get("ic_residual_m_s2"),
            "moordyn_coupled_force_t0_N": md0, "ours_coupled_force_N": ours0.tolist(),
            "max_rel_diff": max(math.dist(a, b) / math.hypot(*b)
                                for a, b in zip(md0, ours0.tolist()))}
        for amp, periods in GRID.items():
            r = _md(deck, ms, tmp, DTM_S, periods, amp, options)
            out["moordyn"][f"{amp:g}"] = {k: r[k] for k in (
                "period_s", "amplitude_m", "k_real_N_per_m", "k_imag_N_per_m", "k_abs_N_per_m",
                "phase_deg", "dt_s", "wall_s")}
    path = OUT / f"moordyn_family_{name}.json"
    path.write_text(json.dumps(out, indent=1) + "\n")
    print("wrote", path, flush=True)
    return path


def _version() -> str:
    from importlib.metadata import version

    return version("moordyn")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    names = sorted(p.stem for p in DECKS.glob("*.txt"))
    ap.add_argument("--deck", nargs="*", choices=names, default=names)
    for n in ap.parse_args().deck:
        make(n)
