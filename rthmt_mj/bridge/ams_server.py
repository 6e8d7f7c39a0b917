"""A minimal ADS server (AMS/TCP, port 48898): the subset an ADS client needs to reach a
PLC's symbols — handles by name, symbol info, read and write by handle or by index, sum read
and sum write, read state, device info. It serves the twin's shared image
(rthmt_mj.bridge.server.SharedImage) from a process of its own.

Why not pyads' test server: it is built for unit tests (a thread per client, request and
response objects, logging calls) and spends ~0.2 ms of Python per request, which put the
bridge's round trip p99 over 1 ms on two cores. This one parses with precompiled structs and
answers from a select loop; the wire format is the same (Beckhoff's AMS/TCP and ADS
specification, as pyads' own test server implements it), so clients cannot tell them apart.

Hardened against malformed input (issue 20): a request too short for its command, with
sizes that do not add up, or for an unknown command or index group gets an ADS error code;
a packet whose framing is broken (an AMS/TCP length below the AMS header, above
MAX_PACKET_BYTES, or an AMS data length that disagrees with it) closes that connection. A
request for another AMS net id or port is refused as TwinCAT's router refuses it
(ERR_TARGET_MACHINE / ERR_TARGET_PORT in the AMS header). Memory is bounded: MAX_PACKET_BYTES
buffered per connection, MAX_RESPONSE_BYTES per answer, MAX_SUM sub-commands per sum command,
MAX_CONNECTIONS established connections, MAX_PENDING that have not yet sent a request, each
with a time-out, so that no client can lock another out (the bounds' reasons below). An
allow-list of client addresses and AMS net ids (TwinCAT's routes) is required for a binding
other than loopback. ADS itself has no authentication: anyone who reaches the port and passes
the allow-list can write the PLC's force.
"""
from __future__ import annotations

import ipaddress
import selectors
import socket
import struct
from dataclasses import dataclass

from .server import SAMPLE

SAMPLE_INDEX = {slot: k for k, slot in enumerate(SAMPLE)}

# ADS commands and index groups (Beckhoff TcAdsDef.h, as pyads.constants names them)
CMD_READ_DEVICE_INFO, CMD_READ, CMD_WRITE, CMD_READ_STATE, CMD_READ_WRITE = 1, 2, 3, 4, 9
IG_SYM_HNDBYNAME = 0xF003
IG_SYM_VALBYHND = 0xF005
IG_SYM_RELEASEHND = 0xF006
IG_SYM_INFOBYNAMEEX = 0xF009
IG_SUMUP_READ = 0xF080
IG_SUMUP_WRITE = 0xF081
IG_DATA = 0x4020  # where the served variables live (the %M area of a TwinCAT PLC)
ADS_STATE_RUN = 5
ERR_NONE = 0
ERR_SERVICE_NOT_SUPPORTED = 0x701
ERR_INVALID_GROUP = 0x702
ERR_INVALID_OFFSET = 0x703
ERR_SYMBOL_NOT_FOUND = 0x710
ERR_INVALID_SIZE = 0x705  # ADSERR_DEVICE_INVALIDSIZE: parameter size not correct
ERR_TARGET_PORT = 0x6  # ERR_TARGETPORTNOTFOUND (AMS router)
ERR_TARGET_MACHINE = 0x7  # ERR_TARGETMACHINENOTFOUND (AMS router)
PLC_PORT = 851  # TwinCAT 3's first PLC runtime

# Bounds (why): the bridge's biggest request is a sum write of 4 symbols (~100 bytes) and
# pyads' symbol-info answers are < 1 kB; 64 kB is far above every request a client of these
# six symbols makes and keeps a flood of connections at MAX_CONNECTIONS x 64 kB of memory.
MAX_PACKET_BYTES = 65536
MAX_RESPONSE_BYTES = 65536
MAX_SUM = 500  # TwinCAT's limit of sub-commands in one sum command
MAX_CONNECTIONS = 16  # a bridge opens one or two
# Nobody can lock the bridge out (issue 36): a connection counts against MAX_CONNECTIONS only
# once it has sent a whole, routed request ("established"); until then it is pending, at most
# MAX_PENDING of them, the oldest closed to admit a new one, and each has HANDSHAKE_S to send
# its first request (a bridge sends it within milliseconds of connecting) [choice]. An
# established connection silent for IDLE_S is closed (the bridge talks every 8 ms link step;
# 10 s is 1250 of them) [choice]; when all MAX_CONNECTIONS are established, a new one takes
# the slot of the one silent longest, so idle or slow sockets never hold out an active client.
MAX_PENDING = 64
HANDSHAKE_S = 2.0
IDLE_S = 10.0
ADST_REAL64, ADST_BIT = 5, 33

