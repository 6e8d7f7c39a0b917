"""MoorDyn's long-period (T > 10 s) stiffness of the 2-line deck again with the
coupling step capped at 0.05 s (the first reference drove MoorDyn with T/200 steps, up to 0.5 s,
which raises its |K| by up to 3 %); merged into tests/reference by --merge.

    python scenarios/decks/patch_long_periods.py 0.1    # then 1.0, 2.0, mesh2
    python scenarios/decks/patch_long_periods.py --merge
"""
import json
import sys
from pathlib import Path

from rthmt_mj.shipped import DECKS_DIR

ROOT = Path(__file__).resolve().parents[2]  # the checkout: tests/reference is written there
import make_moordyn_references as m  # noqa: E402 - beside this script

LONG = [p for p in m.PERIODS_S if p / 200 > 0.05]


def run(kind: str) -> None:
    import tempfile

    from rthmt_mj.fem.system import MooringSystem

    deck = DECKS_DIR / "asgard_b_2line.txt"
    ms = MooringSystem.from_moordyn(deck)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        if kind == "mesh2":
            r = m._md(deck, ms, tmp, "mesh2", m.DTM_S, [100.0], 1.0, seg_scale=2.0)
        else:
            r = m._md(deck, ms, tmp, f"a{kind}", m.DTM_S, LONG, float(kind))
    Path(f"/tmp/patch_{kind}.json").write_text(json.dumps(r))




def merge() -> None:
    path = ROOT / "tests" / "reference" / "moordyn_stiffness_asgard_b_2line.json"
    ref = json.loads(path.read_text())
    keys = ("k_real_N_per_m", "k_imag_N_per_m", "k_abs_N_per_m", "phase_deg", "dt_s")
    patched = []
    for amp, entry in ref["moordyn"].items():
        source = Path(f"/tmp/patch_{float(amp):.1f}.json")
        if not source.exists():
            continue
        patched.append(amp)
        patch = json.loads(source.read_text())
        for j, period in enumerate(patch["period_s"]):
            i = entry["period_s"].index(period)
            for k in keys:
                entry[k][i] = patch[k][j]
    mesh_path = Path("/tmp/patch_mesh2.json")
    mc = ref["mesh_check"]
    if not mesh_path.exists():
        mesh_path = None
    if mesh_path is None and isinstance(mc["dtM_s"], dict):
        mesh_path = False  # recomputed by an earlier merge: keep it
    mesh = json.loads(mesh_path.read_text()) if mesh_path else {"k_abs_N_per_m": [None],
                                                                 "phase_deg": [None]}
    i = mc["periods_s"].index(100.0) if 100.0 in mc["periods_s"] else None
    if mesh_path is False or i is None:
        pass
    elif mesh_path is None:  # not recomputed: drop the 0.5 s-coupling value
        for k in ("k_abs_N_per_m", "phase_deg"):
            del mc[k][i]
        del mc["periods_s"][i]
    else:
        mc["k_abs_N_per_m"][i] = mesh["k_abs_N_per_m"][0]
        mc["phase_deg"][i] = mesh["phase_deg"][0]
    if not isinstance(mc["dtM_s"], dict):
        mc["dtM_s"] = {"1": mc["dtM_s"], "10": mc["dtM_s"], "100": m.DTM_S}
    ref["long_periods_recomputed_for_amplitudes_m"] = sorted(
        set(ref.get("long_periods_recomputed_for_amplitudes_m", [])) | set(patched), key=float)
    fine = ref["moordyn"]["1"]
    own = [fine["k_abs_N_per_m"][fine["period_s"].index(p)] for p in mc["periods_s"]]
    own_ph = [fine["phase_deg"][fine["period_s"].index(p)] for p in mc["periods_s"]]
    mc["max_rel_change_abs_K"] = max(abs(a - b) / b for a, b in zip(mc["k_abs_N_per_m"], own))
    mc["max_change_phase_deg"] = max(abs(a - b) for a, b in zip(mc["phase_deg"], own_ph))
    ref["coupling_step"] = ("MoorDyn driven with steps of min(T/200, 0.05 s) where listed in "
                            "long_periods_recomputed_for_amplitudes_m (periods of 30 s and more "
                            "recomputed by scenarios/decks/patch_long_periods.py); elsewhere "
                            "T/200 up to 0.5 s")
    path.write_text(json.dumps(ref, indent=1) + "\n")
    print("merged into", path)


if __name__ == "__main__":
    if sys.argv[1] == "--merge":
        merge()
    else:
        run(sys.argv[1])
