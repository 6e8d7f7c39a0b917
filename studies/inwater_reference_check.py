"""Issue 32, item 4: the in-water numerical reference checked before the loop is judged
against it.

The reference (rthmt_mj/loop/reference.py: the hull of rigs/hull alone in its basin, MuJoCo,
coupled to the FEM, no rig) is released from the RTHMT decay's offset (0.12 m model scale,
as the issue's table) and its period and damping ratio are measured the way the loop's are
(procedures/criteria.py: damping_ratio, the first overshoot). Against it, an estimate that
shares no code with the simulation but the inputs (the MJCF's geometry and mass, the
DNV-RP-C205 coefficients of water/params.py, the MoorDyn deck):

- mass: the hull's 406 kg plus the surge added mass rho sum(Ca V_submerged) of its members,
  by hand from the MJCF geometry (columns Ca 1.0 on the submerged volume; the two pontoons
  that run along y, broadside to the flow, Ca 0.6; those along x none);
- hydrostatics: surge has no hydrostatic restoring; the mooring's stiffness and damping come
  from MoorDyn (an independent code, OSU's), its dynamic stiffness K(i w) = k_real + i k_imag
  of the coupled points moved along x at the decay's mean amplitude and the estimated period
  (rthmt_mj/fem/moordyn_ref.py); MoorPy's quasi-static secant stiffness over the same
  amplitude beside it;
- damping: the lines' k_imag / (2 k_real) (drag and seabed friction, as MoorDyn computes
  them), and the hull's quadratic Morison drag 0.5 rho Cd A |u| u of the members linearised
  by equal energy over a cycle, b = (8 / 3 pi) 0.5 rho sum(Cd A) w X. The water model is
  Morison's: no radiation damping (at the surge period the waves the hull makes are 10 times
  its length: radiation damping is small on a real hull too, and the twin has none);
- the mean amplitude X of the first half cycle (release to the first overshoot), by
  iteration on zeta.

Left out (their size in the result's ``neglected``): the pitch that the force at the deck
hooks (0.30 m above the water line) excites, and the lines' nonlinearity beyond the
first harmonic.

    python -m studies.inwater_reference_check [--duration 100] [--out FILE.json]
"""
from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

CASE = "rthmt_decay_in_water.toml"
RELEASE_M = 0.12  # model scale, the table
CA_COLUMN, CA_PONTOON_BROADSIDE = 1.0, 0.6  # DNV-RP-C205 (water/params.py's sources)
CD_COLUMN, CD_PONTOON = 1.0, 2.0
# MoorDyn's coupling step (full scale) at the ~200 s surge period: 1/1000 of the period; its
# own step is the deck's dtM (moordyn_ref.py measured the force 3 % off with 0.5 s steps at
# T = 100 s, so the step is kept well below that)
MOORDYN_COUPLING_DT_FULL_S = 0.2


def scenario(sets=()):
    from rthmt_mj.scenario import load_scenario
    from rthmt_mj.shipped import SCENARIOS_DIR

    return load_scenario(SCENARIOS_DIR / CASE, [f"rthmt.decay_release_m={RELEASE_M}",
                                                *sets])


def reference_decay(s, duration_s: float, release_m: float = RELEASE_M):
    """(t, surge) of the numerical reference released from ``release_m`` at rest, level."""
    from rthmt_mj.loop.hybrid import fem_system
    from rthmt_mj.loop.reference import FloatingHull, simulate
    from rthmt_mj.scaling import for_scenario

    scales = for_scenario(s)
    floater = FloatingHull(s, scales, release_m, 0.0, 0.0, 0.0)
    n = int(round(duration_s / s.cycle_s))
    x = simulate(fem_system(s), floater, release_m, np.zeros(n), s.cycle_s,
                 s.reference.fem_step_s, scales)
    return s.cycle_s * np.arange(1, n + 1), x


def measured(t, x, rest_m: float = 0.0) -> dict:
    """Period (mean of the first crossings' spacing, two per period) and the first-overshoot
    damping ratio, as criteria.damping_ratio measures the loop."""
    from rthmt_mj.procedures.criteria import damping_ratio

    d = x - rest_m
    i = np.flatnonzero(np.sign(d[1:]) != np.sign(d[:-1]))
    # the crossing instants by linear interpolation
    tc = t[i] - d[i] * (t[i + 1] - t[i]) / (d[i + 1] - d[i])
    period = float(2 * np.mean(np.diff(tc[:5]))) if len(tc) >= 3 else math.nan
    return {"period_s": period, "damping_ratio": damping_ratio(t, x, rest_m),
            "crossings_s": [float(v) for v in tc[:6]]}


