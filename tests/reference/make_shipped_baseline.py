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
rthmt_mj/loop/coupling.py: "linear"'s path jumped at every link step and the published force
alternated from sub-step to sub-step): the 2 kg instability case's lags fall (drive lag 68 ->
13 ms, J1 102 -> 47 ms; it still trips in the full run), stability_map's oscillation RMS by
65-67 %, rthmt_decay_in_water's 4 s J2/J3 rise (147 -> 256 %, 20 -> 45 %) and rthmt_in_water's
J4/J5 by 41 %/35 % (both on the tracker's 25 Hz frames, docs/compensation.md), pullout's forces
by at most 0.3 %, the others' J4/J5 by at most 0.9 %; rthmt_2dof on 2026-12-17 for its
carriage, 40 -> 120 kg (the shipped 40 kg ran away in sway at 10.0 s with
the RTHMT tuning; 120 kg is 1.5 times the twin's sway boundary, scenarios/rthmt_2dof.toml;
every other scenario unchanged; recorded with the smooth sub-step path). Run from the repository root:

    python tests/reference/make_shipped_baseline.py [NAME ...]
"""
from __future__ import annotations

import json
import math
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
OUT = Path(__file__).resolve().parent / "shipped_baseline.json"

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


def last_row(run_dir: Path) -> dict:
    """The last recorded row of the run's time series at full precision."""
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
            x = float(table.column(name)[-1].as_py())
            out[name] = x if math.isfinite(x) else repr(x)
    return out


def record(name: str, overrides: list[str]) -> dict:
    from rthmt_mj.run import run_file

    with tempfile.TemporaryDirectory() as tmp:
        path, summary = run_file(ROOT / "scenarios" / f"{name}.toml", overrides, out_dir=tmp,
                                 report=False)
        return {"overrides": overrides, "outcome": summary.get("outcome"),
                "metrics": numbers(summary.get("metrics", {})),
                "last_row": last_row(Path(path))}


def main(names: list[str]) -> None:
    table = json.loads(OUT.read_text()) if OUT.exists() else {}
    for name in names or CASES:
        table[name] = record(name, CASES[name])
        print(name, table[name]["outcome"], flush=True)
        OUT.write_text(json.dumps(table, indent=1, sort_keys=True) + "\n")


if __name__ == "__main__":
    main(sys.argv[1:])


def differences(name: str, expected: dict) -> list[str]:
    """What a fresh run of ``name`` gives that differs from ``expected`` (one line each):
    the summary's numbers exactly (they are rounded there), the last row to 1e-9 relative."""
    got = record(name, expected["overrides"])
    out = []
    if got["outcome"] != expected["outcome"]:
        out.append(f"{name}: outcome {got['outcome']} != {expected['outcome']}")
    if got["metrics"] != json.loads(json.dumps(expected["metrics"])):
        for key in sorted(set(got["metrics"]) | set(expected["metrics"])):
            a, b = got["metrics"].get(key), expected["metrics"].get(key)
            if json.loads(json.dumps(a)) != b:
                out.append(f"{name}: metrics.{key} {a!r} != {b!r}")
    for key, b in expected["last_row"].items():
        a = got["last_row"].get(key)
        if isinstance(b, str) or a is None or isinstance(a, str):
            if a != b:
                out.append(f"{name}: last_row.{key} {a!r} != {b!r}")
        elif abs(a - b) > 1e-9 * max(1.0, abs(b)):
            out.append(f"{name}: last_row.{key} {a!r} != {b!r}")
    return out
