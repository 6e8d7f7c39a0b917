"""``rthmt bridge``: the FEM as the numerical side of a PLC over ADS, the job of the thesis'
HlaToTwinCat (appendix D), against a real TwinCAT PLC or the twin. It stops cleanly after
``steps`` link steps (0: no limit) or when the PLC sets its end symbol ([link] run_ended).

It runs the loop's own FEM coupling (rthmt_mj/link/coupling.py FemCoupling), configured from
a scenario and its rig package as the in-process loop is: the same FEM (loop/hybrid.py
fem_system, its start at coupled_start), the same scales, link step, sub-steps and sub-step
path (link.substep_prediction), every [[coupled]] DOF. Only the transport differs: where the
loop's link model (link/model.py) delays each sub-step's force by its latency and jitter, the
bridge polls the PLC every sub-step of wall time (one ADS sum-read: the clock, the end flag,
every DOF's displacement), steps the FEM one link step on the PLC's link-step grid, and
writes each sub-step's forces with its FEM time (one sum-write) once the PLC's clock has
reached the time the loop publishes it at; ADS, the poll's phase and the machine add the
delay the loop models.

Faults end with a non-zero exit: a lost connection (exit 3; the PLC's watchdog then trips the
rig), a NaN or diverging FEM (exit 4: the safe force and the fault symbol are written first),
too many link steps in a row caught up late (exit 5, likewise).
"""
from __future__ import annotations

import json
import math
import time
from collections import deque
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ConfigError, RthmtError
from ..link.coupling import FemCoupling
from ..loop.hybrid import coupled_start, fem_system
from ..pacing import Pacer
from ..rig.package import package_of
from ..scaling import for_scenario
from ..scenario import Scenario
from .symbols import Symbols, symbols_of

ADSERR_SYMBOL_NOT_FOUND = 0x710  # ADSERR_DEVICE_SYMBOLNOTFOUND (Beckhoff ADS return codes)

EXIT_LOST, EXIT_FEM, EXIT_LATE = 3, 4, 5


class BridgeFault(RthmtError):
    def __init__(self, message: str, code: int):
        super().__init__(message)
        self.code = code


@dataclass
class BridgeConfig:
    """``scenario``: what the bridge couples (its rig package's DOFs and [link], its deck,
    mesh, backend, link step, sub-steps and scales); ``symbols``: None for the package's
    (bridge/symbols.py symbols_of), or a symbol file's renaming of them."""
    ams_net_id: str
    scenario: Scenario | None = None
    ip: str = "127.0.0.1"
    port: int = 851
    steps: int = 1000  # link steps (0: until the PLC ends the run)
    max_late_steps: int = 25
    inject_nan_at: int | None = None  # fault test: the FEM returns NaN from link step N
    inject_late_at: int | None = None  # fault test: each link step from N takes 3 link steps
    local_ams_net_id: str = "127.0.0.1.1.2"
    connect_timeout_s: float = 30.0
    symbols: Symbols | None = None


class Connection:
    """pyads with symbol handles, as the Java program accessed them; every coupled DOF's
    displacement and force (``symbols.to_fem`` / ``from_fem``)."""

    def __init__(self, cfg: BridgeConfig, symbols: Symbols):
        import pyads

        self.pyads = pyads
        pyads.open_port()
        try:
            pyads.set_local_address(cfg.local_ams_net_id)
        except Exception:  # noqa: BLE001 - Windows' TwinCAT router owns the local address
            pass
        pyads.add_route(cfg.ams_net_id, cfg.ip)
        self.conn = pyads.Connection(cfg.ams_net_id, cfg.port, cfg.ip)
        self.conn.open()
        s = self.s = symbols
        self.h = {}
        for name in s.names():
            try:
                self.h[name] = self.conn.get_handle(name)
            except pyads.ADSError as exc:
                if getattr(exc, "err_code", None) != ADSERR_SYMBOL_NOT_FOUND:
                    raise
                self.close()
                # the PLC answered: a wrong name, not a PLC still starting (no retrying)
                raise ConfigError(f"the PLC at {cfg.ip} ({cfg.ams_net_id}) has no symbol "
                                  f"'{name}' (ADS error 0x710)", "--symbols") from None
        self._read = [s.clock, s.end, *s.to_fem]

    def read_sample(self) -> tuple[float, bool, tuple]:
        """(clock, ended, displacements) in one ADS sum-read, all from the same PLC cycle."""
        values = self.conn.read_list_by_name(self._read)
        return (float(values[self.s.clock]), bool(values[self.s.end]),
                tuple(float(values[n]) for n in self.s.to_fem))

    def write(self, forces: tuple, fem_time: float) -> None:
        """The forces and the FEM time in one ADS sum-write: the PLC never sees one without
        the others."""
        data = {name: float(f) for name, f in zip(self.s.from_fem, forces)}
        data[self.s.time] = float(fem_time)
        self.conn.write_list_by_name(data)

    def fault(self, safe_force: float) -> None:
        for name in self.s.from_fem:
            self.conn.write_by_name("", float(safe_force), self.pyads.PLCTYPE_LREAL,
                                    handle=self.h[name])
        self.conn.write_by_name("", True, self.pyads.PLCTYPE_BOOL, handle=self.h[self.s.fault])

    def close(self) -> None:
        try:
            for handle in self.h.values():
                self.conn.release_handle(handle)
            self.conn.close()
        except Exception:  # noqa: BLE001 - closing a dead link
            pass


