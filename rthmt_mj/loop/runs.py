"""RTHMT runs as the CLI makes them: the hybrid loop, its criteria, the numerical reference,
the pull-out and the stability map. Each returns the metrics for summary.json."""
from __future__ import annotations


import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from ..experiments.metrics import lag_ms
from ..fem.system import MooringSystem
from ..record.timeseries import TimeSeriesWriter, read_timeseries
from ..scaling import for_scenario
from ..scenario import Scenario
from . import criteria
from .hybrid import CHANNELS, HybridRun, deck_path
from .reference import FloatingHull, PointMass, simulate


def _columns(table) -> dict:
    return {k: table.column(k).to_numpy() for k in table.column_names}


def rthmt_metrics(s: Scenario, result, data: dict) -> tuple[dict, dict]:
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
        # the force wanted now is the FEM's force for the carriage's present motion; with
        # delay compensation the FEM sees the surge predicted delay_compensation_s ahead, so
        # its force is that many cycles early (a time shift, for a time-invariant FEM)
        command = data["force_command_n"]
        if s.rthmt.delay_compensation:
            from .plc_setup import delay_compensation_horizon_s

            shift = int(round(delay_compensation_horizon_s(s) / dt))
            if shift:
                command = np.concatenate([np.full(shift, command[0]), command[:-shift]])
        m.update(criteria.tracking(command[window], data["force_achieved_n"][window], dt))
        # the mooring drive's set point against its actual position, as fig. 8.7 compares them
        m["drive_lag_ms"] = lag_ms(data["target_left_m"][window],
                                  data["drive_left_m"][window], dt)
        holds = criteria.hold_lengths(data["force_command_n"][window])
        if len(holds):
            m["link_hold_ms"] = {"mean": float(holds.mean() * dt * 1e3),
                                 "min": float(holds.min() * dt * 1e3),
                                 "max": float(holds.max() * dt * 1e3)}
    else:
        m.update({"J1_ms": None, "J2": None, "J3": None})
    delays = np.array(result.link_delays_s)
    m["link_delay_ms"] = float(delays.mean() * 1e3) if len(delays) else None
    reference = {}
    start = result.release_time_s if result.release_time_s is not None else result.run_time_s
    i0 = int(np.searchsorted(t, start + 0.5 * dt))
    if s.reference.enabled and i0 < len(t) - 10:
        fem = MooringSystem.from_moordyn(deck_path(s), elements_per_line=s.fem.elements_per_line or None,
                                         friction=s.fem.seabed_friction)
        k = s.rig.spring_stiffness_n_per_m
        env0 = data["target_right_m"][i0]
        env = k * (data["target_right_m"] - env0)
        surge0 = float(data["surge_true_m"][i0])
        scales = for_scenario(s)
        if s.rig.model == "hull_in_water.xml":
            # the same hull in the same waves (same seed), the force at its deck hooks
            floater = FloatingHull(s, scales, surge0, float(data["heave_m"][i0]),
                                   float(data["pitch_rad"][i0]), float(t[i0]))
        else:
            floater = PointMass(s.rig.carriage_mass_kg, surge0)
        ref = simulate(fem, floater, surge0, env[i0:], dt, s.reference.fem_step_s, scales)
        reference = {"t_s": t[i0:], "surge_m": ref}
        stop = int(np.searchsorted(t, end)) - i0
        # the floater's true surge, not the sensor's: with optical tracking the PLC's surge
        # is a filtered, delayed measurement (the encoder's differs by its 1 um bit)
        true = data["surge_true_m"]
        if stop > 100:
            m.update(criteria.response(true[i0:i0 + stop], ref[:stop]))
        if s.rthmt.decay_release_m:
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
    for key in ("J1_ms", "J2", "J3", "J4", "J5"):
        m.setdefault(key, None)
    return m, reference


def run_rthmt(s: Scenario, run_dir, observer=None, progress=None, ads=None) -> dict:
    """``ads``: (ip, port, Symbols[, engine, cpu]) to serve the PLC over ADS and run in real time, the FEM
    being an external `rthmt bridge`."""
    writer = TimeSeriesWriter(run_dir.timeseries, CHANNELS)
    hybrid = HybridRun(s, writer)
    hybrid.observer = observer
    hybrid.progress = progress
    server = None
    if ads is not None:
        from ..bridge.server import TwinADSServer

        ip, port, symbols, *options = ads  # options: engine, server CPU
        server = TwinADSServer(hybrid.plc, symbols, ip, port, *options)
        hybrid.external = server
        hybrid.realtime = True
        server.start()
    if observer is not None:
        observer.seabed(hybrid.fem.env.depth_m, 1500.0)
    import time

    wall = time.perf_counter()
    try:
        result = hybrid.run()
        loop_wall = time.perf_counter() - wall
    finally:
        writer.close()
        if server is not None:
            server.end_run()
            server.stop()
    data = _columns(read_timeseries(run_dir.path))
    metrics, reference = rthmt_metrics(s, result, data)
    metrics["loop_real_time_factor"] = float(data["t_s"][-1]) / loop_wall
    if reference:
        pq.write_table(pa.table(reference), run_dir.path / "reference.parquet")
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
    sym_pull = plc.symbol("ReadSurgePos.PULLOUT")
    sym_step = plc.symbol("ReadSurgePos.pulloutStep")
    sym_emt = plc.symbol("ReadSurgePos.EMT")
    sym_from = plc.symbol("GVL.FromPlc")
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


def run_stability_map(s: Scenario, run_dir) -> dict:
    """Carriage mass against link latency: each cell a short RTHMT run, stable or tripped,
    beside the boundary of the linearized delay model (rthmt_mj.loop.stability)."""
    import dataclasses

    from .stability import critical_mass, identify_fem, predicted_stable

    cells = []
    for mass in s.map.masses_kg:
        for latency in s.map.latencies_s:
            cell = dataclasses.replace(
                s, duration_s=s.map.duration_s,
                rig=dataclasses.replace(s.rig, carriage_mass_kg=mass),
                link=dataclasses.replace(s.link, latency_s=latency),
                reference=dataclasses.replace(s.reference, enabled=False))
            result = HybridRun(cell).run()
            cells.append({"mass_kg": mass, "latency_s": latency,
                          "stable": result.outcome == "completed",
                          "trip_time_s": result.trip_time_s})
    fem_model = identify_fem(s)
    for cell in cells:
        cell["predicted_stable"] = predicted_stable(s, fem_model, cell["mass_kg"], cell["latency_s"])
    agree = sum(c["stable"] == c["predicted_stable"] for c in cells)
    lat_max = max(s.map.latencies_s)
    boundary = [(lat, critical_mass(s, fem_model, lat))
                for lat in np.linspace(0.0, lat_max, 25)]
    pq.write_table(pa.table({k: [c[k] for c in cells] for k in
                             ("mass_kg", "latency_s", "stable", "predicted_stable")}),
                   run_dir.path / "stability_map.parquet")
    return {"outcome": "completed", "cells": cells, "fem_linear_model": fem_model,
            "boundary": boundary, "agreement": agree / len(cells), "simulated_time_s": None}
