"""report.png/.svg, heatmap.png and distributions.png read back: what the pictures say (their
text in the SVG, the artists in the figure), not only that they exist."""
import json
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from rthmt_mj.campaign.plots import distributions, heatmap
from rthmt_mj.campaign.results import results_table
from rthmt_mj.record.figure import pyplot, texts_outside
from rthmt_mj.record.report_rthmt import rthmt_figure
from rthmt_mj.record.timeseries import read_timeseries
from rthmt_mj.run import run_file

ROOT = Path(__file__).resolve().parents[1]
LIMITS_M = {0.4, 0.35}  # DriveCommandsLeft/Right Max/MinlimitDrive x 1e-7 m per bit [C.2, C.4]


@pytest.fixture(scope="module")
def tripped_run(tmp_path_factory):
    """2 kg with the short start ramp: runs away and trips on the mooring drive's limit (at
    5.3 s since the link's sub-step path is smooth; 3.3 s with "linear")."""
    out = tmp_path_factory.mktemp("report") / "run"
    run_file(ROOT / "rthmt_mj" / "scenarios" / "instability.toml",
             ["duration_s=8", "rthmt.rampstep_cycles=1000", "reference.enabled=false"],
             out_dir=out)
    return out


def _svg_texts(path: Path) -> list[str]:
    root = ET.parse(path).getroot()
    return ["".join(el.itertext()) for el in root.iter() if el.tag.endswith("text")]


def test_report_svg_names_the_trip_its_cause_the_limits_and_both_clocks(tripped_run):
    summary = json.loads((tripped_run / "summary.json").read_text())
    assert summary["outcome"] == "tripped"
    assert (tripped_run / "report.png").stat().st_size > 20_000
    texts = _svg_texts(tripped_run / "report.svg")
    joined = "\n".join(texts)
    assert f"trip at {summary['trip_time_s']:.3f} s" in joined
    assert "mooring drive (left)" in summary["trip_cause"]
    # the cause is in the legend (wrapped) and the title
    assert summary["trip_cause"] in " ".join(joined.split())
    assert joined.count("time [s], model scale") == 3  # surge, force, drives
    assert sum("full scale" in t for t in texts) == 3
    assert "software limit," in joined and "delay [ms], model scale" in joined


def test_report_figure_keeps_legends_off_the_data_and_text_inside_the_page(tripped_run):
    plt = pyplot()
    summary = json.loads((tripped_run / "summary.json").read_text())
    table = read_timeseries(tripped_run)
    fig = rthmt_figure(tripped_run, summary, table, plt)
    assert texts_outside(fig) == []
    renderer = fig.canvas.get_renderer()
    legends = 0
    for ax in fig.axes:
        legend = ax.get_legend()
        if legend is None:
            continue
        legends += 1
        box, lbox = ax.get_window_extent(renderer), legend.get_window_extent(renderer)
        assert lbox.x0 >= box.x1, ax.get_title()  # beside the axes, not on the data
        assert lbox.x1 <= fig.bbox.x1
    assert legends == 4
    surge_ax, force_ax, drive_ax, hist_ax = fig.axes[:4]
    # the software limits drawn as horizontal lines at +-0.4 m and +-0.35 m
    levels = {round(abs(line.get_ydata()[0]), 3) for line in drive_ax.get_lines()
              if len(set(line.get_ydata())) == 1 and line.get_ydata()[0] != 0}
    assert LIMITS_M <= levels
    # the trip marked at its time in each time panel
    for ax in (surge_ax, force_ax, drive_ax):
        xs = [line.get_xdata()[0] for line in ax.get_lines() if len(set(line.get_xdata())) == 1]
        assert summary["trip_time_s"] in xs
    # the histogram counts every force that reached the PLC
    counted = sum(p.get_height() for p in hist_ax.patches)
    assert counted == int(table.column("link_new").to_numpy().sum())
    plt.close(fig)


def _rows():
    rows = []
    for i, (mass, lat, outcome, trip, j2) in enumerate([
            (2.0, 0.0, "tripped", 4.25, 0.71), (5.0, 0.0, "completed", None, 0.061),
            (2.0, 0.016, "tripped", 3.58, 0.88), (5.0, 0.016, "completed", None, 0.038)]):
        rows.append({"run_id": f"run-{i}", "seed": 0, "param:rig.carriage_mass_kg": mass,
                     "param:link.latency_s": lat, "status": "done", "outcome": outcome,
                     "trip_time_s": trip, "metric:outcome": outcome,
                     "metric:trip_time_s": trip, "metric:J2": j2})
    return rows


