"""The twin mode's servers, attached to a run from outside the engine: the PLC served over
ADS for `rthmt bridge` (real time, the FEM external) and the optical tracker's frames streamed
as QTM's real-time server. A procedure takes any such attachment as an object with
``attach(hybrid)`` (before the loop), ``finish(result, hybrid)`` (after it) and ``stop()``
(always), so that neither the engine nor a procedure opens a network server itself."""
from __future__ import annotations

from ..errors import ConfigError


class AdsServing:
    """``ads``: (ip, port, Symbols[, engine, cpu]) to serve the PLC over ADS and run in real
    time, the FEM being an external `rthmt bridge`. Symbols None: the run's rig package's
    (bridge/symbols.py symbols_of: every coupled DOF, its [link])."""

    def __init__(self, ip, port, symbols, *options):
        self.args = (ip, port, symbols, *options)
        self.server = None

    def attach(self, hybrid) -> None:
        from .server import TwinADSServer

        ip, port, symbols, *options = self.args  # options: engine, server CPU
        if symbols is None:
            from .symbols import symbols_of

            symbols = symbols_of(hybrid.package)
        self.server = TwinADSServer(hybrid.plc, symbols, ip, port, *options)
        # the FEM's forces the run records (fem_force_*_full_n: the coupling's newest, which
        # the in-process FEM sets) are, in the twin, those the bridge's last write brought
        coupling = hybrid.coupling
        self.server.on_forces = lambda forces: setattr(coupling, "last", forces)
        hybrid.external = self.server
        hybrid.realtime = True
        self.server.start()

    def finish(self, result, hybrid) -> None:
        """A twin run is failed when no numerical side ever connected (RTHMT never started),
        and a trip says so when the ADS server died (issue 20)."""
        server = self.server
        if server.died or not server.alive():
            if result.outcome == "tripped":
                result.trip_cause += f" ({server.died})"
            else:
                result.outcome, result.trip_cause = "failed", server.died
        if not hybrid.external_ready and result.outcome == "completed":
            result.outcome = "failed"
            result.trip_cause = ("no numerical side connected: no force ever came over ADS, "
                                 "RTHMT never started (start `rthmt bridge`)")

    def stop(self) -> None:
        if self.server is not None:
            self.server.end_run()
            self.server.stop()


class QtmStreaming:
    """(host, port, allowed client IPs or None) of a QTM real-time server streaming the
    optical tracker's frames as each reaches the PLC (rthmt_mj/bridge/qtm_server.py)."""

    def __init__(self, frame_rate_hz: float, host: str, port: int, allow=None):
        self.frame_rate_hz, self.host, self.port, self.allow = frame_rate_hz, host, port, allow
        self.server = None

    def attach(self, hybrid) -> None:
        from .qtm_server import QTMServer

        if hybrid.tracking is None:
            raise ConfigError("streaming QTM needs the optical tracker (tracking.sensor)",
                              "<command line>", "--qtm-port")
        self.server = QTMServer(self.frame_rate_hz, host=self.host, port=self.port,
                                allow=self.allow)
        try:
            self.server.start_thread()
        except OSError as exc:
            self.server = None
            raise ConfigError(f"cannot serve QTM on {self.host}:{self.port}: "
                              f"{exc.strerror or exc}", "<command line>", "--qtm-port") from None
        hybrid.tracking.on_frame = self.server.publish

    def finish(self, result, hybrid) -> None:
        pass

    def stop(self) -> None:
        if self.server is not None:
            self.server.stop_thread()
