"""RTHMT runs as the CLI makes them: the hybrid loop, its criteria, the numerical reference,
the pull-out and the stability map. Each returns the metrics for summary.json."""
from __future__ import annotations

import math

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from .dry_metrics import lag_ms
from ..record.timeseries import TimeSeriesWriter, read_timeseries
from ..rig.package import package_of
from ..rig.springs import environmental_stiffness_n_per_m, springs_of
from ..plc.watch import watch_channels
from ..scaling import for_scenario
from ..scenario import Scenario
from . import criteria
from ..loop.hybrid import CHANNELS, HybridRun, deck_path, fem_system
from ..loop.plc_setup import software_limits_m
from ..loop.reference import FloatingHull, PointMass, desired_force, simulate


def _columns(table) -> dict:
    return {k: table.column(k).to_numpy() for k in table.column_names}


def desired_series(s: Scenario, data: dict, start_s: float, stop_i: int,
                   x0_coupled=None) -> np.ndarray:
    """The benchmark's desired force for the first ``stop_i`` samples (NaN before the FEM
    started): a fresh FEM of the run's deck and mesh along the carriage's true position,
    put in the encoder's frame (the FEM's surge is the encoder's, zeroed at start-up)."""
    t = data["t_s"][:stop_i]
    x = data["carriage_position_m"][:stop_i]
    i0 = int(np.searchsorted(t, start_s - 1e-9))
    offset = float(np.median(x[i0:] - data["surge_m"][i0:stop_i]))
    fem = fem_system(s)
    return desired_force(fem, t, x - offset, start_s, s.link.step_s / s.link.substeps,
                         for_scenario(s), x0_coupled=x0_coupled)


def achieved_channel(s: Scenario) -> str:
    """The achieved force the criteria judge: what the force rings read where the rig's
    drives on the coupled axis have rings (the benchmark's, Silva et al. 2020), else the
    springs' true force (a rig without load cells: the twin's physics)."""
    pkg = package_of(s.rig)
    axis = pkg.coupled[0].axis
    has_rings = any(d.signals.get("ring") for d in pkg.drives if d.axis == axis)
    return "ring_mooring_n" if has_rings else "force_achieved_n"


