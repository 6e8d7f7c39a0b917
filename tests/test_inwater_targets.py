"""Issue 32's targets in water, held from the study inwater_targets (studies/inwater_targets.py:
its committed result when it matches today's code and inputs, else the study run now, slow).
The bounds are the issue's ("Targets"), typed here, not the study's: a target met is a plain
assertion on the measured value; a target not met is a strict xfail with the limit that stops
it (docs/explanation/in-water.md), so that it fails the day the target is met."""
from __future__ import annotations

import functools

import pytest

# the targets: (row quantity prefix, bound, kind)
DAMPING = 10.0  # % of the numerical reference's damping ratio
DECAY_J4 = 5.0  # %
SEA_J2_PCT = 15.0  # %
SEA_J4 = 5.0  # %
DESIGN_FORCE = 10.0  # % of the twin's mooring force peak
HELD_OFFSET = 10.0  # % of the FEM's mean force

BOUNDS = {
    "decay: damping ratio loop / reference - 1": ("abs", DAMPING),
    "decay: J4 %": ("max", DECAY_J4),
    "rthmt_in_water: J2 %": ("max", SEA_J2_PCT),
    "rthmt_in_water: J4 %": ("max", SEA_J4),
    "design check's mooring force peak / twin's - 1": ("abs", DESIGN_FORCE),
    "force concept on the hull: held offset applied short": ("max", HELD_OFFSET),
}

# the targets not met, each with what stops it (docs/explanation/in-water.md)
FILTER_DELAY = ("the thesis' filter's 58 ms: SurgeForce infers the springs' force from the "
                "late surge, a damper of 2 k_spring tau (studies/inwater_mechanism.py); the "
                "hull ships the fused chain")
SEA_J2 = ("the springs hook 0.30 m above the hull's pitch axis, SurgeForce takes the surge "
          "for their position (2 k_spring h theta, the encoder's whole excess); on the tracked "
          "chains a second part, not found (docs/explanation/in-water.md)")
NOT_MET = {
    ("decay: damping ratio loop / reference - 1", "thesis filter"): FILTER_DELAY,
    ("decay: J4 %", "thesis filter"): FILTER_DELAY,
    ("rthmt_in_water: J4 %", "thesis filter"): FILTER_DELAY,
    ("design check's mooring force peak / twin's - 1", "thesis filter"):
        "the twin's peak under the thesis filter is far above the design's, whose sensing "
        "model (design/sensing.py: the filter's ripple) does not give it; not found here",
    ("rthmt_in_water: J2 %", "thesis filter"): SEA_J2,
    ("rthmt_in_water: J2 %", "fusion"): SEA_J2,
    ("rthmt_in_water: J2 %", "encoder"): SEA_J2,
    ("force concept on the hull: held offset applied short", "fusion"):
        "the forcer's rail friction (rig.drive_wagon_friction_n) against the held offset's "
        "mean force; without it the concept applies it within 10 % (the study's limits)",
}


@functools.lru_cache(maxsize=None)
def _result() -> dict:
    from rthmt_mj.study import find, load_result, run_study, stale_reasons
    from tests.fem_helpers import ROOT

    study = find("inwater_targets")
    result = load_result(study.name, ROOT)
    if result is None or stale_reasons(study, result, ROOT):
        import tempfile
        from pathlib import Path

        with tempfile.TemporaryDirectory() as tmp:
            result = run_study(study, ROOT, Path(tmp))
    return result["values"]


def _met(quantity: str, value: float) -> bool:
    kind, bound = BOUNDS[quantity]
    return (abs(value) if kind == "abs" else value) <= bound


CASES = [(q, c) for q in BOUNDS for c in ("thesis filter", "fusion", "encoder")
         if not q.startswith("force concept")] + [
    ("force concept on the hull: held offset applied short", "fusion")]


