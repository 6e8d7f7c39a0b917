"""Scenario files, --set overrides, and bad input: clear errors naming file and key, a
non-zero exit and nothing written."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

from rthmt_mj.cli import main
from rthmt_mj.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]
DRY = ["decay", "friction_static", "friction_kinetic", "drive_sine", "drive_step"]


@pytest.mark.parametrize("name", DRY)
def test_scenario_files_load(name):
    scenario = load_scenario(ROOT / "rthmt_mj" / "scenarios" / f"{name}.toml")
    assert scenario.kind == name


def test_overrides_reach_the_parameters():
    s = load_scenario(ROOT / "rthmt_mj" / "scenarios" / "decay.toml", [
        "rig.carriage_mass_kg=5", "rig.spring_stiffness_n_per_m=80", "rig.friction_static_n=2",
        "rig.friction_kinetic_n=2.5", "decay.release_offset_m=0.2", "duration_s=3",
        "drive.tuning=rthmt"])
    assert (s.rig.carriage_mass_kg, s.rig.spring_stiffness_n_per_m) == (5.0, 80.0)
    assert (s.rig.friction_static_n, s.rig.friction_kinetic_n) == (2.0, 2.5)
    assert (s.decay.release_offset_m, s.duration_s, s.drive.tuning) == (0.2, 3.0, "rthmt")


def test_run_writes_summary_timeseries_and_report(tmp_path):
    out = tmp_path / "run"
    code = main(["run", str(ROOT / "rthmt_mj" / "scenarios" / "drive_step.toml"), "--out", str(out),
                 "--set", "duration_s=0.8"])
    assert code == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["scenario"]["duration_s"] == 0.8
    assert "rise_time_90_ms" in summary["metrics"]
    assert (out / "report.png").stat().st_size > 10_000
    import pandas as pd
    import polars as pl

    frame = pd.read_parquet(out / "timeseries")
    assert len(frame) == summary["rows"] == 800  # duration_s at the 1 ms cycle
    assert pl.read_parquet(out / "timeseries" / "*.parquet").height == len(frame)


def _bad(tmp_path, text: str | None, *args) -> tuple[int, str, Path]:
    path = tmp_path / "bad.toml"
    if text is not None:
        path.write_text(text)
    out = tmp_path / "out"
    proc = subprocess.run([sys.executable, "-m", "rthmt_mj.cli", "run", str(path), "--out",
                           str(out), *args], capture_output=True, text=True, cwd=ROOT)
    return proc.returncode, proc.stderr, out


@pytest.mark.parametrize("text, args, needle", [
    ('kind = "decay"\n[rig]\ncarriage_mas_kg = 3\n', [], "key 'rig.carriage_mas_kg': unknown key"),
    ('kind = "decay"\n[rig]\ncarriage_mass_kg = "heavy"\n', [], "key 'rig.carriage_mass_kg': expected a number"),
    ('kind = "decay"\n[rig]\ncarriage_mass_kg = -1\n', [], "key 'rig.carriage_mass_kg': must be > 0"),
    ('kind = "decay"\n', ["--set", "rig.carriage_mass_kg=0"], "key 'rig.carriage_mass_kg': must be > 0"),
    ('kind = "decay"\n[decay]\nrelease_offset_m = 0.4\n', [], "outside its linear range"),
    ('kind = "decay"\n[rig]\nspring_length_home_m = 0.9\n', [], "outside its linear range"),
    ('kind = "decay"\nduration_s = [1,\n', [], "TOML syntax error"),
    ('kind = "decay"\n', ["--set", "drive.tuning=fast"], "key 'drive.tuning': must be one of"),
    ('kind = "swim"\n', [], "key 'kind': must be one of"),
])
def test_bad_input_is_named_and_nothing_is_written(tmp_path, text, args, needle):
    code, err, out = _bad(tmp_path, text, *args)
    assert code != 0
    assert needle in err, err
    assert "bad.toml" in err
    assert "Traceback" not in err
    assert not out.exists()


def test_toml_syntax_error_names_the_line(tmp_path):
    code, err, out = _bad(tmp_path, 'kind = "decay"\n\nduration_s = = 3\n')
    assert code != 0 and "line 3" in err and not out.exists()


def test_missing_scenario_file(tmp_path):
    code, err, out = _bad(tmp_path, None)
    assert code != 0 and "not found" in err and "bad.toml" in err and not out.exists()