def rthmt_metrics(s: Scenario, result, data: dict, x0_coupled=None) -> tuple[dict, dict]:
    """The criteria of a 1-DOF run (N DOF: rthmt_mj.procedures.dof_metrics) and its numerical
    reference series; ``x0_coupled``: where the run's FEM started (default: the deck's)."""
    t = data["t_s"]
    dt = s.cycle_s
    m = {"outcome": result.outcome, "trip_cause": result.trip_cause,
         "trip_time_s": result.trip_time_s, "drives_off_time_s": result.drives_off_time_s,
         "end_stop_time_s": result.end_stop_time_s, "fem_error": result.fem_error,
         "fem_steps": result.fem_steps, "start_up": [f"{ts:.3f} s {name}" for ts, name in result.sequence]}
    ramp_end = result.run_time_s + s.rthmt.rampstep_cycles * dt
    end = result.trip_time_s if result.trip_time_s is not None else t[-1]
    window = (t >= ramp_end) & (t <= end)
    if window.sum() > 1000:
        # the benchmark (Silva et al. 2020): achieved = the force rings as SurgeForce combines
        # them, desired = a fresh FEM driven along the carriage's recorded motion
        m.update(criteria.command_spring_diagnostics(data["force_command_n"][window],
                                                     data["force_achieved_n"][window], dt))
        stop_i = int(np.searchsorted(t, end, side="right"))
        desired = desired_series(s, data, result.start_time_s + dt, stop_i, x0_coupled)
        data["force_desired_n"] = np.concatenate([desired, np.full(len(t) - stop_i, np.nan)])
        # the window where the desired force exists (the fresh FEM ends on its last whole step)
        w = window[:stop_i] & np.isfinite(desired)
        ring = data[achieved_channel(s)][:stop_i][w]
        m.update(criteria.tracking(desired[w], ring, dt))
        # J1's parts, measured on the run (diagnostics): link + FEM, mooring drive, ring
        m["lag_parts_ms"] = criteria.lag_parts(desired[w], data["force_command_n"][:stop_i][w],
                                               data["force_achieved_n"][:stop_i][w], ring, dt)
        # the mooring drive's set point against its actual position, as fig. 8.7 compares them
        drive_lag = lag_ms(data["target_left_m"][window], data["drive_left_m"][window], dt)
        m["drive_lag_ms"] = None if math.isnan(drive_lag) else drive_lag
        holds = criteria.hold_lengths(data["force_command_n"][window])
        if len(holds):
            m["link_hold_ms"] = {"mean": float(holds.mean() * dt * 1e3),
                                 "min": float(holds.min() * dt * 1e3),
                                 "max": float(holds.max() * dt * 1e3)}
    else:
        m.update({"J1_ms": None, "J2_pct": None, "J3_pct": None})
    delays = np.array(result.link_delays_s)
    m["link_delay_ms"] = float(delays.mean() * 1e3) if len(delays) else None
    reference = {}
    start = result.release_time_s if result.release_time_s is not None else result.run_time_s
    i0 = int(np.searchsorted(t, start + 0.5 * dt))
    if s.reference.enabled and i0 < len(t) - 10:
        fem = fem_system(s)
        # the wave maker's share: its spring's stiffness times its set point's travel (the
        # 1-DOF layout's target_right_m is the environmental drive's; 0 without one)
        pkg = package_of(s.rig)
        k = environmental_stiffness_n_per_m(pkg, springs_of(pkg, s.rig), pkg.coupled[0].axis)
        env0 = data["target_right_m"][i0]
        env = k * (data["target_right_m"] - env0)
        surge0 = float(data["surge_true_m"][i0])
        scales = for_scenario(s)
        if package_of(s.rig).in_water:
            # the same hull in the same waves (same seed), the force at its deck hooks
            floater = FloatingHull(s, scales, surge0, float(data["heave_m"][i0]),
                                   float(data["pitch_rad"][i0]), float(t[i0]))
        else:
            floater = PointMass(s.rig.carriage_mass_kg, surge0)
        ref = simulate(fem, floater, surge0, env[i0:], dt, s.reference.fem_step_s, scales,
                       x0_coupled=x0_coupled)
        reference = {"t_s": t[i0:], "surge_m": ref}
        stop = int(np.searchsorted(t, end)) - i0
        # J4/J5 over the same window as J1-J3 (after the start ramp, up to a trip), on the
        # floater's true surge, not the sensor's: with optical tracking the PLC's surge is a
        # filtered, delayed measurement (the encoder's differs by its 1 um bit)
        true = data["surge_true_m"]
        w = window[i0:i0 + stop]
        if w.sum() > 100:
            m.update(criteria.response(true[i0:i0 + stop][w], ref[:stop][w]))
        if result.release_time_s is not None:
            # equilibrium: where the carriage stood before the pull-out (zero mooring force)
            rest = float(data["surge_true_m"][int(np.searchsorted(t, result.run_time_s))])
            m["damping_ratio"] = criteria.damping_ratio(t[i0:i0 + stop],
                                                        true[i0:i0 + stop], rest)
            m["reference_damping_ratio"] = criteria.damping_ratio(t[i0:i0 + stop], ref[:stop],
                                                                  rest)
    if result.outcome == "tripped" and result.trip_time_s is not None:
        import dataclasses

        from ..record.trip_analysis import classify_trip

        m["trip_analysis"] = classify_trip(data, result.trip_time_s, result.trip_cause,
                                           dataclasses.asdict(s), result.fem_error,
                                           start_s=result.run_time_s or 0.0)
    for key in criteria.KEYS:
        m.setdefault(key, None)
    return m, reference


