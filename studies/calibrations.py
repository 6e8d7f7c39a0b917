"""The calibrations (docs/VALIDATION.md, beside the validation matrix): each calibrated key,
its value, the target it was set to meet and where (rthmt_mj/scenario/provenance.py). A
target a key was calibrated on is no validation of the twin: no case of the matrix uses it."""
from __future__ import annotations

from pathlib import Path

from studies._common import table


def run(out_dir: Path) -> dict:
    from rthmt_mj.scenario.keys import calibrated

    rows = calibrated()
    return {"values": {r["key"]: {"default": r["default"], "target": r["target"]} for r in rows},
            "render": {"calibrations": table(
                ["key (parameter)", "value", "target it was calibrated on", "where"],
                [[f"`{r['key']}`", f"`{r['default']!r}`" + (f" {r['unit']}" if r["unit"] else ""),
                  r["target"], r["where"]] for r in rows])}}
