"""The 2-DOF rig's stability boundary, twin and linear model, recorded for
tests/test_stability_coupled.py (the twin runs and the FEM's forced runs take minutes):

    python -m studies.make_2dof_stability twin [MASS_KG ...]   # -> twin_2dof_growth.json
    python -m studies.make_2dof_stability shipped               # -> twin_2dof_growth.json
    python -m studies.make_2dof_stability model                 # -> k_2dof_matrix.json

twin: rthmt_mj/scenarios/rthmt_2dof.toml (140 elements a line, the RTHMT tuning, the sine 30 deg off
surge), one 20 s run per carriage mass with the reference off
(studies/probe_2dof_growth.py): per axis the growth rate of the command's 2-8 Hz
oscillation while it is small, its RMS over the last wave period, and the outcome.
shipped: the same for the scenario as shipped, its own carriage and duration.

model: the 16-line mooring's 2 x 2 dynamic stiffness matrix K(i w) where the twin's FEM starts
(the lines' horizontal equilibrium), on the design check's band (``design.band_points``
frequencies 0.5-20 Hz on the rig) at the scenario's ``map.stiffness_amplitude_full_m``, and K
along each axis at the wave period over stability.WAVE_AMPLITUDES_FULL_M (the friction's
damping), model scale, through rthmt_mj.design.mooring.FemMooring ($RTHMT_DESIGN_CACHE).
"""
from __future__ import annotations

import json
import subprocess
import sys

from studies import ROOT

HERE = ROOT / "tests" / "reference"
SCENARIO = ROOT / "rthmt_mj" / "scenarios" / "rthmt_2dof.toml"
MASSES_KG = (40.0, 45.0, 50.0, 55.0, 60.0, 70.0, 80.0, 90.0)
DURATION_S = 20.0


def _probes(masses, duration_s: float) -> list[dict]:
    out = subprocess.run([sys.executable, "-m", "studies.probe_2dof_growth",
                          *[str(m) for m in masses], "--duration", str(duration_s)],
                         check=True, capture_output=True, text=True, cwd=ROOT).stdout
    probes = [json.loads(line) for line in out.splitlines() if line.startswith("{")]
    for p in probes:
        p.pop("wall_s", None)
    return probes


def _write(**entries) -> None:
    f = HERE / "twin_2dof_growth.json"
    data = json.loads(f.read_text()) if f.exists() else {}
    data.update({"scenario": "rthmt_mj/scenarios/rthmt_2dof.toml", **entries})
    f.write_text(json.dumps(data, indent=1) + "\n")


def twin(masses) -> None:
    _write(duration_s=DURATION_S, probes=_probes(masses, DURATION_S))


def shipped() -> None:
    from rthmt_mj.scenario import load_scenario

    s = load_scenario(SCENARIO)
    _write(shipped=_probes([s.rig.carriage_mass_kg], s.duration_s)[0])


def model() -> None:
    from rthmt_mj.design.check import stability_model
    from rthmt_mj.design.mooring import FemMooring
    from rthmt_mj.scenario import load_scenario

    s = load_scenario(SCENARIO, ["design.band_points=24"])
    fems = [FemMooring(s, a) for a in "xy"]
    models = [stability_model(s, fem) for fem in fems]
    freqs = models[0]["freqs_hz"]
    amp = s.map.stiffness_amplitude_full_m
    K = {f"{i}{j}": [[z.real, z.imag] for z in fems["xy".index(j)].cross_dynamic(freqs, amp, i)]
         for i in "xy" for j in "xy"}
    (HERE / "k_2dof_matrix.json").write_text(json.dumps(
        {"scenario": "rthmt_mj/scenarios/rthmt_2dof.toml", "band_points": 24, "amplitude_full_m": amp,
         "fem_start_offset_m": list(fems[0].offset or (0.0, 0.0)),
         "freqs_hz": freqs, "K_n_per_m": K,
         "k_wave_table": {a: m["k_wave_table"] for a, m in zip("xy", models)}}, indent=1) + "\n")


if __name__ == "__main__":
    what = sys.argv[1] if len(sys.argv) > 1 else ""
    if what == "twin":
        twin([float(m) for m in sys.argv[2:]] or MASSES_KG)
    elif what == "shipped":
        shipped()
    elif what == "model":
        model()
    else:
        sys.exit("usage: make_2dof_stability.py twin [MASS_KG ...] | shipped | model")
