"""The PLC scope (rthmt run --watch, rthmt plc run --trace), rthmt keys, and summary.json as a
reader finds it."""
import csv
import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from rthmt_mj.procedures import sections_by_kind
from rthmt_mj.scenario.keys import keys
from rthmt_mj.record.summary import round_sig
from rthmt_mj.scenario import Scenario

ROOT = Path(__file__).resolve().parents[1]
ST = sorted(str(p) for p in (ROOT / "rthmt_mj" / "rigs" / "dry" / "plc").glob("*.st"))
BIT_M = 1e-7  # drive.position_bit_m [C.2-C.6]


def cli(*args):
    return subprocess.run([sys.executable, "-m", "rthmt_mj.cli", *map(str, args)],
                          capture_output=True, text=True, cwd=ROOT)


@pytest.fixture(scope="module")
def watched_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("watch") / "run"
    proc = cli("run", ROOT / "rthmt_mj" / "scenarios" / "rthmt_regular.toml", "--set", "duration_s=3",
               "--set", "reference.enabled=false", "--no-report", "--out", out,
               "--watch", "GVL.motorpos2", "--watch", "GVL.bTrip", "--watch", "MAIN.PlcTime")
    assert proc.returncode == 0, proc.stderr
    return out


def test_watched_symbols_are_columns_of_the_time_series(watched_run):
    data = pd.read_parquet(watched_run / "timeseries")
    assert len(data) == 3000
    # the environmental drive's set point is motorpos2 counts, sent as a DINT
    np.testing.assert_allclose(data["GVL.motorpos2"] * BIT_M, data["target_right_m"],
                               atol=1.01 * BIT_M)
    assert data["GVL.motorpos2"].abs().max() > 1e5  # the waves run from 2 s
    assert (data["GVL.bTrip"].astype(bool) == data["trip"].astype(bool)).all()
    # the PLC's own clock, one cycle per row
    np.testing.assert_allclose(np.diff(data["MAIN.PlcTime"]), 0.001, atol=1e-9)


def test_the_report_has_a_panel_per_watched_symbol(watched_run):
    import xml.etree.ElementTree as ET

    assert cli("report", watched_run).returncode == 0
    root = ET.parse(watched_run / "report.svg").getroot()
    texts = ["".join(el.itertext()) for el in root.iter() if el.tag.endswith("text")]
    for name in ("GVL.motorpos2", "GVL.bTrip", "MAIN.PlcTime"):
        assert f"PLC symbol {name} (rthmt run --watch)" in texts
    assert texts.count("time [s], model scale") == 3 + 3


def test_an_unknown_watched_symbol_is_a_one_line_error_before_anything_is_written(tmp_path):
    proc = cli("run", ROOT / "rthmt_mj" / "scenarios" / "rthmt_regular.toml", "--out", tmp_path / "r",
               "--watch", "GVL.nope")
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines() == [
        "rthmt: error: --watch GVL.nope: unknown symbol 'GVL.nope'"]
    assert not (tmp_path / "r").exists()


def test_plc_trace_writes_every_watched_variable_every_cycle(tmp_path):
    for name in ("trace.csv", "trace.parquet"):
        path = tmp_path / name
        proc = cli("plc", "run", *ST, "--program", "MAIN", "--cycles", "50", "--set",
                   "EnvironmentalForcing.TurnOnWaves=TRUE", "--watch", "GVL.motorpos2",
                   "--watch", "MAIN.PlcTime", "--trace", path)
        assert proc.returncode == 0, proc.stderr
        if name.endswith(".csv"):
            with open(path) as f:
                rows = list(csv.DictReader(f))
            frame = pd.DataFrame(rows).astype(float)
        else:
            frame = pd.read_parquet(path)
        assert list(frame.columns) == ["cycle", "t_s", "GVL.motorpos2", "MAIN.PlcTime"]
        assert frame["cycle"].tolist() == list(range(1, 51))
        np.testing.assert_allclose(frame["MAIN.PlcTime"], frame["t_s"], atol=1e-9)
        # the last row is what `plc run` prints at the end
        printed = [ln for ln in proc.stdout.splitlines() if ln.startswith("GVL.motorpos2")][0]
        assert float(printed.split("=")[1]) == pytest.approx(frame["GVL.motorpos2"].iloc[-1])
    assert cli("plc", "run", *ST, "--cycles", "2", "--trace", tmp_path / "t.csv").returncode == 2


