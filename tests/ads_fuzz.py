"""Malformed AMS/TCP traffic for the twin's ADS server, generated from a seed (issue 20 item 5).

    packets(seed, n)      -> [(label, bytes)]  one request each, every kind of malformation
    send(port, data)      -> "answered" | "closed" | "silent"  what the server did with it
    alive(port)           -> bool   a valid ADS read-state is answered
    flood(port, n)        -> (opened, refused)  n connections at once

Used by tests/test_ams_server.py and by tests/ads_load.py (the twin's loop under this load).
"""
from __future__ import annotations

import random
import socket
import struct

NET_ID = bytes([127, 0, 0, 1, 1, 1])
SENDER = bytes([127, 0, 0, 1, 1, 2])


def ams(cmd: int, data: bytes, *, target=NET_ID, port=851, dlen=None, tcp_len=None,
        reserved=0, invoke=1) -> bytes:
    head = struct.pack("<6sH6sHHHIII", target, port, SENDER, 32905, cmd, 4,
                       len(data) if dlen is None else dlen, 0, invoke)
    length = 32 + len(data) if tcp_len is None else tcp_len
    return struct.pack("<HI", reserved, length) + head + data


def _rw(group, offset, read_len, wdata, write_len=None):
    return struct.pack("<IIII", group, offset, read_len,
                       len(wdata) if write_len is None else write_len) + wdata


