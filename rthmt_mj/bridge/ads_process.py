"""The ADS server process: pyads' test server whose variables are the shared image's slots.

    python -m rthmt_mj.bridge.ads_process SHM IP PORT CLOCK SURGE FORCE TIME FAULT END
"""
from __future__ import annotations

import signal
import struct
import sys
import time

from pyads import constants
from pyads.testserver import AdsTestServer, AdvancedHandler, PLCVariable

from .server import SharedImage

_LREAL = struct.Struct("<d")
_BOOL = struct.Struct("<?")


class _SlotVariable(PLCVariable):
    """A PLC variable whose bytes are read from / written to a slot of the shared image; the
    (clock, surge) pair comes from one consistent snapshot per request."""

    def __init__(self, name, slot, image, snapshot, boolean=False):
        self._slot, self._image, self._snapshot, self._bool = slot, image, snapshot, boolean
        super().__init__(name, False if boolean else 0.0,
                         constants.ADST_BIT if boolean else constants.ADST_REAL64,
                         "BOOL" if boolean else "LREAL")

    @property
    def value(self) -> bytes:
        if self._slot in self._snapshot:
            v = self._snapshot[self._slot]
        else:
            v = self._image.get(self._slot)
        return _BOOL.pack(bool(v)) if self._bool else _LREAL.pack(v)

    @value.setter
    def value(self, data: bytes) -> None:
        if not hasattr(self, "_image"):  # PLCVariable.__init__ sets an initial value
            return
        if self._bool:
            self._image.set(self._slot, 1.0 if data[:1] != b"\x00" else 0.0)
        else:
            self._image.set(self._slot, _LREAL.unpack(data[:8])[0])


class _Handler(AdvancedHandler):
    def __init__(self, image, snapshot):
        super().__init__()
        self._image, self._snapshot = image, snapshot

    def handle_request(self, request):
        clock, surge = self._image.sample()
        self._snapshot["clock"], self._snapshot["surge"] = clock, surge
        return super().handle_request(request)


def main(argv: list[str]) -> int:
    shm, ip, port, clock, surge, force, tim, fault, end = argv
    image = SharedImage(shm)
    snapshot: dict = {}
    handler = _Handler(image, snapshot)
    for name, slot, boolean in ((clock, "clock", False), (surge, "surge", False),
                                (force, "force", False), (tim, "time", False),
                                (fault, "fault", True), (end, "end", True)):
        handler.add_variable(_SlotVariable(name, slot, image, snapshot, boolean))
    server = AdsTestServer(handler=handler, ip_address=ip, port=int(port), logging=False)
    server.start()
    print("ready", flush=True)
    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
    while not stop:
        time.sleep(0.05)
    server.stop()
    image.buf = None
    image.shm.close()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
