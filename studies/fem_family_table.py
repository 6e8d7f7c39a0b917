"""The deck family's K table (issue 33): our FEM against the cached MoorDyn references.

    rthmt study run fem_family_table        (the registered study, rendered into
                                             docs/explanation/fem-accuracy.md)
    python -m studies.fem_family_table [--json] [--hydro-directions node|element]

For each tests/reference/moordyn_family_<deck>.json (studies/decks/make_family_references.py):
|K| and phase of MoorDyn and ours, and our difference, per amplitude and period; the target
is 3 % / 3 deg (tests/test_fem_family.py). MoorDyn's side is the cached reference (the study's
stamp hashes it and its deck); ours is recomputed. The registered study also renders the same
cases with MoorDyn's node directions for drag and added mass (``node_directions``) and the
buoyed line's worst case at 1, 2 and 4 times the deck's segments, MoorDyn run live on each
(``buoyed_mesh``)."""
from __future__ import annotations

import argparse
import json
from importlib.metadata import version
from pathlib import Path

from rthmt_mj.fem.model import HYDRO_DIRECTIONS
from studies._common import fmt, table as md_table

ROOT = Path(__file__).resolve().parents[1]
REFERENCE_GLOB = "moordyn_family_*.json"
ABS_K_PCT, PHASE_DEG = 3.0, 3.0  # the target (tests/test_fem_family.py)


def reference_files() -> list[Path]:
    return sorted((ROOT / "tests" / "reference").glob(REFERENCE_GLOB))


def inputs() -> tuple[str, ...]:
    """The cached references and the decks they were made on (relative to the checkout)."""
    refs = reference_files()
    decks = sorted({json.loads(p.read_text())["deck"] for p in refs})
    return (*(str(p.relative_to(ROOT)) for p in refs), *decks)


def table(hydro_directions: str = "element") -> list[dict]:
    """``hydro_directions``: our FEM's drag and added-mass direction convention
    (rthmt_mj.fem.model.hydro_direction_ends; the registered study uses the default)."""
    from rthmt_mj.fem.stiffness import dynamic_stiffness, magnitude_phase

    rows = []
    for path in reference_files():
        ref = json.loads(path.read_text())
        for amp, md in ref["moordyn"].items():
            ours = dynamic_stiffness(ROOT / ref["deck"], md["period_s"], float(amp),
                                     hydro_directions=hydro_directions, **ref["schedule"])
            mag, ph = magnitude_phase(ours["k_real_N_per_m"], ours["k_imag_N_per_m"])
            for T, m, p, mr, pr in zip(md["period_s"], mag, ph, md["k_abs_N_per_m"],
                                       md["phase_deg"]):
                rows.append({"deck": Path(ref["deck"]).stem, "amplitude_m": float(amp),
                             "period_s": T, "moordyn_abs_K_N_per_m": mr, "moordyn_phase_deg": pr,
                             "ours_abs_K_N_per_m": float(m), "ours_phase_deg": float(p),
                             "abs_K_diff_pct": 100 * (float(m) / mr - 1),
                             "phase_diff_deg": (float(p) - pr + 180) % 360 - 180,
                             "moordyn_version": ref.get("moordyn_version"),
                             "moordyn_dtM_s": ref.get("dtM_s")})
    return rows


BUOYED = "studies/decks/family/buoyed_300.txt"
BUOYED_CASE = {"amplitude_m": 0.1, "period_s": 2.0}  # the case furthest outside the target
MESH_SCALES = (1, 2, 4)


