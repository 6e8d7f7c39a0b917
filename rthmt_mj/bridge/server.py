"""The twin's PLC as an ADS device on loopback: pyads' test server (AMS/TCP on port 48898)
with a handler whose variables mirror the PLC symbols the bridge uses. The twin's loop copies
them into the PLC before each scan and out of it after, as TwinCAT's ADS router serves a
running PLC's memory between cycles."""
from __future__ import annotations

import struct
import threading

from pyads import constants
from pyads.testserver import AdsTestServer, AdvancedHandler, PLCVariable

from .symbols import Symbols

_ADS_TYPES = {"LREAL": (constants.ADST_REAL64, "<d"), "BOOL": (constants.ADST_BIT, "<?")}


class _LockedHandler(AdvancedHandler):
    """Each ADS request is answered whole while the PLC's image is not being copied."""

    def __init__(self, lock):
        super().__init__()
        self._lock = lock

    def handle_request(self, request):
        with self._lock:
            return super().handle_request(request)


class TwinADSServer:
    def __init__(self, plc, symbols: Symbols | None = None, ip: str = "127.0.0.1",
                 port: int = 48898):
        self.plc = plc
        symbols = symbols or Symbols()
        self.symbols = symbols
        self.lock = threading.Lock()
        self.handler = _LockedHandler(self.lock)
        self._vars = {}
        for name, typ in ((symbols.surge, "LREAL"), (symbols.force, "LREAL"),
                          (symbols.time, "LREAL"), (symbols.fault, "BOOL"),
                          (symbols.end, "BOOL"), (symbols.clock, "LREAL")):
            ads_type, fmt = _ADS_TYPES[typ]
            var = PLCVariable(name, plc.read(name), ads_type, typ)
            self.handler.add_variable(var)
            self._vars[name] = (var, struct.Struct(fmt), plc.symbol(name))
        self.server = AdsTestServer(handler=self.handler, ip_address=ip, port=port, logging=False)

    def start(self) -> None:
        import sys

        # the server thread shares the GIL with the 1 ms loop: let it in within 0.2 ms,
        # not Python's default 5 ms
        sys.setswitchinterval(0.0002)
        self.server.start()

    def stop(self) -> None:
        self.server.stop()

    def sync_in(self) -> bool:
        """Written values (force, time, fault) into the PLC; True when a new time arrived."""
        s = self.symbols
        new = False
        for name in (s.force, s.time, s.fault):
            var, fmt, sym = self._vars[name]
            value = fmt.unpack(var.value[: fmt.size])[0]
            if name == s.time and value != sym.get():
                new = True
            sym.set(value)
        return new

    def sync_out(self) -> None:
        # under the lock that every ADS request holds: a sum-read sees the clock and the
        # surge of one and the same cycle
        with self.lock:
            for name in (self.symbols.clock, self.symbols.surge):
                var, fmt, sym = self._vars[name]
                var.value = fmt.pack(sym.get())

    def end_run(self, linger_s: float = 1.0) -> None:
        """Tell the numerical side the test is over and keep serving a moment, so that it
        reads that and stops cleanly."""
        import time

        var, fmt, sym = self._vars[self.symbols.end]
        sym.set(True)
        var.value = fmt.pack(True)
        time.sleep(linger_s)
