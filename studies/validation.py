"""docs/VALIDATION.md's tables, generated: the validation matrix (cases with a reference
independent of the twin), the linear models against the twin's own output, the twin against
itself, the calibrations and the regression baselines. A case a study computes shows that
study's result and pass/fail; a case the suite holds names its test (the suite's pass is
its result)."""
from __future__ import annotations

from pathlib import Path

from studies import ROOT
from studies._common import fmt, table
from studies.validation_cases import CASES

ATTEMPT_PCT = 15.0  # L-08/L-09: the linear model's aim against the twin's bracket
LONG_LATENCIES_S = (0.016, 0.032)  # L-08: where the link delay dominates
FIG_8_7_LAG_MS, FIG_8_7_TOL = 30.0, 0.3  # L-28 [choice: read off a figure]
RUNAWAY_WITHIN_S = 10.0  # L-07: "within seconds" of the waves [8.1.2]


def _results():
    from rthmt_mj.study import load_result

    return {name: (load_result(name, ROOT) or {}).get("values") for name in
            ("regular_run", "instability", "stability_map")}


def j1_in_band(r):
    v = r["regular_run"]
    lo, hi = v["j1_bounds_ms"]
    j1 = v["J1_ms"]
    return f"J1 {fmt(j1)} ms; band {fmt(lo)}-{fmt(hi)} ms", j1 is not None and lo < j1 < hi


def link_part(r):
    v = r["regular_run"]
    got, hand = v["lag_parts_ms"].get("desired_to_command"), v["link_hand_count_ms"]
    return (f"{fmt(got)} ms; hand count {fmt(hand)} ms",
            got is not None and abs(got - hand) <= 1.0)


def runaway(r):
    v = r["instability"]
    after = v["trip_after_waves_s"]
    ok = (v["outcome"] == "tripped" and "software limit" in (v["trip_cause"] or "")
          and after is not None and after < RUNAWAY_WITHIN_S)
    return f"{v['outcome']} {fmt(after)} s after the waves ({v['trip_cause'] or '-'})", ok


def _rows(r):
    return {round(c["latency_s"], 6): c for c in r["stability_map"]["critical_mass"]}


def long_latency_boundary(r):
    rows = _rows(r)
    picked = [rows[round(lat, 6)] for lat in LONG_LATENCIES_S]
    text = "; ".join(f"{fmt(c['latency_s'] * 1e3, 0)} ms: model {fmt(c['model_critical_mass_kg'])}"
                     f" kg, twin {fmt(c['twin_critical_mass_kg'])} kg ({fmt(c['error_pct'], 0)} %)"
                     for c in picked)
    ok = all(c["error_pct"] is not None and abs(c["error_pct"]) <= ATTEMPT_PCT for c in picked)
    ok = ok and picked[1]["model_critical_mass_kg"] > picked[0]["model_critical_mass_kg"]
    return text, ok


def whole_boundary(r):
    rows = list(_rows(r).values())
    worst = max(rows, key=lambda c: abs(c["error_pct"] or 0))
    missed = [fmt(c["latency_s"] * 1e3, 0) for c in rows
              if c["error_pct"] is None or abs(c["error_pct"]) > ATTEMPT_PCT]
    text = (f"largest {fmt(worst['error_pct'], 1)} % at {fmt(worst['latency_s'] * 1e3, 0)} ms"
            + (f"; missed at {', '.join(missed)} ms" if missed else ""))
    return text, not missed


def drive_lag_fig_8_7(r):
    lag = r["regular_run"]["drive_lag_ms"]
    ok = lag is not None and abs(lag - FIG_8_7_LAG_MS) <= FIG_8_7_TOL * FIG_8_7_LAG_MS
    return f"{fmt(lag)} ms", ok


def _matrix(cases, results) -> tuple[str, dict]:
    rows, verdicts = [], {}
    for c in cases:
        if "judge" in c:
            try:
                text, ok = globals()[c["judge"]](results)
                verdict = "pass" if ok else "**fail**"
            except (KeyError, TypeError):
                text, verdict = "no result (run its study)", "-"
            source = {"j1_in_band": "regular_run", "link_part": "regular_run",
                      "runaway": "instability", "drive_lag_fig_8_7": "regular_run"}.get(
                c["judge"], "stability_map")
            study = f"`{source}`"
        elif "test" in c["test"] and not c["test"].startswith(("checked by hand", "by hand")):
            text, verdict, study = "the suite", "suite", "-"
        else:
            text, verdict, study = "not re-run (no study, no test)", "-", "-"
        verdicts[c["id"]] = verdict.strip("*")
        rows.append([c["id"], c["what"], c["reference"], c["metric"], c["acceptance"], text,
                     verdict, study, c["test"]])
    header = ["ID", "check", "reference", "metric", "acceptance", "result", "pass/fail",
              "study", "test"]
    return table(header, rows), verdicts


def run(out_dir: Path) -> dict:
    results = _results()
    render, values = {}, {}
    for group in ("validation", "model", "self"):
        for section in dict.fromkeys(c["section"] for c in CASES):
            cases = [c for c in CASES if c["group"] == group and c["section"] == section]
            if not cases:
                continue
            text, verdicts = _matrix(cases, results)
            key = f"{group}_{section.lower().replace(' ', '_')}"
            render[key] = text
            values.update(verdicts)
    return {"values": values, "render": render}
