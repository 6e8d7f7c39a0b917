"""Issue 32's targets, re-measured: the hull in water under RTHMT with each surge chain a basin
can run (tracking.sensor, tracking.chain):

- ``thesis filter``: the optical tracker at 25 Hz through FB_PoseFilter (the thesis' chain);
- ``fusion``: the same frames fused with an IMU on the hull (rigs/hull ReadMotion);
- ``encoder``: the carriage encoder (a dry rig's sensor: the twin's best case).

Rows (each: value, target, pass or fail):

- the RTHMT decay in water (rthmt_decay_in_water.toml pulled 0.12 m, as the issue's table):
  its damping ratio (first overshoot, procedures/criteria.py) against its numerical
  reference's (the hull alone on the FEM, checked by studies/inwater_reference_check.py),
  target within 10 %; J4 <= 5 %;
- rthmt_in_water (JONSWAP Hs 6 m, Tp 12 s): J2 <= 15 %, J4 <= 5 %;
- the design check's mooring force peak on rthmt_in_water against the twin's (the FEM's
  force from its first exchange, model scale, as studies/design_vs_twin.py reads it), within
  10 %;
- the force concept on the hull (rig.actuation = "force"): the mean of the force it applies
  against the FEM's over the held offset (the hull pulled 5 cm and let go in the sea, the short
  run of tests/test_actuation_scenarios.py), within 10 %.

Durations: the decay runs the scenario's own 40 s (release at 4.6 s; the first overshoot
needs one period, ~3.7 s model; J4 over ten periods); the sea its 120 s (the issue's table:
J2 and J4 are standard deviations of one JONSWAP realisation, a shorter one is a few wave
groups); the force concept 4 s (its held offset settles within ~1 s, Ki 6.9 1/s).

Every run is the hull package as it ships (rigs/hull [defaults]: the mooring drive's
feed-forward on) with the chain's keys. Beside each chain's decay: the drive's part. The
mechanism (studies/inwater_mechanism.py): SurgeForce infers the springs' force from the
measured surge and the drive's position, so any lag between the hull and the spring's far
end damps the hull by ~2 k_spring tau; the sensing chain's tau is the filter's, the drive's
own lag (Kv 70 1/s, ~13 ms) is every chain's. The rows ``drive feed-forward off`` run the same
decay without SurgeForce's drive feed-forward (rthmt.drive_feedforward = false, the thesis'
PLC) to show that part.
"""
from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np

from studies._common import fmt, table

DECAY = ("rthmt_decay_in_water", ["rthmt.decay_release_m=0.12"])
SEA = ("rthmt_in_water", [])
CHAINS = {  # name: the --set that selects it
    "thesis filter": ['tracking.sensor="tracking"', 'tracking.chain="filter"'],
    "fusion": ['tracking.sensor="tracking"', 'tracking.chain="fusion"'],
    "encoder": ['tracking.sensor="encoder"'],
}
NO_FEEDFORWARD = ["rthmt.drive_feedforward=false"]
# the targets (issue 32, "Targets")
DAMPING_REL = 0.10
DECAY_J4_PCT = 5.0
SEA_J2_PCT = 15.0
SEA_J4_PCT = 5.0
DESIGN_FORCE_REL = 0.10
HELD_OFFSET_REL = 0.10
# the force concept's short run (tests/test_actuation_scenarios.py SHORT, COMMON, AFTER_S)
FORCE_RUN = ["rig.actuation=\"force\"", "reference.enabled=false", "rthmt.rampstep_cycles=200",
             "duration_s=4.0", "water.waves_start_s=0.6", "water.ramp_s=1.0",
             "rthmt.decay_release_m=0.05", "rthmt.decay_pull_s=1.0"]
FORCE_AFTER_S = 1.0
HELD_LIMITS = {"the forcer's rail friction off": ["rig.drive_wagon_friction_n=0.0"],
               "Ki 20 1/s (the dry rig's)": ["actuation.force_ki_per_s=20.0"]}
SMOOTH_CYCLES = 50  # 50 ms: below the load link's 46 Hz ringing


