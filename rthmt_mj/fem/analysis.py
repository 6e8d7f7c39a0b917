"""Analyses behind ``rthmt fem``: statics, restoring curve, prescribed-motion dynamics, bench.

Plain functions of a deck path returning JSON-ready dicts (full scale, SI)."""
from __future__ import annotations

import math
import time

import numpy as np

from .system import MooringSystem, translate

AXES = {"x": 0, "y": 1, "z": 2}


def _system(deck: str, **mesh) -> MooringSystem:
    return MooringSystem.from_moordyn(deck, **mesh)


def statics(deck: str, **mesh) -> dict:
    ms = _system(deck, **mesh)
    ms.initialize()
    return {"fairlead_tension_N": ms.fairlead_tensions().tolist(),
            "anchor_tension_N": ms.anchor_tensions().tolist(),
            "coupled_force_N": ms.coupled_forces().reshape(-1, 3).tolist()}


def restoring(deck: str, axis: str, offsets_m: list[float], profiles: bool = True,
              start_m=None, **mesh) -> dict:
    """Static force on all coupled points together, moved rigidly by each offset, its slope
    (the restoring stiffness), and per line the fairlead and anchor tensions, the grounded and
    suspended lengths and the touchdown point (rthmt_mj.fem.profiles). Each offset starts from
    the equilibrium of the previous one (continuation outwards from the offset nearest 0).

    ``force_N``: (3 per offset) the lines' force on the coupled points; ``stiffness_N_per_m``:
    -dF_axis/d offset by central differences of the curve (one-sided at its ends).
    ``start_m``: (dx, dy) the offsets are counted from (default: the deck's fairleads)."""
    from .profiles import line_profile

    ms = _system(deck, **mesh)
    x0 = ms.coupled_x0.reshape(-1, 3).copy()
    if start_m is not None:
        x0[:, :len(start_m)] += np.asarray(start_m, float)
    ms.initialize(x0.ravel())
    k = AXES[axis]
    order = np.argsort(offsets_m)
    # start the sweep at the offset nearest zero and go outwards both ways
    start = int(np.argmin(np.abs(np.asarray(offsets_m)[order])))
    forces: dict[int, list[float]] = {}
    lines: dict[int, list[dict]] = {}
    state = (ms.X.copy(), ms.T.copy(), ms.F.copy())
    for sweep in (order[start:], order[:start][::-1]):
        ms.X, ms.T, ms.F = state[0].copy(), state[1].copy(), state[2].copy()
        for i in sweep:
            x, _ = translate(x0, offsets_m[i], axis=k)
            f = ms.resolve_statics(x.ravel()).reshape(-1, 3).sum(axis=0)
            forces[int(i)] = f.tolist()
            if profiles:
                lines[int(i)] = [line_profile(ms, n) for n in range(ms.n_lines)]
    offsets = [float(o) for o in offsets_m]
    f_axis = np.array([forces[i][k] for i in range(len(offsets))])
    out = {"deck": str(deck), "axis": axis, "offsets_m": offsets,
           "force_N": [forces[i] for i in range(len(offsets))],
           "force_axis_N": f_axis.tolist()}
    if len(offsets) >= 2:
        srt = np.argsort(offsets)
        slope = np.empty(len(offsets))
        slope[srt] = -np.gradient(f_axis[srt], np.asarray(offsets)[srt])
        out["stiffness_N_per_m"] = slope.tolist()
    if profiles:
        names = ("fairlead_tension_N", "anchor_tension_N", "grounded_length_m",
                 "suspended_length_m", "touchdown_from_anchor_m")
        out["lines"] = [{"line": n + 1, **{key: [lines[i][n][key] for i in range(len(offsets))]
                                           for key in names}}
                        for n in range(ms.n_lines)]
        out["profiles_xyz_m"] = [[lines[i][n]["nodes_xyz_m"] for n in range(ms.n_lines)]
                                 for i in range(len(offsets))]
    return out


def horizontal_equilibrium(fem: MooringSystem, tol_n: float = 100.0, step_m: float = 0.5,
                           max_iterations: int = 12) -> tuple[float, float]:
    """The (dx, dy) offset of the coupled points (full scale, m) at which the lines' net
    horizontal force vanishes: where an unloaded floater rests on its mooring. Newton with a
    finite-difference Jacobian; each evaluation is a static solve."""
    x0 = fem.coupled_x0.reshape(-1, 3).copy()

    def force(d):
        f = fem.initialize(translate(x0, d)[0].ravel()).reshape(-1, 3)
        return np.array([f[:, 0].sum(), f[:, 1].sum()])

    d = np.zeros(2)
    f = force(d)
    for _ in range(max_iterations):
        if np.abs(f).max() < tol_n:
            break
        jac = np.column_stack([(force(d + step_m * e) - f) / step_m for e in np.eye(2)])
        d = d - np.linalg.solve(jac, f)
        f = force(d)
    else:
        raise RuntimeError(f"no horizontal equilibrium within {max_iterations} iterations "
                           f"(net force {f} N)")
    return float(d[0]), float(d[1])


