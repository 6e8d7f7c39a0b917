"""MoorDyn as a reference, run in a child process.

MoorDyn's Python wheel prints every step to stdout and can segfault on a malformed deck; the
child redirects fd 1 and a crash only fails the call. MoorDyn is a test extra, not a runtime
dependency: ``run`` raises RthmtError when it is not installed.
"""
from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

from ..errors import RthmtError

MAX_COUPLING_DT_S = 0.05  # s, largest step MoorDyn's coupled points are driven with
# MoorDyn's initial-condition solve ends with "Remaining error after N s = X m/s2" on stdout
# and goes on whatever X is (issue 33: on a 600 m chain-wire-chain deck with the free points
# on the straight line it stopped at 5.7 m/s2, the fairlead force 72 kN / -120 kN against the
# equilibrium's 156 kN / -526 kN, and K(5 s) came out 5 % / 7 deg off). Refused above this:
# an unbalanced acceleration of 0.5 % of g [converged decks measured 0.005-0.02 m/s2].
MAX_IC_RESIDUAL_M_S2 = 0.05
_IC_LINE = re.compile(r"Remaining error after\s+([-+0-9.eE]+)\s*s\s*=\s*([-+0-9.eE]+)\s*(m/s2|%)")


def ic_residual(log_text: str) -> tuple[float, str] | None:
    """(value, unit) of MoorDyn's last "Remaining error ... = X m/s2" (static IC solve) or
    "... = X% on line" (dynamic IC solve) in its stdout, or None when it printed none."""
    hits = _IC_LINE.findall(log_text)
    if not hits:
        return None
    _, value, unit = hits[-1]
    return float(value), unit


def init_checked(moordyn, deck: str, x0, max_residual_m_s2: float | None = None,
                 label: str | None = None):
    """moordyn.Create + Init with MoorDyn's stdout captured, its IC residual read and a failed
    IC refused (SystemExit naming the deck and the residual); fd 1 is left on /dev/null.
    Returns (system, residual m/s2 or None)."""
    import numpy as np

    limit = MAX_IC_RESIDUAL_M_S2 if max_residual_m_s2 is None else max_residual_m_s2
    with tempfile.TemporaryFile(mode="w+b") as log:
        os.dup2(log.fileno(), 1)
        try:
            s = moordyn.Create(deck)
            moordyn.Init(s, np.asarray(x0, float).ravel(), np.zeros(np.size(x0)))
        finally:
            sys.stdout.flush()
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, 1)
            os.close(devnull)
        log.seek(0)
        text = log.read().decode("utf-8", "replace")
    found = ic_residual(text)
    residual = None
    if found is not None:
        value, unit = found
        if unit == "m/s2":
            residual = value
            if not value <= limit:
                raise SystemExit(f"{label or deck}: MoorDyn's initial condition failed (remaining error "
                                 f"{value:g} m/s2 > {limit:g}); give the free points nearer "
                                 "their equilibrium (studies/decks/make_family_decks.py)")
    return s, residual


def _version(package: str) -> str | None:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version(package)
    except PackageNotFoundError:
        return None


def run(task: dict, timeout_s: float = 600.0) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "out.json")
        task = dict(task, out=out)
        if "deck" in task:
            # MoorDyn writes its .out files beside the deck: a copy in the temporary folder
            copy = os.path.join(tmp, os.path.basename(task["deck"]))
            shutil.copyfile(task["deck"], copy)
            task.update(deck=copy, deck_label=str(task["deck"]))
        proc = subprocess.run([sys.executable, "-m", "rthmt_mj.fem.moordyn_ref"],
                              input=json.dumps(task), text=True, capture_output=True,
                              timeout=timeout_s)
        if proc.returncode != 0 or not os.path.exists(out):
            tail = (proc.stderr or "").strip().splitlines()[-3:]
            raise RthmtError(f"MoorDyn reference failed (exit {proc.returncode}): "
                             + " | ".join(tail))
        with open(out) as fh:
            return json.load(fh)