def _run(name: str, sets: list, folder: Path | None = None) -> tuple[dict, Path | None]:
    import json
    import tempfile

    from rthmt_mj.run import run_file
    from rthmt_mj.shipped import SCENARIOS_DIR

    if folder is not None:
        path, summary = run_file(SCENARIOS_DIR / f"{name}.toml", sets, out_dir=folder,
                                 report=False)
        return json.loads(json.dumps(summary)), Path(path)
    with tempfile.TemporaryDirectory() as tmp:
        _, summary = run_file(SCENARIOS_DIR / f"{name}.toml", sets, out_dir=tmp, report=False)
    return json.loads(json.dumps(summary)), None


def twin_mooring_force_peak(s, folder: Path) -> float:
    """The FEM's force on the hull, from its first exchange, its peak at model scale
    (studies/design_vs_twin.py twin_values' ``mooring force peak``)."""
    from rthmt_mj.record.timeseries import read_timeseries
    from rthmt_mj.scaling import for_scenario
    from studies.design_vs_twin import _peak_force

    f = read_timeseries(folder).column("fem_force_full_n").to_numpy()
    return float(for_scenario(s).force_to_model(_peak_force(f)))


def design_mooring_force_peak(s) -> float:
    from studies.design_vs_twin import design_values

    return float(design_values(s)[""]["mooring force peak"])


def held_offset_shortfall(sets=()) -> dict:
    """The force concept on the hull: the mean force it applies against the FEM's over the
    held offset, after FORCE_AFTER_S, both smoothed over SMOOTH_CYCLES."""
    from rthmt_mj.loop.hybrid import CHANNELS, HybridRun
    from rthmt_mj.scenario import load_scenario
    from rthmt_mj.shipped import SCENARIOS_DIR

    s = load_scenario(SCENARIOS_DIR / "rthmt_in_water.toml", [*FORCE_RUN, *sets])
    result = HybridRun(s).run()
    rows = np.array(result.rows, dtype=float)
    c = {k: rows[:, j] for j, k in enumerate(CHANNELS)}
    w = c["t_s"] > FORCE_AFTER_S
    box = np.ones(SMOOTH_CYCLES) / SMOOTH_CYCLES
    cmd = np.convolve(c["force_command_n"][w], box, mode="valid")
    got = np.convolve(c["force_achieved_n"][w], box, mode="valid")
    return {"outcome": result.outcome, "command_mean_n": float(cmd.mean()),
            "applied_mean_n": float(got.mean()),
            "shortfall": float(abs(got.mean() - cmd.mean()) / abs(cmd.mean()))}


def _row(what: str, chain: str, value, target: str, ok) -> dict:
    return {"quantity": what, "chain": chain, "value": value, "target": target,
            "pass": None if ok is None else bool(ok)}


def _chain(chain: str, out_dir: Path) -> dict:
    """One chain's decays (drive feed-forward as shipped and off) and its sea run, with the
    design check's and the twin's mooring force peaks."""
    from rthmt_mj.scenario import load_scenario
    from rthmt_mj.shipped import SCENARIOS_DIR

    sets = CHAINS[chain]
    d = {}
    m = _run(DECAY[0], DECAY[1] + sets)[0]["metrics"]
    d["decay"] = {k: m.get(k) for k in ("damping_ratio", "reference_damping_ratio",
                                         "J2_pct", "J4_pct")}
    m = _run(DECAY[0], DECAY[1] + sets + NO_FEEDFORWARD)[0]["metrics"]
    d["decay_no_feedforward"] = {k: m.get(k) for k in ("damping_ratio",
                                                       "reference_damping_ratio", "J4_pct")}
    folder = out_dir / f"sea_{chain.replace(' ', '_')}"
    summary, path = _run(SEA[0], SEA[1] + sets, folder)
    s = load_scenario(SCENARIOS_DIR / f"{SEA[0]}.toml", SEA[1] + sets)
    d["sea"] = {"outcome": summary["outcome"],
                **{k: summary["metrics"].get(k) for k in ("J1_ms", "J2_pct", "J4_pct")},
                "twin_mooring_force_peak_n": twin_mooring_force_peak(s, path),
                "design_mooring_force_peak_n": design_mooring_force_peak(s)}
    d["sea"]["pitch_fit"] = pitch_fit(s, path)
    shutil.rmtree(path)  # keep the result folder small: the numbers are above
    return d


