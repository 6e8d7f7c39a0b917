"""Malformed decks give a clear error with file, line and reason, never a crash."""
import subprocess
import sys

import pytest

from rthmt_mj.fem.deck import DeckError, read_deck
from tests.fem_helpers import ROOT, SINGLE_LINE, TWO_LINE

GOOD = SINGLE_LINE.replace("{kbot}", "3e6")


def _write(tmp_path, text):
    path = tmp_path / "deck.txt"
    path.write_text(text)
    return path


def _line_of(text, needle):
    return next(i for i, row in enumerate(text.splitlines(), 1) if needle in row)


@pytest.mark.parametrize("mutate, reason, row_needle", [
    (lambda t: t[: t.index("------------------------- need this line")], "closing dashed line", None),
    (lambda t: t.replace("1    chain      1        2        1340      70       -", "1    chain      1        2"),
     "columns", "1    chain      1        2"),
    (lambda t: t.replace("1    chain      1        2        1340", "1    rope       1        2        1340"),
     "unknown line type 'rope'", "1    rope"),
    (lambda t: t.replace("1    chain      1        2        1340", "1    chain      1        7        1340"),
     "point 7 is not defined", "1    chain      1        7"),
    (lambda t: t.replace("1340      70", "-1340     70"), "UnstrLen must be > 0", "-1340"),
    (lambda t: t.replace("chain      0.142   367.5", "chain      0.142   heavy"), "'heavy' is not a number",
     "chain      0.142   heavy"),
    (lambda t: t.replace("2    Coupled    50", "2    Floating   50"), "attachment 'Floating'", "Floating"),
])
def test_bad_decks(tmp_path, mutate, reason, row_needle):
    text = mutate(GOOD)
    path = _write(tmp_path, text)
    with pytest.raises(DeckError) as info:
        read_deck(path)
    message = str(info.value)
    assert reason in message
    assert str(path) in message
    if row_needle:
        assert f":{_line_of(text, row_needle)}:" in message


def test_missing_deck(tmp_path):
    with pytest.raises(DeckError, match="not found"):
        read_deck(tmp_path / "nope.txt")


def test_cli_reports_bad_deck_without_traceback(tmp_path):
    path = _write(tmp_path, GOOD[: GOOD.index("---------------------- OPTIONS")])
    proc = subprocess.run([sys.executable, "-m", "rthmt_mj.cli", "fem", "statics", str(path)],
                          capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode != 0
    assert "closing dashed line" in proc.stderr and "Traceback" not in proc.stderr


def test_shipped_decks_read():
    deck = read_deck(TWO_LINE)
    assert len(deck.lines) == 10 and deck.depth_m == 300.0
    kinds = sorted(p.kind for p in deck.points.values())
    assert kinds.count("coupled") == 2 and kinds.count("fixed") == 2


def test_current_profile_option(tmp_path):
    text = GOOD.replace("300      WtrDpth", "0:1.0;90:0.9;100:0  CurrentProfile\n210  CurrentHeading\n300      WtrDpth")
    deck = read_deck(_write(tmp_path, text))
    assert deck.current_profile == [(0.0, 1.0), (90.0, 0.9), (100.0, 0.0)]
    assert deck.current_heading_deg == 210.0
