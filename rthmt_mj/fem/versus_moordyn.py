"""Our FEM against MoorDyn on the same deck, mesh and prescribed motion (``rthmt fem bench
--vs-moordyn``, the study fem_speed): MoorDyn at several dtM in child processes
(rthmt_mj.fem.moordyn_ref), accuracy against the finest, speed against the largest dtM that
is stable and as accurate as the target (issue 33: each line's peak fairlead tension within
0.5 % of converged MoorDyn)."""
from __future__ import annotations

import os
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from ..errors import RthmtError

# the equal accuracy: each line's peak fairlead tension within 0.5 % of converged
# MoorDyn (issue 33)
PEAK_TENSION_TARGET = 0.005


def versions() -> dict:
    from importlib.metadata import PackageNotFoundError, version

    out = {}
    for name in ("rthmt_mj", "moordyn", "numpy", "numba"):
        try:
            out[name] = version(name)
        except PackageNotFoundError:
            out[name] = None
    return out


def load_1min() -> float | None:
    """The machine's 1-minute load average (a benchmark on a shared machine says it)."""
    try:
        return os.getloadavg()[0]
    except OSError:
        return None


def peak_deviation(a: list[float], b: list[float]) -> float:
    """Largest |a - b| / b over the lines."""
    return max(abs(x - y) / y for x, y in zip(a, b))


def moordyn_runs(deck: str, duration_s: float, dt_s: float, amplitude_m: float,
                 period_s: float, dtms: list[float], ours: dict, progress=None,
                 **mesh) -> tuple[list[dict], list[int]]:
    """MoorDyn on the same deck, mesh and motion at each dtM, in child processes; our own
    fairlead tension extremes over the same motion go into ``ours``
    (``fairlead_tension_max_N_dynamic``). ``progress``: an object with stage(text) and
    advance() (rthmt_mj.progress.Progress), or None. Returns (runs, segments per deck line)."""
    from . import moordyn_ref
    from .analysis import dynamic
    from .system import MooringSystem
    from .variants import write_variant

    ms = MooringSystem.from_moordyn(deck, **mesh)
    counts = np.bincount(ms.mesh.deck_line_of_element, minlength=len(ms.deck.lines))
    fairleads = []
    for line in range(ms.n_lines):
        node, _ = ms._end_nodes(line)
        pid = int(ms.mesh.point_of_node[node])
        fairleads.append([line, ms.mesh.coupled_points.index(pid)])
    if progress is not None:
        progress.stage("rthmt_mj FEM tensions")
    mine = dynamic(deck, "x", amplitude_m, period_s, period_s, duration_s, dt_s, **mesh)
    ours["fairlead_tension_max_N_dynamic"] = mine["fairlead_tension_max_N"]
    if progress is not None:
        progress.advance()
    runs = []
    with tempfile.TemporaryDirectory() as tmp:
        for dtm in dtms:
            if progress is not None:
                progress.stage(f"MoorDyn at dtM = {dtm:g} s")
            path = write_variant(deck, Path(tmp) / f"deck_{dtm}.txt", dtm_s=dtm,
                                 segments={k: int(c) for k, c in enumerate(counts)})
            task = {"deck": str(path), "x0": ms.coupled_x0.tolist(), "dt_s": dt_s,
                    "duration_s": duration_s, "axis": "x", "amplitude_m": amplitude_m,
                    "period_s": period_s, "ramp_s": period_s, "fairlead_lines": fairleads}
            try:
                ref = moordyn_ref.run(task)
            except RthmtError as exc:
                runs.append({"dtM_s": dtm, "stable": False, "error": str(exc)})
                continue
            except subprocess.TimeoutExpired as exc:  # a slow machine, not an unstable step
                runs.append({"dtM_s": dtm, "stable": None,
                             "error": f"MoorDyn's worker timed out after {exc.timeout:g} s"})
                continue
            finally:
                if progress is not None:
                    progress.advance()
            values = ref["fairlead_tension_max_N"] + ref["fairlead_tension_min_N"]
            stable = bool(all(np.isfinite(values)) and max(values) < 1e9)
            run = {"dtM_s": dtm, "stable": stable}
            if stable:
                run.update({k: ref.get(k) for k in (
                    "wall_s", "cpu_s", "real_time_factor", "real_time_factor_cpu",
                    "step_p50_ms", "step_p99_ms", "moordyn_version",
                    "fairlead_tension_max_N", "fairlead_tension_min_N")})
                # ours against this run: the extremes max and min, and the peaks alone
                run["max_fairlead_tension_deviation"] = peak_deviation(
                    mine["fairlead_tension_max_N"] + mine["fairlead_tension_min_N"], values)
                run["peak_fairlead_tension_deviation"] = peak_deviation(
                    mine["fairlead_tension_max_N"], ref["fairlead_tension_max_N"])
            runs.append(run)
    return runs, counts.tolist()


def compare(ours: dict, runs: list[dict]) -> dict:
    """Accuracy against MoorDyn at its finest stable dtM (the converged reference; how much the
    two finest differ says how converged it is) and speed against MoorDyn at its largest
    stable dtM that is as accurate as the target (equal accuracy), both from the runs of one
    bench: our FEM and every MoorDyn run measured minutes apart on the same machine (the
    CPU-time ratio is the one a load does not inflate)."""
    stable = sorted((r for r in runs if r.get("stable")), key=lambda r: r["dtM_s"])
    if not stable:
        return {"accuracy_target": PEAK_TENSION_TARGET}
    ref = stable[0]
    out = {"accuracy_target": PEAK_TENSION_TARGET, "reference_dtM_s": ref["dtM_s"]}
    for r in stable:
        r["peak_deviation_vs_reference"] = peak_deviation(r["fairlead_tension_max_N"],
                                                          ref["fairlead_tension_max_N"])
    if len(stable) > 1:
        out["reference_convergence"] = {"dtM_s": stable[1]["dtM_s"],
                                        "peak_deviation": stable[1]["peak_deviation_vs_reference"]}
    mine = ours["fairlead_tension_max_N_dynamic"]
    out["fem_peak_deviation_vs_reference"] = peak_deviation(mine, ref["fairlead_tension_max_N"])
    out["fem_within_target"] = out["fem_peak_deviation_vs_reference"] <= PEAK_TENSION_TARGET
    # kept for the readers of earlier benches: against the finest and the largest stable dtM
    out["accuracy_vs_moordyn_finest_dtM_s"] = ref["dtM_s"]
    out["peak_fairlead_tension_deviation_vs_finest"] = out["fem_peak_deviation_vs_reference"]
    largest = stable[-1]
    out["largest_stable_dtM_s"] = largest["dtM_s"]
    out["ratio_vs_moordyn_largest_stable_dtM"] = (ours["real_time_factor"]
                                                  / largest["real_time_factor"])
    out["ratio_vs_moordyn_largest_stable_dtM_cpu"] = (ours["real_time_factor_cpu"]
                                                      / largest["real_time_factor_cpu"])
    accurate = [r for r in stable if r["peak_deviation_vs_reference"] <= PEAK_TENSION_TARGET]
    speed_ref = accurate[-1]  # the reference itself is always accurate
    out["equal_accuracy_dtM_s"] = speed_ref["dtM_s"]
    out["ratio_at_equal_accuracy_wall"] = ours["real_time_factor"] / speed_ref["real_time_factor"]
    out["ratio_at_equal_accuracy_cpu"] = (ours["real_time_factor_cpu"]
                                          / speed_ref["real_time_factor_cpu"])
    return out