PITCH_FIT_FROM_S = 15.0  # after the sea's ramp (waves from 2 s, ramp 10 s) [choice]


def pitch_fit(s, folder: Path) -> dict:
    """The sea's force error (the springs' force on the hull, force_achieved_n, minus the FEM's,
    force_command_n) fitted as e0 + c theta on the hull's pitch after PITCH_FIT_FROM_S: the
    springs hook on the deck edge above the pitch axis, so a pitch theta moves each hook by
    h theta that SurgeForce (which infers the spring lengths from the surge alone) does not
    see, a force 2 k_spring h theta. Returns c, the hook height it implies (-c / 2 k), and the
    window's J2 with and without the fitted term."""
    from rthmt_mj.record.timeseries import read_timeseries

    tab = read_timeseries(folder)
    t = tab.column("t_s").to_numpy()
    w = t > PITCH_FIT_FROM_S
    desired = tab.column("force_command_n").to_numpy()[w]
    err = tab.column("force_achieved_n").to_numpy()[w] - desired
    theta = tab.column("pitch_rad").to_numpy()[w]
    a = np.column_stack([np.ones_like(theta), theta])
    coef, *_ = np.linalg.lstsq(a, err, rcond=None)
    left = err - a @ coef
    k = s.rig.spring_stiffness_n_per_m
    return {"n_per_rad": float(coef[1]), "hook_height_m": float(-coef[1] / (2 * k)),
            "J2_window_pct": 100 * float(err.std() / desired.std()),
            "J2_without_pitch_pct": 100 * float(left.std() / desired.std())}


