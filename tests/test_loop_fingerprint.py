"""Speed work keeps the physics: short runs of the three loops give main's summary numbers
(tests/reference/loop_fingerprint.json, written by studies/make_loop_fingerprint.py)
within 1e-6 of each channel's range (tests/reference/regression.py: below what the rig can
measure, above the round-off between dependency releases). The bit-identical check of a
refactor is the script's `--check --exact`, on one machine, not a suite test."""
import json
from pathlib import Path

import pytest

from studies.make_loop_fingerprint import CASES, compare, fingerprint

REF = json.loads((Path(__file__).parent / "reference" / "loop_fingerprint.json").read_text())


@pytest.mark.parametrize("name", sorted(CASES))
def test_short_run_gives_mains_summary_numbers(name):
    assert compare(fingerprint(name), REF[name]) == []
