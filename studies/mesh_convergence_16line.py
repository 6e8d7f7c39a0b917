"""Issue 14 item 9: at which mesh does the 16-line deck's dynamic stiffness converge?

    python -m studies.mesh_convergence_16line [--json OUT]

K(iw) of scenarios/decks/asgard_b_16line.txt (rthmt_mj.fem.stiffness.dynamic_stiffness,
surge, 0.1 m, full scale) at the full-scale periods of the 2-DOF loop's band (model 1 to
5 Hz at lambda = 30), for elements_per_line = 20, 40, 70 (the deck's own), 100, 140; the
largest relative change of |K| over the periods from each mesh to the next.
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from rthmt_mj.fem.stiffness import dynamic_stiffness

DECK = Path(__file__).resolve().parents[1] / "rthmt_mj" / "scenarios" / "decks" / "asgard_b_16line.txt"
PERIODS_S = [1.1, 1.6, 2.5, 5.5]  # full scale: 5, 3.4, 2.2, 1 Hz on the rig
MESHES = [20, 40, 70, 100, 140]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--json", type=Path, default=None)
    ap.add_argument("--meshes", type=int, nargs="*", default=MESHES)
    a = ap.parse_args()
    rows = []
    prev = None
    for n in a.meshes:
        wall = time.perf_counter()
        r = dynamic_stiffness(DECK, PERIODS_S, 0.1, elements_per_line=n)
        k = np.array(r["k_real_N_per_m"]) + 1j * np.array(r["k_imag_N_per_m"])
        change = float(np.max(np.abs(k - prev) / np.abs(k))) if prev is not None else None
        prev = k
        rows.append({"elements_per_line": n, "k_abs_N_per_m": np.abs(k).tolist(),
                     "phase_deg": np.degrees(np.angle(k)).tolist(),
                     "max_change_from_previous": change, "wall_s": time.perf_counter() - wall})
        print(json.dumps(rows[-1]), flush=True)
    if a.json:
        a.json.write_text(json.dumps({"periods_s": PERIODS_S, "rows": rows}, indent=1))


if __name__ == "__main__":
    main()