def run_rthmt(s: Scenario, run_dir, observer=None, progress=None, watch: list[str] = (),
              attachments=()) -> dict:
    """``watch``: PLC symbols recorded every cycle as columns of their own name.
    ``attachments``: what the twin mode attaches from outside (rthmt_mj/bridge/attach.py: the
    PLC served over ADS, the tracker's QTM stream), each with ``attach(hybrid)``,
    ``finish(result, hybrid)`` and ``stop()``."""
    hybrid = HybridRun(s)
    channels, hybrid.watched = watch_channels(hybrid.plc, list(watch))
    writer = TimeSeriesWriter(run_dir.timeseries, {**hybrid.channels, **channels})
    hybrid.writer = writer
    hybrid.observer = observer
    hybrid.progress = progress
    attached = []
    try:
        for item in attachments:
            item.attach(hybrid)
            attached.append(item)
        if observer is not None:
            observer.seabed(hybrid.fem.env.depth_m, 1500.0)
        import time

        from ..proctime import process_age_s

        loop_start_s = process_age_s()  # start-up cost: process start to the 1 ms loop
        loop_start_cpu_s = time.process_time()  # the same on the process's CPU time (load-proof)
        wall = time.perf_counter()
        result = hybrid.run()
        loop_wall = time.perf_counter() - wall
        for item in attached:
            item.finish(result, hybrid)
    finally:
        writer.close()
        for item in reversed(attached):
            item.stop()
    data = _columns(read_timeseries(run_dir.path))
    if hybrid.n_dof == 1:
        metrics, reference = rthmt_metrics(s, result, data, hybrid.x0_coupled)
    else:  # the criteria per coupled DOF
        from .dof_metrics import dof_metrics, dof_reference

        metrics = dof_metrics(s, result, data, hybrid)
        ref = dof_reference(s, hybrid, result, data)
        metrics.update(ref.get("metrics", {}))
        reference = ref.get("series", {})
    metrics["loop_real_time_factor"] = float(data["t_s"][-1]) / loop_wall
    if result.pacing is not None:  # a real-time run (the twin): how its 1 ms cycle held
        metrics["pacing"] = result.pacing
    metrics["loop_start_s"] = loop_start_s
    metrics["loop_start_cpu_s"] = loop_start_cpu_s
    metrics["loop_wall_s"] = loop_wall
    metrics["software_limits_m"] = software_limits_m(hybrid.plc, hybrid.package, s)
    if reference:
        pq.write_table(pa.table(reference), run_dir.path / "reference.parquet")
    if "force_desired_n" in data:  # the benchmark's two forces, for the report and checks
        pq.write_table(pa.table({"t_s": data["t_s"], "force_desired_n": data["force_desired_n"],
                                 "force_achieved_n": data[achieved_channel(s)]}),
                       run_dir.path / "criteria.parquet")
    metrics["simulated_time_s"] = float(data["t_s"][-1])
    return metrics


