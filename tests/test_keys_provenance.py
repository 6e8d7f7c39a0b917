"""Every scenario key says where its default comes from (rthmt_mj/scenario/provenance.py):
[thesis ...], [calibration: target], [assumption], [choice] or [source: ...];
`rthmt keys --calibrated` lists the calibrations with their targets."""
import pytest

from rthmt_mj.cli import main
from rthmt_mj.scenario.keys import calibrated, keys
from rthmt_mj.scenario.provenance import CALIBRATIONS, KEYS, KINDS, from_doc, provenance


def test_every_key_has_a_source_of_a_known_kind():
    missing = [r["key"] for r in keys() if provenance(r["key"], r["doc"]) is None]
    assert missing == []
    for r in keys():
        kind, detail = provenance(r["key"], r["doc"])
        assert kind in KINDS and detail, r["key"]
        assert r["source"].startswith(f"[{kind}: ")


def test_the_provenance_tables_name_only_real_keys():
    names = {r["key"] for r in keys()}
    assert set(CALIBRATIONS) - names == set()
    assert set(KEYS) - names == set()


@pytest.mark.parametrize("doc, kind", [
    ("[8.1.2] the most it could carry", "thesis"),
    ("[table 8.1] at 15 kg", "thesis"),
    ("[C.6 line 16] actual position", "thesis"),
    ("[issue 17] then [assumption: 10 ms]", "assumption"),
    ("[DNV-RP-C205 table A-1]", "source"),
    ("[calibrated] force loop", "calibration"),
    ("no tag at all", None),
])
def test_a_docs_first_source_tag_gives_its_kind(doc, kind):
    got = from_doc(doc)
    assert (got[0] if got else None) == kind


def test_keys_calibrated_lists_each_calibration_with_its_target(capsys):
    assert main(["keys", "--calibrated"]) == 0
    out = capsys.readouterr().out
    for row in calibrated():
        assert f"{row['key']} = " in out
        assert row["target"][:30] in out.replace("\n      ", " ")
    # the drive's tuning is a calibration on the thesis' step and sine tests, not a prediction
    assert "drive.tuning" in out and "[8.0.1]" in out
