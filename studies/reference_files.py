"""The regression baselines and reference files the suite reads (tests/reference/): what each
guards, which study or script makes it, its size; a table for docs/VALIDATION.md. A baseline
guards against an unmeant change; it validates nothing (its numbers are the twin's own)."""
from __future__ import annotations

from pathlib import Path

from studies import ROOT
from studies._common import table

# file -> (kind, what it guards, how it is made)
FILES = {
    "shipped_baseline.json": (
        "regression baseline", "every shipped scenario's summary numbers and last row (short "
        "runs): an unmeant change of the twin", "python -m studies.make_shipped_baseline"),
    "loop_fingerprint.json": (
        "regression baseline", "the loop's recorded rows, hashed by stretch: an unmeant change "
        "of the engine", "python -m studies.make_loop_fingerprint"),
    "twin_2dof_growth.json": (
        "twin-derived reference", "the 2-DOF twin's oscillation growth per carriage mass: what "
        "the coupled linear model is held to (recompute after a physics change)",
        "python -m studies.make_2dof_stability twin; ... shipped"),
    "design_twin_regular.json": (
        "twin-derived reference", "the twin's response of rthmt_regular for the design check's "
        "linear model", "python -m studies.design_twin_reference"),
    "force_loop_twin.json": (
        "twin-derived reference", "the force concept's loop on the twin, for "
        "rthmt_mj/design/force_loop.py", "python -m studies.force_loop_tuning"),
    "k_2dof_matrix.json": (
        "derived input", "the 16-line mooring's 2x2 dynamic stiffness for the coupled model",
        "python -m studies.make_2dof_stability k"),
    "moordyn_stiffness_asgard_b_2line.json": (
        "independent reference", "MoorDyn's dynamic stiffness of the 2-line deck (VALIDATION "
        "F10, F12-F14)", "python rthmt_mj/scenarios/decks/make_moordyn_references.py"),
    "moordyn_stiffness_asgard_b_16line.json": (
        "independent reference", "MoorDyn's dynamic stiffness of the 16-line deck (F11)",
        "python rthmt_mj/scenarios/decks/make_moordyn_references.py"),
}
# the FEM's deck family (issue 33): one MoorDyn reference per deck of studies/decks/family
FILES.update({
    f"moordyn_family_{deck.stem}.json": (
        "independent reference", f"MoorDyn's dynamic stiffness of the family deck {deck.stem} "
        "(tests/test_fem_family.py, study fem_family_table)",
        "python -m studies.decks.make_family_references")
    for deck in sorted((ROOT / "studies" / "decks" / "family").glob("*.txt"))})


def run(out_dir: Path) -> dict:
    folder = ROOT / "tests" / "reference"
    rows, values = [], {}
    present = sorted(p.name for p in folder.glob("*.json"))
    for name in present:
        kind, guards, made = FILES.get(name, ("unlisted", "(not described: add it to "
                                              "studies/reference_files.py)", "-"))
        values[name] = {"kind": kind}
        rows.append([f"`tests/reference/{name}`", kind, guards, f"`{made}`"])
    return {"values": values,
            "render": {"baselines": table(["file", "kind", "guards", "made by"], rows)}}