def connect(cfg: BridgeConfig, symbols: Symbols) -> Connection:
    """Connect, retrying for ``connect_timeout_s`` (the PLC may still be starting); a symbol
    the PLC does not have is bad input at once."""
    give_up = time.monotonic() + cfg.connect_timeout_s
    while True:
        try:
            return Connection(cfg, symbols)
        except ConfigError:
            raise
        except Exception as exc:  # noqa: BLE001 - any failure to connect
            if time.monotonic() > give_up:
                raise BridgeFault(f"cannot connect to {cfg.ams_net_id} at {cfg.ip}:{cfg.port}: "
                                  f"{exc}", EXIT_LOST) from None
            time.sleep(0.25)


def _ads_errors(pyads):
    return (pyads.ADSError, OSError, ConnectionError, RuntimeError)


class _Value:
    """A PLC symbol as the coupling sees it (get/set): on the bridge, a displacement of the
    latest ADS sample, or a value to write."""
    __slots__ = ("value",)

    def __init__(self, value=0.0):
        self.value = value

    def get(self):
        return self.value

    def set(self, value) -> None:
        self.value = value


class Outbox:
    """The link the coupling publishes into, on the bridge (link/model.py's publish and
    reset): each sub-step's forces with the PLC time the loop publishes them at; ``due``
    hands the newest one the PLC's clock has reached."""

    def __init__(self):
        self.queue: deque = deque()

    def publish(self, value, sent_s: float) -> None:
        self.queue.append((sent_s, value if isinstance(value, tuple) else (value,)))

    def reset(self, value) -> None:
        self.queue.clear()

    def due(self, t_s: float):
        """(sent_s, forces) of the newest publication sent by ``t_s`` (None if none)."""
        out = None
        while self.queue and self.queue[0][0] <= t_s + 1e-9:
            out = self.queue.popleft()
        return out


class _NanFrom:
    """Fault test: the FEM's forces are NaN from its ``n``-th step on (the coupling's own
    non-finite check then faults, as on a diverging FEM)."""

    def __init__(self, fem, n: int):
        self._fem, self._left = fem, n

    def step(self, *args):
        force = self._fem.step(*args)
        self._left -= 1
        return force if self._left >= 0 else np.full_like(force, math.nan)

    def __getattr__(self, name):
        return getattr(self._fem, name)


@dataclass
class _Steps:
    """What FemCoupling counts into (the loop's HybridResult fields it uses)."""
    fem_steps: int = 0
    fem_error: str | None = None


