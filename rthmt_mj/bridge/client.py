"""``rthmt bridge``: the FEM as the numerical side of a PLC over ADS, the job of the thesis'
HlaToTwinCat (appendix D), against a real TwinCAT PLC or the twin. It stops cleanly after
``steps`` steps (0: no limit) or when the PLC sets its end symbol (MAIN.bRunEnded).

Every link step (model time, paced to the wall clock) it reads the surge (already full scale),
steps the FEM (full-scale time runs sqrt(lambda) slower), writes the summed horizontal force
and the FEM time. Faults end with a non-zero exit: a lost connection (exit 3; the PLC's
watchdog then trips the rig), a NaN or diverging FEM (exit 4: the safe force and the fault
symbol are written first), too many late steps in a row (exit 5, likewise).
"""
from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ConfigError, RthmtError
from ..fem.system import FEMDivergence, MooringSystem, translate
from ..pacing import Pacer
from ..scaling import RIG, Scales
from .symbols import Symbols

ADSERR_SYMBOL_NOT_FOUND = 0x710  # ADSERR_DEVICE_SYMBOLNOTFOUND (Beckhoff ADS return codes)

EXIT_LOST, EXIT_FEM, EXIT_LATE = 3, 4, 5


class BridgeFault(RthmtError):
    def __init__(self, message: str, code: int):
        super().__init__(message)
        self.code = code


@dataclass
class BridgeConfig:
    ams_net_id: str
    ip: str = "127.0.0.1"
    port: int = 851
    deck: str = ""
    steps: int = 1000
    step_s: float = 0.008  # model time, as the rig's HLA/Java link
    substeps: int = 2
    max_late_steps: int = 25
    inject_nan_at: int | None = None
    inject_late_at: int | None = None  # fault test: each step from here takes 3 link steps
    local_ams_net_id: str = "127.0.0.1.1.2"
    connect_timeout_s: float = 30.0
    symbols: Symbols = Symbols()
    # the PLC's length scale (its scaleDisp): full-scale time runs sqrt(lambda) slower; the
    # surge and force cross the link at full scale, so time is all the bridge scales
    length_scale: float = RIG.length
    # the numerical substructure: our FEM or MoorDyn (a worker process, the deck's dtM)
    backend: str = "rthmt"


class Connection:
    """pyads with symbol handles, as the Java program accessed them."""

    def __init__(self, cfg: BridgeConfig):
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
        s = cfg.symbols
        self.h = {}
        for name in (s.surge, s.force, s.time, s.fault, s.end, s.clock):
            try:
                self.h[name] = self.conn.get_handle(name)
            except pyads.ADSError as exc:
                if getattr(exc, "err_code", None) != ADSERR_SYMBOL_NOT_FOUND:
                    raise
                self.close()
                # the PLC answered: a wrong name, not a PLC still starting (no retrying)
                raise ConfigError(f"the PLC at {cfg.ip} ({cfg.ams_net_id}) has no symbol "
                                  f"'{name}' (ADS error 0x710)", "--symbols") from None
        self.s = s

    def read_surge(self) -> float:
        return self.conn.read_by_name("", self.pyads.PLCTYPE_LREAL, handle=self.h[self.s.surge])

    def read_clock(self) -> float:
        return self.conn.read_by_name("", self.pyads.PLCTYPE_LREAL, handle=self.h[self.s.clock])

    def read_sample(self) -> tuple[float, float]:
        """(clock, surge) in one ADS sum-read, so both come from the same PLC cycle."""
        values = self.conn.read_list_by_name([self.s.clock, self.s.surge])
        return float(values[self.s.clock]), float(values[self.s.surge])

    def ended(self) -> bool:
        return bool(self.conn.read_by_name("", self.pyads.PLCTYPE_BOOL, handle=self.h[self.s.end]))

    def write(self, force: float, fem_time: float) -> None:
        """Force and FEM time in one ADS sum-write: the PLC never sees one without the other."""
        self.conn.write_list_by_name({self.s.force: float(force), self.s.time: float(fem_time)})

    def fault(self, safe_force: float) -> None:
        self.conn.write_by_name("", float(safe_force), self.pyads.PLCTYPE_LREAL,
                                handle=self.h[self.s.force])
        self.conn.write_by_name("", True, self.pyads.PLCTYPE_BOOL, handle=self.h[self.s.fault])

    def close(self) -> None:
        try:
            for handle in self.h.values():
                self.conn.release_handle(handle)
            self.conn.close()
        except Exception:  # noqa: BLE001 - closing a dead link
            pass


def connect(cfg: BridgeConfig) -> Connection:
    """Connect, retrying for ``connect_timeout_s`` (the PLC may still be starting); a symbol
    the PLC does not have is bad input at once."""
    give_up = time.monotonic() + cfg.connect_timeout_s
    while True:
        try:
            return Connection(cfg)
        except ConfigError:
            raise
        except Exception as exc:  # noqa: BLE001 - any failure to connect
            if time.monotonic() > give_up:
                raise BridgeFault(f"cannot connect to {cfg.ams_net_id} at {cfg.ip}:{cfg.port}: "
                                  f"{exc}", EXIT_LOST) from None
            time.sleep(0.25)


def _ads_errors(pyads):
    return (pyads.ADSError, OSError, ConnectionError, RuntimeError)