class _Campaign:
    name = "t"
    metrics = ["outcome", "trip_time_s", "J2"]
    swept = ["rig.carriage_mass_kg", "link.latency_s"]


def test_heatmap_is_categorical_with_trip_times_and_j2_in_the_cells():
    plt = pyplot()
    fig = heatmap(_Campaign, _rows(), "rig.carriage_mass_kg", "link.latency_s")
    ax = fig.axes[0]
    cells = sorted(t.get_text() for t in ax.texts)
    assert cells == sorted(["trip\n4.25 s", "trip\n3.58 s", "J2\n0.061", "J2\n0.038"])
    image = ax.get_images()[0].get_array()
    # two categories, one colour each: tripped at 2 kg, completed at 5 kg
    assert image[0, 0] == image[1, 0] != image[0, 1] == image[1, 1]
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["completed", "tripped"]
    assert ax.get_xlabel() == "rig.carriage_mass_kg [kg]"
    assert texts_outside(fig) == []
    plt.close(fig)


def test_distributions_count_all_runs_and_explain_empty_panels():
    plt = pyplot()
    rows = _rows()
    for r in rows[:2]:
        r["seed"] = 1
    fig = distributions(_Campaign, rows)
    outcome_ax, trip_ax, j2_ax = fig.axes
    assert [p.get_height() for p in outcome_ax.patches] == [2, 2, 0]
    assert trip_ax.get_title() == "trip_time_s: 2 of 4 runs"
    assert "2 runs did not trip" in trip_ax.texts[0].get_text()
    assert sum(p.get_height() for p in j2_ax.patches) == 4
    assert j2_ax.get_xlabel() == "J2 [normalized error]" and j2_ax.get_ylabel() == "runs"
    assert "4 runs (2 seeds x 4 parameter sets)" in fig._suptitle.get_text()
    assert texts_outside(fig) == []
    plt.close(fig)
    empty = [dict(r, **{"metric:J2": None, "status": "failed"}) for r in _rows()]
    fig = distributions(_Campaign, empty)
    assert "no value in any run" in fig.axes[2].texts[0].get_text()
    assert "4 failed" in fig.axes[2].texts[0].get_text()
    plt.close(fig)


def test_results_table_has_a_line_per_run():
    text = results_table(_rows(), _Campaign.metrics)
    lines = text.splitlines()
    assert lines[0].split() == ["run", "seed", "link.latency_s", "rig.carriage_mass_kg",
                                "outcome", "trip_time_s", "J2"]
    assert len(lines) == 2 + 4
    assert re.search(r"run-0\s+0\s+0\s+2\s+tripped\s+4.25\s+0.71", lines[2])


def test_sweep_prints_the_table_and_every_run_has_its_report(tmp_path):
    spec = tmp_path / "c.toml"
    spec.write_text(f'name = "t"\nscenario = "{ROOT / "rthmt_mj" / "scenarios" / "decay.toml"}"\n'
                    'overrides = ["duration_s=1"]\nseeds = 1\n'
                    'metrics = ["natural_period_s", "outcome"]\n'
                    '[grid]\n"rig.carriage_mass_kg" = [10.0, 15.0]\n')
    proc = subprocess.run([sys.executable, "-m", "rthmt_mj.cli", "sweep", str(spec), "--out",
                           str(tmp_path / "out")], capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    head = proc.stdout.splitlines()[0].split()
    assert head == ["run", "seed", "rig.carriage_mass_kg", "outcome", "natural_period_s"]
    assert proc.stdout.count("completed") == 2
    assert "\r" not in proc.stderr  # no progress off a terminal
    reports = list((tmp_path / "out" / "runs").glob("*/report.png"))
    assert len(reports) == 2
    assert all(p.stat().st_size > 10_000 for p in reports)
    # a dry run's report follows the same habits: legends beside, nothing past the edge
    from rthmt_mj.record.report import _panel_report

    plt = pyplot()
    run = reports[0].parent
    fig = _panel_report(run, json.loads((run / "summary.json").read_text()),
                        read_timeseries(run), plt)
    assert texts_outside(fig) == []
    renderer = fig.canvas.get_renderer()
    for ax in fig.axes[:-1]:
        assert ax.get_legend().get_window_extent(renderer).x0 >= ax.get_window_extent(renderer).x1
        assert ax.get_xlabel() == "time [s], model scale"
    plt.close(fig)