def _child(task: dict) -> dict:
    import math
    import time

    import numpy as np

    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    try:
        import moordyn
    except ImportError:
        raise SystemExit("moordyn is not installed (pip install moordyn)") from None
    from rthmt_mj.fem.analysis import prescribed_motion
    from rthmt_mj.fem.system import translate

    x0 = np.array(task["x0"], float).reshape(-1, 3)
    s, _ = init_checked(moordyn, task["deck"], x0, task.get("max_ic_residual_m_s2"),
                        task.get("deck_label"))
    dt = task["dt_s"]
    n = int(round(task["duration_s"] / dt))
    k = {"x": 0, "y": 1, "z": 2}[task.get("axis", "x")]
    amp, period, ramp = task["amplitude_m"], task["period_s"], task["ramp_s"]
    keep_from = task["duration_s"] - 2 * period
    chains = task["fairlead_lines"]  # MoorDyn line numbers whose end B is a fairlead
    nlines = len(chains)
    tmax = [-math.inf] * nlines
    tmin = [math.inf] * nlines
    fmax, fmin = -math.inf, math.inf
    lat = []
    wall0 = time.perf_counter()
    cpu0 = time.thread_time()  # this thread's CPU time: what a loaded machine does not inflate
    t = 0.0
    for i in range(n):
        t = i * dt
        xs, vs = prescribed_motion(t, amp, period, ramp)
        x, v = translate(x0, xs, vs, k)
        t0 = time.perf_counter()
        f = np.array(moordyn.Step(s, x.ravel(), v.ravel(), t, dt)).reshape(-1, 3)
        lat.append(time.perf_counter() - t0)
        if t + dt >= keep_from - 1e-9:
            fx = float(f[:, 0].sum())
            fmax, fmin = max(fmax, fx), min(fmin, fx)
            for j, (_line, point) in enumerate(chains):
                ten = float(np.linalg.norm(f[point]))
                tmax[j] = max(tmax[j], ten)
                tmin[j] = min(tmin[j], ten)
    wall = time.perf_counter() - wall0
    cpu = time.thread_time() - cpu0
    lat = np.array(lat)
    moordyn.Close(s)
    return {"fairlead_tension_max_N": tmax, "fairlead_tension_min_N": tmin,
            "force_x_max_N": fmax, "force_x_min_N": fmin,
            "wall_s": wall, "cpu_s": cpu, "moordyn_version": _version("moordyn"),
            "real_time_factor": task["duration_s"] / wall,
            "real_time_factor_cpu": task["duration_s"] / cpu,
            "step_p50_ms": float(np.percentile(lat, 50) * 1e3),
            "step_p99_ms": float(np.percentile(lat, 99) * 1e3)}


def _stiffness_child(task: dict) -> dict:
    """Dynamic stiffness by MoorDyn: the same ramped sine, exact end-of-step path and
    first-harmonic projection as rthmt_mj.fem.stiffness. Each period starts from a fresh
    MoorDyn system (its own initial-condition solve); the fairlead tensions and the coupled
    points' forces at t = 0 are returned so that a silent IC failure shows."""
    import math
    import time

    import numpy as np

    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    try:
        import moordyn
    except ImportError:
        raise SystemExit("moordyn is not installed (pip install moordyn)") from None
    from rthmt_mj.fem.stiffness import first_harmonic, path_step, schedule

    x0 = np.array(task["x0"], float).reshape(-1, 3)
    k = {"x": 0, "y": 1, "z": 2}[task.get("axis", "x")]
    amp = float(task["amplitude_m"])
    out = {"period_s": [], "k_real_N_per_m": [], "k_imag_N_per_m": [], "dt_s": [],
           "force0_N": [], "wall_s": []}
    for period in task["periods_s"]:
        wall0 = time.perf_counter()
        s, residual = init_checked(moordyn, task["deck"], x0,
                                   task.get("max_ic_residual_m_s2"), task.get("deck_label"))
        out["ic_residual_m_s2"] = residual
        if not out["force0_N"]:
            pts = [moordyn.GetPoint(s, i + 1) for i in range(moordyn.GetNumberPoints(s))]
            coupled = [p for p in pts if moordyn.GetPointType(p) == moordyn.POINT_TYPE_COUPLED]
            out["force0_N"] = [list(moordyn.GetPointForce(p)) for p in coupled]
            out["fairlead_tension0_N"] = [float(np.linalg.norm(f)) for f in out["force0_N"]]
        omega = 2 * math.pi / period
        # coupling step: MoorDyn's force depends on it at long periods (measured at T = 100 s:
        # |K| 3 % higher with 0.5 s steps than with 0.05 s), so it is capped
        target = task.get("dt_s") or min(period / 200, task.get("max_coupling_dt_s",
                                                                 MAX_COUPLING_DT_S))
        dt, n_before, n_measure = schedule(period, target, task["ramp_periods"],
                                           task["settle_periods"], task["measure_periods"])
        ramp_s = task["ramp_periods"] * period
        t_keep, f_keep = [], []
        for i in range(n_before + n_measure):
            t = i * dt
            xs, vs = path_step(t + dt, dt, amp, omega, ramp_s)
            x = x0.copy()
            x[:, k] += xs
            v = np.zeros_like(x0)
            v[:, k] = vs
            f = np.array(moordyn.Step(s, x.ravel(), v.ravel(), t, dt)).reshape(-1, 3)
            if i >= n_before:
                t_keep.append(t + dt)
                f_keep.append(float(f[:, k].sum()))
        moordyn.Close(s)
        kr, ki = first_harmonic(np.array(t_keep), np.array(f_keep), omega, amp)
        if not (math.isfinite(kr) and math.isfinite(ki)):
            raise SystemExit(f"MoorDyn gave a non-finite force at T = {period} s")
        out["period_s"].append(period)
        out["k_real_N_per_m"].append(kr)
        out["k_imag_N_per_m"].append(ki)
        out["dt_s"].append(dt)
        out["wall_s"].append(time.perf_counter() - wall0)
    out["amplitude_m"] = amp
    return out


