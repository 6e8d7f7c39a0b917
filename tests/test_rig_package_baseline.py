"""Every shipped scenario gives the numbers it gave before the rig packages (issue 16): short
runs against tests/reference/shipped_baseline.json (studies/make_shipped_baseline.py),
the summary's numbers within their resolution and the last row within 1e-6 of each channel's
range (tests/reference/regression.py). The bit-identical check of a refactor is the script's
`--check --exact`, on one machine, not a suite test."""
import json
from pathlib import Path

import pytest

from studies.make_shipped_baseline import OUT, differences

BASELINE = json.loads(Path(OUT).read_text())


@pytest.mark.parametrize("name", sorted(BASELINE))
def test_shipped_scenario_gives_the_numbers_of_before(name):
    assert differences(name, BASELINE[name]) == []
