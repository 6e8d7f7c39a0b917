"""rthmt compare: cases of different scenarios, one table and one plot; bad files named."""
import json

import pytest

from rthmt_mj.compare import load_comparison, run_comparison
from rthmt_mj.errors import ConfigError

from conftest import SCENARIOS


def write(tmp_path, text):
    path = tmp_path / "cmp.toml"
    path.write_text(text)
    return path


def test_comparison_runs_each_case_and_reuses_finished_ones(tmp_path, capfd):
    path = write(tmp_path, f"""
name = "t"
metrics = ["natural_period_s", "outcome"]
[[case]]
label = "dry decay"
scenario = "{SCENARIOS / 'decay.toml'}"
overrides = ["duration_s=4"]
[[case]]
label = "hull decay"
scenario = "{SCENARIOS / 'decay_in_water.toml'}"
overrides = ["duration_s=10"]
""")
    out = tmp_path / "out"
    rows = run_comparison(path, out)
    assert capfd.readouterr().err == ""  # no progress off a terminal
    assert [r["label"] for r in rows] == ["dry decay", "hull decay"]
    assert all(r["outcome"] == "completed" for r in rows)
    # a heavier floater on the same springs swings slower
    assert rows[1]["natural_period_s"] > rows[0]["natural_period_s"]
    assert (out / "comparison.png").stat().st_size > 10_000
    assert "| hull decay |" in (out / "comparison.md").read_text()
    stamp = (out / rows[0]["folder"] / "summary.json").stat().st_mtime_ns
    again = run_comparison(path, out)
    assert again == rows
    assert (out / rows[0]["folder"] / "summary.json").stat().st_mtime_ns == stamp
    assert json.loads((out / "comparison.json").read_text())["rows"] == rows


@pytest.mark.parametrize("text, key", [
    ('name = "t"\ncolour = 1\n[[case]]\nlabel = "a"\nscenario = "x.toml"\n', "colour"),
    ('name = "t"\n', "case"),
    ('[[case]]\nlabel = "a"\n', "case[0].scenario"),
    (f'[[case]]\nlabel = "a"\nscenario = "{SCENARIOS / "decay.toml"}"\noverrides = ["rig.nope=1"]\n',
     "case[0]"),
])
def test_bad_comparison_files_name_the_key(tmp_path, text, key):
    with pytest.raises(ConfigError, match=key.replace("[", r"\[").replace("]", r"\]")):
        load_comparison(write(tmp_path, text))
