"""The RTHMT co-simulation: MuJoCo rig (physics step), PLC (1 ms), link and FEM (link step),
for any rig package (rigs/NAME) with N coupled degrees of freedom (rig.toml [[coupled]]: the
dry rig's and the hull's surge, the 2-DOF rig's surge and sway, 1 to 6).

One PLC cycle: the rig's sensors fill the %I* image, the link hands the PLC the force (one per
coupled DOF, its [[coupled]] from_fem) that has arrived by now (zero-order hold), the PLC
scans, every link step each DOF's displacement (to_fem) goes to the FEM, and the %Q* image
(control words, set points) drives the rig through one cycle of physics. The FEM runs at
full scale; rthmt_mj.scaling converts its clock. Model scale elsewhere.

What a run records: rthmt_mj.loop.rows (``CHANNELS`` for one coupled DOF, the names tests,
recorders and reports use; per DOF ``surge_m``, ``sway_m``, ``force_command_x_n``, ... for N).
Where the FEM's coupled points start: the deck's fairleads, or the lines' horizontal
equilibrium when the package says ``fem_start = "equilibrium"`` (the 2-DOF rig's as-built
16 lines do not balance at their nominal fairleads).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import ConfigError
from ..fem.system import MooringSystem, translate
from ..pacing import Pacer
from ..shipped import SCENARIOS_DIR
from ..rig.drive import STATUS_FOLLOWING, STATUS_TORQUE
from ..rig.optical import uses_tracking
from ..rig.concepts import make_rig
from ..rig.excitation import dof_input_series
from ..rig.package import in_water, package_of
from ..rig.springs import environmental_stiffness_n_per_m
from ..scaling import check_plc_scales, for_scenario
from ..scenario import Scenario
from ..link.coupling import FemCoupling
from ..water.spectrum import irregular_force_series
from ..link.model import Link
from .hand import Hand, decay_pulls
from .plc_constants import package_constants, write_rig_constants
from .plc_setup import package_plc, start_up
from .rows import CHANNELS, channels_of, dof_row, one_dof_row, one_dof_scene
from .tracking import TrackingInLoop

__all__ = ["CHANNELS", "HybridResult", "HybridRun", "coupled_start", "decay_pulls", "deck_path",
           "fem_system", "mooring_state"]



def deck_path(scenario: Scenario) -> Path:
    path = Path(scenario.fem.deck)
    return path if path.is_absolute() else SCENARIOS_DIR / path


def fem_system(scenario: Scenario):
    """The scenario's numerical substructure: our FEM (``fem.backend = "rthmt"``) or MoorDyn
    in a worker process (``"moordyn"``, rthmt_mj.fem.moordyn_backend; the deck's own mesh
    and dtM, seabed friction as the deck sets it)."""
    if scenario.fem.backend == "moordyn":
        from ..fem.moordyn_backend import MoorDynSystem

        return MoorDynSystem(deck_path(scenario))
    return MooringSystem.from_moordyn(deck_path(scenario),
                                      elements_per_line=scenario.fem.elements_per_line or None,
                                      friction=scenario.fem.seabed_friction)


def coupled_start(scenario: Scenario, package, fem):
    """Where the FEM's coupled points start (full scale, (n, 3)): the deck's fairleads, or
    the lines' horizontal equilibrium for a package with ``fem_start = "equilibrium"``. The
    loop's and the ADS bridge's (bridge/client.py) FEM start here alike."""
    x0 = fem.coupled_x0.reshape(-1, 3).copy()
    if package.fem_start == "equilibrium":
        # the floater at rest on its springs is the platform at rest on its mooring: the
        # coupled points start from the lines' horizontal equilibrium (our statics)
        if scenario.fem.backend != "rthmt":
            raise ConfigError(f"the rig package {package.source} starts the FEM at the lines' "
                              "horizontal equilibrium: our FEM only", None, "fem.backend")
        from ..fem.analysis import horizontal_equilibrium

        x0, _ = translate(fem.coupled_x0, horizontal_equilibrium(fem))
    return x0


def mooring_state(fem: MooringSystem):
    """Node positions and tensions of every line, full scale, for the viewer."""
    lines, tensions = [], []
    for i in range(fem.n_lines):
        lines.append(fem.node_positions(i))
        ten = fem.node_tensions(i)
        tensions.append(np.append(ten, ten[-1]))
    return lines, tensions, 2.0 * max(float(np.max(fem.fairlead_tensions())), 1.0)


def rig_masses(rig, s) -> list:
    """What moves along each coupled DOF (the floater and its yoke)."""
    return list(getattr(rig, "axis_mass_kg", None) or [s.rig.carriage_mass_kg] * len(rig.model.q_axis))


@dataclass
class HybridResult:
    outcome: str = "completed"
    trip_cause: str | None = None
    trip_time_s: float | None = None
    end_stop_time_s: float | None = None
    drives_off_time_s: float | None = None
    fem_error: str | None = None
    rows: list = field(default_factory=list)
    sequence: list = field(default_factory=list)
    start_time_s: float = 0.0
    run_time_s: float = 0.0
    release_time_s: float | None = None
    fem_steps: int = 0
    link_delays_s: list = field(default_factory=list)
    # a real-time run's pacing (rthmt_mj/pacing.py Pacer.stats): cycles, late ones, overruns
    pacing: dict | None = None


def note_trip(result: HybridResult, plc, cause_code: int, causes: dict, t_s: float,
              observer=None) -> None:
    """The first trip of a run into its result: failed (the PLC stopped on an exception) or
    tripped (the ST program's TripCause, with the FEM's error if it had one)."""
    result.trip_time_s = t_s
    if plc.stopped:
        result.outcome, result.trip_cause = "failed", f"PLC stopped: {plc.fault}"
    else:
        result.outcome = "tripped"
        result.trip_cause = causes.get(cause_code, f"trip cause {cause_code}")
        if result.fem_error:
            result.trip_cause += f" ({result.fem_error})"
    if observer is not None:
        observer.event(t_s, f"trip: {result.trip_cause}")


class HybridRun:
    """The loop of a scenario's rig package, N coupled DOFs (``n_dof``). ``external``: an
    object with sync_in() -> bool and sync_out(), the numerical side over ADS
    (rthmt_mj.bridge.server) instead of the in-process link and FEM; ``realtime`` paces the
    loop to the wall clock, one PLC cycle per cycle_s. ``channels``: what it records."""

    def __init__(self, scenario: Scenario, writer=None, external=None, realtime: bool = False):
        s = scenario
        self.s = s
        self.rng = np.random.default_rng(s.seed)
        self.scales = for_scenario(s)
        # the rig package: its model, PLC, I/O map, link symbols, start-up and trip causes; its
        # actuation (issue 18: springs, force, cable) picks the rig class
        self.package = pkg = package_of(s.rig)
        self.n_dof = len(pkg.coupled)
        self.channels = channels_of(pkg)
        self.rig = make_rig(s, pkg, s.cycle_s, rng=self.rng, water=s.water,
                            scales=self.scales, seed=s.seed)
        self.plc = package_plc(pkg, s.cycle_s, s.rthmt.plc_sources, s.rthmt.plc_engine)
        # the scenario's scales go into the PLC, as an operator sets them in TwinCAT
        self.plc.write(pkg.scales["length"], self.scales.length)
        self.plc.write(pkg.scales["force"], self.scales.force)
        check_plc_scales(self.plc, self.scales, pkg.scales)
        # the rig's springs, offsets, limits and feed-forward too (rthmt_mj/loop/plc_constants)
        write_rig_constants(self.plc, package_constants(pkg, s))
        # in water the floater's surge comes from optical tracking (rthmt_mj/loop/tracking)
        mdl = self.rig.model
        self.tracking = (TrackingInLoop(s, self.plc, mdl.model, mdl.data, mdl.floater_body, pkg)
                         if uses_tracking(s.tracking, in_water(s.rig)) else None)
        self.fem = fem_system(s)
        self.fem.warm_up()  # the kernel's first call must not land inside the 1 ms loop
        self.x0_coupled = coupled_start(s, pkg, self.fem)
        self.link = Link(s.link, s.cycle_s, self.rng)
        self.writer = writer
        self.sequence = start_up(pkg, s)
        p, link_sym = self.plc, pkg.link
        # the link symbols per coupled DOF ([[coupled]]); the first DOF's by their 1-DOF names
        self.sym_to_fem = [p.symbol(c.link["to_fem"]) for c in pkg.coupled]
        self.sym_from_fem = [p.symbol(c.link["from_fem"]) for c in pkg.coupled]
        self.sym_position = [p.symbol(c.link["position"]) for c in pkg.coupled]
        self.sym_command = [p.symbol(c.link["command"]) for c in pkg.coupled]
        self.sym_force, self.sym_surge_full = self.sym_from_fem[0], self.sym_to_fem[0]
        self.sym_surge, self.sym_cmd = self.sym_position[0], self.sym_command[0]
        self.sym_time = p.symbol(link_sym["fem_time"])
        self.sym_trip = p.symbol(link_sym["trip"])
        self.sym_cause = p.symbol(link_sym["trip_cause"])
        self.sym_fault = p.symbol(link_sym["fault"])
        self.sym_series = p.symbol(link_sym["wave_series"]) if "wave_series" in link_sym else None
        self.sym_env0 = (p.symbol(link_sym["env_drive_zero"]) if "env_drive_zero" in link_sym
                         else None)
        self.env_zero_m = None  # the drives' positions at startRTHMT
        self.link_cycles = int(round(s.link.step_s / s.cycle_s))
        if self.link_cycles < 1 or abs(self.link_cycles * s.cycle_s - s.link.step_s) > 1e-12:
            raise ValueError("link.step_s must be a whole number of PLC cycles")
        # the FEM's side of the link for the coupled DOFs (rthmt_mj/link/coupling.py)
        self.coupling = FemCoupling(self.fem, self.x0_coupled, [c.axis for c in pkg.coupled],
                                    self.link, self.scales, s.link.step_s, s.link.substeps,
                                    self.sym_to_fem, self.sym_from_fem,
                                    self.sym_time, self.sym_fault,
                                    substep_prediction=s.link.substep_prediction)
        self.series = None
        if s.rthmt.waves == "series":
            if self.sym_series is None:
                raise ConfigError(f"the rig package {pkg.source} has no link.wave_series "
                                  "symbol for the irregular sea", None, "rthmt.waves")
            _, force = irregular_force_series(s.duration_s, s.cycle_s, s.rthmt.hs_full_m,
                                              s.rthmt.tp_full_s, s.rthmt.jonswap_gamma,
                                              s.rthmt.env_force_amplitude_n, s.seed,
                                              scales=self.scales)
            # the environmental drive's position (counts) that puts that force on its spring
            # (the package's environmental spring along the first coupled DOF)
            k_env = environmental_stiffness_n_per_m(pkg, mdl.springs, pkg.coupled[0].axis)
            if not k_env:
                raise ConfigError(f"the rig package {pkg.source} has no environmental drive "
                                  "for the irregular sea", None, "rthmt.waves")
            self.series = force / k_env / s.drive.position_bit_m
        self.external = external
        self.realtime = realtime
        self.external_ready = False
        self.cycle_hook = None  # f(k, t) before each scan, for scripted modes (pull-out)
        self.observer = None  # e.g. a RerunLogger: .cycle(k, row, ...), .event(t, text)
        self.progress = None  # f(simulated_s, total_s), called once a simulated second
        self.watched = []  # getters of PLC symbols recorded after the channels (--watch)
        # the scenario's force inputs per DOF ([[rthmt.inputs]], rthmt_mj/rig/excitation.py),
        # one row a cycle; what the last cycle applied, for the recording
        n_cycles = int(round(s.duration_s / s.cycle_s))
        self.inputs_n = (dof_input_series(s, pkg, np.arange(n_cycles) * s.cycle_s)
                         if s.rthmt.inputs else None)
        self.input_force_n = [0.0] * self.n_dof

    # ------------------------------------------------------------------ FEM and link
    @property
    def fem_active(self) -> bool:
        return self.coupling.active

    @property
    def last_fem_fx(self) -> float:
        return self.coupling.last[0]

    def _mooring_state(self):
        return mooring_state(self.fem)

    # ------------------------------------------------------------------ the loop
    def run(self) -> HybridResult:
        if not self.realtime:
            return self._run()
        # real time (the twin): Python's cyclic garbage collector paused for the loop, as a
        # PLC runtime allocates nothing in its task (a full collection of the objects the
        # start-up made takes milliseconds, a late cycle); the start-up's objects frozen out
        # of it, reference counting still frees the loop's own garbage
        # The recorder writes its parts from a thread of its own, and a thread holding the
        # interpreter gives it back within 0.2 ms (Python's default switch interval, 5 ms,
        # would be five late cycles)
        import gc
        import sys

        if self.writer is not None and hasattr(self.writer, "start_background"):
            self.writer.start_background()
        interval = sys.getswitchinterval()
        sys.setswitchinterval(0.0002)
        gc.collect()
        gc.freeze()
        enabled = gc.isenabled()
        gc.disable()
        try:
            return self._run()
        finally:
            if enabled:
                gc.enable()
            gc.unfreeze()
            sys.setswitchinterval(interval)

    def _run(self) -> HybridResult:
        s = self.s
        rig, plc, link = self.rig, self.plc, self.link
        coupling, link_cycles = self.coupling, self.link_cycles
        result = HybridResult()
        n = int(round(s.duration_s / s.cycle_s))
        mdl = rig.model
        d = mdl.data
        status_keys = rig.status_keys
        # the floater's end stoppers' pistons per coupled DOF (its joint's range); the hull
        # has none
        stops = [(q, *st) for q, st in zip(mdl.q_axis, getattr(mdl, "axis_stops_m",
                                                              [mdl.floater_stops_m])) if st]
        trip_seen = False
        delay_ms = 0.0
        hand = None
        # a run paused by the machine carries on at real time rather than racing
        pacer = Pacer(s.cycle_s, slack_s=2 * s.cycle_s) if self.realtime else None
        one_dof = self.n_dof == 1
        record = one_dof_row(self) if one_dof else dof_row(self)
        from_fem = self.sym_from_fem
        observer = self.observer
        # the hull and the N-DOF rigs: their own model drawn, not rig.xml's three wagons
        generic_scene = observer is not None and (mdl.hydro is not None or not one_dof)
        if generic_scene:
            observer.attach(mdl.model, d)
        scene = one_dof_scene(rig) if observer is not None and not generic_scene else None
        watched = self.watched
        inputs_n = self.inputs_n
        for k in range(n):
            t = k * s.cycle_s
            steps = ()
            if not self.sequence.finished:
                conditions = {"drives_following": all(
                    rig.inputs[key] & STATUS_FOLLOWING for key in status_keys),
                    "numerical_side_ready": self.external is None or self.external_ready}
                steps = self.sequence.due(t, conditions)
            for step in steps:
                for name, value in step.writes.items():
                    plc.write(name, value)
                if step.action == "start_fem":
                    if self.external is None:
                        coupling.start(t)
                    result.start_time_s = t
                    self.env_zero_m = rig.drive_positions_m()
                elif step.action == "release":
                    result.run_time_s = t
                    pulls = decay_pulls(s, len(mdl.q_axis))
                    if any(pulls):
                        hand = [Hand(float(mdl.data.qpos[q]), p, t, s.rthmt.decay_pull_s,
                                     mass) if p else None
                                for p, q, mass in zip(pulls, mdl.q_axis, rig_masses(rig, s))]
                        result.release_time_s = next(h.release_s for h in hand if h)
                    # a step may be timed after the hand lets go (rig.package.EVENTS)
                    self.sequence.mark("let_go", result.release_time_s
                                       if result.release_time_s is not None else t)
            if hand is not None or inputs_n is not None:
                if inputs_n is not None:
                    self.input_force_n[:] = inputs_n[k].tolist()
                for j, f in enumerate(self.input_force_n):
                    h = hand[j] if hand is not None else None
                    if h is None and inputs_n is None:
                        continue
                    if h is not None:
                        f += h.force(t, float(mdl.data.qpos[mdl.q_axis[j]]),
                                     float(mdl.data.qvel[mdl.dof_axis[j]]))
                    if j == 0:
                        rig.external_force_n = f
                    else:
                        mdl.data.qfrc_applied[mdl.dof_axis[j]] = f
            new = False
            if self.external is not None:
                new = self.external.sync_in()
                self.external_ready = self.external_ready or new
            elif coupling.active or link._queue:
                value, new = link.deliver(k)
                if new:
                    if one_dof:
                        from_fem[0].set(value)
                    else:
                        for sym, f in zip(from_fem, value if isinstance(value, tuple)
                                          else (value,) * len(from_fem)):
                            sym.set(f)
                    self.sym_time.set(self.scales.time_to_full(link.last_sent_s))
                    delay_ms = link.delays_s[-1] * 1e3
            if self.cycle_hook is not None:
                self.cycle_hook(k, t)
            plc.write_inputs(rig.inputs)
            tracker_x = self.tracking.cycle(t) if self.tracking is not None else math.nan
            if self.series is not None:
                self.sym_series.set(float(self.series[k]))
            out = plc.scan()
            if self.external is not None:
                self.external.sync_out()
            if coupling.active and k % link_cycles == 0:
                coupling.exchange(t, result)
            inp = rig.cycle(out)
            tripped = bool(self.sym_trip.get()) or plc.stopped
            row = record(out, inp, new, delay_ms, tracker_x, tripped)
            if watched:
                row += tuple(get() for get in watched)
            if self.writer is not None:
                self.writer.append(row)
            else:
                result.rows.append(row)
            if observer is not None:
                positions, tensions = scene() if scene is not None else (None, None)
                observer.cycle(k, row, positions, tensions,
                               self._mooring_state if coupling.active else None)
            if result.end_stop_time_s is None and any(not lo < d.qpos[q] < hi
                                                      for q, lo, hi in stops):
                result.end_stop_time_s = d.time
            if tripped and not trip_seen:
                trip_seen = True
                note_trip(result, plc, int(self.sym_cause.get()), self.package.trip_causes, d.time,
                          observer)
            if trip_seen and result.drives_off_time_s is None and not any(
                    inp[key] & STATUS_TORQUE for key in status_keys):
                result.drives_off_time_s = d.time
            if trip_seen and d.time - result.trip_time_s >= s.rthmt.stop_after_trip_s:
                break
            if self.progress is not None and k % 1000 == 999:
                self.progress(d.time, s.duration_s)
            if pacer is not None:
                pacer.tick()
        result.sequence = self.sequence.log
        result.link_delays_s = list(link.delays_s)
        result.pacing = pacer.stats() if pacer is not None else None
        return result
