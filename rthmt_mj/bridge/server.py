"""The twin's PLC as an ADS device on loopback.

The ADS side runs in a process of its own — an AMS/TCP server (port 48898,
rthmt_mj.bridge.ams_server, or pyads' test server for comparison) whose variables live in a
small shared-memory block — so that answering a request never waits for the twin's 1 ms loop
(in one process they share a GIL). The twin copies the
block into the PLC before each scan and out of it after, as TwinCAT serves a running PLC's
memory between cycles. A sequence counter makes the clock and the surge one consistent pair.

Layout (little-endian doubles): seq, clock, surge, force, time, fault, end, then the second
to sixth coupled DOFs' displacement and force (surge_1, force_1, ...; rig.toml [[coupled]]),
so that a 1-DOF client and server see the layout they always had.
"""
from __future__ import annotations

import struct
import subprocess
import sys
import time
from multiprocessing import shared_memory

from ..errors import ConfigError, RthmtError
from .symbols import MAX_DOFS, Symbols, check_types, slots

SLOTS = ("seq", "clock", "surge", "force", "time", "fault", "end",
         *(f"{kind}_{i}" for i in range(1, MAX_DOFS) for kind in ("surge", "force")))
# what one consistent sample holds: the PLC's clock and every DOF's displacement
SAMPLE = ("clock", "surge", *(f"surge_{i}" for i in range(1, MAX_DOFS)))
_D = struct.Struct("<d")
SIZE = 8 * len(SLOTS)


def _off(slot: str) -> int:
    return 8 * SLOTS.index(slot)


class SharedImage:
    def __init__(self, name: str | None = None):
        if name is None:
            self.shm = shared_memory.SharedMemory(create=True, size=SIZE)
            self.shm.buf[:SIZE] = bytes(SIZE)
            self.owner = True
        else:
            self.shm = shared_memory.SharedMemory(name=name)
            self.owner = False
            # Python < 3.13 registers an attached block with this process's resource tracker,
            # which would unlink it when this (server) process ends; the twin owns it
            from multiprocessing import resource_tracker

            try:
                resource_tracker.unregister(self.shm._name, "shared_memory")
            except Exception:  # noqa: BLE001 - newer Pythons do not register it
                pass
        self.buf = self.shm.buf

    @property
    def name(self) -> str:
        return self.shm.name

    def get(self, slot: str) -> float:
        return _D.unpack_from(self.buf, _off(slot))[0]

    def set(self, slot: str, value: float) -> None:
        _D.pack_into(self.buf, _off(slot), float(value))

    def publish(self, clock: float, surge: float, *more: float) -> None:
        """Seqlock write of the clock and the DOFs' displacements (the first, then ``more``)."""
        seq = self.get("seq") + 1.0
        self.set("seq", seq)  # odd: writing
        self.set("clock", clock)
        self.set("surge", surge)
        for i, x in enumerate(more, start=1):
            self.set(f"surge_{i}", x)
        self.set("seq", seq + 1.0)

    def sample(self) -> tuple:
        """(clock, surge, surge_1, ...): one consistent sample, in SAMPLE's order."""
        while True:
            seq = self.get("seq")
            if int(seq) % 2 == 0:
                values = tuple(self.get(slot) for slot in SAMPLE)
                if self.get("seq") == seq:
                    return values

    def close(self) -> None:
        self.buf = None
        self.shm.close()
        if self.owner:
            try:
                self.shm.unlink()
            except FileNotFoundError:
                pass