_TCP = struct.Struct("<HI")  # reserved, length of the AMS packet
_AMS = struct.Struct("<6sH6sHHHIII")  # target, port, source, port, cmd, flags, length, error, invoke
_U32 = struct.Struct("<I")
_III = struct.Struct("<III")
_IIII = struct.Struct("<IIII")
_D = struct.Struct("<d")
_B = struct.Struct("<?")


def net_id_bytes(text: str) -> bytes:
    """'127.0.0.1.1.1' as the 6 bytes of an AMS header; ValueError if it is not one."""
    parts = text.split(".")
    if len(parts) != 6 or not all(p.isdigit() and int(p) < 256 for p in parts):
        raise ValueError(f"not an AMS net id (six numbers 0-255 with dots): {text!r}")
    return bytes(int(p) for p in parts)


@dataclass
class Variable:
    name: str
    slot: str  # of the shared image
    boolean: bool = False

    @property
    def size(self) -> int:
        return 1 if self.boolean else 8


class AmsServer:
    def __init__(self, image, variables: list[Variable], ip: str = "127.0.0.1",
                 port: int = 48898, net_id: str | None = None,
                 allow_ips: list[str] | None = None, allow_net_ids: list[str] | None = None):
        """``net_id``: the AMS net id served (None: any); ``allow_ips`` / ``allow_net_ids``:
        the clients let in (None: any; required for a binding other than loopback)."""
        if not ipaddress.ip_address(ip).is_loopback and not allow_ips:
            raise ValueError(f"binding ADS to {ip} (not loopback) needs an allow-list of "
                             "client addresses: ADS has no authentication")
        self.net_id = None if net_id is None else net_id_bytes(net_id)
        self.allow_ips = None if allow_ips is None else set(allow_ips)
        self.allow_net_ids = (None if allow_net_ids is None
                              else {net_id_bytes(n) for n in allow_net_ids})
        self.refused = 0  # connections refused (limit, allow-list)
        self.dropped = 0  # connections closed for broken framing
        self.image = image
        self.vars = variables
        self.by_name = {v.name.lower(): i for i, v in enumerate(variables)}
        # index offsets 8 bytes apart in IG_DATA; handles 1..n
        self.by_offset = {8 * i: i for i in range(len(variables))}
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.sock.bind((ip, port))
        self.sock.listen(256)
        self.sock.setblocking(False)
        self.requests = 0

    # -------------------------------------------------------------- variable access
    def _get(self, i: int, snap: tuple) -> bytes:
        v = self.vars[i]
        k = SAMPLE_INDEX.get(v.slot)  # the clock and the displacements: from one sample
        value = self.image.get(v.slot) if k is None else snap[k]
        return _B.pack(bool(value)) if v.boolean else _D.pack(value)

    def _set(self, i: int, data: bytes) -> None:
        v = self.vars[i]
        if v.boolean:
            self.image.set(v.slot, 1.0 if data[:1] != b"\x00" else 0.0)
        else:
            self.image.set(v.slot, _D.unpack_from(data)[0])

    def _index(self, group: int, offset: int) -> int | None:
        if group == IG_SYM_VALBYHND:
            i = offset - 1
            return i if 0 <= i < len(self.vars) else None
        if group == IG_DATA:
            return self.by_offset.get(offset)
        return None

    def _info(self, i: int) -> bytes:
        v = self.vars[i]
        name, typ = v.name.encode(), (b"BOOL" if v.boolean else b"LREAL")
        length = 6 * 4 + 3 * 2 + len(name) + 1 + len(typ) + 1 + 1
        return (struct.pack("<IIIIIIHHH", length, IG_DATA, 8 * i, v.size,
                            ADST_BIT if v.boolean else ADST_REAL64, 0, len(name), len(typ), 0)
                + name + b"\x00" + typ + b"\x00" + b"\x00")

    # -------------------------------------------------------------- one request
    def handle(self, cmd: int, data: bytes) -> tuple[int, bytes]:
        """(ADS result, response data after the result); a malformed request is an ADS error
        (ERR_INVALID_SIZE), never an exception."""
        try:
            return self._handle(cmd, data)
        except (struct.error, IndexError, ValueError, OverflowError):
            return ERR_INVALID_SIZE, (_U32.pack(0) if cmd in (CMD_READ, CMD_READ_WRITE) else b"")

    def _handle(self, cmd: int, data: bytes) -> tuple[int, bytes]:
        if cmd == CMD_READ_WRITE:
            group, offset, read_len, write_len = _IIII.unpack_from(data)
            wdata = data[16:16 + write_len]
            if len(wdata) != write_len:
                return ERR_INVALID_SIZE, _U32.pack(0)
            if group in (IG_SUMUP_READ, IG_SUMUP_WRITE) and not (
                    0 < offset <= MAX_SUM and len(wdata) >= 12 * offset):
                return ERR_INVALID_SIZE, _U32.pack(0)
            if group == IG_SUMUP_READ:
                snap = self.image.sample()
                results, values = [], []
                total = 4 * offset
                for k in range(offset):
                    g, o, size = _III.unpack_from(wdata, 12 * k)
                    total += size
                    if total > MAX_RESPONSE_BYTES or total > read_len:
                        return ERR_INVALID_SIZE, _U32.pack(0)
                    i = self._index(g, o)
                    if i is None:
                        results.append(ERR_SYMBOL_NOT_FOUND)
                        values.append(bytes(size))
                    else:
                        results.append(ERR_NONE)
                        values.append(self._get(i, snap)[:size])
                out = struct.pack(f"<{offset}I", *results) + b"".join(values)
                return ERR_NONE, _U32.pack(len(out)) + out
            if group == IG_SUMUP_WRITE:
                pos = 12 * offset
                results = []
                for k in range(offset):
                    g, o, size = _III.unpack_from(wdata, 12 * k)
                    if pos + size > len(wdata):
                        return ERR_INVALID_SIZE, _U32.pack(0)
                    i = self._index(g, o)
                    if i is None:
                        results.append(ERR_SYMBOL_NOT_FOUND)
                    elif size < self.vars[i].size:
                        results.append(ERR_INVALID_SIZE)
                    else:
                        self._set(i, wdata[pos:pos + size])
                        results.append(ERR_NONE)
                    pos += size
                out = struct.pack(f"<{offset}I", *results)
                return ERR_NONE, _U32.pack(len(out)) + out
            if group in (IG_SYM_HNDBYNAME, IG_SYM_INFOBYNAMEEX):
                i = self.by_name.get(wdata.rstrip(b"\x00").decode(errors="replace").lower())
                if i is None:
                    return ERR_SYMBOL_NOT_FOUND, _U32.pack(0)
                out = _U32.pack(i + 1) if group == IG_SYM_HNDBYNAME else self._info(i)
                return ERR_NONE, _U32.pack(len(out)) + out
            i = self._index(group, offset)
            if i is None:
                return ERR_INVALID_GROUP, _U32.pack(0)
            if wdata and len(wdata) < self.vars[i].size:
                return ERR_INVALID_SIZE, _U32.pack(0)
            out = self._get(i, self.image.sample())[:read_len]
            if wdata:
                self._set(i, wdata)
            return ERR_NONE, _U32.pack(len(out)) + out
        if cmd == CMD_READ:
            group, offset, length = _III.unpack_from(data)
            i = self._index(group, offset)
            if i is None:
                return ERR_INVALID_GROUP, _U32.pack(0)
            out = self._get(i, self.image.sample())[:length]
            return ERR_NONE, _U32.pack(len(out)) + out
        if cmd == CMD_WRITE:
            group, offset, length = _III.unpack_from(data)
            if group == IG_SYM_RELEASEHND:
                return ERR_NONE, b""
            i = self._index(group, offset)
            if i is None:
                return ERR_INVALID_GROUP, b""
            value = data[12:12 + length]
            if len(value) != length or length < self.vars[i].size:
                return ERR_INVALID_SIZE, b""
            self._set(i, value)
            return ERR_NONE, b""
        if cmd == CMD_READ_STATE:
            return ERR_NONE, struct.pack("<HH", ADS_STATE_RUN, 0)
        if cmd == CMD_READ_DEVICE_INFO:
            return ERR_NONE, struct.pack("<BBH16s", 3, 1, 4024, b"rthmt_mj twin")
        return ERR_SERVICE_NOT_SUPPORTED, b""

    # -------------------------------------------------------------- the loop
    def _answer(self, buf: bytearray, out: list) -> bool:
        """Answer every whole packet in ``buf``; False when the framing is broken (the
        connection is then closed)."""
        while len(buf) >= 6:
            reserved, length = _TCP.unpack_from(buf)
            if reserved != 0 or not 32 <= length <= MAX_PACKET_BYTES:
                return False
            if len(buf) < 6 + length:
                return True
            target, tport, source, sport, cmd, _flags, dlen, _err, invoke = \
                _AMS.unpack_from(buf, 6)
            if dlen != length - 32:
                return False
            data = bytes(buf[38:38 + dlen])
            del buf[:6 + length]
            if self.net_id is not None and target != self.net_id:
                result, body, err = None, b"", ERR_TARGET_MACHINE
            elif tport != PLC_PORT:
                result, body, err = None, b"", ERR_TARGET_PORT
            elif self.allow_net_ids is not None and source not in self.allow_net_ids:
                return False  # no route for this sender: TwinCAT's router drops it
            else:
                result, body = self.handle(cmd, data)
                err = 0
            payload = b"" if result is None else _U32.pack(result) + body
            out.append(_TCP.pack(0, 32 + len(payload))
                       + _AMS.pack(source, sport, target, tport, cmd, 0x0005,
                                   len(payload), err, invoke) + payload)
            self.requests += 1
        return True

    def _allowed(self, address) -> bool:
        return self.allow_ips is None or address[0] in self.allow_ips

    def serve(self, stop) -> None:
        """Serve until ``stop()`` is true (checked every 50 ms). A connection whose requests
        break the framing, or that raises anything unforeseen, is closed; the server goes on.
        Connections are admitted as MAX_PENDING, HANDSHAKE_S and IDLE_S say above."""
        import time

        sel = selectors.DefaultSelector()
        sel.register(self.sock, selectors.EVENT_READ, None)
        clients: dict = {}  # conn -> its unanswered bytes
        last: dict = {}  # conn -> when it last sent a request (or connected)
        established: set = set()
        self.evicted = 0  # pending or idle connections closed to make room or by timeout

        def drop(conn):
            sel.unregister(conn)
            clients.pop(conn, None)
            last.pop(conn, None)
            established.discard(conn)
            conn.close()

        def oldest(conns):
            return min(conns, key=lambda c: last[c])

        def sweep(now):
            for conn in list(clients):
                limit = IDLE_S if conn in established else HANDSHAKE_S
                if now - last[conn] > limit:
                    self.evicted += 1
                    drop(conn)

        swept = time.monotonic()
        try:
            while not stop():
                now = time.monotonic()
                if now - swept > 0.25:
                    sweep(now)
                    swept = now
                for key, _ in sel.select(0.05):
                    s = key.fileobj
                    if s is self.sock:
                        while True:  # every connection the backlog holds
                            try:
                                conn, address = self.sock.accept()
                            except BlockingIOError:
                                break
                            except OSError:  # out of file descriptors, a reset in the backlog
                                self.refused += 1
                                break
                            if not self._allowed(address):
                                self.refused += 1
                                conn.close()
                                continue
                            pending = [c for c in clients if c not in established]
                            if len(pending) >= MAX_PENDING:
                                self.evicted += 1
                                drop(oldest(pending))
                            conn.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
                            conn.setblocking(False)
                            clients[conn] = bytearray()
                            last[conn] = time.monotonic()
                            sel.register(conn, selectors.EVENT_READ, None)
                        continue
                    if s not in clients:  # closed earlier in this round
                        continue
                    try:
                        chunk = s.recv(MAX_PACKET_BYTES)
                    except BlockingIOError:
                        continue
                    except OSError:
                        chunk = b""
                    if not chunk:
                        drop(s)
                        continue
                    buf = clients[s]
                    buf += chunk
                    out: list = []
                    try:
                        ok = self._answer(buf, out)
                    except Exception:  # noqa: BLE001 - never let one client kill the server
                        ok = False
                    if not ok:
                        self.dropped += 1
                    elif out:
                        last[s] = time.monotonic()
                        if s not in established:
                            if len(established) >= MAX_CONNECTIONS:
                                self.evicted += 1
                                drop(oldest(established))
                            established.add(s)
                    try:
                        if out:
                            s.setblocking(True)
                            s.settimeout(1.0)  # a client that does not read is dropped
                            s.sendall(b"".join(out))
                            s.setblocking(False)
                    except OSError:
                        ok = False
                    if not ok:
                        drop(s)
        finally:
            for s in list(clients):
                s.close()
            sel.close()
            self.sock.close()
