"""MoorDyn reference files for the FEM tests (run from the repository root; slow, minutes).

    python scenarios/decks/make_moordyn_references.py [--quick]

For each shipped Asgard deck, MoorDyn's dynamic stiffness K(iw) with the same ramped sine,
end-of-step path and first-harmonic projection as ``rthmt fem stiffness``
(rthmt_mj.fem.stiffness), on the deck's own mesh, at a converged time step, in a child process
(MoorDyn's wheel prints to stdout and can crash). Written to tests/reference/*.json with the
convergence checks beside the numbers:

* time step: dtM = DTM_S and DTM_S / 2 at a few periods; the relative change of |K| and of
  the phase is stored (``dtm_check``) and must be below 0.5 % / 0.5 deg for DTM_S to count as
  converged (the script stops otherwise);
* mesh: MoorDyn at twice the deck's NumSegs (``mesh_check``), the same periods; the change is
  the discretization effect the FEM tests compare to our own mesh convergence;
* friction: the decks set FricDamp so that MoorDyn's friction law is ours (see
  make_asgard_decks.py); ``no_friction`` holds MoorDyn without FrictionCoefficient at amplitude
  1 m, to show what friction does in both models;
* coupling step: MoorDyn is driven with steps of min(T/200, 0.05 s) (moordyn_ref): with
  T/200 up to 0.5 s its |K| at T = 100 s comes out 3 % higher (9.98e4 against 9.67e4 N/m);
* t = 0: MoorDyn's coupled forces after its initial-condition solve beside ours from statics
  (``statics_check``): MoorDyn's IC solver can fail silently.
"""
from __future__ import annotations

import argparse
import json
import math
import tempfile
from pathlib import Path

from rthmt_mj.shipped import DECKS_DIR

ROOT = Path(__file__).resolve().parents[2]  # the checkout: tests/reference is written there

from rthmt_mj.fem import moordyn_ref  # noqa: E402
from rthmt_mj.fem.stiffness import magnitude_phase  # noqa: E402
from rthmt_mj.fem.system import MooringSystem  # noqa: E402
from rthmt_mj.fem.variants import write_variant  # noqa: E402

OUT = ROOT / "tests" / "reference"
DTM_S = 0.0005  # converged: see dtm_check (0.001 vs 0.0005 s differ by far less than 0.5 %)
PERIODS_S = [1.0, 2.0, 3.0, 5.0, 7.0, 10.0, 15.0, 20.0, 30.0, 50.0, 70.0, 100.0]
AMPLITUDES_M = [0.1, 1.0, 2.0]
CHECK_PERIODS_S = [1.0, 10.0, 100.0]
SCHEDULE = {"ramp_periods": 3, "settle_periods": 1, "measure_periods": 3}
DECKS = {
    "asgard_b_2line": {"periods": PERIODS_S, "amplitudes": AMPLITUDES_M},
    # 8 times the cost: one amplitude, fewer periods
    "asgard_b_16line": {"periods": [1.0, 5.0, 20.0, 100.0], "amplitudes": [1.0]},
}


def _segments(ms: MooringSystem, scale: float) -> dict[int, int]:
    return {k: max(1, round(line.segments * scale)) for k, line in enumerate(ms.deck.lines)}


def _md(deck: Path, ms: MooringSystem, tmp: Path, tag: str, dtm: float, periods, amplitude,
        seg_scale: float = 1.0) -> dict:
    options = None
    if seg_scale != 1.0 and "fricdamp" in ms.deck.options:
        # FricDamp is per node: a node of a finer mesh carries less weight
        options = {"FricDamp": float(ms.deck.options["fricdamp"]) / seg_scale}
    variant = write_variant(deck, tmp / f"{tag}.txt", dtm_s=dtm,
                            segments=_segments(ms, seg_scale) if seg_scale != 1.0 else None,
                            options=options)
    task = {"deck": str(variant), "x0": ms.coupled_x0.tolist(), "axis": "x",
            "amplitude_m": amplitude, "periods_s": list(periods), **SCHEDULE}
    r = moordyn_ref.stiffness(task)
    mag, ph = magnitude_phase(r["k_real_N_per_m"], r["k_imag_N_per_m"])
    r["k_abs_N_per_m"] = mag.tolist()
    r["phase_deg"] = ph.tolist()
    print(f"  {tag}: " + ", ".join(f"T={p:g}: {m:.4g} N/m {a:.2f} deg"
                                    for p, m, a in zip(periods, mag, ph)), flush=True)
    return r


