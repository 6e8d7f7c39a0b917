"""The summary numbers of every shipped scenario, short runs, recorded into
tests/reference/shipped_baseline.json (tests/test_rig_package_baseline.py compares against it).

Recorded on main before the rig packages (issue 16) changed the loop: the refactor must give
the same numbers. Re-recorded since, one entry each, where a change of physics or criterion was
meant to move the numbers: stability_map on 2026-12-17 (the linear model's friction damping at
the carriage's own wave velocity and the map's oscillation criterion, issue 14 item 8; every
other scenario unchanged); instability and rthmt_decay_in_water on 2026-12-17 (J1's parts,
lag_parts_ms, measured as the growth of the lag behind the desired force so that they add up
to J1, issue 18; every other number unchanged); instability, pullout, rthmt_2dof,
rthmt_decay_in_water, rthmt_in_water, rthmt_irregular, rthmt_regular and stability_map on
2026-12-17 after the one loop for N DOF had passed against the file unchanged, for the FEM's
reuse of the previous step's factorization (issue 22, the same 1e-5 m correction tolerance):
summary metrics move by at most 0.6 %, the unstable instability case's J4/J5 by 4 %/3 %, the
linear model's K by at most 0.5 % (2 % at one frequency's small imaginary part); instability,
pullout, rthmt_2dof, rthmt_decay_in_water, rthmt_in_water, rthmt_irregular, rthmt_regular and
stability_map on 2026-12-17 for the link's sub-step path (link.substep_prediction = "smooth",
rthmt_mj/link/coupling.py: "linear"'s path jumped at every link step and the published force
alternated from sub-step to sub-step): the 2 kg instability case's lags fall (drive lag 68 ->
13 ms, J1 102 -> 47 ms; it still trips in the full run), stability_map's oscillation RMS by
65-67 %, rthmt_decay_in_water's 4 s J2/J3 rise (147 -> 256 %, 20 -> 45 %) and rthmt_in_water's
J4/J5 by 41 %/35 % (both on the tracker's 25 Hz frames, docs/explanation/compensation.md), pullout's forces
by at most 0.3 %, the others' J4/J5 by at most 0.9 %; rthmt_2dof on 2026-12-17 for its
carriage, 40 -> 120 kg (the shipped 40 kg ran away in sway at 10.0 s with
the RTHMT tuning; 120 kg is 1.5 times the twin's sway boundary, rthmt_mj/scenarios/rthmt_2dof.toml;
every other scenario unchanged; recorded with the smooth sub-step path). Every entry
re-recorded on 2026-12-22 with each channel's range and largest change in one row
(``ranges``, ``max_steps``: the suite's tolerance, tests/reference/regression.py), main's code unchanged, mujoco 4.2.0,
numpy 2.4.6, scipy 1.17.1 (the command below printed what moved: round-off only).
drive_sine, instability and rthmt_decay_in_water re-recorded on 2026-12-22 for the two-sided
lag (issue 30: metrics.lag_ms searches -200..+200 ms with the set point's window in the middle,
a peak on the window's edge is None): drive_sine's lag 2.996 -> 3.001 ms, instability's J1
47.21 -> 47.29 ms, drive lag 13.06 -> 13.14 ms, its parts within 0.2 ms; the 4 s
rthmt_decay_in_water's J1 29.85 ms -> None (its window is too short for a peak inside +-200 ms)
and its command-spring lag 14.25 -> -185.2 ms (a decay's two short signals: no delay to read);
every other scenario unchanged.
Every entry re-recorded on 2026-12-22 for issues 29 and 33: rthmt_decay_in_water's and
rthmt_in_water's start-up lists the dry package's step "optical tracking" (the tracker's
settings moved from the loop into rigs/dry/rig.toml); stability_map's linear model is the
actuation identified on the twin (design/actuation.py; was the thesis PLC's formulas): its
friction damping 8.727 -> 8.888 N s/m, boundary and model masses by up to 3 %; every other move
round-off (at most 1e-8 relative: the start statics on the compiled kernel, issue 33).

Run from the repository root:

    python -m studies.make_shipped_baseline [NAME ...]      record, print what moved
    python -m studies.make_shipped_baseline --check [--exact] [NAME ...]
                                                                    compare (a refactor's check)

rthmt_decay_in_water and rthmt_in_water re-recorded on 2026-12-22 for issue 32: the hull
package's defaults are now tracking.chain = "fusion" (ReadMotion: the tracker fused with the
hull's IMU) and rthmt.drive_feedforward = true (rigs/hull/rig.toml, the reasons beside them;
study inwater_targets): the in-water runs' surge reaches the FEM through another chain by
design; every other scenario unchanged.
"""
from __future__ import annotations

import json
import math
import sys
import tempfile
from pathlib import Path

from studies import ROOT
from tests.reference.regression import max_step, number_close, summary_close

from rthmt_mj.shipped import SCENARIOS_DIR

OUT = ROOT / "tests" / "reference" / "shipped_baseline.json"