class TwinADSServer:
    """In the twin's process: owns the shared image and the server process."""

    def __init__(self, plc, symbols: Symbols | None = None, ip: str = "127.0.0.1",
                 port: int = 48898, engine: str = "rthmt", cpu: int | None = None,
                 net_id: str | None = "127.0.0.1.1.1", allow: list[str] | None = None,
                 allow_net_ids: list[str] | None = None):
        """``net_id``: the AMS net id the twin answers to (the bridge's --ams-net-id);
        ``allow``/``allow_net_ids``: the clients let in (TwinCAT's routes), required when
        ``ip`` is not loopback (ADS has no authentication)."""
        self.plc = plc
        self.symbols = symbols or Symbols()
        s = self.symbols
        if engine not in ("rthmt", "pyads"):
            raise ValueError(f"unknown ADS server engine {engine!r} (rthmt or pyads)")
        self.slots = slots(s)  # slot -> symbol, the other DOFs' as surge_1, force_1, ...
        self._sym = {}
        for slot, name in self.slots.items():
            try:
                self._sym[slot] = plc.symbol(name)
            except RthmtError as exc:
                raise ConfigError(str(exc), "--symbols", slot) from None
        check_types(s, {slot: getattr(sym.type, "name", str(sym.type))
                        for slot, sym in self._sym.items()})
        self._to_fem = [self._sym["surge"], *(self._sym[f"surge_{i}"]
                                               for i in range(1, len(s.more) + 1))]
        force_slots = ["force", *(f"force_{i}" for i in range(1, len(s.more) + 1))]
        self._from_fem = [(slot, self._sym[slot]) for slot in force_slots]
        # the shared image only once every symbol is checked: a refused symbol file leaves
        # no shared-memory segment behind (issue 36)
        self.image = SharedImage()
        self.died = ""  # why the server process ended, if it did (the twin trips on it)
        self._polls = 0
        for slot, sym in self._sym.items():
            if slot not in SAMPLE:
                self.image.set(slot, float(sym.get()))
        self.sync_out()
        self.ip, self.port = ip, port
        self.engine = engine
        self.cpu = cpu  # pin the server process to this CPU (rthmt_mj.pacing.pin_cpu)
        self.options = ((["--net-id", net_id] if net_id else [])
                        + (["--allow", ",".join(allow)] if allow else [])
                        + (["--allow-net-ids", ",".join(allow_net_ids)] if allow_net_ids else []))
        self.proc = None
        self.on_forces = None  # f(forces per DOF) when new ones arrived (bridge/attach.py)

    def start(self, timeout_s: float = 15.0) -> None:
        """Start the server process; retry while the port is still held by a server that is
        shutting down."""
        s = self.symbols
        give_up = time.monotonic() + timeout_s
        while True:
            self.proc = subprocess.Popen(
                [sys.executable, "-m", "rthmt_mj.bridge.ads_process"]
                + (["--cpu", str(self.cpu)] if self.cpu is not None else [])
                + (["--pyads-testserver"] if self.engine == "pyads" else self.options)
                + [arg for a, b in s.more for arg in ("--dof", f"{a},{b}")]
                + [self.image.name, self.ip, str(self.port), s.clock, s.surge, s.force, s.time,
                   s.fault, s.end],
                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            line = self.proc.stdout.readline()  # "ready" once the socket listens
            if "ready" in line:
                return
            error = self.proc.stderr.read().strip().splitlines()[-1:] or ["no output"]
            self.proc.wait()
            if self.proc.returncode == 2 or time.monotonic() > give_up:  # 2: bad options
                from ..errors import RthmtError

                raise RthmtError(f"the ADS server on {self.ip}:{self.port} did not start: "
                                 f"{error[0]}")
            time.sleep(0.5)

    def stop(self) -> None:
        if self.proc is not None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.proc.kill()
        self.image.close()

    # the server process is polled every so many cycles (a waitpid: microseconds)
    POLL_CYCLES = 50

    def alive(self) -> bool:
        """False once the server process has ended; ``died`` then says why."""
        if self.died:
            return False
        if self.proc is None or self.proc.poll() is None:
            return True
        err = (self.proc.stderr.read() or "").strip().splitlines() if self.proc.stderr else []
        self.died = (f"the ADS server process ended (exit code {self.proc.returncode}"
                     + (f": {err[-1][:200]}" if err else "") + ")")
        return False

    def sync_in(self) -> bool:
        """Written values (force, time, fault) into the PLC; True when a new time arrived.
        A dead server sets the PLC's link fault: the rig trips, the run says why."""
        img, sym = self.image, self._sym
        self._polls += 1
        if self._polls % self.POLL_CYCLES == 0 and not self.alive():
            sym["fault"].set(True)
            return False
        new = img.get("time") != sym["time"].get()
        forces = tuple(img.get(slot) for slot, _ in self._from_fem)
        for (_, force), f in zip(self._from_fem, forces):
            force.set(f)
        if new and self.on_forces is not None:
            self.on_forces(forces)
        sym["time"].set(img.get("time"))
        sym["fault"].set(bool(img.get("fault")))
        return new

    def sync_out(self) -> None:
        self.image.publish(self._sym["clock"].get(), *(x.get() for x in self._to_fem))

    def end_run(self, linger_s: float = 1.0) -> None:
        """Tell the numerical side the test is over; keep serving a moment so it reads it."""
        self._sym["end"].set(True)
        self.image.set("end", 1.0)
        time.sleep(linger_s)