class BridgeCoupling:
    """The loop's FemCoupling behind the bridge's transport: built from a scenario as
    loop/hybrid.py builds it, its PLC symbols replaced by the ADS sample and the writes."""

    def __init__(self, scenario: Scenario, inject_nan_at: int | None = None):
        s = scenario
        self.scenario, self.package = s, package_of(s.rig)
        self.scales = for_scenario(s)
        self.cycle_s, self.step_s = s.cycle_s, s.link.step_s
        self.fem = fem_system(s)
        self.fem.warm_up()  # the kernel's first call must not land in the first link step
        x0 = coupled_start(s, self.package, self.fem)
        n = len(self.package.coupled)
        self.to_fem = [_Value() for _ in range(n)]
        self.from_fem = [_Value() for _ in range(n)]
        self.fem_time, self.fault = _Value(), _Value(False)
        self.outbox = Outbox()
        fem = self.fem if inject_nan_at is None else _NanFrom(
            self.fem, inject_nan_at * s.link.substeps)
        self.coupling = FemCoupling(fem, x0, [c.axis for c in self.package.coupled],
                                    self.outbox, self.scales, s.link.step_s, s.link.substeps,
                                    self.to_fem, self.from_fem, self.fem_time, self.fault,
                                    substep_prediction=s.link.substep_prediction)
        self.result = _Steps()
        self.done = 0  # the last link step stepped, on the PLC's grid (m step_s)
        self.steps = 0

    def scan_time(self, clock_s: float) -> float:
        """The PLC's clock counts the scan that just ran (PlcTime += cycle), the loop's time
        its start: the time the loop gives the same scan."""
        return clock_s - self.cycle_s

    def start(self, clock_s: float, x: tuple) -> tuple:
        """The FEM's static equilibrium at the displacements the PLC sends now (as the loop
        at startRTHMT); returns (forces, FEM time) to write."""
        for sym, xi in zip(self.to_fem, x):
            sym.set(xi)
        t = self.scan_time(clock_s)
        self.coupling.start(t)
        # the loop exchanges on the scans k with k % link_cycles == 0, from startRTHMT's on
        self.done = math.ceil(t / self.step_s - 1e-6) - 1
        self.sample = (t, tuple(x))
        return self.coupling.last, self.fem_time.get()

    def follow(self, clock_s: float, x: tuple) -> int:
        """Step the FEM to the PLC's clock: every link step of the grid the clock has passed,
        one FemCoupling link step each, as the loop's exchange: the displacements at the
        grid's time and their backward difference over the link step. The bridge's reads
        fall anywhere between two grid times (its poll's phase, a late read): the
        displacements at a grid time are interpolated between the two reads around it (the
        PLC's clock of each), so a read 3 ms late moves nothing but the FEM's wall-clock
        moment (a read's own displacement, held, would put 3 ms of motion into one link
        step's velocity, and the lines' stiffness into the force: the chatter the smooth path
        removed). Returns how many link steps it took; ``result.fem_error`` says if the FEM
        faulted."""
        c = self.coupling
        t = self.scan_time(clock_s)
        t0, x0 = self.sample
        self.sample = (t, tuple(x))
        last = math.floor(t / self.step_s + 1e-6)
        due = last - self.done
        if due <= 0:
            return 0
        span = t - t0
        for _ in range(due):
            t_m = (self.done + 1) * self.step_s
            # a read on the grid's scan is that scan's displacement (the PLC's clock is a sum
            # of cycles: within a microsecond of the grid is on it)
            w = 1.0 if span <= 0 or t - t_m < 1e-6 else min(max((t_m - t0) / span, 0.0), 1.0)
            x_m = tuple(a + w * (b - a) for a, b in zip(x0, x))
            v = tuple((xi - pi) / c.step_full for xi, pi in zip(x_m, c.prev))
            c.advance(t_m, x_m, v, self.result)
            self.done += 1
            self.steps += 1
            if self.result.fem_error:
                break
        return due

    def due(self, clock_s: float):
        """(forces, FEM time full scale) the PLC should hold by now, or None."""
        pub = self.outbox.due(self.scan_time(clock_s))
        if pub is None:
            return None
        sent_s, forces = pub
        return forces, self.scales.time_to_full(sent_s)


