"""Outside the shipped rig packages' own files no module of rthmt_mj names a symbol of the
thesis' PLC (appendix C: its programs' variables, its I/O signal names) or the hull's model
file (issue 29): whatever judges a run reads them from the rig package. Comments and
docstrings may cite them; code (every other string) may not."""
from __future__ import annotations

import ast
import re
from pathlib import Path

import rthmt_mj

PACKAGE = Path(rthmt_mj.__file__).parent
# the thesis rig's PLC programs and global list (rigs/dry/plc), the signals of its I/O tree
# (rigs/dry/plc/rig_io.toml) and the hull's MJCF file (rigs/hull/model)
THESIS = re.compile(r"\b(MAIN|GVL|SurgeForce|ReadSurgePos|DriveCommandsLeft|DriveCommandsRight|"
                    r"EnvironmentalForcing|ReadTracking|TestRunSine)\.[A-Za-z_]|\bLM10\b|"
                    r"Kraftring|wStatusWord[12]\b|diPos(Actual|Control)Value[12]\b|"
                    r"hull_in_water\.xml")


def thesis_strings(path: Path) -> list[str]:
    tree = ast.parse(path.read_text())
    docs = {id(n.value) for n in ast.walk(tree)
            if isinstance(n, ast.Expr) and isinstance(n.value, ast.Constant)}
    return [f"{path.relative_to(PACKAGE)}:{n.lineno}: {n.value[:60]!r}" for n in ast.walk(tree)
            if isinstance(n, ast.Constant) and isinstance(n.value, str)
            and id(n) not in docs and THESIS.search(n.value)]


def test_no_module_names_a_thesis_symbol():
    found = [hit for p in sorted(PACKAGE.rglob("*.py")) if "rigs" not in p.relative_to(PACKAGE).parts
             for hit in thesis_strings(p)]
    assert found == []


def test_the_check_finds_a_planted_symbol(tmp_path):
    planted = PACKAGE / "_planted_for_test.py"
    planted.write_text('"""SurgeForce.springstiff1 in a docstring is a citation."""\n'
                       'SYMBOL = "SurgeForce.springstiff1"\n')
    try:
        assert thesis_strings(planted) == ["_planted_for_test.py:2: 'SurgeForce.springstiff1'"]
    finally:
        planted.unlink()