@pytest.mark.parametrize("quantity, chain", CASES)
def test_target(quantity, chain):
    rows = {(r["quantity"], r["chain"]): r for r in _result()["rows"]}
    value = rows[(quantity, chain)]["value"]
    if (quantity, chain) in NOT_MET:
        assert not _met(quantity, value), value
        pytest.xfail(f"{value:.1f} against {BOUNDS[quantity][1]:g} %: "
                     f"{NOT_MET[(quantity, chain)]}")
    assert _met(quantity, value), value


def test_the_hull_ships_the_chain_that_meets_more_targets():
    """rigs/hull's tracking.chain default is the in-water chain (the tracker through the
    thesis' filter, or fused with the IMU) that meets more of the targets."""
    from rthmt_mj.scenario import load_scenario
    from rthmt_mj.shipped import SCENARIOS_DIR

    values = _result()
    met = {c: sum(1 for r in values["rows"] if r["chain"] == c and r["quantity"] in BOUNDS
                  and _met(r["quantity"], r["value"])) for c in ("thesis filter", "fusion")}
    chosen = load_scenario(SCENARIOS_DIR / "rthmt_in_water.toml").tracking.chain
    assert {"filter": "thesis filter", "fusion": "fusion"}[chosen] == max(met, key=met.get)
    assert met["fusion"] != met["thesis filter"]


def test_without_the_drive_feed_forward_the_undelayed_chains_damp_the_decay_too_much():
    """The mechanism (studies/inwater_mechanism.py): the mooring drive's own lag makes the
    springs a damper as a late surge does, so without the feed-forward neither the fusion nor
    the encoder keeps the decay's damping within the target, and with it both do. (On the
    thesis filter's late surge the feed-forward leads the drive off that surge and damps
    more, the study's rows: it takes the drive's lag, not the sensor's.)"""
    rows = {(r["quantity"], r["chain"]): r["value"] for r in _result()["rows"]}
    for chain in ("fusion", "encoder"):
        off = rows[("decay, drive feed-forward off: damping ratio loop / reference - 1", chain)]
        on = rows[("decay: damping ratio loop / reference - 1", chain)]
        assert off > DAMPING >= abs(on), (chain, off, on)


def test_the_held_offsets_limit_is_the_forcers_friction():
    """What stops the force concept's held offset (issue 32: "show the physical limit"): the
    same short run with the forcer's rail friction off applies the FEM's mean force within
    the target; as shipped it does not."""
    values = _result()
    off = values["held_offset_limits"]["the forcer's rail friction off"]["shortfall"]
    assert 100 * off <= HELD_OFFSET < 100 * values["held_offset"]["shortfall"]


# the fit's other terms (heave, surge velocity) moved the pitch coefficient by 0.1 % on an
# encoder sea run; 10 % leaves room for the chain's noise and fails a fit on anything else
HOOK_HEIGHT_REL = 0.10


def test_the_seas_force_error_is_the_hooks_above_the_pitch_axis():
    """What stops the sea's J2 (issue 32: "show the physical limit"): the force error's pitch
    coefficient gives back the hooks' height above the pitch axis in the hull's MJCF (the
    springs' sites; not the study's number), and without that one term J2 is within the
    target, on the encoder (no sensing content). On the tracked chains a second part
    dominates (docs/explanation/in-water.md), so the fit is held on the encoder alone."""
    import mujoco

    from rthmt_mj.rig.package import load_package, shipped

    pkg = load_package(shipped("hull"))
    model = mujoco.MjModel.from_xml_path(str(pkg.model))
    hooks = [model.site_pos[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, n)][2]
             for n in ("hull_hook_left", "hull_hook_right")]
    assert hooks[0] == hooks[1] > 0
    for chain in ("encoder",):
        fit = _result()["chains"][chain]["sea"]["pitch_fit"]
        assert fit["hook_height_m"] == pytest.approx(hooks[0], rel=HOOK_HEIGHT_REL), chain
        assert fit["J2_window_pct"] > SEA_J2_PCT >= fit["J2_without_pitch_pct"], (chain, fit)
