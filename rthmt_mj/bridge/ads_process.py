"""The ADS server process: the twin's symbols, served from the shared image.

    python -m rthmt_mj.bridge.ads_process [--cpu N] [--pyads-testserver] [--net-id ID]
        [--allow IP,IP] [--allow-net-ids ID,ID] [--dof TO_FEM,FROM_FEM ...]
        SHM IP PORT CLOCK SURGE FORCE TIME FAULT END

``--dof``, once per coupled DOF after the first (rig.toml [[coupled]] order): its displacement
and force symbols, served from the image's surge_1 / force_1, ...

rthmt_mj.bridge.ams_server answers the requests (``--pyads-testserver`` serves them with
pyads' test server instead, for comparison: ``rthmt bench ads``). ``--net-id``: the AMS net
id served (requests for another are refused); ``--allow``/``--allow-net-ids``: the clients
let in (required for a binding other than loopback). Options come before the positionals.
Prints ``ready PORT`` once the socket listens (PORT 0 binds a free port, the one printed).
"""
from __future__ import annotations

import signal
import struct
import sys
import time

from .server import SAMPLE, SharedImage

_LREAL = struct.Struct("<d")
_BOOL = struct.Struct("<?")


def _pyads_testserver(image, ip, port, names, stop):
    from pyads import constants
    from pyads.testserver import AdsTestServer, AdvancedHandler, PLCVariable

    snapshot: dict = {}

    class _SlotVariable(PLCVariable):
        def __init__(self, name, slot, boolean=False):
            self._slot, self._bool = slot, boolean
            super().__init__(name, False if boolean else 0.0,
                             constants.ADST_BIT if boolean else constants.ADST_REAL64,
                             "BOOL" if boolean else "LREAL")
            self._ready = True

        @property
        def value(self) -> bytes:
            v = snapshot[self._slot] if self._slot in snapshot else image.get(self._slot)
            return _BOOL.pack(bool(v)) if self._bool else _LREAL.pack(v)

        @value.setter
        def value(self, data: bytes) -> None:
            if not getattr(self, "_ready", False):  # PLCVariable.__init__ sets a first value
                return
            image.set(self._slot, (1.0 if data[:1] != b"\x00" else 0.0) if self._bool
                      else _LREAL.unpack(data[:8])[0])

    class _Handler(AdvancedHandler):
        def handle_request(self, request):
            snapshot.update(zip(SAMPLE, image.sample()))
            return super().handle_request(request)

    handler = _Handler()
    for name, slot, boolean in names:
        handler.add_variable(_SlotVariable(name, slot, boolean))
    server = AdsTestServer(handler=handler, ip_address=ip, port=int(port), logging=False)
    server.start()
    print("ready", flush=True)
    while not stop:
        time.sleep(0.05)
    server.stop()


def main(argv: list[str]) -> int:
    options: dict = {}
    while argv and argv[0].startswith("--"):
        flag = argv.pop(0)
        if flag == "--pyads-testserver":
            options[flag] = True
        elif flag == "--dof":
            options.setdefault(flag, []).append(argv.pop(0).split(","))
        else:
            options[flag] = argv.pop(0)
    if "--cpu" in options:
        from ..pacing import pin_cpu

        pin_cpu(int(options["--cpu"]), "--ads-cpu")
    shm, ip, port, clock, surge, force, tim, fault, end = argv
    image = SharedImage(shm)
    names = ((clock, "clock", False), (surge, "surge", False), (force, "force", False),
             (tim, "time", False), (fault, "fault", True), (end, "end", True),
             *((name, f"{kind}_{i}", False) for i, pair in enumerate(options.get("--dof", []), 1)
               for name, kind in zip(pair, ("surge", "force"))))
    stop: list = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
    if options.get("--pyads-testserver"):
        _pyads_testserver(image, ip, port, names, stop)
    else:
        from .ams_server import AmsServer, Variable

        def split(key):
            return options[key].split(",") if options.get(key) else None

        try:
            server = AmsServer(image, [Variable(n, slot, b) for n, slot, b in names], ip,
                               int(port), options.get("--net-id"), split("--allow"),
                               split("--allow-net-ids"))
        except ValueError as exc:
            print(f"error: {exc}", file=sys.stderr, flush=True)
            return 2
        print(f"ready {server.sock.getsockname()[1]}", flush=True)  # the port (PORT 0: the OS's)
        server.serve(lambda: bool(stop))
    image.buf = None
    image.shm.close()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