def run_pullout(s: Scenario, run_dir) -> dict:
    """The PLC's PULLOUT mode: the surge sent to the FEM ramps by pulloutStep per cycle with
    the carriage held; it pauses at every ``record_every_m`` for ``settle_cycles`` and the
    FEM's force is recorded there. Out to +max, then to -max."""
    p = s.pullout
    writer = TimeSeriesWriter(run_dir.timeseries, CHANNELS)
    hybrid = HybridRun(s, writer)
    plc = hybrid.plc
    # the package's pull-out mode ([link] pullout, pullout_step, pullout_encoder, pullout_surge)
    link = hybrid.package.link
    sym_pull, sym_step, sym_emt, sym_from = (
        plc.symbol(link[k]) for k in ("pullout", "pullout_step", "pullout_encoder", "pullout_surge"))
    targets = [i * p.record_every_m for i in range(1, int(round(p.max_offset_m / p.record_every_m)) + 1)]
    targets += [-x for x in [0.0] + targets]
    state = {"i": 0, "hold": 0, "records": [(0.0, None)], "acc": []}

    def hook(k, t):
        if k == 0:
            sym_emt.set(False)  # the carriage is held; the PLC's own surge drives the FEM
        if not hybrid.fem_active or state["i"] >= len(targets):
            return
        target = targets[state["i"]]
        x = sym_from.get()
        if state["hold"] > 0:
            state["hold"] -= 1
            # the lines' slowest modes ring on lightly damped: average the last quarter
            if state["hold"] < p.settle_cycles // 4:
                state["acc"].append(hybrid.last_fem_fx)
            if state["hold"] == 0:
                state["records"].append((x, float(np.mean(state["acc"]))))
                state["acc"] = []
                state["i"] += 1
            return
        if abs(target - x) <= p.step_m / 2:
            sym_pull.set(False)
            state["hold"] = p.settle_cycles
            return
        sym_step.set(p.step_m if target > x else -p.step_m)
        sym_pull.set(True)

    hybrid.cycle_hook = hook
    try:
        result = hybrid.run()
    finally:
        writer.close()
    recs = [(x, f) for x, f in state["records"] if f is not None]
    offsets_full = [for_scenario(s).length_to_full(x) for x, _ in recs]
    forces = [f for _, f in recs]
    from ..fem.analysis import restoring

    ref = restoring(str(deck_path(s)), "x", offsets_full,
                    elements_per_line=s.fem.elements_per_line or None)["force_N"]
    ref_fx = [f[0] for f in ref]
    scale = max(abs(f) for f in ref_fx) if ref_fx else 1.0
    dev = [abs(a - b) / max(abs(b), 0.1 * scale) for a, b in zip(forces, ref_fx)]
    pq.write_table(pa.table({"offset_full_m": offsets_full, "force_pullout_full_n": forces,
                             "force_statics_full_n": ref_fx}), run_dir.path / "restoring.parquet")
    return {"outcome": result.outcome, "offsets_full_m": offsets_full,
            "force_pullout_full_n": forces, "force_statics_full_n": ref_fx,
            "max_deviation": max(dev) if dev else None, "trip_cause": result.trip_cause}


def loop_band_rms(rows, band_hz, window_s: float) -> float:
    """RMS (N) of the command force (GVL.FromJava, CHANNELS' "command") band-passed to
    ``band_hz`` over the last ``window_s`` of the rows (a tripped run: up to the trip)."""
    from scipy.signal import butter, sosfiltfilt

    cols = [list(CHANNELS).index(c) for c in ("t_s", "force_command_n", "trip")]
    data = np.asarray([[r[i] for i in cols] for r in rows], float)
    t, cmd, tripped = data.T
    end = t[np.argmax(tripped > 0)] if tripped.any() else t[-1]
    dt = t[1] - t[0]
    sos = butter(4, band_hz, btype="band", fs=1.0 / dt, output="sos")
    keep = t <= end
    y = sosfiltfilt(sos, cmd[keep])
    last = t[keep] > end - window_s
    return float(np.std(y[last]))


GROWTH_FROM_S = 4.0  # after the 2 s command ramp (0.6-2.6 s) and its transient [choice]
GROWTH_WINDOW_S = 1.0
# the largest band RMS counted as small [choice: a third of the ~15 N limit cycle the 50-60 kg
# 2-DOF carriages settle in, five times its ~1 N noise floor]
GROWTH_LINEAR_LIMIT_N = 5.0