def run_bridge(cfg: BridgeConfig, log=print, trace: list | None = None) -> dict:
    """Returns the step statistics; raises BridgeFault (with an exit code) on a fault."""
    if cfg.scenario is None:
        raise ConfigError("the bridge needs a scenario or a rig package", "<command line>",
                          "--package")
    bc = BridgeCoupling(cfg.scenario, cfg.inject_nan_at)
    symbols = cfg.symbols if cfg.symbols is not None else symbols_of(bc.package)
    n_dof = len(bc.package.coupled)
    if len(symbols.to_fem) != n_dof:
        raise ConfigError(f"{len(symbols.to_fem)} coupled DOFs in the symbols, {n_dof} in the "
                          f"rig package {bc.package.source}", "--symbols")
    s = cfg.scenario
    poll_s = s.link.step_s / s.link.substeps  # a sub-step of wall time
    link = connect(cfg, symbols)
    errors = _ads_errors(link.pyads)
    lat, late_run = [], 0
    late_steps: list = []  # the first link steps caught up late (for the record)
    ended = False
    written = 0
    pacer = None
    try:
        c_prev, ended, x = link.read_sample()
        forces, fem_time = bc.start(c_prev, x)
        link.write(forces, fem_time)
        pacer = Pacer(poll_s)
        while not ended:
            t_start = time.perf_counter()
            clock, ended, x = link.read_sample()
            if ended:
                break
            if clock > c_prev:  # the PLC has scanned since: a new sample
                c_prev = clock
                before = bc.done
                due = bc.follow(clock, x)
                if bc.result.fem_error:
                    link.fault(symbols.safe_force_n)
                    raise BridgeFault(f"FEM fault at link step {bc.steps}: "
                                      f"{bc.result.fem_error}; wrote the safe force "
                                      f"{symbols.safe_force_n} N and {symbols.fault} = TRUE",
                                      EXIT_FEM)
                if due:
                    if cfg.inject_late_at is not None and bc.steps >= cfg.inject_late_at:
                        time.sleep(3 * s.link.step_s)
                    if due > 1:
                        late_run += 1
                        if len(late_steps) < 20:
                            late_steps.append(before + 1)
                        if late_run >= cfg.max_late_steps:
                            link.fault(symbols.safe_force_n)
                            raise BridgeFault(f"{late_run} link steps in a row caught up late "
                                              f"(the {s.link.step_s * 1e3:.0f} ms link step "
                                              "missed)", EXIT_LATE)
                    else:
                        late_run = 0
                pub = bc.due(clock)
                if pub is not None:
                    link.write(*pub)
                    written += 1
                if due:
                    lat.append(time.perf_counter() - t_start)
                if trace is not None:
                    trace.append((t_start, clock, x, due, pub))
            if cfg.steps > 0 and bc.steps >= cfg.steps:
                break
            pacer.tick()
    except errors as exc:
        raise BridgeFault(f"lost the connection to {cfg.ams_net_id}: {exc}", EXIT_LOST) from None
    finally:
        link.close()
    lat = np.array(lat) if lat else np.zeros(1)
    return {"steps": bc.steps, "dofs": n_dof, "writes": written,
            "fem_steps": bc.result.fem_steps,
            "overruns": pacer.overruns if pacer is not None else 0,
            "late_steps": late_steps, "run_ended_by_plc": ended,
            "step_p50_ms": float(np.percentile(lat, 50) * 1e3),
            "step_p99_ms": float(np.percentile(lat, 99) * 1e3)}


def roundtrip_bench(cfg: BridgeConfig, steps: int = 10000) -> dict:
    """Per-step round trip (read the clock and the displacements, write the forces and the
    time: one sum-read and one sum-write, as a bridge poll does) p50/p99 over ``steps``,
    paced at the scenario's link step (8 ms without one), counting steps that miss it. Run
    it against a twin that is not running RTHMT (it writes 0 N)."""
    symbols = cfg.symbols
    if symbols is None:
        symbols = (symbols_of(package_of(cfg.scenario.rig)) if cfg.scenario is not None
                   else Symbols())
    step_s = cfg.scenario.link.step_s if cfg.scenario is not None else 0.008
    link = connect(cfg, symbols)
    rtt, overruns = [], 0
    errors = _ads_errors(link.pyads)
    zeros = (0.0,) * len(symbols.from_fem)
    try:
        pacer = Pacer(step_s)
        for _ in range(steps):
            t0 = time.perf_counter()
            clock, _, _ = link.read_sample()
            link.write(zeros, clock)
            rtt.append(time.perf_counter() - t0)
            overruns += pacer.tick()
    except errors as exc:
        raise BridgeFault(f"lost the connection after {len(rtt)} steps: {exc}", EXIT_LOST) from None
    finally:
        link.close()
    rtt = np.array(rtt)
    return {"steps": steps, "roundtrip_p50_ms": float(np.percentile(rtt, 50) * 1e3),
            "roundtrip_p99_ms": float(np.percentile(rtt, 99) * 1e3), "overruns": overruns}


def write_json(path: str | Path, data: dict) -> None:
    Path(path).write_text(json.dumps(data, indent=2) + "\n")