def prescribed_motion(t: float, amplitude_m: float, period_s: float, ramp_s: float
                      ) -> tuple[float, float]:
    """x = A r(t) sin(2 pi t / T), r rising linearly 0 -> 1 over ramp_s; (x, dx/dt)."""
    w = 2 * math.pi / period_s
    if ramp_s > 0 and t < ramp_s:
        r, dr = t / ramp_s, 1.0 / ramp_s
    else:
        r, dr = 1.0, 0.0
    return (amplitude_m * r * math.sin(w * t),
            amplitude_m * (dr * math.sin(w * t) + r * w * math.cos(w * t)))


def dynamic(deck: str, axis: str, amplitude_m: float, period_s: float, ramp_s: float,
            duration_s: float, dt_s: float = 0.05, out_path=None, **mesh) -> dict:
    """Prescribed ramped sine of all coupled points; with ``out_path`` the deck's OUTPUTS (or
    fairlead and anchor tensions) every step as Parquet (rthmt_mj.fem.outputs)."""
    ms = _system(deck, **mesh)
    ms.initialize()
    recorder = None
    if out_path is not None:
        from .outputs import Recorder

        recorder = Recorder(ms)
        recorder.sample(ms, 0.0)
    x0 = ms.coupled_x0.reshape(-1, 3)
    k = AXES[axis]
    n = int(round(duration_s / dt_s))
    keep_from = duration_s - 2 * period_s
    tmax = np.full(ms.n_lines, -np.inf)
    tmin = np.full(ms.n_lines, np.inf)
    fmax, fmin = -np.inf, np.inf
    for i in range(n):
        t = i * dt_s
        s, ds = prescribed_motion(t, amplitude_m, period_s, ramp_s)
        x, v = translate(x0, s, ds, k)
        f = ms.step(x.ravel(), v.ravel(), t, dt_s).reshape(-1, 3)
        if recorder is not None:
            recorder.sample(ms, t + dt_s)
        if t + dt_s >= keep_from - 1e-9:
            ten = ms.fairlead_tensions()
            tmax = np.maximum(tmax, ten)
            tmin = np.minimum(tmin, ten)
            fx = float(f[:, 0].sum())
            fmax, fmin = max(fmax, fx), min(fmin, fx)
    result = {"fairlead_tension_max_N": tmax.tolist(), "fairlead_tension_min_N": tmin.tolist(),
              "force_x_max_N": fmax, "force_x_min_N": fmin}
    if recorder is not None:
        result["out"] = str(recorder.write(out_path))
        result["channels"] = [f"{n}_{u}" for n, u, _ in recorder.channels]
    return result


def bench(deck: str, duration_s: float = 60.0, dt_s: float = 0.1, amplitude_m: float = 5.0,
          period_s: float = 20.0, **mesh) -> dict:
    """Real-time factor (simulated s per wall s) and step latency of our FEM under a ramped
    surge sine. The kernels are loaded (or compiled, the first time) before the timed steps, as
    the loop does: a first run after the kernels changed no longer times numba's compile."""
    ms = _system(deck, **mesh)
    ms.warm_up()
    x0 = ms.coupled_x0.reshape(-1, 3)
    n = int(round(duration_s / dt_s))
    lat = np.empty(n)
    lat_cpu = np.empty(n)
    wall0 = time.perf_counter()
    cpu0 = time.thread_time()
    for i in range(n):
        t = i * dt_s
        s, ds = prescribed_motion(t, amplitude_m, period_s, period_s)
        x, v = translate(x0, s, ds, 0)
        t0, c0 = time.perf_counter(), time.thread_time()
        ms.step(x.ravel(), v.ravel(), t, dt_s)
        lat[i] = time.perf_counter() - t0
        lat_cpu[i] = time.thread_time() - c0
    wall = time.perf_counter() - wall0
    cpu = time.thread_time() - cpu0
    return {"elements": int(len(ms.mesh.L0)), "lines": ms.n_lines, "dt_s": dt_s,
            "simulated_s": duration_s, "wall_s": wall, "cpu_s": cpu,
            "real_time_factor": duration_s / wall,
            # on this thread's CPU time: the same on a loaded machine (the wall holds waits)
            "real_time_factor_cpu": duration_s / cpu,
            "step_p50_ms": float(np.percentile(lat, 50) * 1e3),
            "step_p99_ms": float(np.percentile(lat, 99) * 1e3),
            # each step's CPU time: its latency without the waits for a core (a shared machine)
            "step_cpu_p50_ms": float(np.percentile(lat_cpu, 50) * 1e3),
            "step_cpu_p99_ms": float(np.percentile(lat_cpu, 99) * 1e3),
            "fairlead_tension_N": ms.fairlead_tensions().tolist()}