def loop_band_growth(t: np.ndarray, force: np.ndarray, end_s: float, band_hz,
                     period_s: float) -> dict:
    """The loop-band oscillation of a run's command ``force`` (N) up to ``end_s``: its RMS
    band-passed to ``band_hz`` over the last ``period_s`` (loop_band_rms's), over 1 s windows
    from GROWTH_FROM_S, and its growth rate (1/s): a line through log(RMS) of the windows up
    to the first above GROWTH_LINEAR_LIMIT_N (at least three). Positive: the small oscillation
    grows (the linear loop is unstable); near zero at the noise floor."""
    from scipy.signal import butter, sosfiltfilt

    dt = t[1] - t[0]
    keep = t <= end_s
    y = sosfiltfilt(butter(4, band_hz, btype="band", fs=1.0 / dt, output="sos"), force[keep])
    tk = t[keep]
    last = float(np.std(y[tk > end_s - period_s]))
    edges = np.arange(GROWTH_FROM_S, end_s - GROWTH_WINDOW_S + 1e-9, GROWTH_WINDOW_S)
    rms = [float(np.std(y[(tk >= a) & (tk < a + GROWTH_WINDOW_S)])) for a in edges]
    n = next((i + 1 for i, r in enumerate(rms) if r > GROWTH_LINEAR_LIMIT_N), len(rms))
    n = max(n, min(3, len(rms)))
    rate = (float(np.polyfit(edges[:n] + 0.5 * GROWTH_WINDOW_S, np.log(rms[:n]), 1)[0])
            if n >= 3 else None)
    return {"last_period_rms_n": last, "window_rms_n": rms, "growth_per_s": rate,
            "growth_windows": n}


KICK_PUSH_S = 0.01  # each push of the kick: a velocity step in 10 ms [choice: far shorter than the loop band's periods]
KICK_SETTLE_S = 0.5  # the kicked window starts after the pushes' forced response [choice]


def kick_force(s: Scenario, mass_kg: float, t: float) -> float:
    """The map's kick (map.kick_m_per_s, kick_s, kick_gap_s) on a floater of ``mass_kg`` at
    run time ``t`` (N): a push of kick_m_per_s at kick_s and its opposite kick_gap_s later,
    each over KICK_PUSH_S."""
    mp = s.map
    push = mass_kg * mp.kick_m_per_s / KICK_PUSH_S
    if mp.kick_s <= t < mp.kick_s + KICK_PUSH_S:
        return push
    if mp.kick_s + mp.kick_gap_s <= t < mp.kick_s + mp.kick_gap_s + KICK_PUSH_S:
        return -push
    return 0.0


def release_s(s: Scenario) -> float:
    """When the floater is free: the release (rthmt.run_s), after the decay's hand when the
    run pulls (loop.hybrid._Hand: the pull, then held for 1 s)."""
    pulls = list(s.rthmt.decay_release_dof_m) or [s.rthmt.decay_release_m]
    return s.rthmt.run_s + (s.rthmt.decay_pull_s + 1.0 if any(pulls) else 0.0)


def kicked_growth(t: np.ndarray, force: np.ndarray, end_s: float, band_hz,
                  kick_s: float) -> dict:
    """The growth rate (1/s) of a run's loop-band oscillation (the command ``force`` (N)
    band-passed to ``band_hz``) from the kick to the run's end ``end_s``: ln(late / kicked)
    over the time between, ``kicked`` its RMS over the 1 s from kick_s + KICK_SETTLE_S, ``late``
    over the last third of the time after that window. Whole thirds of the run, not one period:
    the envelope beats (the loop band's close modes, the slow mode on the lines) and a loop
    that grows slowly and then saturates, or decays and then jumps into a limit cycle, is
    judged by where it ends, not by its first seconds."""
    from scipy.signal import butter, sosfiltfilt

    dt = t[1] - t[0]
    keep = t <= end_s
    tk = t[keep]
    y = sosfiltfilt(butter(4, band_hz, btype="band", fs=1.0 / dt, output="sos"), force[keep])
    a = kick_s + KICK_SETTLE_S
    b = a + 1.0
    if end_s - b < 3.0:
        return {"kicked_rms_n": None, "late_rms_n": None, "growth_per_s": None}
    c = end_s - (end_s - b) / 3.0
    kicked = float(np.std(y[(tk >= a) & (tk < b)]))
    late = float(np.std(y[tk >= c]))
    rate = math.log(max(late, 1e-12) / max(kicked, 1e-12)) / (0.5 * (c + end_s) - 0.5 * (a + b))
    return {"kicked_rms_n": kicked, "late_rms_n": late, "growth_per_s": rate}