def buoyed_mesh() -> list[dict]:
    """The buoyed line's case outside the target at the deck's mesh and at two and four times
    as many segments on every line, MoorDyn (run here, dtM 1 ms over the mesh scale, the
    reference's dynamic IC) and ours on the same mesh each: whether the two codes' difference
    is one of the mesh's resonance or stays as the mesh converges."""
    import tempfile

    from rthmt_mj.fem import moordyn_ref
    from rthmt_mj.fem.deck import read_deck
    from rthmt_mj.fem.stiffness import dynamic_stiffness, magnitude_phase
    from rthmt_mj.fem.system import MooringSystem
    from rthmt_mj.fem.variants import write_variant

    ref = json.loads((ROOT / "tests" / "reference" / "moordyn_family_buoyed_300.json").read_text())
    deck = ROOT / BUOYED
    lines = read_deck(deck).lines
    amp, period = BUOYED_CASE["amplitude_m"], BUOYED_CASE["period_s"]
    out = []
    with tempfile.TemporaryDirectory() as tmp:
        for scale in MESH_SCALES:
            variant = write_variant(deck, Path(tmp) / f"buoyed_x{scale}.txt",
                                    dtm_s=ref["dtM_s"] / scale,
                                    segments={k: line.segments * scale
                                              for k, line in enumerate(lines)},
                                    options=ref.get("ic_options"))
            ms = MooringSystem.from_moordyn(variant)
            md = moordyn_ref.stiffness({"deck": str(variant), "x0": ms.coupled_x0.tolist(),
                                        "axis": "x", "amplitude_m": amp, "periods_s": [period],
                                        **ref["schedule"]})
            mk, mp = magnitude_phase(md["k_real_N_per_m"], md["k_imag_N_per_m"])
            ours = dynamic_stiffness(variant, [period], amp, **ref["schedule"])
            ok, op = magnitude_phase(ours["k_real_N_per_m"], ours["k_imag_N_per_m"])
            out.append({"mesh_scale": scale, "elements": int(len(ms.mesh.L0)),
                        "moordyn_abs_K_N_per_m": float(mk[0]), "moordyn_phase_deg": float(mp[0]),
                        "ours_abs_K_N_per_m": float(ok[0]), "ours_phase_deg": float(op[0]),
                        "abs_K_diff_pct": 100 * (float(ok[0]) / float(mk[0]) - 1),
                        "phase_diff_deg": (float(op[0]) - float(mp[0]) + 180) % 360 - 180})
    return out


def within(r: dict) -> bool:
    return abs(r["abs_K_diff_pct"]) < ABS_K_PCT and abs(r["phase_diff_deg"]) < PHASE_DEG


def worst(rows: list[dict]) -> dict:
    return max(rows, key=lambda r: max(abs(r["abs_K_diff_pct"]) / ABS_K_PCT,
                                       abs(r["phase_diff_deg"]) / PHASE_DEG))


