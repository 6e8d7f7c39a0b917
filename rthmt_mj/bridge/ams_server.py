"""A minimal ADS server (AMS/TCP, port 48898): the subset an ADS client needs to reach a
PLC's symbols — handles by name, symbol info, read and write by handle or by index, sum read
and sum write, read state, device info. It serves the twin's shared image
(rthmt_mj.bridge.server.SharedImage) from a process of its own.

Why not pyads' test server: it is built for unit tests (a thread per client, request and
response objects, logging calls) and spends ~0.2 ms of Python per request, which put the
bridge's round trip p99 over 1 ms on two cores. This one parses with precompiled structs and
answers from a select loop; the wire format is the same (Beckhoff's AMS/TCP and ADS
specification, as pyads' own test server implements it), so clients cannot tell them apart.
"""
from __future__ import annotations

import select
import socket
import struct
from dataclasses import dataclass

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
ADST_REAL64, ADST_BIT = 5, 33

_TCP = struct.Struct("<HI")  # reserved, length of the AMS packet
_AMS = struct.Struct("<6sH6sHHHIII")  # target, port, source, port, cmd, flags, length, error, invoke
_U32 = struct.Struct("<I")
_III = struct.Struct("<III")
_IIII = struct.Struct("<IIII")
_D = struct.Struct("<d")
_B = struct.Struct("<?")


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
                 port: int = 48898):
        self.image = image
        self.vars = variables
        self.by_name = {v.name.lower(): i for i, v in enumerate(variables)}
        # index offsets 8 bytes apart in IG_DATA; handles 1..n
        self.by_offset = {8 * i: i for i in range(len(variables))}
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.sock.bind((ip, port))
        self.sock.listen(4)
        self.requests = 0

    # -------------------------------------------------------------- variable access
    def _get(self, i: int, snap: tuple) -> bytes:
        v = self.vars[i]
        if v.slot == "clock":
            value = snap[0]
        elif v.slot == "surge":
            value = snap[1]
        else:
            value = self.image.get(v.slot)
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
        """(ADS result, response data after the result)."""
        if cmd == CMD_READ_WRITE:
            group, offset, read_len, write_len = _IIII.unpack_from(data)
            wdata = data[16:16 + write_len]
            if group == IG_SUMUP_READ:
                snap = self.image.sample()
                results, values = [], []
                for k in range(offset):
                    g, o, size = _III.unpack_from(wdata, 12 * k)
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
                    i = self._index(g, o)
                    if i is None:
                        results.append(ERR_SYMBOL_NOT_FOUND)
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
            self._set(i, data[12:12 + length])
            return ERR_NONE, b""
        if cmd == CMD_READ_STATE:
            return ERR_NONE, struct.pack("<HH", ADS_STATE_RUN, 0)
        if cmd == CMD_READ_DEVICE_INFO:
            return ERR_NONE, struct.pack("<BBH16s", 3, 1, 4024, b"rthmt_mj twin")
        return ERR_SERVICE_NOT_SUPPORTED, b""

    # -------------------------------------------------------------- the loop
    def serve(self, stop) -> None:
        """Serve until ``stop()`` is true (checked every 50 ms)."""
        clients: dict = {}
        while not stop():
            ready, _, _ = select.select([self.sock, *clients], [], [], 0.05)
            for s in ready:
                if s is self.sock:
                    conn, _ = self.sock.accept()
                    conn.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
                    clients[conn] = bytearray()
                    continue
                try:
                    chunk = s.recv(65536)
                except OSError:
                    chunk = b""
                if not chunk:
                    clients.pop(s).clear()
                    s.close()
                    continue
                buf = clients[s]
                buf += chunk
                out = []
                while len(buf) >= 6:
                    _, length = _TCP.unpack_from(buf)
                    if len(buf) < 6 + length:
                        break
                    target, tport, source, sport, cmd, _flags, dlen, _err, invoke = \
                        _AMS.unpack_from(buf, 6)
                    data = bytes(buf[38:38 + dlen])
                    del buf[:6 + length]
                    result, body = self.handle(cmd, data)
                    payload = _U32.pack(result) + body
                    out.append(_TCP.pack(0, 32 + len(payload))
                               + _AMS.pack(source, sport, target, tport, cmd, 0x0005,
                                           len(payload), 0, invoke) + payload)
                    self.requests += 1
                if out:
                    try:
                        s.sendall(b"".join(out))
                    except OSError:
                        clients.pop(s).clear()
                        s.close()
        for s in clients:
            s.close()
        self.sock.close()