def probe_stable(s: Scenario, mass_kg: float, latency_s: float, duration_s: float) -> dict:
    """One short RTHMT run of ``s`` at that carriage mass and link latency: stable when it
    completes without a trip and, with map.oscillation_limit_n > 0, the command's oscillation
    in the loop's band over the last wave period stays below that limit. map.criterion
    "growth": the floater kicked (kick_force) and stable when it completes and the kicked
    oscillation's growth rate (kicked_growth) is at most map.growth_limit_per_s."""
    import dataclasses

    from ..errors import ConfigError

    cell = dataclasses.replace(
        s, kind="rthmt", duration_s=duration_s,
        rig=dataclasses.replace(s.rig, carriage_mass_kg=mass_kg),
        link=dataclasses.replace(s.link, latency_s=latency_s),
        reference=dataclasses.replace(s.reference, enabled=False))
    growth = s.map.criterion == "growth"
    run = HybridRun(cell)
    if growth and s.map.kick_m_per_s > 0:
        if s.map.kick_s < release_s(s):
            raise ConfigError(f"the kick at {s.map.kick_s} s comes before the floater is "
                              f"released ({release_s(s):.3g} s)", None, "map.kick_s")
        # after the release nothing else pushes the floater (before it the decay's hand
        # does): from then on the kick is the external force
        free_s = release_s(s)

        def kick(k, t):
            if t >= free_s:
                run.rig.external_force_n = kick_force(s, mass_kg, t)
        run.cycle_hook = kick
    result = run.run()
    completed = result.outcome == "completed"
    limit = s.map.oscillation_limit_n
    rms = loop_band_rms(result.rows, s.map.oscillation_band_hz, s.rthmt.wave_period_s)
    out = {"mass_kg": mass_kg, "latency_s": latency_s,
           "stable": completed and (limit <= 0 or rms <= limit),
           "completed": completed, "oscillation_rms_n": rms,
           "trip_time_s": result.trip_time_s}
    if growth:
        g = {"growth_per_s": None}
        if completed:
            cols = list(zip(*result.rows))
            t = np.asarray(cols[list(CHANNELS).index("t_s")])
            force = np.asarray(cols[list(CHANNELS).index("force_command_n")])
            g = kicked_growth(t, force, float(t[-1]), s.map.oscillation_band_hz, s.map.kick_s)
        out.update(g)
        rate = g["growth_per_s"]
        out["stable"] = completed and rate is not None and rate <= s.map.growth_limit_per_s
    return out


def bisect_critical_mass(probe, lo_kg: float, hi_kg: float, tol_kg: float) -> tuple[dict, list]:
    """Bisection on the carriage mass: ``probe(mass)`` -> dict with "stable". Returns
    ({"critical_mass_kg", "bracket_kg"}, probes); the critical mass is the bracket's middle,
    None with a note when the bracket's ends do not straddle the boundary."""
    probes = [probe(hi_kg)]
    if not probes[-1]["stable"]:
        return {"critical_mass_kg": None, "bracket_kg": [hi_kg, None],
                "note": f"unstable at mass_max_kg = {hi_kg}"}, probes
    probes.append(probe(lo_kg))
    if probes[-1]["stable"]:
        return {"critical_mass_kg": None, "bracket_kg": [None, lo_kg],
                "note": f"stable at mass_min_kg = {lo_kg}"}, probes
    while hi_kg - lo_kg > tol_kg:
        mid = 0.5 * (lo_kg + hi_kg)
        probes.append(probe(mid))
        if probes[-1]["stable"]:
            hi_kg = mid
        else:
            lo_kg = mid
    return {"critical_mass_kg": 0.5 * (lo_kg + hi_kg), "bracket_kg": [lo_kg, hi_kg]}, probes


