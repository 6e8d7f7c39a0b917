"""``rthmt fem ...``: statics, restoring, dynamic, bench of a MoorDyn deck (full scale)."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..errors import RthmtError
from ..shipped import deck_file


def parse_offsets(text: str) -> list[float]:
    """'-40:40:10' (start:stop:step, stop included) or '1,2,5'."""
    try:
        if ":" in text:
            start, stop, step = (float(v) for v in text.split(":"))
            if step <= 0:
                raise ValueError
            n = int(np.floor((stop - start) / step + 1e-9)) + 1
            return [round(start + i * step, 10) for i in range(n)]
        return [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise RthmtError(f"--offsets: expected START:STOP:STEP or a comma list, got {text!r}") from None


def _mesh(args) -> dict:
    out = {}
    if getattr(args, "elements_per_line", None):
        out["elements_per_line"] = args.elements_per_line
    if getattr(args, "segments_scale", None):
        out["segments_scale"] = args.segments_scale
    return out


def _print(result: dict, as_json: bool) -> None:
    if as_json:
        print(json.dumps(result, indent=2))
        return
    for key, value in result.items():
        if isinstance(value, list) and value and isinstance(value[0], float):
            value = ", ".join(f"{v:.6g}" for v in value)
        print(f"{key}: {value}")


def _statics(args) -> int:
    from ..fem.analysis import statics

    _print(statics(str(args.deck), **_mesh(args)), args.json)
    return 0


def _restoring(args) -> int:
    from ..fem.analysis import restoring

    offsets = parse_offsets(args.offsets)
    if not offsets or len(offsets) > 1000:
        raise RthmtError(f"--offsets: give 1 to 1000 offsets, got {len(offsets)}")
    result = restoring(str(args.deck), args.axis, offsets, **_mesh(args))
    if args.plot is not None:
        from ..fem.plots import restoring_plot

        result["plot"] = str(restoring_plot(result, args.plot))
    if args.json:
        print(json.dumps(result, indent=2))
        return 0
    ax = args.axis
    print(f"restoring of {args.deck} along {ax} (full scale)")
    print(f"{'offset_m':>9} {'F' + ax + '_kN':>10} {'stiffness_kN_per_m':>19}  "
          "per line: fairlead / anchor tension (kN), suspended length (m), touchdown (m)")
    stiff = result.get("stiffness_N_per_m", [float("nan")] * len(offsets))
    for i, o in enumerate(result["offsets_m"]):
        per = "  ".join(
            f"L{ln['line']}: {ln['fairlead_tension_N'][i] / 1e3:.0f}/{ln['anchor_tension_N'][i] / 1e3:.0f}"
            f" {ln['suspended_length_m'][i]:.0f}"
            f" {ln['touchdown_from_anchor_m'][i] if ln['touchdown_from_anchor_m'][i] is not None else float('nan'):.0f}"
            for ln in result["lines"])
        print(f"{o:9.3g} {result['force_axis_N'][i] / 1e3:10.1f} {stiff[i] / 1e3:19.2f}  {per}")
    if "plot" in result:
        print(f"plot: {result['plot']}")
    return 0


def _dynamic(args) -> int:
    from ..fem.analysis import dynamic

    if args.duration < 2 * args.period:
        raise RthmtError("--duration must cover at least two periods")
    if args.out is not None and args.out.suffix.lower() != ".parquet":
        raise RthmtError(f"--out {args.out}: the time series is written as Parquet (.parquet)")
    if args.out is not None and not args.out.parent.is_dir():
        raise RthmtError(f"--out {args.out}: folder {args.out.parent} does not exist")
    _print(dynamic(str(args.deck), args.axis, args.amplitude, args.period, args.ramp,
                   args.duration, args.dt, out_path=args.out, **_mesh(args)), args.json)
    return 0


def _stiffness(args) -> int:
    from ..fem.stiffness import dynamic_stiffness, magnitude_phase

    result = dynamic_stiffness(str(args.deck), args.periods, args.amplitude, args.axis,
                               elements_per_line=args.elements_per_line,
                               segments_scale=args.segments_scale,
                               ramp_periods=args.ramp_periods,
                               measure_periods=args.measure_periods, dt_s=args.dt)
    if args.json:
        print(json.dumps(result, indent=2))
        return 0
    mag, phase = magnitude_phase(result["k_real_N_per_m"], result["k_imag_N_per_m"])
    print(f"dynamic stiffness of {args.deck} along {args.axis}, amplitude {args.amplitude} m "
          f"({result['elements']} elements, full scale)")
    print(f"{'period_s':>9} {'k_real_N_per_m':>15} {'k_imag_N_per_m':>15} {'|K|_N_per_m':>13} "
          f"{'phase_deg':>9}")
    for p, kr, ki, m, ph in zip(result["period_s"], result["k_real_N_per_m"],
                                result["k_imag_N_per_m"], mag, phase):
        print(f"{p:9.3g} {kr:15.5g} {ki:15.5g} {m:13.5g} {ph:9.2f}")
    return 0


def loop_fem_step_full_s() -> float:
    """The FEM sub-step the hybrid loop takes, full scale: the link's step over its sub-steps
    (model time, rthmt_mj/link/model.py's defaults: 8 ms in 2) at the rig's default scales
    (rthmt_mj/scaling.py, lambda 30): 21.9 ms. Read from those defaults, not written here
    (this module is the command line's: it may read the loop's defaults)."""
    from ..link.model import LinkConfig
    from ..scaling import Scales

    link = LinkConfig()
    return Scales().time_to_full(link.step_s / link.substeps)


def _bench(args) -> int:
    from ..progress import Progress
    from ..fem import analysis, versus_moordyn

    dt_note = "--dt"
    if args.dt is None:
        args.dt = loop_fem_step_full_s()
        dt_note = "the loop's FEM sub-step (link.step_s / link.substeps, model time, at lambda 30)"

    if args.vs_moordyn:
        import importlib.util

        if importlib.util.find_spec("moordyn") is None:
            raise RthmtError("--vs-moordyn needs MoorDyn's Python package, which is not "
                             "installed: pip install moordyn (or pip install -e '.[test]')")

    # stages: our FEM; with --vs-moordyn our tensions and one MoorDyn run per dtM
    bar = Progress("fem bench", 1 + (1 + len(args.moordyn_dtm) if args.vs_moordyn else 0),
                   estimate=False)  # stages of unequal length: no time left
    bar.stage("rthmt_mj FEM")
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1, user_api="blas"):  # one thread, as in the loop
        ours = analysis.bench(str(args.deck), args.duration, args.dt, args.amplitude,
                              args.period, **_mesh(args))
    bar.advance()
    result = {"deck": str(args.deck), "dt_s": args.dt, "dt_from": dt_note,
              "versions": versus_moordyn.versions(), "load_1min": versus_moordyn.load_1min(),
              "fem": ours}
    if args.vs_moordyn:
        runs, counts = versus_moordyn.moordyn_runs(
            str(args.deck), args.duration, args.dt, args.amplitude, args.period,
            args.moordyn_dtm, ours, progress=bar, **_mesh(args))
        result["moordyn"] = {"runs": runs, "segments_per_deck_line": counts}
        result.update(versus_moordyn.compare(ours, runs))
        result["load_1min_after"] = versus_moordyn.load_1min()
    bar.close()
    ours.pop("fairlead_tension_N", None)
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        _print_bench(result)
    return 0


def _print_bench(result: dict) -> None:
    v = result["versions"]
    ours = result["fem"]
    print(f"{result['deck']}: {ours['lines']} lines, {ours['elements']} elements, "
          f"step {result['dt_s'] * 1e3:.1f} ms ({result['dt_from']})")
    print(f"rthmt_mj {v['rthmt_mj']}, MoorDyn {v['moordyn']}; 1-min load "
          f"{result['load_1min']:.1f}" + (f" -> {result['load_1min_after']:.1f}"
                                          if result.get("load_1min_after") is not None else ""))
    print(f"{'':24s} {'wall_s':>8s} {'cpu_s':>8s} {'RTF wall':>9s} {'RTF cpu':>9s} "
          f"{'peak T vs ref':>14s}")

    def row(name, r, dev):
        dev_s = "-" if dev is None else f"{100 * dev:.3f} %"
        print(f"{name:24s} {r['wall_s']:8.2f} {r['cpu_s']:8.2f} {r['real_time_factor']:9.2f} "
              f"{r['real_time_factor_cpu']:9.2f} {dev_s:>14s}")

    row("rthmt_mj FEM", ours, result.get("fem_peak_deviation_vs_reference"))
    for r in result.get("moordyn", {}).get("runs", []):
        name = f"MoorDyn dtM {r['dtM_s'] * 1e3:g} ms"
        if r.get("stable"):
            row(name, r, r.get("peak_deviation_vs_reference"))
        else:
            print(f"{name:24s} {r.get('error') or 'unstable'}")
    if "ratio_at_equal_accuracy_cpu" in result:
        print(f"accuracy reference: MoorDyn dtM {result['reference_dtM_s'] * 1e3:g} ms; target "
              f"{100 * result['accuracy_target']:g} %: FEM "
              f"{'within' if result['fem_within_target'] else 'NOT within'}")
        print(f"ratio at equal accuracy (MoorDyn dtM {result['equal_accuracy_dtM_s'] * 1e3:g} "
              f"ms): {result['ratio_at_equal_accuracy_wall']:.1f}x wall, "
              f"{result['ratio_at_equal_accuracy_cpu']:.1f}x CPU")


def _quiet(func):
    """No numpy RuntimeWarning streams: a non-finite result ends as the command's one error
    line (FEMDivergence) instead."""
    import functools
    import warnings

    @functools.wraps(func)
    def run(args):
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore", RuntimeWarning)
            return func(args)
    return run


def register(sub) -> None:
    fem = sub.add_parser("fem", help="mooring FEM on a MoorDyn deck (full scale)")
    fsub = fem.add_subparsers(dest="fem_command", required=True)

    def common(p):
        p.add_argument("deck", type=deck_file, help="a MoorDyn deck file, or a shipped deck by "
                       "name (asgard_b_2line, asgard_b_16line)")
        p.add_argument("--json", action="store_true", help="print JSON")
        p.add_argument("--elements-per-line", type=int, default=None,
                       help="mesh: elements per mooring line, shared by length")
        p.add_argument("--segments-scale", type=float, default=None,
                       help="mesh: scale on the deck's NumSegs")

    p = fsub.add_parser("statics", help="fairlead and anchor tensions at equilibrium")
    common(p)
    p.set_defaults(func=_quiet(_statics))

    p = fsub.add_parser("restoring", help="static restoring force against offset")
    common(p)
    p.add_argument("--axis", choices=["x", "y", "z"], default="x")
    p.add_argument("--offsets", default="-40:40:10", help="START:STOP:STEP (m) or a list")
    p.add_argument("--plot", type=Path, default=None,
                   help="force/stiffness against offset and the line profiles (.png/.svg/.pdf)")
    p.set_defaults(func=_quiet(_restoring))

    p = fsub.add_parser("dynamic", help="prescribed ramped sine of all coupled points")
    common(p)
    p.add_argument("--axis", choices=["x", "y", "z"], default="x")
    p.add_argument("--amplitude", type=float, required=True, help="m")
    p.add_argument("--period", type=float, required=True, help="s")
    p.add_argument("--ramp", type=float, default=0.0, help="s")
    p.add_argument("--duration", type=float, required=True, help="s")
    p.add_argument("--dt", type=float, default=0.05, help="FEM step (s)")
    p.add_argument("--out", type=Path, default=None,
                   help="write the deck's OUTPUTS channels (default: fairlead and anchor "
                        "tensions) every step as Parquet with units")
    p.set_defaults(func=_quiet(_dynamic))

    p = fsub.add_parser("stiffness", help="dynamic stiffness K(iw) under forced harmonic motion")
    common(p)
    p.add_argument("--axis", choices=["x", "y", "z"], default="x")
    p.add_argument("--periods", type=float, nargs="+", required=True, help="full-scale periods (s)")
    p.add_argument("--amplitude", type=float, required=True, help="motion amplitude (m)")
    p.add_argument("--ramp-periods", type=int, default=3, help="smooth ramp, periods (>= 3)")
    p.add_argument("--measure-periods", type=int, default=3,
                   help="whole periods projected on sin and cos (>= 3)")
    p.add_argument("--dt", type=float, default=None,
                   help="FEM step (s); default T/200, at most 0.5 s")
    p.set_defaults(func=_quiet(_stiffness))

    p = fsub.add_parser("bench", help="real-time factor and step latency (optionally vs MoorDyn)")
    common(p)
    p.add_argument("--vs-moordyn", action="store_true")
    p.add_argument("--duration", type=float, default=60.0)
    p.add_argument("--dt", type=float, default=None,
                   help="FEM step (s, full scale); default the hybrid loop's FEM sub-step "
                        "(4 ms model time at lambda 30: 21.9 ms)")
    p.add_argument("--amplitude", type=float, default=5.0)
    p.add_argument("--period", type=float, default=20.0)
    p.add_argument("--moordyn-dtm", type=float, nargs="+",
                   default=[0.001, 0.002, 0.003, 0.0035, 0.004],
                   help="MoorDyn steps (s): the finest stable one is the accuracy reference, "
                        "the largest stable one within the accuracy target (each line's peak "
                        "fairlead tension within 0.5 %% of the reference) the speed reference")
    p.set_defaults(func=_quiet(_bench))