def _node_state_child(task: dict) -> dict:
    """MoorDyn's state and its nodal forces and masses at one instant of the ramped sine of
    ``rthmt fem stiffness`` (period ``period_s``, stopped after ``stop_periods`` periods):
    per MoorDyn line (deck order) and node, position, velocity, net force, weight, drag
    (transverse + tangential), seabed force and the 3x3 mass matrix (structural + added)."""
    import math

    import numpy as np

    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    try:
        import moordyn
    except ImportError:
        raise SystemExit("moordyn is not installed (pip install moordyn)") from None
    from rthmt_mj.fem.stiffness import path_step, schedule

    x0 = np.array(task["x0"], float).reshape(-1, 3)
    k = {"x": 0, "y": 1, "z": 2}[task.get("axis", "x")]
    amp, period = float(task["amplitude_m"]), float(task["period_s"])
    omega = 2 * math.pi / period
    s, residual = init_checked(moordyn, task["deck"], x0, task.get("max_ic_residual_m_s2"),
                        task.get("deck_label"))
    pts = [moordyn.GetPoint(s, i + 1) for i in range(moordyn.GetNumberPoints(s))]
    force0 = [list(moordyn.GetPointForce(p)) for p in pts
              if moordyn.GetPointType(p) == moordyn.POINT_TYPE_COUPLED]
    dt, _, _ = schedule(period, task.get("dt_s"), 3, 1, 3)
    ramp_s = 3 * period
    n = int(round(task["stop_periods"] * period / dt))
    for i in range(n):
        t = i * dt
        xs, vs = path_step(t + dt, dt, amp, omega, ramp_s)
        x = x0.copy()
        x[:, k] += xs
        v = np.zeros_like(x0)
        v[:, k] = vs
        moordyn.Step(s, x.ravel(), v.ravel(), t, dt)
    names = {"pos": "GetLineNodePos", "vel": "GetLineNodeVel", "force": "GetLineNodeForce",
             "weight": "GetLineNodeWeight", "drag": "GetLineNodeDrag",
             "seabed": "GetLineNodeSeabedForce", "mass": "GetLineNodeM"}
    lines = []
    for j in range(moordyn.GetNumberLines(s)):
        line = moordyn.GetLine(s, j + 1)
        nodes = moordyn.GetLineNumberNodes(line)
        lines.append({key: [np.array(getattr(moordyn, f)(line, i), float).tolist()
                            for i in range(nodes)] for key, f in names.items()})
    moordyn.Close(s)
    return {"time_s": n * dt, "dt_s": dt, "lines": lines, "ic_residual_m_s2": residual,
            "force0_N": force0}


def node_state(task: dict, timeout_s: float = 600.0) -> dict:
    """MoorDyn's nodal state and forces (see _node_state_child) in a child process."""
    return run(dict(task, mode="node_state"), timeout_s)


def stiffness(task: dict, timeout_s: float = 3600.0) -> dict:
    """MoorDyn's dynamic stiffness (see _stiffness_child) in a child process."""
    return run(dict(task, mode="stiffness"), timeout_s)


if __name__ == "__main__":
    task = json.loads(sys.stdin.read())
    child = {"stiffness": _stiffness_child, "node_state": _node_state_child}
    result = child.get(task.get("mode"), _child)(task)
    with open(task["out"], "w") as fh:
        json.dump(result, fh)