def step_to(fem, x0, fem_t: float, h: float, clock_full: float, lead: float, x: float,
            v: float, fx: float = math.nan) -> tuple[float, int, float]:
    """Step the FEM in steps of ``h`` from ``fem_t`` to ``clock_full + lead`` (full scale),
    the coupled points at each step's end time moved from the surge ``x`` taken at
    ``clock_full`` with velocity ``v``. Returns (FEM time, steps taken, last force x)."""
    steps = 0
    while fem_t + 0.5 * h < clock_full + lead:
        coupled, vel = translate(x0, x + v * (fem_t + h - clock_full), v, 0)
        f = fem.step(coupled.ravel(), vel.ravel(), fem_t, h).reshape(-1, 3)
        fem_t += h
        steps += 1
        fx = float(f[:, 0].sum())
    return fem_t, steps, fx


def run_bridge(cfg: BridgeConfig, log=print, trace: list | None = None) -> dict:
    """Returns the step statistics; raises BridgeFault (with an exit code) on a fault."""
    if cfg.backend == "moordyn":
        from ..fem.moordyn_backend import MoorDynSystem

        fem = MoorDynSystem(cfg.deck)
    else:
        fem = MooringSystem.from_moordyn(cfg.deck)
    x0 = fem.coupled_x0.reshape(-1, 3).copy()
    # warm up before the first real step: the compiled kernel loads on its first call
    fem.initialize(x0.ravel())
    fem.step(x0.ravel(), np.zeros(x0.size), 0.0, 0.01)
    link = connect(cfg)
    errors = _ads_errors(link.pyads)
    lat, overruns, late_run = [], 0, 0
    late_steps: list = []  # the first steps that missed the link step (for the record)
    fem_t = 0.0
    try:
        c_prev, x_prev = link.read_sample()
        coupled, _ = translate(x0, x_prev)
        f0 = fem.initialize(coupled.ravel()).reshape(-1, 3)
        # The FEM keeps one step length, h, and follows the PLC's clock: each exchange steps
        # it to the PLC time of the sample plus the usual lead (substeps - 1) h, in as many
        # steps of h as that takes. A late read is caught up in more steps, an early one in
        # fewer; a step of another length rings the lines (a 3x longer one swung the force
        # by 1 MN through Newmark's velocity update and tripped the rig).
        SCALES = Scales(length=cfg.length_scale)
        h = SCALES.time_to_full(cfg.step_s / cfg.substeps)
        lead = (cfg.substeps - 1) * h
        fem_t = SCALES.time_to_full(c_prev) + lead
        link.write(float(f0[:, 0].sum()), fem_t)
        pacer = Pacer(cfg.step_s)
        ended = False
        for n in range(cfg.steps if cfg.steps > 0 else 10 ** 12):
            t_start = time.perf_counter()
            if link.ended():
                ended = True
                break
            clock, x = link.read_sample()
            dt_model = clock - c_prev
            if dt_model <= 0:  # the PLC has not scanned since: nothing new to step
                pacer.tick()
                continue
            c_prev = clock
            clock_full = SCALES.time_to_full(clock)
            v = (x - x_prev) / SCALES.time_to_full(dt_model)
            x_prev = x
            fx = math.nan
            try:
                fem_t, steps, fx = step_to(fem, x0, fem_t, h, clock_full, lead, x, v, fx)
                if not steps:  # less than half a step of PLC time: keep the last force
                    pacer.tick()
                    continue
                if cfg.inject_nan_at is not None and n >= cfg.inject_nan_at:
                    fx = math.nan
                if cfg.inject_late_at is not None and n >= cfg.inject_late_at:
                    time.sleep(3 * cfg.step_s)
                if not math.isfinite(fx):
                    raise FEMDivergence(f"FEM force is {fx} at step {n}")
            except FEMDivergence as exc:
                link.fault(cfg.symbols.safe_force_n)
                raise BridgeFault(f"FEM fault: {exc}; wrote the safe force "
                                  f"{cfg.symbols.safe_force_n} N and {cfg.symbols.fault} = TRUE",
                                  EXIT_FEM) from None
            link.write(fx, fem_t)
            lat.append(time.perf_counter() - t_start)
            if trace is not None:
                trace.append((t_start, clock, x, dt_model, fx, fem.substeps_taken))
            if pacer.tick():
                overruns += 1
                late_steps.append(n)
                late_run += 1
                if late_run >= cfg.max_late_steps:
                    link.fault(cfg.symbols.safe_force_n)
                    raise BridgeFault(f"{late_run} FEM steps in a row missed the "
                                      f"{cfg.step_s * 1e3:.0f} ms link step", EXIT_LATE)
            else:
                late_run = 0
    except errors as exc:
        raise BridgeFault(f"lost the connection to {cfg.ams_net_id}: {exc}", EXIT_LOST) from None
    finally:
        link.close()
    lat = np.array(lat) if lat else np.zeros(1)
    return {"steps": len(lat), "overruns": overruns, "late_steps": late_steps[:20],
            "run_ended_by_plc": ended,
            "step_p50_ms": float(np.percentile(lat, 50) * 1e3),
            "step_p99_ms": float(np.percentile(lat, 99) * 1e3)}


def roundtrip_bench(cfg: BridgeConfig, steps: int = 10000) -> dict:
    """Per-step round trip (read clock and surge, write force and time: one sum-read and one
    sum-write, as a bridge step does) p50/p99 over ``steps``, paced at ``step_s``, counting
    steps that miss it. Run it against a twin that is not running RTHMT (it writes 0 N)."""
    link = connect(cfg)
    rtt, overruns = [], 0
    errors = _ads_errors(link.pyads)
    try:
        pacer = Pacer(cfg.step_s)
        for _ in range(steps):
            t0 = time.perf_counter()
            clock, _ = link.read_sample()
            link.write(0.0, clock)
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