def hull_by_hand(s) -> dict:
    """Mass, surge added mass and the quadratic drag constant sum(0.5 rho Cd A) of the hull,
    from the MJCF's geoms (model scale); no code of rthmt_mj.water."""
    import mujoco

    from rthmt_mj.rig.package import load_package

    model = mujoco.MjModel.from_xml_path(str(load_package(s.rig.package).model))
    body = model.body("hull").id
    rho = s.water.density_kg_per_m3
    added, drag = 0.0, 0.0
    for g in range(model.ngeom):
        if model.geom_bodyid[g] != body:
            continue
        name = model.geom(g).name
        pos, size = model.geom_pos[g], model.geom_size[g]
        if name.startswith("column_"):
            r, half = size[0], size[1]
            wet = min(max(-(pos[2] - half), 0.0), 2 * half)  # below z = 0
            added += rho * CA_COLUMN * math.pi * r * r * wet
            drag += 0.5 * rho * CD_COLUMN * 2 * r * wet
        elif name.startswith("pontoon_") and size[1] > size[0]:  # along y: broadside
            hx, hy, hz = size
            added += rho * CA_PONTOON_BROADSIDE * 8 * hx * hy * hz
            drag += 0.5 * rho * CD_PONTOON * 2 * hy * 2 * hz
    return {"mass_kg": float(model.body_mass[body]), "added_mass_kg": added,
            "quadratic_drag_n_s2_per_m2": drag}


def moorpy_secant_n_per_m(deck: Path, amplitude_full_m: float) -> float:
    """MoorPy's quasi-static surge stiffness (full scale), the secant over +-amplitude."""
    import moorpy as mp

    def fx(dx):
        ms = mp.System(file=str(deck))
        for p in ms.pointList:
            if p.type == -1:
                p.setPosition(np.array(p.r) + [dx, 0.0, 0.0])
        ms.initialize()
        ms.solveEquilibrium(tol=0.001, maxIter=2000)
        return sum(p.getForces()[0] for p in ms.pointList if p.type == -1)

    return (fx(-amplitude_full_m) - fx(amplitude_full_m)) / (2 * amplitude_full_m)


def estimate(s, release_m: float = RELEASE_M, iterations: int = 2) -> dict:
    """The independent estimate (module docstring): period and damping ratio of the first
    half cycle from ``release_m``."""
    from rthmt_mj.fem.moordyn_ref import stiffness
    from rthmt_mj.fem.system import MooringSystem
    from rthmt_mj.loop.hybrid import deck_path
    from rthmt_mj.scaling import for_scenario

    sc = for_scenario(s)
    deck = Path(deck_path(s))
    hull = hull_by_hand(s)
    mass = hull["mass_kg"] + hull["added_mass_kg"]
    x0 = MooringSystem.from_moordyn(str(deck)).coupled_x0.tolist()
    zeta, amp = 0.0, release_m
    k_qs = sc.stiffness_to_model(moorpy_secant_n_per_m(deck, sc.length_to_full(release_m)))
    k_model = k_qs
    for _ in range(iterations):
        omega = math.sqrt(k_model / mass)
        period_full = sc.time_to_full(2 * math.pi / omega)
        md = stiffness({"deck": str(deck), "x0": x0, "axis": "x",
                        "amplitude_m": sc.length_to_full(amp), "periods_s": [period_full],
                        "ramp_periods": 3, "settle_periods": 1, "measure_periods": 3,
                        "dt_s": MOORDYN_COUPLING_DT_FULL_S})
        kr, ki = md["k_real_N_per_m"][0], md["k_imag_N_per_m"][0]
        k_model = sc.stiffness_to_model(kr)
        omega = math.sqrt(k_model / mass)
        zeta_lines = ki / (2 * kr)
        b_hull = 8 / (3 * math.pi) * hull["quadratic_drag_n_s2_per_m2"] * omega * amp
        zeta_hull = b_hull / (2 * mass * omega)
        zeta = zeta_lines + zeta_hull
        overshoot = release_m * math.exp(-math.pi * zeta / math.sqrt(1 - zeta * zeta))
        amp = 0.5 * (release_m + overshoot)
    return {"mass_kg": hull["mass_kg"], "added_mass_kg": hull["added_mass_kg"],
            "moorpy_secant_k_model_n_per_m": k_qs,
            "moordyn_k_real_model_n_per_m": k_model,
            "moordyn_k_imag_full_n_per_m": ki, "moordyn_k_real_full_n_per_m": kr,
            "mean_amplitude_model_m": amp, "period_s": 2 * math.pi / omega,
            "damping_ratio": zeta, "damping_ratio_lines": zeta_lines,
            "damping_ratio_hull_drag": zeta_hull,
            "quadratic_drag_n_s2_per_m2": hull["quadratic_drag_n_s2_per_m2"]}


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=100.0)
    ap.add_argument("--out", default=None)
    args = ap.parse_args(argv)
    s = scenario()
    t, x = reference_decay(s, args.duration)
    ref = measured(t, x)
    est = estimate(s)
    out = {"reference": ref, "estimate": est,
           "period_error_pct": 100 * (ref["period_s"] / est["period_s"] - 1),
           "damping_error_pct": 100 * (ref["damping_ratio"] / est["damping_ratio"] - 1)}
    text = json.dumps(out, indent=1)
    if args.out:
        Path(args.out).write_text(text)
    print(text)


if __name__ == "__main__":
    main()
