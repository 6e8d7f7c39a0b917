"""The design check (`rthmt design NAME`, rthmt_mj/design/check.py) of every shipped scenario
it takes: status, exit code and the failing and warning lines, and the full table of a few
(docs/explanation/design-check.md). The 2-DOF scenario is checked with fewer band points
(design.band_points, see TWO_DOF). Its run time is the stiffness cache's
($RTHMT_DESIGN_CACHE): seconds to a minute when warm; cold, the forced FEM runs of every band
take tens of minutes (most of it the 2-DOF rig's 16-line deck and the hull's decay)."""
from __future__ import annotations

from pathlib import Path

from studies._common import table

# the 16-line deck's FEM per band frequency and axis is the cost [choice: 24 points, the
# check's own key; the shipped 100 make the cold study tens of minutes]
TWO_DOF = ["design.band_points=24"]
SKIP_KINDS = ("load_tracking", "disturbance_rejection")  # the qualification tests: no lines
FULL = ("rthmt_regular", "instability", "rthmt_in_water", "rthmt_2dof")


def run(out_dir: Path) -> dict:
    from rthmt_mj.design.check import design_check, format_table
    from rthmt_mj.scenario import load_scenario
    from rthmt_mj.shipped import SCENARIOS_DIR

    rows, values, render = [], {}, {}
    for path in sorted(SCENARIOS_DIR.glob("*.toml")):
        s = load_scenario(path, TWO_DOF if path.stem == "rthmt_2dof" else [])
        if s.kind in SKIP_KINDS:
            continue
        try:
            r = design_check(s)
        except Exception as exc:  # noqa: BLE001 - a check that crashes is shown as such
            values[path.stem] = {"status": "error", "error": f"{type(exc).__name__}: {exc}"}
            rows.append([path.stem, "error", "-", f"the check crashes ({type(exc).__name__})",
                         "-"])
            continue
        fails = [ln["quantity"] for ln in r["lines"] if ln["status"] == "fail"]
        warns = [ln["quantity"] for ln in r["lines"] if ln["status"] == "warn"]
        exit_code = 8 if r["status"] == "fail" else 0
        values[path.stem] = {"status": r["status"], "exit": exit_code, "lines": r["lines"]}
        rows.append([path.stem, r["status"], str(exit_code), ", ".join(fails) or "-",
                     ", ".join(warns) or "-"])
        if path.stem in FULL:
            sets = " --set " + " ".join(TWO_DOF) if path.stem == "rthmt_2dof" else ""
            render[path.stem] = (f"`rthmt design {path.stem}{sets}`:\n\n```\n"
                                 f"{format_table(r)}exit {exit_code}\n```\n")
    render["shipped"] = table(["scenario", "status", "exit", "fail", "warn"], rows)
    return {"values": values, "render": render}