def run_stability_map(s: Scenario, run_dir) -> dict:
    """The stability boundary: at each latency the twin's critical carriage mass by bisection
    (short RTHMT runs, stable or tripped) beside the linear model's (rthmt_mj.design.stability:
    drive loops, friction's equivalent damping, the link chain, K(i w) of the FEM)."""
    from ..design.stability import critical_mass, fem_stiffness, friction_damping, link_response

    mp = s.map
    model = fem_stiffness(s, amplitude_full_m=mp.stiffness_amplitude_full_m)
    rows, probes = [], []
    for latency in mp.latencies_s:
        twin, cells = bisect_critical_mass(
            lambda mass, latency=latency: probe_stable(s, mass, latency, mp.duration_s),
            mp.mass_min_kg, mp.mass_max_kg, mp.mass_tolerance_kg)
        link = link_response(s, model["freqs_hz"], latency)  # once for both models
        predicted = critical_mass(s, model, latency, link=link)
        for c in cells:
            c["predicted_stable"] = c["mass_kg"] > predicted
        probes += cells
        m_twin = twin["critical_mass_kg"]
        rows.append({"latency_s": latency, "twin_critical_mass_kg": m_twin,
                     "twin_bracket_kg": twin["bracket_kg"], "note": twin.get("note"),
                     "model_critical_mass_kg": predicted,
                     "model_no_friction_kg": critical_mass(s, model, latency, friction=False,
                                                           link=link),
                     "error_pct": 100.0 * (predicted - m_twin) / m_twin if m_twin else None})
    agree = sum(c["stable"] == c["predicted_stable"] for c in probes)
    lat_max = max(mp.latencies_s)
    boundary = [(float(lat), critical_mass(s, model, float(lat)))
                for lat in np.linspace(0.0, lat_max, 25)]
    pq.write_table(pa.table({k: [c[k] for c in probes] for k in
                             ("mass_kg", "latency_s", "stable", "completed",
                              "oscillation_rms_n", "predicted_stable")}),
                   run_dir.path / "stability_map.parquet")
    _boundary_plot(rows, boundary, run_dir.path / "stability_boundary.png")
    errors = [abs(r["error_pct"]) for r in rows if r["error_pct"] is not None]
    return {"outcome": "completed", "critical_mass": rows, "cells": probes,
            "stability_criterion": ("completes without a trip" if mp.oscillation_limit_n <= 0
                                    else "completes without a trip, command's RMS in "
                                    f"{mp.oscillation_band_hz} Hz over the last wave period "
                                    f"<= {mp.oscillation_limit_n} N"),
            "fem_linear_model": model, "friction_damping_n_s_per_m": friction_damping(s, model),
            "boundary": boundary, "agreement": agree / len(probes),
            "max_error_pct": max(errors) if errors else None, "simulated_time_s": None}


def _boundary_plot(rows, boundary, path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.5))
    lat = [r["latency_s"] * 1e3 for r in rows]
    def half_bracket(r):
        lo, hi = r["twin_bracket_kg"]
        return 0.5 * (hi - lo) if lo is not None and hi is not None else 0.0

    ax.errorbar(lat, [r["twin_critical_mass_kg"] or np.nan for r in rows],
                yerr=[half_bracket(r) for r in rows], fmt="o", capsize=3,
                label="twin (bisection)")
    ax.plot([b[0] * 1e3 for b in boundary], [b[1] for b in boundary], "k-",
            label="linear model")
    ax.set_xlabel("link latency [ms]")
    ax.set_ylabel("critical carriage mass [kg]")
    ax.set_title("Stability boundary: lighter carriages run away")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