def _leaf_fields(cls, prefix=""):
    out = []
    for f in dataclasses.fields(cls):
        default = f.default if f.default is not dataclasses.MISSING else f.default_factory()
        if dataclasses.is_dataclass(default):
            out += _leaf_fields(type(default), f"{prefix}{f.name}.")
        else:
            out.append(prefix + f.name)
    return out


def test_keys_lists_every_scenario_key_with_unit_default_and_doc():
    rows = keys()
    assert [r["key"] for r in rows] == _leaf_fields(Scenario)
    by_key = {r["key"]: r for r in rows}
    latency = by_key["link.latency_s"]
    assert (latency["unit"], latency["type"], latency["default"]) == ("s", "number", 0.002)
    assert "FEM + transport" in latency["doc"]
    assert by_key["rig.spring_stiffness_n_per_m"]["unit"] == "N/m"
    assert by_key["rthmt.wave_amplitude_counts"]["unit"] == "counts"
    # the comment above a field in the source is part of its documentation
    assert "Both springs are alike" in by_key["rig.spring_preelongation_m"]["doc"]
    proc = cli("keys", "link")
    assert proc.returncode == 0
    assert proc.stdout.splitlines()[0] == "link.step_s = 0.008 [s]  (number, must be > 0)"
    assert "link.fault = 'none'  (string, must be one of 'none', 'lost', 'frozen', 'nan')" \
        in proc.stdout
    assert all(line.startswith(("link.", "    ")) for line in proc.stdout.splitlines())
    bad = cli("keys", "nope")
    assert bad.returncode == 2 and "sections: top, rig, drive" in bad.stderr
    assert "rthmt keys" in cli("run", "--help").stdout
    kind = {r["key"].split(".")[0] for r in keys(kind="decay", sections_by_kind=sections_by_kind()) if "." in r["key"]}
    assert kind == {"rig", "drive", "decay", "water"}  # a hull (rig.model) brings its basin


def _floats(value, key=""):
    """Floats of a summary section, but the times of events (to the microsecond)."""
    if isinstance(value, dict):
        for k, v in value.items():
            yield from _floats(v, k)
    elif isinstance(value, list):
        for v in value:
            yield from _floats(v, key)
    elif isinstance(value, float) and not key.endswith("_time_s"):
        yield value


def test_summary_has_the_sections_of_its_kind_metrics_once_and_rounded(watched_run, tmp_path):
    s = json.loads((watched_run / "summary.json").read_text())
    sections = {k for k, v in s["scenario"].items() if isinstance(v, dict)}
    assert sections == {"rig", "drive", "fem", "link", "rthmt", "reference", "scale"}
    for key in ("outcome", "trip_cause", "trip_time_s"):
        assert key in s and key not in s["metrics"]
    for key in ("J1_ms", "J2_pct", "link_delay_ms"):
        assert key in s["metrics"] and key not in s
    assert set(s["timing"]) == {"simulated_time_s", "wall_time_s",
                                "real_time_factor_whole_run", "real_time_factor_loop",
                                "loop_start_s", "loop_start_cpu_s", "loop_wall_s"}
    assert s["timing"]["loop_start_s"] > 0 and s["timing"]["loop_wall_s"] > 0
    for value in _floats(s["metrics"]):
        assert value == round_sig(value, 4), value
    assert s["software_limits_m"]["mooring_drive_left_m"] == [-0.4, 0.4]
    out = tmp_path / "decay"
    assert cli("run", ROOT / "rthmt_mj" / "scenarios" / "decay.toml", "--set", "duration_s=1", "--no-report",
               "--out", out).returncode == 0
    d = json.loads((out / "summary.json").read_text())
    assert {k for k, v in d["scenario"].items() if isinstance(v, dict)} == {"rig", "drive",
                                                                         "decay"}
    assert "real_time_factor_loop" not in d["timing"] and d["outcome"] == "completed"
    for value in _floats(d["metrics"]):
        assert value == round_sig(value, 4), value
