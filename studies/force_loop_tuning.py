"""The force concept's loop gains for a rig package, by the rule of docs/explanation/actuation.md, from the
linear model of the loop (rthmt_mj/design/force_loop.py):

    python -m studies.force_loop_tuning [--hull] [--margin-db 6] [--set KEY=VALUE ...]

The scenario is scenarios/disturbance_rejection.toml with rig.actuation = "force" and the
--set keys (--hull: the hull in water as studies/actuation_comparison.py holds it). It
prints the plant the model reads from the scenario's keys, the link resonance, the critical
Ki (Kp 0) with the floater held by the qualification grip and free on its springs, and the
rule's Ki: the held floater's critical Ki less ``--margin-db`` of gain margin, at most the
dry rig's calibrated 20 1/s (rthmt_mj/rig/actuation.py); with the margins the scenario's
own gains leave. A lab writes the result into its package's rig.toml ([defaults.actuation]
force_ki_per_s, as rigs/hull does).
"""
from __future__ import annotations

import argparse
import math

from studies import ROOT, hull_overrides

DRY_CALIBRATED_KI_PER_S = 20.0  # rthmt_mj/rig/actuation.py: the dry rig's load tracking test
RULE_MARGIN_DB = 6.0  # the rule's gain margin at the link's resonance [choice]


def main(argv=None) -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--hull", action="store_true", help="the hull in water, held as in "
                                                        "studies/actuation_comparison.py")
    ap.add_argument("--margin-db", type=float, default=RULE_MARGIN_DB)
    ap.add_argument("--set", dest="sets", action="append", default=[])
    a = ap.parse_args(argv)
    HULL = hull_overrides()

    from rthmt_mj.design import force_loop as fl
    from rthmt_mj.scenario import load_scenario

    sets = ['rig.actuation="force"'] + (HULL if a.hull else []) + a.sets
    s = load_scenario(ROOT / "rthmt_mj" / "scenarios" / "disturbance_rejection.toml", sets)
    held, free = fl.plant_of(s), fl.plant_of(s, held=False)
    print(f"plant (held): {held}")
    f_link = math.sqrt(held.link_stiffness_n_per_m / held.forcer_mass_kg) / (2 * math.pi)
    zeta = held.link_damping_n_s_per_m / (2 * math.sqrt(held.link_stiffness_n_per_m
                                                        * held.forcer_mass_kg))
    print(f"link resonance (forcer on the link, floater fixed): {f_link:.1f} Hz, "
          f"link damping {100 * zeta:.1f} % of critical")
    kp, ki = s.actuation.force_kp, s.actuation.force_ki_per_s
    for name, p in (("held by the grip", held), ("free on its springs", free)):
        crit = fl.critical_ki(p, kp)
        z, f = fl.least_damped(p, kp, ki)
        print(f"{name}: critical Ki {crit:.2f} 1/s (Kp {kp:g}); at the scenario's Ki {ki:g}: "
              f"ringing mode {f:.1f} Hz |z| {z:.5f}, gain margin "
              f"{fl.gain_margin_db(p, kp, ki):+.2f} dB")
    tuned = fl.tuned_gains(held, a.margin_db, kp, DRY_CALIBRATED_KI_PER_S)
    print(f"rule ({a.margin_db:g} dB on the held floater, at most {DRY_CALIBRATED_KI_PER_S:g}): "
          f"force_kp = {kp:g}, force_ki_per_s = {tuned:.2f} (free-floater margin "
          f"{fl.gain_margin_db(free, kp, tuned):+.2f} dB)")


if __name__ == "__main__":
    main()