def run(out_dir: Path) -> dict:
    from concurrent.futures import ProcessPoolExecutor

    from rthmt_mj.scenario import load_scenario
    from rthmt_mj.shipped import SCENARIOS_DIR

    rows = []
    # the chains' runs and the force concept's, three processes at a time (each its own
    # runs; the numbers do not depend on the order)
    with ProcessPoolExecutor(max_workers=3) as pool:
        jobs = {chain: pool.submit(_chain, chain, out_dir) for chain in CHAINS}
        held_jobs = {"as shipped": pool.submit(held_offset_shortfall, ())}
        held_jobs.update({name: pool.submit(held_offset_shortfall, tuple(sets))
                          for name, sets in HELD_LIMITS.items()})
        chains = {chain: job.result() for chain, job in jobs.items()}
        helds = {name: job.result() for name, job in held_jobs.items()}
    for chain, d in chains.items():
        dec, ff = d["decay"], d["decay_no_feedforward"]
        rel = dec["damping_ratio"] / dec["reference_damping_ratio"] - 1.0
        rows.append(_row("decay: damping ratio loop / reference - 1", chain, 100 * rel,
                         f"within {100 * DAMPING_REL:.0f} %", abs(rel) <= DAMPING_REL))
        rows.append(_row("decay: J4 %", chain, dec["J4_pct"], f"<= {DECAY_J4_PCT:g} %",
                         dec["J4_pct"] <= DECAY_J4_PCT))
        rel_ff = ff["damping_ratio"] / ff["reference_damping_ratio"] - 1.0
        rows.append(_row("decay, drive feed-forward off: damping ratio loop / reference - 1",
                         chain, 100 * rel_ff, f"within {100 * DAMPING_REL:.0f} %",
                         abs(rel_ff) <= DAMPING_REL))
        rows.append(_row("decay, drive feed-forward off: J4 %", chain, ff["J4_pct"],
                         f"<= {DECAY_J4_PCT:g} %", ff["J4_pct"] <= DECAY_J4_PCT))
    for chain, d in chains.items():
        sea = d["sea"]
        rows.append(_row("rthmt_in_water: J2 %", chain, sea["J2_pct"], f"<= {SEA_J2_PCT:g} %",
                         sea["J2_pct"] <= SEA_J2_PCT))
        rows.append(_row("rthmt_in_water: J4 %", chain, sea["J4_pct"], f"<= {SEA_J4_PCT:g} %",
                         sea["J4_pct"] <= SEA_J4_PCT))
    for chain, d in chains.items():
        sea = d["sea"]
        rel = sea["design_mooring_force_peak_n"] / sea["twin_mooring_force_peak_n"] - 1.0
        rows.append(_row("design check's mooring force peak / twin's - 1", chain, 100 * rel,
                         f"within {100 * DESIGN_FORCE_REL:.0f} %", abs(rel) <= DESIGN_FORCE_REL))
    # what stops it (not targets): the forcer's rail friction removed, and the dry rig's
    # force-loop integral (Ki 20 1/s, which rings at the hull's load-link resonance)
    held = helds.pop("as shipped")
    limits = helds
    s = load_scenario(SCENARIOS_DIR / "rthmt_in_water.toml", FORCE_RUN)
    default_chain = "encoder" if s.tracking.sensor == "encoder" else s.tracking.chain
    rows.append(_row("force concept on the hull: held offset applied short", default_chain,
                     100 * held["shortfall"], f"within {100 * HELD_OFFSET_REL:.0f} %",
                     held["shortfall"] <= HELD_OFFSET_REL))
    met = {c: sum(1 for r in rows if r["chain"] == c and r["pass"]) for c in CHAINS}
    values = {"chains": chains, "held_offset": held, "held_offset_limits": limits,
              "rows": rows, "targets_met": met,
              "default_chain": s.tracking.chain}
    render = {
        "targets": table(["quantity", "chain", "value", "target", "pass"],
                         [[r["quantity"], r["chain"], fmt(r["value"], 1), r["target"],
                           "pass" if r["pass"] else "FAIL"] for r in rows]),
        "decay": table(["chain", "damping ratio loop", "reference", "feed-forward off",
                        "J4 %", "J4 % feed-forward off"],
                       [[c, fmt(d["decay"]["damping_ratio"], 4),
                         fmt(d["decay"]["reference_damping_ratio"], 4),
                         fmt(d["decay_no_feedforward"]["damping_ratio"], 4),
                         fmt(d["decay"]["J4_pct"], 1), fmt(d["decay_no_feedforward"]["J4_pct"], 1)]
                        for c, d in chains.items()]),
        "sea": table(["chain", "outcome", "J1 ms", "J2 %", "J4 %",
                      "mooring force peak: design N", "twin N"],
                     [[c, d["sea"]["outcome"], fmt(d["sea"]["J1_ms"], 1),
                       fmt(d["sea"]["J2_pct"], 1), fmt(d["sea"]["J4_pct"], 1),
                       fmt(d["sea"]["design_mooring_force_peak_n"], 2),
                       fmt(d["sea"]["twin_mooring_force_peak_n"], 2)]
                      for c, d in chains.items()]),
        "pitch": table(["chain", "J2 % after the ramp", "force error per pitch N/rad",
                        "hook height it implies m", "J2 % without it"],
                       [[c, fmt(d["sea"]["pitch_fit"]["J2_window_pct"], 1),
                         fmt(d["sea"]["pitch_fit"]["n_per_rad"], 1),
                         fmt(d["sea"]["pitch_fit"]["hook_height_m"], 3),
                         fmt(d["sea"]["pitch_fit"]["J2_without_pitch_pct"], 1)]
                        for c, d in chains.items()]),
        "held_offset": table(["force concept on the hull", "FEM's mean force N", "applied N",
                              "short %", "outcome"],
                             [[name, fmt(h["command_mean_n"], 2), fmt(h["applied_mean_n"], 2),
                               fmt(100 * h["shortfall"], 0), h["outcome"]]
                              for name, h in {"as shipped": held, **limits}.items()]),
        "met": ", ".join(f"{c} {n} of {sum(1 for r in rows if r['chain'] == c)}"
                         for c, n in met.items()),
    }
    assert all(math.isfinite(r["value"]) for r in rows), rows
    return {"values": values, "render": render}
