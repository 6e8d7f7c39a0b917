"""``rthmt fem restoring`` as MoorPy/MoorDyn/OrcaFlex users expect it (issue 19 item 3):
stiffness, per-line tensions, touchdown and suspended length, plots, named JSON fields; and
``--vs-moordyn`` without MoorDyn."""
import importlib.util
import json

import numpy as np
import pytest

from rthmt_mj.cli import main
from rthmt_mj.fem.catenary import solve_catenary
from tests.fem_helpers import TWO_LINE


def test_restoring_json_named_fields_and_profiles(tmp_path, capsys):
    plot = tmp_path / "restoring.png"
    code = main(["fem", "restoring", str(TWO_LINE), "--offsets=-20:20:10", "--json",
                 "--plot", str(plot)])
    assert code == 0
    r = json.loads(capsys.readouterr().out)
    assert r["offsets_m"] == [-20.0, -10.0, 0.0, 10.0, 20.0]
    # symmetric deck: no force at 0, antisymmetric force, symmetric stiffness rising with offset
    f = np.array(r["force_axis_N"])
    assert abs(f[2]) < 1.0 and f[0] == pytest.approx(-f[4], rel=1e-6)
    k = np.array(r["stiffness_N_per_m"])
    assert k[2] > 0 and k[0] > k[1] > 0.9 * k[2]
    # the slope is the curve's: central difference
    assert k[2] == pytest.approx(-(f[3] - f[1]) / 20.0, rel=1e-9)
    line1, line2 = r["lines"]
    assert line1["fairlead_tension_N"][2] == pytest.approx(line2["fairlead_tension_N"][2])
    # moving towards line 2 slackens line 1: less suspended, more on the seabed
    assert line1["suspended_length_m"][4] < line1["suspended_length_m"][2]
    assert line1["touchdown_from_anchor_m"][4] > line1["touchdown_from_anchor_m"][2]
    total = 700 + 300 + 180 + 120 + 40
    for i in range(5):
        assert line1["suspended_length_m"][i] + line1["grounded_length_m"][i] == pytest.approx(total)
    # anchor on a frictionless seabed at rest: the anchor tension is the horizontal tension
    from rthmt_mj.fem.analysis import statics

    horizontal = abs(statics(str(TWO_LINE))["coupled_force_N"][0][0])
    assert line1["anchor_tension_N"][2] == pytest.approx(horizontal, rel=0.01)
    # the plot has ink in both panels
    import matplotlib.image as mpimg

    img = mpimg.imread(plot)
    assert img.shape[0] > 300 and img.shape[1] > 800
    ink = img[..., :3].mean(axis=2) < 0.6
    half = img.shape[1] // 2
    assert ink[:, :half].mean() > 0.01 and ink[:, half:].mean() > 0.01


def test_single_line_touchdown_matches_the_analytic_catenary(tmp_path, capsys):
    from tests.fem_helpers import SINGLE_WEIGHT_N_PER_M, single_line_deck

    deck = single_line_deck(tmp_path)
    assert main(["fem", "restoring", str(deck), "--offsets", "0", "--json",
                 "--elements-per-line", "140"]) == 0
    r = json.loads(capsys.readouterr().out)
    cat = solve_catenary(1257.0, 280.0, 1340.0, SINGLE_WEIGHT_N_PER_M, 1.7e9)
    td = r["lines"][0]["touchdown_from_anchor_m"][0]
    assert td == pytest.approx(cat.touchdown_x_m, abs=1340 / 140 * 1.5)
    assert r["lines"][0]["suspended_length_m"][0] == pytest.approx(
        1340 - cat.grounded_length_m, abs=1340 / 140 * 1.5)


def test_vs_moordyn_without_moordyn_says_how_to_install(monkeypatch, capsys):
    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "moordyn" else real(name, *a))
    code = main(["fem", "bench", str(TWO_LINE), "--vs-moordyn", "--duration", "1"])
    err = capsys.readouterr().err
    assert code != 0
    assert "pip install moordyn" in err and len(err.strip().splitlines()) == 1


def test_bad_plot_suffix_is_a_clear_error(tmp_path, capsys):
    code = main(["fem", "restoring", str(TWO_LINE), "--offsets", "0,5", "--plot",
                 str(tmp_path / "x.gif")])
    assert code != 0 and ".png, .svg or .pdf" in capsys.readouterr().err
