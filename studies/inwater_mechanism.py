"""Issue 32, item 1: where the in-water RTHMT decay's extra damping comes from.

The RTHMT decay in water (rthmt_mj/scenarios/rthmt_decay_in_water.toml, pulled 0.12 m, no
waves, 100 s, seed 0) is run once per variant, one thing changed at a time: the surge sensor
(encoder, tracking), the tracker's frame rate, its noise, the PLC's filter, the link's
sub-step path and the lines' drag (a copy of the deck with Cd = CdAx = 0 on every line type;
the numerical reference then runs on the same copy). For each run, from its own series:

- the damping ratio of the hull's true surge and of its numerical reference (first overshoot,
  procedures/criteria.py: damping_ratio), their ratio, J2 and J4 (summary.json);
- ``sent_hf_mm``: the RMS, full scale, of the surge the PLC sends the FEM (surge_sent_full_m)
  above ``HF_HZ`` (model scale), i.e. what is not the hull's slow motion;
- ``fem_v_hf_m_per_s``: the RMS, full scale, of the fairlead velocity the FEM is given
  (the link step's backward difference of the sent surge, link/coupling.py) above ``HF_HZ``;
- ``ref_v_m_per_s``: the RMS of the hull's true surge velocity (full scale) over the same
  window, the slow motion the jitter rides on.

    python -m studies.inwater_mechanism --out DIR [--case decay|waves] [--duration S]
        [--only TEXT] [--table]

``--case waves``: rthmt_in_water.toml (JONSWAP, 120 s) with the encoder, the 25 Hz tracker
and the fusion; its damping columns are empty (no decay). The fusion variants are the hull
package's fused chain (tracking.chain = "fusion", rigs/hull ReadMotion).

The same command resumes (a finished run's summary.json is kept); ``--table`` prints the
markdown table from DIR/rows.json.
"""
from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

HF_HZ = 1.0  # model scale: 4x the hull's surge frequency (period ~3-4 s model) [choice]
CASES = {  # the issue's table: the decay pulled 0.12 m, 100 s; the sea 120 s
    "decay": ("rthmt_decay_in_water.toml", ["rthmt.decay_release_m=0.12"], 100.0),
    "waves": ("rthmt_in_water.toml", [], 120.0)}

QUIET = ["tracking.noise_mm=0.0", "tracking.noise_deg=0.0", "tracking.outlier_rate_per_s=0.0",
         "tracking.dropout_rate_per_s=0.0"]
# from the thesis' chain: no drive feed-forward (rigs/hull turns it on by default)
NOFF = ["rthmt.drive_feedforward=false"]
ENC = ['tracking.sensor="encoder"', *NOFF]
TRK = ['tracking.sensor="tracking"', 'tracking.chain="filter"', *NOFF]  # the thesis' filter
FUSED = ['tracking.sensor="tracking"', 'tracking.chain="fusion"', *NOFF]  # rigs/hull ReadMotion


def variants(drag_off_deck: str, case: str = "decay"):
    """(name, --set list); one change at a time from the default (25 Hz, filter on)."""
    nodrag = [f'fem.deck="{drag_off_deck}"']
    fused = FUSED
    if case == "waves":
        yield "encoder", ENC
        yield "tracking 25 Hz, filter 5 Hz (default)", TRK
        yield "tracking 25 Hz + IMU fusion", fused
        yield "encoder, drive feed-forward", ENC + ["rthmt.drive_feedforward=true"]
        yield "tracking 25 Hz + IMU fusion, drive feed-forward", fused + [
            "rthmt.drive_feedforward=true"]
        return
    yield "tracking 25 Hz + IMU fusion", fused
    yield "tracking 25 Hz + IMU fusion, sub-steps hold", fused + ['link.substep_prediction="hold"']
    # the mooring drive's own lag is the same mechanism (the springs move with the hull before
    # the drive follows): the PLC's feed-forward of the drive (SurgeForce: bDriveFF) takes it
    yield "encoder, drive feed-forward", ENC + ["rthmt.drive_feedforward=true"]
    yield "tracking 25 Hz + IMU fusion, drive feed-forward", fused + [
        "rthmt.drive_feedforward=true"]
    yield "encoder", ENC
    yield "tracking 25 Hz, filter 5 Hz (default)", TRK
    yield "tracking 25 Hz, filter off", TRK + ["tracking.filter=false"]
    yield "tracking 25 Hz, filter 1 Hz", TRK + ["tracking.filter_cutoff_hz=1.0"]
    yield "tracking 25 Hz, no noise/outliers/dropouts", TRK + QUIET
    yield "tracking 100 Hz, filter 5 Hz", TRK + ["tracking.frame_rate_hz=100.0"]
    yield "tracking 400 Hz, filter 5 Hz", TRK + ["tracking.frame_rate_hz=400.0"]
    yield "tracking 400 Hz, filter off", TRK + ["tracking.frame_rate_hz=400.0",
                                                "tracking.filter=false"]
    yield "tracking 1000 Hz, quiet, filter off", TRK + QUIET + ["tracking.frame_rate_hz=1000.0",
                                                                "tracking.filter=false"]
    yield "tracking 25 Hz, sub-steps hold", TRK + ['link.substep_prediction="hold"']
    yield "tracking 25 Hz, sub-steps linear", TRK + ['link.substep_prediction="linear"']
    yield "encoder, sub-steps hold", ENC + ['link.substep_prediction="hold"']
    yield "encoder, line drag off", ENC + nodrag
    yield "tracking 25 Hz, line drag off", TRK + nodrag