def _change(a: dict, b: dict) -> dict:
    rel = [abs(x - y) / y for x, y in zip(a["k_abs_N_per_m"], b["k_abs_N_per_m"])]
    dph = [abs(x - y) for x, y in zip(a["phase_deg"], b["phase_deg"])]
    return {"max_rel_change_abs_K": max(rel), "max_change_phase_deg": max(dph)}


def make(name: str, spec: dict, quick: bool) -> None:
    deck = DECKS_DIR / f"{name}.txt"
    ms = MooringSystem.from_moordyn(deck)
    ours0 = ms.initialize().reshape(-1, 3)
    out = {"deck": f"rthmt_mj/scenarios/decks/{name}.txt", "dtM_s": DTM_S, "schedule": SCHEDULE,
           "axis": "x", "generated_by": "studies/decks/make_moordyn_references.py",
           "moordyn": {}}
    amplitudes = spec["amplitudes"][:1] if quick else spec["amplitudes"]
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        print(name, flush=True)
        check = CHECK_PERIODS_S if not quick else CHECK_PERIODS_S[:1]
        if name == "asgard_b_2line":
            coarse = _md(deck, ms, tmp, "dtm_coarse", 2 * DTM_S, check, 1.0)
            fine = _md(deck, ms, tmp, "dtm_fine", DTM_S, check, 1.0)
            change = _change(coarse, fine)
            out["dtm_check"] = {"periods_s": check, "dtM_s": [2 * DTM_S, DTM_S], **change}
            if change["max_rel_change_abs_K"] > 0.005 or change["max_change_phase_deg"] > 0.5:
                raise SystemExit(f"MoorDyn not converged at dtM = {DTM_S}: {change}")
            mesh2 = _md(deck, ms, tmp, "mesh2", DTM_S / 2, check, 1.0, seg_scale=2.0)
            out["mesh_check"] = {"periods_s": check, "segments_scale": 2.0, "dtM_s": DTM_S / 2,
                                 "k_abs_N_per_m": mesh2["k_abs_N_per_m"],
                                 "phase_deg": mesh2["phase_deg"], **_change(fine, mesh2)}
        if name == "asgard_b_2line":
            nofric = write_variant(deck, tmp / "nofric_src.txt", options={"FrictionCoefficient": 0.0})
            r = _md(nofric, ms, tmp, "nofric", DTM_S, spec["periods"], 1.0)
            out["no_friction"] = {k: r[k] for k in ("period_s", "k_abs_N_per_m", "phase_deg")}
        for amp in amplitudes:
            r = _md(deck, ms, tmp, f"a{amp}", DTM_S, spec["periods"], amp)
            out["moordyn"][f"{amp:g}"] = {k: r[k] for k in (
                "period_s", "amplitude_m", "k_real_N_per_m", "k_imag_N_per_m", "k_abs_N_per_m",
                "phase_deg", "dt_s")}
            if "statics_check" not in out:
                md0 = r["force0_N"]
                out["statics_check"] = {
                    "moordyn_coupled_force_t0_N": md0, "ours_coupled_force_N": ours0.tolist(),
                    "max_rel_diff": max(math.dist(a, b) / math.hypot(*b)
                                        for a, b in zip(md0, ours0.tolist()))}
    OUT.mkdir(parents=True, exist_ok=True)
    path = OUT / f"moordyn_stiffness_{name}.json"
    path.write_text(json.dumps(out, indent=1) + "\n")
    print("wrote", path, flush=True)


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="one amplitude, one check period")
    ap.add_argument("--deck", choices=list(DECKS), nargs="*", default=list(DECKS))
    a = ap.parse_args()
    for n in a.deck:
        make(n, DECKS[n], a.quick)