def packets(seed: int = 0, n: int = 300) -> list[tuple[str, bytes]]:
    """Seeded malformed requests: fixed cases (the issue's: six zero bytes, short and
    mis-sized requests, gigabyte claims, unknown commands and groups, another net id or port)
    and random mutations of valid requests."""
    rng = random.Random(seed)
    valid = [
        ams(4, b""),
        ams(2, struct.pack("<III", 0xF005, 1, 8)),
        ams(9, _rw(0xF003, 0, 4, b"MAIN.LRealFromPLC\x00")),
        ams(9, _rw(0xF080, 2, 24, struct.pack("<IIIIII", 0x4020, 0, 8, 0x4020, 8, 8))),
        ams(9, _rw(0xF081, 2, 8, struct.pack("<IIIIII", 0xF005, 3, 8, 0xF005, 4, 8)
                   + struct.pack("<dd", 1.0, 2.0))),
        ams(3, struct.pack("<III", 0xF005, 3, 8) + struct.pack("<d", 0.5)),
    ]
    fixed = [
        ("six zero bytes", bytes(6)),
        ("tcp header only, length 32", struct.pack("<HI", 0, 32)),
        ("tcp length below the AMS header", struct.pack("<HI", 0, 10) + bytes(10)),
        ("tcp length of 4 GiB", struct.pack("<HI", 0, 0xFFFFFFFF) + bytes(64)),
        ("tcp length of 1 GiB, little data", struct.pack("<HI", 0, 1 << 30) + bytes(1000)),
        ("reserved field set", ams(4, b"", reserved=0x1000)),
        ("AMS data length disagrees", ams(2, struct.pack("<III", 0xF005, 1, 8), dlen=100)),
        ("read with no parameters", ams(2, b"")),
        ("read, 4 bytes", ams(2, b"\x00" * 4)),
        ("write with no parameters", ams(3, b"")),
        ("write, value shorter than claimed", ams(3, struct.pack("<III", 0xF005, 3, 8) + b"\x01")),
        ("write of 1 byte to an LREAL", ams(3, struct.pack("<III", 0xF005, 3, 1) + b"\x01")),
        ("read-write with no parameters", ams(9, b"")),
        ("read-write, write length 1 GiB", ams(9, _rw(0xF003, 0, 4, b"x", 1 << 30))),
        ("sum read, 1 GiB of an unknown symbol",
         ams(9, _rw(0xF080, 1, 0xFFFFFFFF, struct.pack("<III", 0x1234, 0, 1 << 30)))),
        ("sum read of 2^32-1 sub-commands", ams(9, _rw(0xF080, 0xFFFFFFFF, 8, b""))),
        ("sum read, sub-commands missing", ams(9, _rw(0xF080, 5, 100, bytes(12)))),
        ("sum write, values missing",
         ams(9, _rw(0xF081, 2, 8, struct.pack("<IIIIII", 0xF005, 3, 8, 0xF005, 4, 8)))),
        ("sum write, 1 GiB value claimed", ams(9, _rw(0xF081, 1, 4, struct.pack("<III", 0xF005, 3, 1 << 30)))),
        ("unknown command 0", ams(0, b"")),
        ("unknown command 6 (add notification)", ams(6, bytes(40))),
        ("unknown command 0xFFFF", ams(0xFFFF, bytes(16))),
        ("unknown index group", ams(2, struct.pack("<III", 0xDEAD, 0, 8))),
        ("handle 0", ams(2, struct.pack("<III", 0xF005, 0, 8))),
        ("handle 2^32-1", ams(2, struct.pack("<III", 0xF005, 0xFFFFFFFF, 8))),
        ("handle by name, not UTF-8", ams(9, _rw(0xF003, 0, 4, b"\xff\xfe\x00"))),
        ("handle by name, 60 kB name", ams(9, _rw(0xF003, 0, 4, b"A" * 60000))),
        ("another AMS net id", ams(4, b"", target=bytes([10, 1, 2, 3, 1, 1]))),
        ("another AMS port", ams(4, b"", port=10000)),
        ("two requests, the second truncated", valid[0] + valid[1][:20]),
    ]
    out = list(fixed)
    while len(out) < n:
        base = bytearray(rng.choice(valid))
        kind = rng.randrange(5)
        if kind == 0:  # truncate
            data, label = bytes(base[:rng.randrange(1, len(base))]), "truncated"
        elif kind == 1:  # flip bytes
            for _ in range(rng.randint(1, 6)):
                base[rng.randrange(len(base))] = rng.randrange(256)
            data, label = bytes(base), "bytes flipped"
        elif kind == 2:  # a random 32-bit field in the ADS parameters
            pos = 38 + 4 * rng.randrange(max(1, (len(base) - 38) // 4)) if len(base) > 42 else 2
            struct.pack_into("<I", base, min(pos, len(base) - 4), rng.choice(
                [0, 1, 7, 0xFFFF, 0x7FFFFFFF, 0xFFFFFFFF, rng.getrandbits(32)]))
            data, label = bytes(base), "field set"
        elif kind == 3:  # random bytes appended
            data, label = bytes(base) + rng.randbytes(rng.randrange(1, 200)), "garbage appended"
        else:  # pure noise
            data, label = rng.randbytes(rng.randrange(1, 300)), "noise"
        out.append((f"mutant {len(out)}: {label}", data))
    return out


def send(port: int, data: bytes, timeout_s: float = 0.5) -> str:
    """Send ``data`` on a fresh connection; what came back before the timeout."""
    with socket.create_connection(("127.0.0.1", port), timeout=2.0) as s:
        s.settimeout(timeout_s)
        try:
            s.sendall(data)
            got = s.recv(65536)
        except (socket.timeout, TimeoutError):
            return "silent"  # waiting for the rest of a packet it was promised
        except OSError:
            return "closed"
        return "answered" if got else "closed"


def alive(port: int) -> bool:
    """A valid read-state request is answered with ADS state RUN."""
    try:
        with socket.create_connection(("127.0.0.1", port), timeout=2.0) as s:
            s.settimeout(2.0)
            s.sendall(ams(4, b"", invoke=99))
            got = b""
            while len(got) < 6 + 32 + 8:
                chunk = s.recv(100)
                if not chunk:
                    return False
                got += chunk
            return struct.unpack_from("<IHH", got, 38) == (0, 5, 0)
    except OSError:
        return False


def flood(port: int, n: int) -> tuple[int, int]:
    """Open ``n`` connections at once; (held open by the server, closed by it at once)."""
    socks = []
    held = refused = 0
    try:
        for _ in range(n):
            try:
                socks.append(socket.create_connection(("127.0.0.1", port), timeout=2.0))
            except OSError:
                refused += 1
        for s in socks:
            s.settimeout(0.2)
            try:
                held += 0 if s.recv(1) == b"" else 1
                refused += 0
            except (socket.timeout, TimeoutError):
                held += 1  # still open: the server kept it
            except OSError:
                pass
        refused = n - held
    finally:
        for s in socks:
            s.close()
    return held, refused