def run(out_dir: Path) -> dict:
    """The registered study: every row, the rows outside the target, both codes' versions."""
    rows = table()
    md_versions = sorted({str(r["moordyn_version"]) for r in rows})
    ours_version = version("rthmt_mj")
    body = [[r["deck"], fmt(r["amplitude_m"], 1), fmt(r["period_s"], 0),
             fmt(r["moordyn_abs_K_N_per_m"] / 1e3, 2), fmt(r["moordyn_phase_deg"], 1),
             fmt(r["ours_abs_K_N_per_m"] / 1e3, 2), fmt(r["ours_phase_deg"], 1),
             f"{r['abs_K_diff_pct']:+.1f}", f"{r['phase_diff_deg']:+.1f}",
             "yes" if within(r) else "**no**"] for r in rows]
    outside = [r for r in rows if not within(r)]
    w = worst(rows)
    decks = sorted({r["deck"] for r in rows})
    summary = (f"{len(rows)} cases on {len(decks)} decks; {len(rows) - len(outside)} within "
               f"{ABS_K_PCT:g} % / {PHASE_DEG:g} deg of MoorDyn "
               f"{', '.join(md_versions)} (rthmt_mj {ours_version}). Worst: {w['deck']}, "
               f"A {fmt(w['amplitude_m'], 1)} m, T {fmt(w['period_s'], 0)} s: |K| "
               f"{w['abs_K_diff_pct']:+.1f} %, phase {w['phase_diff_deg']:+.1f} deg.")
    if outside:
        summary += " Outside the target: " + "; ".join(
            f"{r['deck']} A {fmt(r['amplitude_m'], 1)} m T {fmt(r['period_s'], 0)} s "
            f"({r['abs_K_diff_pct']:+.1f} %, {r['phase_diff_deg']:+.1f} deg)" for r in outside)
        summary += "."
    # MoorDyn's own node-direction convention for drag and added mass, the same cases
    node_rows = table("node")
    node_outside = [r for r in node_rows if not within(r)]
    moved = max(zip(rows, node_rows), key=lambda p: abs(p[1]["abs_K_diff_pct"]
                                                        - p[0]["abs_K_diff_pct"]))
    node_summary = (
        f"With MoorDyn's node directions (hydro_directions \"node\"): "
        f"{len(node_rows) - len(node_outside)} of {len(node_rows)} within the target; outside: "
        + "; ".join(f"{r['deck']} A {fmt(r['amplitude_m'], 1)} m T {fmt(r['period_s'], 0)} s "
                    f"({r['abs_K_diff_pct']:+.2f} %, {r['phase_diff_deg']:+.2f} deg)"
                    for r in node_outside)
        + f". The largest change of the |K| difference between the two conventions: "
          f"{moved[0]['deck']} A {fmt(moved[0]['amplitude_m'], 1)} m T "
          f"{fmt(moved[0]['period_s'], 0)} s, {moved[0]['abs_K_diff_pct']:+.2f} -> "
          f"{moved[1]['abs_K_diff_pct']:+.2f} %.\n")
    mesh_rows = buoyed_mesh()
    mesh_table = md_table(
        ["segments x", "elements", "MoorDyn \\|K\\| kN/m", "MoorDyn phase deg",
         "ours \\|K\\| kN/m", "ours phase deg", "\\|K\\| diff %", "phase diff deg"],
        [[str(r["mesh_scale"]), str(r["elements"]), fmt(r["moordyn_abs_K_N_per_m"] / 1e3, 2),
          fmt(r["moordyn_phase_deg"], 1), fmt(r["ours_abs_K_N_per_m"] / 1e3, 2),
          fmt(r["ours_phase_deg"], 1), f"{r['abs_K_diff_pct']:+.1f}",
          f"{r['phase_diff_deg']:+.1f}"] for r in mesh_rows])
    render = {
        "buoyed_mesh": f"buoyed_300, A {fmt(BUOYED_CASE['amplitude_m'], 1)} m, "
                       f"T {fmt(BUOYED_CASE['period_s'], 0)} s:\n\n" + mesh_table,
        "node_directions": node_summary,
        "k_table": md_table(["deck", "A m", "T s", "MoorDyn \\|K\\| kN/m", "MoorDyn phase deg",
                             "ours \\|K\\| kN/m", "ours phase deg", "\\|K\\| diff %",
                             "phase diff deg", f"within {ABS_K_PCT:g} % / {PHASE_DEG:g} deg"],
                            body),
        "summary": summary + "\n",
        "versions": f"MoorDyn {', '.join(md_versions)}, rthmt_mj {ours_version}\n",
    }
    return {"values": {"rows": rows, "moordyn_versions": md_versions,
                       "rthmt_mj_version": ours_version, "outside_target": len(outside),
                       "worst": w, "node_directions_rows": node_rows,
                       "node_directions_outside_target": len(node_outside),
                       "buoyed_mesh": mesh_rows},
            "render": render}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--hydro-directions", choices=HYDRO_DIRECTIONS, default="element",
                    help="the drag and added-mass direction convention of our FEM")
    args = ap.parse_args()
    rows = table(args.hydro_directions)
    if args.json:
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
    w = worst(rows)
    print(f"worst against the 3 % / 3 deg target: {w['deck']} A {w['amplitude_m']:g} m "
          f"T {w['period_s']:g} s: {w['abs_K_diff_pct']:+.2f} %, "
          f"{w['phase_diff_deg']:+.2f} deg")


if __name__ == "__main__":
    main()
