"""What the registered studies share: running a shipped scenario into a study's folder, and
Markdown tables of rounded numbers (a rendered number shows the digits a reader may trust,
few enough that round-off between library versions does not move it)."""
from __future__ import annotations

import json
import shutil
import tempfile
from pathlib import Path

from rthmt_mj.shipped import SCENARIOS_DIR

PICTURES = ("*.png",)


def scenario_file(name: str) -> str:
    """A shipped scenario as an input path relative to the checkout (its hash stamps the
    result)."""
    return f"rthmt_mj/scenarios/{name}.toml"


def run_shipped(name: str, overrides=(), out_dir: Path | None = None, keep=PICTURES,
                report: bool = False) -> dict:
    """Run a shipped scenario (with --set overrides; ``report``: with its report.png); its
    pictures are copied into ``out_dir`` as NAME_picture.png. Returns its summary.json."""
    from rthmt_mj.run import run_file

    with tempfile.TemporaryDirectory() as tmp:
        path, summary = run_file(SCENARIOS_DIR / f"{name}.toml", list(overrides), out_dir=tmp,
                                 report=report)
        if out_dir is not None:
            for pattern in keep:
                for picture in Path(path).glob(pattern):
                    shutil.copy(picture, out_dir / f"{name}_{picture.name}")
        return json.loads(json.dumps(summary))


def fmt(value, digits: int = 1) -> str:
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, (int, float)):
        return f"{value:.{digits}f}"
    return str(value)


def bracket(pair, digits: int = 1) -> str:
    """A bisection's bracket (low, high): "a-b", "< b" (unstable down to the lowest mass), or
    "> a" (stable up to the highest)."""
    lo, hi = pair
    if lo is None:
        return f"< {fmt(hi, digits)}"
    if hi is None:
        return f"> {fmt(lo, digits)}"
    return f"{fmt(lo, digits)}-{fmt(hi, digits)}"


def table(header: list[str], rows: list[list]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines) + "\n"
