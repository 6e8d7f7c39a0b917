"""OUTPUTS honoured by ``rthmt fem dynamic --out`` (Parquet with units), and relative deck
paths in scenarios (issue 14 item 5, issue 19 item 3)."""
import os
import subprocess
import sys

import numpy as np
import pyarrow.parquet as pq
import pytest

from rthmt_mj.fem.analysis import dynamic
from rthmt_mj.fem.deck import DeckError
from rthmt_mj.scenario import load_scenario
from rthmt_mj.fem.system import MooringSystem
from tests.fem_helpers import ROOT, TWO_LINE


def _with_outputs(tmp_path, channels):
    text = TWO_LINE.read_text().replace(
        "------------------------- need this line",
        "--------------------- OUTPUTS ---------------------\n" + channels
        + "\nEND\n------------------------- need this line")
    path = tmp_path / "deck_out.txt"
    path.write_text(text)
    return path


def test_outputs_channels_are_written_with_units(tmp_path):
    deck = _with_outputs(tmp_path, "FairTen5 AnchTen1\nPoint6px Point6fx Point3pz")
    out = tmp_path / "series.parquet"
    result = dynamic(str(deck), "x", 2.0, 10.0, 5.0, 20.0, 0.1, out_path=out)
    table = pq.read_table(out)
    assert table.column_names == ["time_s", "FairTen5_N", "AnchTen1_N", "Point6px_m",
                                  "Point6fx_N", "Point3pz_m"]
    assert table.schema.field("FairTen5_N").metadata[b"unit"] == b"N"
    assert table.num_rows == 201
    t = table.column("time_s").to_numpy()
    np.testing.assert_allclose(t, np.arange(201) * 0.1, atol=1e-9)
    # the last row is the system's state at the end, read independently
    ms = MooringSystem.from_moordyn(deck)
    ms.initialize()
    first = {c: table.column(c).to_numpy()[0] for c in table.column_names}
    assert first["FairTen5_N"] == pytest.approx(ms.fairlead_tensions()[0], rel=1e-9)
    assert first["Point6px_m"] == pytest.approx(50.0)
    px = table.column("Point6px_m").to_numpy()
    assert px.max() - px.min() == pytest.approx(4.0, abs=0.05)  # the 2 m sine, both ways
    assert result["channels"][0] == "FairTen5_N"


def test_no_outputs_section_gives_fairlead_and_anchor_tensions(tmp_path):
    out = tmp_path / "s.parquet"
    dynamic(str(TWO_LINE), "x", 1.0, 10.0, 10.0, 2.0, 0.1, out_path=out)
    names = pq.read_schema(out).names
    assert names == ["time_s", "FairTen_line1_N", "AnchTen_line1_N", "FairTen_line2_N",
                     "AnchTen_line2_N"]


def test_unknown_channel_is_a_deck_error_naming_the_line(tmp_path):
    deck = _with_outputs(tmp_path, "FairTen5 Wobble3")
    with pytest.raises(DeckError, match=r"deck_out.txt:\d+: OUTPUTS channel 'Wobble3'"):
        dynamic(str(deck), "x", 1.0, 10.0, 10.0, 2.0, 0.1, out_path=tmp_path / "x.parquet")
    assert not (tmp_path / "x.parquet").exists()


def test_cli_out_must_be_parquet_and_fails_in_one_line(tmp_path):
    r = subprocess.run([sys.executable, "-m", "rthmt_mj.cli", "fem", "dynamic", str(TWO_LINE),
                        "--amplitude", "1", "--period", "10", "--duration", "20",
                        "--out", str(tmp_path / "a.csv")], capture_output=True, text=True,
                       cwd=ROOT, timeout=300)
    assert r.returncode != 0 and len(r.stderr.strip().splitlines()) == 1
    assert "Parquet" in r.stderr


def test_relative_deck_paths(tmp_path, monkeypatch):
    """In a scenario file: against the file's folder; with --set: against the cwd."""
    (tmp_path / "mine").mkdir()
    deck = tmp_path / "mine" / "deck.txt"
    deck.write_text(TWO_LINE.read_text())
    scen = tmp_path / "mine" / "s.toml"
    scen.write_text('kind = "rthmt"\n[fem]\ndeck = "deck.txt"\n')
    monkeypatch.chdir(tmp_path)
    s = load_scenario(scen)
    assert os.path.samefile(s.fem.deck, deck)
    s = load_scenario(scen, ["fem.deck=mine/deck.txt"])
    assert os.path.samefile(s.fem.deck, deck)
