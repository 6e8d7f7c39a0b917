"""The deck family's K table (issue 33): our FEM against the cached MoorDyn references.

    python -m studies.fem_family_table [--json]

For each tests/reference/moordyn_family_<deck>.json (studies/decks/make_family_references.py):
|K| and phase of MoorDyn and ours, and our difference, per amplitude and period; the target
is 3 % / 3 deg (tests/test_fem_family.py)."""
from __future__ import annotations

import argparse
import json
from importlib.metadata import version
from pathlib import Path

from rthmt_mj.fem.stiffness import dynamic_stiffness, magnitude_phase

ROOT = Path(__file__).resolve().parents[1]


def table() -> list[dict]:
    rows = []
    for path in sorted((ROOT / "tests" / "reference").glob("moordyn_family_*.json")):
        ref = json.loads(path.read_text())
        for amp, md in ref["moordyn"].items():
            ours = dynamic_stiffness(ROOT / ref["deck"], md["period_s"], float(amp),
                                     **ref["schedule"])
            mag, ph = magnitude_phase(ours["k_real_N_per_m"], ours["k_imag_N_per_m"])
            for T, m, p, mr, pr in zip(md["period_s"], mag, ph, md["k_abs_N_per_m"],
                                       md["phase_deg"]):
                rows.append({"deck": Path(ref["deck"]).stem, "amplitude_m": float(amp),
                             "period_s": T, "moordyn_abs_K_N_per_m": mr, "moordyn_phase_deg": pr,
                             "ours_abs_K_N_per_m": float(m), "ours_phase_deg": float(p),
                             "abs_K_diff_pct": 100 * (float(m) / mr - 1),
                             "phase_diff_deg": (float(p) - pr + 180) % 360 - 180,
                             "moordyn_version": ref.get("moordyn_version")})
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true")
    rows = table()
    if ap.parse_args().json:
        print(json.dumps(rows, indent=1))
        return
    print(f"rthmt_mj FEM against MoorDyn {rows[0]['moordyn_version'] if rows else '?'} "
          f"(rthmt_mj {version('rthmt_mj')}), deck mesh, converged dtM")
    print(f"{'deck':18s} {'A_m':>5s} {'T_s':>6s} {'|K| MoorDyn':>12s} {'ph MD':>7s} "
          f"{'|K| ours':>12s} {'ph ours':>7s} {'d|K| %':>7s} {'dph deg':>7s}")
    for r in rows:
        print(f"{r['deck']:18s} {r['amplitude_m']:5g} {r['period_s']:6g} "
              f"{r['moordyn_abs_K_N_per_m']:12.5g} {r['moordyn_phase_deg']:7.2f} "
              f"{r['ours_abs_K_N_per_m']:12.5g} {r['ours_phase_deg']:7.2f} "
              f"{r['abs_K_diff_pct']:+7.2f} {r['phase_diff_deg']:+7.2f}")
    worst = max(rows, key=lambda r: max(abs(r["abs_K_diff_pct"]) / 3, abs(r["phase_diff_deg"]) / 3))
    print(f"worst against the 3 % / 3 deg target: {worst['deck']} A {worst['amplitude_m']:g} m "
          f"T {worst['period_s']:g} s: {worst['abs_K_diff_pct']:+.2f} %, "
          f"{worst['phase_diff_deg']:+.2f} deg")


if __name__ == "__main__":
    main()