def drag_off_deck(deck: Path, out: Path) -> Path:
    """A copy of the MoorDyn deck with every line type's Cd and CdAx set to 0 (columns 7 and
    9 of LINE TYPES), everything else as it is."""
    rows = deck.read_text().splitlines()
    section, out_rows = None, []
    for row in rows:
        if row.startswith("---"):
            section = row.upper()
        f = row.split()
        if section and "LINE TYPES" in section and len(f) >= 10 and _is_number(f[1]):
            f[6], f[8] = "0.0", "0.0"
            row = "  ".join(f)
        out_rows.append(row)
    out.write_text("\n".join(out_rows) + "\n")
    return out


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _highpass_rms(y: np.ndarray, fs_hz: float, f_hz: float) -> float:
    from scipy.signal import butter, sosfiltfilt

    sos = butter(4, f_hz, btype="high", fs=fs_hz, output="sos")
    return float(np.sqrt(np.mean(sosfiltfilt(sos, y) ** 2)))


def stiffness_damping(force_n, x_m, v_m_per_s) -> tuple[float, float]:
    """(k, c) of a force on the hull against its true motion, least squares of
    F = F0 - k x - c v over the window: c > 0 takes energy out of the motion."""
    a = np.column_stack([np.ones_like(x_m), x_m, v_m_per_s])
    coef, *_ = np.linalg.lstsq(a, force_n, rcond=None)
    return -float(coef[1]), -float(coef[2])


def chain_measures(run_dir: Path, s) -> dict:
    """The run's own series: what reaches the FEM beyond the hull's slow motion (module
    docstring), after the release (or the start of RTHMT) up to the end."""
    from rthmt_mj.record.timeseries import read_timeseries
    from rthmt_mj.scaling import for_scenario

    tab = read_timeseries(run_dir)
    d = {k: tab.column(k).to_numpy() for k in ("t_s", "surge_sent_full_m", "surge_true_m",
                                               "carriage_velocity_m_per_s", "fem_force_full_n",
                                               "force_command_n", "ring_mooring_n",
                                               "water_surge_n")}
    sc = for_scenario(s)
    summary = json.loads((run_dir / "summary.json").read_text())
    t = d["t_s"]
    start = 0.6 + s.rthmt.decay_pull_s + 1.5  # after the release [rthmt_decay_in_water.toml]
    for line in summary["metrics"].get("start_up", []):
        if "runRTHMT" in line:
            start = float(line.split()[0]) + s.rthmt.decay_pull_s + 1.5
    keep = t >= start
    cycle = s.cycle_s
    ratio = int(round(s.link.step_s / cycle))
    sent = d["surge_sent_full_m"][keep]
    idx = np.arange(0, len(sent), ratio)
    v_fem = np.diff(sent[idx]) / sc.time_to_full(s.link.step_s)
    v_true = sc.velocity_to_full(1.0) * d["carriage_velocity_m_per_s"][keep]
    x, v = d["surge_true_m"][keep], d["carriage_velocity_m_per_s"][keep]
    budget = {}
    for name, y in (("fem", sc.force_to_model(1.0) * d["fem_force_full_n"][keep]),
                    ("command", d["force_command_n"][keep]), ("ring", d["ring_mooring_n"][keep]),
                    ("water", d["water_surge_n"][keep])):
        k, c = stiffness_damping(y, x, v)
        budget[name] = {"k_n_per_m": k, "c_n_s_per_m": c}
    # the sensing chain's delay: sent - true = offset - tau v (model scale)
    a = np.column_stack([np.ones_like(v), -v])
    tau = float(np.linalg.lstsq(a, sc.length_to_model(1.0) * sent - x, rcond=None)[0][1])
    springs = 2 * s.rig.spring_stiffness_n_per_m
    return {"budget": budget, "sensing_delay_s": tau,
            "rig_damping_n_s_per_m": budget["ring"]["c_n_s_per_m"]
            - budget["command"]["c_n_s_per_m"],
            "springs_times_delay_n_s_per_m": springs * tau,
            "sent_hf_mm": 1e3 * _highpass_rms(sent, 1.0 / cycle, HF_HZ),
            "fem_v_hf_m_per_s": _highpass_rms(v_fem, 1.0 / s.link.step_s, HF_HZ),
            "true_v_m_per_s": float(np.sqrt(np.mean(v_true ** 2))),
            "window_from_s": float(start)}


