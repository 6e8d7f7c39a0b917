"""The FEM's speed against MoorDyn at equal accuracy (issue 33), on the shipped 16-line deck
at 70 elements a line, at the hybrid loop's FEM sub-step (21.9 ms full scale), under the
bench's prescribed surge (5 m, 20 s, ramped over one period, 30 s simulated): what
``rthmt fem bench asgard_b_16line --elements-per-line 70 --vs-moordyn --duration 30`` prints.

A benchmark on a shared machine: both codes run in the same study, minutes apart; the ratio
on each side's CPU time is the one the load does not inflate (the wall ratio and the 1-minute
load are shown beside it)."""
from __future__ import annotations

from pathlib import Path

from studies._common import fmt, table

DECK = "rthmt_mj/scenarios/decks/asgard_b_16line.txt"
ELEMENTS_PER_LINE = 70
DURATION_S, AMPLITUDE_M, PERIOD_S = 30.0, 5.0, 20.0
MOORDYN_DTM_S = (0.001, 0.002, 0.003, 0.0035, 0.004)
RATIO_TARGET = 10.0  # issue 33: >= 10x MoorDyn at equal accuracy


def run(out_dir: Path) -> dict:
    from threadpoolctl import threadpool_limits

    from rthmt_mj.cli.fem import loop_fem_step_full_s
    from rthmt_mj.fem import analysis, versus_moordyn
    from studies import ROOT

    deck = str(ROOT / DECK)
    dt = loop_fem_step_full_s()
    load0 = versus_moordyn.load_1min()
    mesh = {"elements_per_line": ELEMENTS_PER_LINE}
    with threadpool_limits(limits=1, user_api="blas"):  # one thread, as in the loop
        ours = analysis.bench(deck, DURATION_S, dt, AMPLITUDE_M, PERIOD_S, **mesh)
    runs, _ = versus_moordyn.moordyn_runs(deck, DURATION_S, dt, AMPLITUDE_M, PERIOD_S,
                                          list(MOORDYN_DTM_S), ours, **mesh)
    cmp = versus_moordyn.compare(ours, runs)
    load1 = versus_moordyn.load_1min()
    ver = versus_moordyn.versions()

    def pct(x):
        return "-" if x is None else f"{100 * x:.2f} %"

    rows = [[f"rthmt_mj FEM, {dt * 1e3:.1f} ms step", fmt(ours["real_time_factor"], 1),
             fmt(ours["real_time_factor_cpu"], 1), fmt(ours["step_p50_ms"] * 1e3, 0),
             pct(cmp.get("fem_peak_deviation_vs_reference"))]]
    for r in runs:
        name = f"MoorDyn dtM {r['dtM_s'] * 1e3:g} ms"
        if r.get("stable"):
            if r["dtM_s"] == cmp.get("reference_dtM_s"):
                name += " (the reference)"
            elif r["dtM_s"] == cmp.get("equal_accuracy_dtM_s"):
                name += " (largest as accurate as the target)"
            rows.append([name, fmt(r["real_time_factor"], 2), fmt(r["real_time_factor_cpu"], 2),
                         fmt(r["step_p50_ms"] * 1e3, 0), pct(r["peak_deviation_vs_reference"])])
        else:
            rows.append([name, "diverges" if r.get("stable") is False else "timed out",
                         "", "", ""])
    within = cmp.get("fem_within_target")
    ratio_cpu = cmp.get("ratio_at_equal_accuracy_cpu")
    summary = (
        f"rthmt_mj {ver['rthmt_mj']} against MoorDyn {ver['moordyn']}, {ours['lines']} lines, "
        f"{ours['elements']} elements. Accuracy: each line's peak fairlead tension "
        f"{pct(cmp.get('fem_peak_deviation_vs_reference'))} from MoorDyn at dtM "
        f"{fmt(cmp.get('reference_dtM_s', 0) * 1e3, 0)} ms (target 0.5 %: "
        f"{'met' if within else 'not met'}; MoorDyn's own next step "
        f"{pct(cmp.get('reference_convergence', {}).get('peak_deviation'))} from it). "
        f"Speed at equal accuracy (MoorDyn at dtM "
        f"{fmt(cmp.get('equal_accuracy_dtM_s', 0) * 1e3, 1)} ms): "
        f"**{fmt(ratio_cpu, 1)}x on CPU time** (target {RATIO_TARGET:g}x: "
        f"{'met' if ratio_cpu and ratio_cpu >= RATIO_TARGET else 'not met'}), "
        f"{fmt(cmp.get('ratio_at_equal_accuracy_wall'), 1)}x on the wall, 1-minute load "
        f"{fmt(load0, 1)} -> {fmt(load1, 1)} (two cores shared).\n")
    render = {
        "speed_table": table(["", "real-time factor, wall", "on CPU time", "step p50 us, wall",
                              "peak fairlead tension vs reference"], rows),
        "speed_summary": summary,
    }
    for r in runs:  # the tensions themselves stay out of the result's summary
        r.pop("fairlead_tension_max_N", None)
        r.pop("fairlead_tension_min_N", None)
    ours.pop("fairlead_tension_N", None)
    return {"values": {"fem": ours, "moordyn_runs": runs, **cmp, "versions": ver,
                       "load_1min": [load0, load1], "dt_s": dt},
            "render": render}
