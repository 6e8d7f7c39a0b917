"""Bad decks end in one clear line naming file, line and key (issue 20, decks): each mutation
of the shipped 2-line deck is run through ``rthmt fem statics --json`` in-process and must exit
non-zero with exactly one line on stderr, no traceback, nothing on stdout."""
import re

import pytest

from rthmt_mj.cli import main
from tests.fem_helpers import TWO_LINE

BASE = TWO_LINE.read_text()


def _sub(pattern, repl, count=1):
    def mutate(text):
        new, n = re.subn(pattern, repl, text, count=count, flags=re.M)
        assert n, f"mutation {pattern!r} did not apply"
        return new
    return mutate


def _type_field(col, value):
    """Replace column ``col`` (1-based after the name) of the bottom_chain type row."""
    def mutate(text):
        def row(m):
            f = m.group(0).split()
            f[col] = value
            return "  ".join(f)
        return re.sub(r"^bottom_chain .*$", row, text, count=1, flags=re.M)
    return mutate


MUTANTS = {
    # (mutation, words the error must contain)
    "kBot abc": (_sub(r"^3\.0e6\s+kBot", "abc kBot"), ["kBot", "not a number"]),
    "cBot abc": (_sub(r"^3\.0e5\s+cBot", "abc cBot"), ["cBot", "not a number"]),
    "rho abc": (_sub(r"^1025\.0\s+rho", "abc rho"), ["rho", "not a number"]),
    "g abc": (_sub(r"^9\.80665\s+g ", "abc g "), ["option g", "not a number"]),
    "Diam 1e308": (_type_field(1, "1e308"), ["Diam", "outside"]),
    "Diam inf": (_type_field(1, "inf"), ["Diam", "not finite"]),
    "Cd -1": (_type_field(6, "-1"), ["Cd", "outside"]),
    "Ca -1": (_type_field(7, "-1"), ["Ca", "outside"]),
    "EA 0": (_type_field(3, "0"), ["EA", "> 0"]),
    "NumSegs 1000000": (_sub(r"^(1\s+bottom_chain\s+1\s+2\s+700\.00\s+)\d+", r"\g<1>1000000"),
                        ["NumSegs", "1..2000"]),
    "NumSegs 0": (_sub(r"^(1\s+bottom_chain\s+1\s+2\s+700\.00\s+)\d+", r"\g<1>0"), ["NumSegs"]),
    "dtM nan": (_sub(r"^0\.001\s+dtM", "nan dtM"), ["dtM", "not finite"]),
    "dtM 0": (_sub(r"^0\.001\s+dtM", "0 dtM"), ["dtM", "outside"]),
    "WtrDpth -300": (_sub(r"^300\.0\s+WtrDpth", "-300 WtrDpth"), ["WtrDpth", "outside"]),
    "WtrDpth 0": (_sub(r"^300\.0\s+WtrDpth", "0 WtrDpth"), ["WtrDpth", "outside"]),
    "friction -1": (_sub(r"^0\.6\s+FrictionCoefficient", "-1 FrictionCoefficient"),
                    ["FrictionCoefficient", "outside"]),
    "point mass -5": (_sub(r"^(2\s+Free\s+\S+\s+\S+\s+\S+\s+)0", r"\g<1>-5"), ["Mass", "point 2"]),
    "point volume -1": (_sub(r"^(2\s+Free\s+\S+\s+\S+\s+\S+\s+0\s+)0", r"\g<1>-1"),
                        ["Volume", "point 2"]),
    "duplicate line ID": (_sub(r"^2(\s+bottom_chain\s+2\s+3)", r"1\1"), ["line 1", "twice"]),
    "duplicate point ID": (_sub(r"^3(\s+Free)", r"2\1"), ["point 2", "twice"]),
    "no coupled point": (_sub(r"Coupled", "Fixed", count=0), ["no Coupled point"]),
    "coupled at both ends": (_sub(r"^(5\s+platform_chain\s+)5(\s+6)", r"\g<1>12\2"),
                             ["coupled at both ends"]),
    "fairlead below seabed": (_sub(r"^(6\s+Coupled\s+\S+\s+\S+\s+)-20\.0", r"\g<1>-320.0"),
                              ["fairlead 6", "below the seabed"]),
    "all lines 1 m (taut)": (_sub(r"^(\d+\s+\w+\s+\d+\s+\d+\s+)\d+\.\d+", r"\g<1>1.0", count=0),
                             ["UnstrLen", "strain"]),
    "coordinate 1e308": (_sub(r"^(1\s+Fixed\s+)1307\.00", r"\g<1>1e308"), ["X", "beyond"]),
    "truncated": (lambda t: "\n".join(t.splitlines()[:30]) + "\n", ["truncated"]),
    "truncated mid-row": (lambda t: t[: len(t) // 2], ["columns"]),
    "unknown line type": (_sub(r"^(3\s+)wire", r"\1rope"), ["unknown line type"]),
    "unknown point": (_sub(r"^(3\s+wire\s+)3", r"\g<1>99"), ["point 99"]),
    # issue 36: absurd but well-formed input, refused with the reason
    "wire UnstrLen 1e-9": (_sub(r"^(3\s+wire\s+3\s+4\s+)180\.00", r"\g<1>1e-9"),
                           ["line 3", "elements of", "UnstrLen"]),
    "chain EA 1e-3 N": (_type_field(3, "1e-3"), ["bottom_chain", "EA", "wet weight"]),
    "every UnstrLen 1e5 m": (_sub(r"^(\d+\s+\w+\s+\d+\s+\d+\s+)\d+\.\d+", r"\g<1>1e5",
                                  count=0), ["UnstrLen", "times their distance"]),
    "anchor 50 m above the water": (_sub(r"^(1\s+Fixed\s+\S+\s+\S+\s+)-300\.0", r"\g<1>50.0"),
                                    ["anchor 1", "above the water"]),
    "a chain coupled at both ends": (_sub(r"^1(\s+)Fixed", r"1\1Coupled"),
                                     ["coupled at both ends", "through free points"]),
    "latin-1 title": (lambda t: t.replace("Asgard B simplified", "Åsgard B simplified"),
                      ["UTF-8"]),
}


@pytest.mark.parametrize("name", sorted(MUTANTS))
def test_bad_deck_is_one_clear_line(name, tmp_path, capsys):
    mutate, words = MUTANTS[name]
    deck = tmp_path / "mutant.txt"
    text = mutate(BASE)
    deck.write_bytes(text.encode("latin-1") if name == "latin-1 title" else text.encode())
    code = main(["fem", "statics", str(deck), "--json"])
    out, err = capsys.readouterr()
    assert code != 0
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err and "Warning" not in err
    assert str(deck) in lines[0]
    for w in words:
        assert w in lines[0], lines[0]
    if words and any(w in ("twice", "outside", "not a number") for w in words):
        assert re.search(r"mutant\.txt:\d+:", lines[0]), "names the file line"


def test_a_deck_beyond_the_input_limit_is_refused_unread(tmp_path, capsys):
    """The deck reader keeps the inputs' 16 MB limit (rthmt_mj/inputs.py): a 20 MB deck (the
    shipped one padded with comment lines) is one line, not seconds of parsing."""
    deck = tmp_path / "big.txt"
    deck.write_text(BASE + ("# padding " * 9 + "\n") * 220_000)
    code = main(["fem", "statics", str(deck), "--json"])
    out, err = capsys.readouterr()
    assert code == 2 and out == ""
    assert "too large" in err and "16 MB" in err and len(err.strip().splitlines()) == 1


def test_a_16_line_deck_with_a_vanishing_segment_is_refused_not_a_traceback(tmp_path, capsys):
    from tests.fem_helpers import DECKS

    text = (DECKS / "asgard_b_16line.txt").read_text()
    new = re.sub(r"^(\d+\s+wire\w*\s+\d+\s+\d+\s+)\d+(\.\d+)?", r"\g<1>1e-9", text, count=1,
                 flags=re.M)
    assert new != text
    deck = tmp_path / "d16.txt"
    deck.write_text(new)
    code = main(["fem", "statics", str(deck), "--json"])
    out, err = capsys.readouterr()
    assert code == 2 and "Traceback" not in err and "elements of" in err, err