def main(argv=None) -> None:
    from rthmt_mj.run import run_file
    from rthmt_mj.scenario import load_scenario
    from rthmt_mj.shipped import SCENARIOS_DIR

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--case", choices=sorted(CASES), default="decay")
    ap.add_argument("--duration", type=float, default=None)
    ap.add_argument("--only", default=None)
    ap.add_argument("--table", action="store_true")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if args.table:
        print(table(json.loads((out / "rows.json").read_text())))
        return
    from rthmt_mj.loop.hybrid import deck_path

    case, base_sets, duration = CASES[args.case]
    duration = args.duration or duration
    path = SCENARIOS_DIR / case
    base = load_scenario(path, base_sets)
    nodrag = drag_off_deck(Path(deck_path(base)), out / "asgard_b_2line_no_drag.txt").resolve()
    rows_path = out / "rows.json"
    rows = json.loads(rows_path.read_text()) if rows_path.exists() else []
    done = {r["variant"] for r in rows}
    for name, sets in variants(str(nodrag), args.case):
        if args.only and args.only not in name:
            continue
        sets = base_sets + [f"duration_s={duration}"] + list(sets)
        folder = out / _slug(name)
        found = folder / "summary.json"
        if not found.exists():
            run_file(path, sets, out_dir=folder, report=False)
        summary = json.loads(found.read_text())
        m = summary["metrics"]
        s = load_scenario(path, sets)
        row = {"variant": name, "sets": sets, "outcome": summary["outcome"],
               "damping_ratio": m.get("damping_ratio"),
               "reference_damping_ratio": m.get("reference_damping_ratio"),
               "J1_ms": m.get("J1_ms"), "J2_pct": m.get("J2_pct"), "J4_pct": m.get("J4_pct"),
               "J5_pct": m.get("J5_pct"), **chain_measures(folder, s)}
        zr, zl = row["reference_damping_ratio"], row["damping_ratio"]
        row["damping_excess_pct"] = (100.0 * (zl / zr - 1.0) if zr and zl is not None
                                     and math.isfinite(zl) else None)
        rows = [r for r in rows if r["variant"] != name] + [row]
        done.add(name)
        rows_path.write_text(json.dumps(rows, indent=1))
        print(f"{name}: zeta {zl} / {zr}, J4 {row['J4_pct']}, sent_hf {row['sent_hf_mm']:.1f} mm")
    print(table(rows))


def _slug(name: str) -> str:
    return "".join(c if c.isalnum() else "_" for c in name).strip("_")


def _f(v, fmt):
    return "-" if v is None else format(v, fmt)


def table(rows) -> str:
    head = ("| variant | outcome | damping ratio loop / reference | excess % | J2 % | J4 % | "
            "sensing delay ms | c FEM / command / springs on hull / water, N s/m | "
            "rig adds, N s/m | 2 k_spring x delay, N s/m | sent surge > 1 Hz, mm full | "
            "FEM fairlead velocity > 1 Hz, m/s full |\n"
            "|---|---|---|---|---|---|---|---|---|---|---|---|")
    lines = [head]
    for r in rows:
        lines.append(f"| {r['variant']} | {r['outcome']} | {_f(r['damping_ratio'], '.4f')} / "
                     f"{_f(r['reference_damping_ratio'], '.4f')} | "
                     f"{_f(r['damping_excess_pct'], '+.0f')} | {_f(r['J2_pct'], '.1f')} | "
                     f"{_f(r['J4_pct'], '.1f')} | {1e3 * r['sensing_delay_s']:.1f} | "
                     + " / ".join(f"{r['budget'][n]['c_n_s_per_m']:.1f}"
                                  for n in ("fem", "command", "ring", "water"))
                     + f" | {r['rig_damping_n_s_per_m']:.1f} | "
                     f"{r['springs_times_delay_n_s_per_m']:.1f} | {r['sent_hf_mm']:.1f} | "
                     f"{r['fem_v_hf_m_per_s']:.3f} |")
    return "\n".join(lines)


if __name__ == "__main__":
    main()