# scenario file: overrides that make it short (same seed, same everything else)
CASES = {
    "decay": ["duration_s=4"],
    "decay_in_water": ["duration_s=4"],
    "drive_sine": ["duration_s=3"],
    "drive_step": [],
    "friction_kinetic": [],
    "friction_static": ["duration_s=4"],
    "instability": ["duration_s=4"],
    "pullout": ["pullout.max_offset_m=0.02", "pullout.record_every_m=0.01", "pullout.settle_cycles=200", "duration_s=4"],
    "rthmt_2dof": ["duration_s=3.5", "fem.elements_per_line=20"],
    "rthmt_decay_in_water": ["duration_s=4"],
    "rthmt_in_water": ["duration_s=3.5"],
    "rthmt_irregular": ["duration_s=3.5"],
    "rthmt_regular": ["duration_s=3.5"],
    "stability_map": ["map.latencies_s=[0.008]", "map.mass_tolerance_kg=10",
                      "map.duration_s=1.5"],
}


def numbers(value):
    """The numbers (and words) of a summary's metrics, without wall-clock timings."""
    if isinstance(value, dict):
        return {k: numbers(v) for k, v in value.items()
                if "wall" not in k and "real_time" not in k and k != "timing"}
    if isinstance(value, list):
        return [numbers(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return repr(value)
    return value


def last_row(run_dir: Path, ranges: dict | None = None, steps: dict | None = None) -> dict:
    """The last recorded row of the run's time series at full precision (and into
    ``ranges`` each channel's max - min over the run's finite values, into ``steps`` its
    largest change between two rows)."""
    from rthmt_mj.record.timeseries import read_timeseries

    folder = run_dir / "timeseries"
    if not folder.exists():
        return {}
    if not list(folder.glob("part-*.parquet")):
        return {}
    table = read_timeseries(folder)
    out = {}
    if table.num_rows:
        for name in table.column_names:
            column = [float(v) for v in table.column(name).to_pylist() if v is not None]
            x = column[-1] if column else math.nan
            out[name] = x if math.isfinite(x) else repr(x)
            finite = [v for v in column if math.isfinite(v)]
            if ranges is not None:
                ranges[name] = (max(finite) - min(finite)) if finite else 0.0
            if steps is not None:
                steps[name] = max_step(finite)
    return out


def record(name: str, overrides: list[str]) -> dict:
    from rthmt_mj.run import run_file

    with tempfile.TemporaryDirectory() as tmp:
        path, summary = run_file(SCENARIOS_DIR / f"{name}.toml", overrides, out_dir=tmp,
                                 report=False)
        ranges: dict = {}
        steps: dict = {}
        row = last_row(Path(path), ranges, steps)
        return {"overrides": overrides, "outcome": summary.get("outcome"),
                "metrics": numbers(summary.get("metrics", {})),
                "last_row": row, "ranges": ranges, "max_steps": steps}


def compare(name: str, got: dict, expected: dict, exact: bool = False) -> list[str]:
    """What ``got`` (a fresh record of ``name``) gives that differs from ``expected``, one
    line each: the outcome exactly, the summary's numbers within their resolution, the last
    row within each channel's largest change in one row plus 1e-6 of its range
    (tests/reference/regression.py; ``exact``: to the bit)."""
    out = []
    if got["outcome"] != expected["outcome"]:
        out.append(f"{name}: outcome {got['outcome']} != {expected['outcome']}")
    new_metrics = json.loads(json.dumps(got["metrics"]))
    for key in sorted(set(new_metrics) | set(expected["metrics"])):
        a, b = new_metrics.get(key), expected["metrics"].get(key)
        if not summary_close(a, b, exact):
            out.append(f"{name}: metrics.{key} {a!r} != {b!r}")
    ranges, steps = expected.get("ranges", {}), expected.get("max_steps", {})
    for key, b in expected["last_row"].items():
        a = got["last_row"].get(key)
        if isinstance(b, str) or a is None or isinstance(a, str):
            if a != b:
                out.append(f"{name}: last_row.{key} {a!r} != {b!r}")
        elif not number_close(a, b, scale=max(ranges.get(key, 0.0), 1e-300),
                              step=steps.get(key, 0.0), exact=exact):
            out.append(f"{name}: last_row.{key} {a!r} != {b!r}")
    return out


def differences(name: str, expected: dict, exact: bool = False) -> list[str]:
    """What a fresh run of ``name`` gives that differs from ``expected`` (see compare)."""
    return compare(name, record(name, expected["overrides"]), expected, exact)


def main(argv: list[str]) -> int:
    check = "--check" in argv
    exact = "--exact" in argv
    names = [a for a in argv if not a.startswith("--")] or list(CASES)
    table = json.loads(OUT.read_text()) if OUT.exists() else {}
    moved = 0
    for name in names:
        got = record(name, CASES[name])
        lines = compare(name, got, table[name], exact=True) if name in table else \
            [f"{name}: new entry"]
        if check:
            lines = compare(name, got, table[name], exact) if name in table else lines
        moved += bool(lines)
        print(f"{name}: {got['outcome']}, " + ("unchanged" if not lines else
              f"{len(lines)} number(s) {'differ' if check else 'moved'}"), flush=True)
        for line in lines:
            print("  " + line)
        if not check:
            table[name] = got
            OUT.write_text(json.dumps(table, indent=1, sort_keys=True) + "\n")
    return 1 if check and moved else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
