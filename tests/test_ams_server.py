"""rthmt_mj's AMS/TCP server (rthmt_mj/bridge/ams_server.py) against pyads, the client the
bridge uses: handles, symbol info, reads and writes by handle, sum read and sum write, errors."""
import socket
import struct
import subprocess
import sys
import time

import pyads
import pytest

from rthmt_mj.bridge.server import SharedImage

NAMES = ["MAIN.PlcTime", "MAIN.LRealFromPLC", "MAIN.DoubleFromJava", "MAIN.HlATime",
         "MAIN.bLinkFault", "MAIN.bRunEnded"]


def _ready_port(proc) -> int:
    """The port the server process bound (it was given 0: the OS's free pick)."""
    line = proc.stdout.readline()
    assert line.startswith("ready "), line
    return int(line.split()[1])


@pytest.fixture
def served():
    image = SharedImage()
    proc = subprocess.Popen([sys.executable, "-m", "rthmt_mj.bridge.ads_process", image.name,
                             "127.0.0.1", "0", *NAMES], stdout=subprocess.PIPE, text=True)
    yield image, _ready_port(proc)
    proc.terminate()
    proc.wait(timeout=5)
    image.close()


def _request(sock, cmd, data, invoke=7):
    ams = struct.pack("<6sH6sHHHIII", bytes([127, 0, 0, 1, 1, 1]), 851,
                      bytes([127, 0, 0, 1, 1, 2]), 32905, cmd, 4, len(data), 0, invoke)
    sock.sendall(struct.pack("<HI", 0, 32 + len(data)) + ams + data)
    head = b""
    while len(head) < 6:
        head += sock.recv(6 - len(head))
    n = struct.unpack("<HI", head)[1]
    body = b""
    while len(body) < n:
        body += sock.recv(n - len(body))
    target, tport, source, sport, rcmd, flags, length, error, rinvoke = \
        struct.unpack_from("<6sH6sHHHIII", body)
    assert (rcmd, rinvoke, flags & 1) == (cmd, invoke, 1)  # the response to this request
    assert (target, tport) == (bytes([127, 0, 0, 1, 1, 2]), 32905)  # back to the sender
    return body[32:32 + length]


def _read_write(sock, group, offset, read_len, data):
    return _request(sock, 9, struct.pack("<IIII", group, offset, read_len, len(data)) + data)


def test_raw_protocol_handles_sums_and_errors(served):
    image, port = served
    image.publish(12.5, -3.25)
    image.set("force", 7.0)
    with socket.create_connection(("127.0.0.1", port)) as s:
        # a handle by name (case-insensitive, as TwinCAT), then the value by handle
        r = _read_write(s, 0xF003, 0, 4, b"main.lrealfromplc\x00")
        result, length, handle = struct.unpack("<III", r)
        assert (result, length) == (0, 4)
        r = _request(s, 2, struct.pack("<III", 0xF005, handle, 8))
        assert struct.unpack("<IId", r) == (0, 8, -3.25)
        # symbol info: group/offset/size/type, then a sum read of clock and surge
        info = _read_write(s, 0xF009, 0, 0xFFFF, b"MAIN.PlcTime\x00")
        _, _, _, group, offset, size, ads_type = struct.unpack_from("<IIIIIII", info)
        assert (size, ads_type) == (8, 5)
        subs = struct.pack("<IIIIII", group, offset, 8, 0xF005, handle, 8)
        r = _read_write(s, 0xF080, 2, 2 * 12, subs)
        assert struct.unpack("<IIIIdd", r) == (0, 24, 0, 0, 12.5, -3.25)
        # sum write of force and time
        h_force = struct.unpack("<III", _read_write(s, 0xF003, 0, 4, b"MAIN.DoubleFromJava"))[2]
        h_time = struct.unpack("<III", _read_write(s, 0xF003, 0, 4, b"MAIN.HlATime"))[2]
        subs = struct.pack("<IIIIII", 0xF005, h_force, 8, 0xF005, h_time, 8) + struct.pack("<dd", 1.5, 2.5)
        r = _read_write(s, 0xF081, 2, 8, subs)
        assert struct.unpack("<IIII", r) == (0, 8, 0, 0)
        assert (image.get("force"), image.get("time")) == (1.5, 2.5)
        # errors: an unknown symbol, an unknown index group, an unsupported command
        assert struct.unpack_from("<I", _read_write(s, 0xF003, 0, 4, b"MAIN.nope"))[0] == 0x710
        assert struct.unpack_from("<I", _request(s, 2, struct.pack("<III", 0x1234, 0, 8)))[0] == 0x702
        assert struct.unpack_from("<I", _request(s, 6, b"\x00" * 24))[0] == 0x701
        # state: RUN
        assert struct.unpack("<IHH", _request(s, 4, b"")) == (0, 5, 0)


def test_pyads_client_reaches_the_symbols():
    """The calls the bridge makes (rthmt_mj/bridge/client.py), through pyads itself; its
    adslib always dials the AMS router port, 48898, and connects when the route is added: the
    server listens on a loopback address of its own (127.a.b.c) where 48898 is free."""
    from tcp_ports import free_loopback

    ip = free_loopback(48898)
    image = SharedImage()
    image.publish(4.0, 0.125)
    proc = subprocess.Popen([sys.executable, "-m", "rthmt_mj.bridge.ads_process", image.name,
                             ip, "48898", *NAMES], stdout=subprocess.PIPE, text=True)
    try:
        assert _ready_port(proc) == 48898
        pyads.open_port()
        pyads.set_local_address("127.0.0.1.1.2")
        pyads.add_route("127.0.0.1.1.1", ip)
        conn = pyads.Connection("127.0.0.1.1.1", 851, ip)
        conn.open()
        handles = {n: conn.get_handle(n) for n in NAMES}
        values = conn.read_list_by_name(["MAIN.PlcTime", "MAIN.LRealFromPLC"])
        assert values == {"MAIN.PlcTime": 4.0, "MAIN.LRealFromPLC": 0.125}
        conn.write_list_by_name({"MAIN.DoubleFromJava": -2.0e6, "MAIN.HlATime": 9.0})
        assert (image.get("force"), image.get("time")) == (-2.0e6, 9.0)
        conn.write_by_name("", True, pyads.PLCTYPE_BOOL, handle=handles["MAIN.bLinkFault"])
        assert image.get("fault") == 1.0
        assert conn.read_by_name("", pyads.PLCTYPE_BOOL, handle=handles["MAIN.bRunEnded"]) is False
        assert conn.read_state()[0] == pyads.ADSSTATE_RUN
        with pytest.raises(pyads.ADSError):
            conn.get_handle("MAIN.NoSuchSymbol")
        for h in handles.values():
            conn.release_handle(h)
        conn.close()
        pyads.delete_route(pyads.AmsAddr("127.0.0.1.1.1", 851))
        pyads.close_port()
    finally:
        proc.terminate()
        proc.wait(timeout=5)
        image.close()
        time.sleep(0.1)


# ------------------------------------------------------------------ malformed traffic (issue 20)
def _served_process(*options):
    """A server process on a free port: (image, process, port)."""
    image = SharedImage()
    proc = subprocess.Popen([sys.executable, "-m", "rthmt_mj.bridge.ads_process", *options,
                             image.name, "127.0.0.1", "0", *NAMES],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    return image, proc, _ready_port(proc)


def test_malformed_packets_never_kill_the_server():
    """A seeded corpus of 300 malformed requests, each on a fresh connection: every one is
    answered (an ADS error code) or its connection closed, in bounded time; after each the
    server still answers a valid request. The server's memory stays bounded (gigabyte claims
    are refused, not allocated)."""
    from ads_fuzz import alive, packets, send

    image, proc, port = _served_process("--net-id", "127.0.0.1.1.1")
    try:
        corpus = packets(seed=20, n=300)
        seen = {"answered": 0, "closed": 0, "silent": 0}
        t0 = time.monotonic()
        for i, (label, data) in enumerate(corpus):
            seen[send(port, data, timeout_s=0.2)] += 1
            if i % 10 == 0 or i < 30:
                assert proc.poll() is None, f"the server died on {label}"
                assert alive(port), f"no answer after {label}"
        assert proc.poll() is None and alive(port)
        assert time.monotonic() - t0 < 60
        # "silent" is a request shorter than its own length claim (< 64 kB): the server waits
        # for the rest, as a TCP server must; it never answers garbage
        assert seen["answered"] + seen["closed"] + seen["silent"] == len(corpus)
        assert seen["answered"] > 50 and seen["closed"] > 20
        rss_kb = int(open(f"/proc/{proc.pid}/status").read().split("VmRSS:")[1].split()[0])
        assert rss_kb < 200_000  # the 1 GiB sum read allocated nothing
    finally:
        proc.terminate()
        proc.wait(timeout=5)
        image.close()


def test_requests_for_another_net_id_or_port_are_refused():
    from ads_fuzz import ams

    image, proc, port = _served_process("--net-id", "127.0.0.1.1.1")
    try:
        with socket.create_connection(("127.0.0.1", port)) as s:
            for target, ams_port, error in ((bytes([10, 1, 2, 3, 1, 1]), 851, 0x7),
                                            (bytes([127, 0, 0, 1, 1, 1]), 10000, 0x6),
                                            (bytes([127, 0, 0, 1, 1, 1]), 851, 0)):
                s.sendall(ams(4, b"", target=target, port=ams_port))
                got = s.recv(100)
                assert struct.unpack_from("<I", got, 6 + 24)[0] == error  # AMS header error
    finally:
        proc.terminate()
        proc.wait(timeout=5)
        image.close()


def test_a_connection_flood_is_refused_cleanly():
    """1100 connections at once (select() failed past ~1020): at most MAX_PENDING held (none
    of them sends a request, so none is established), the rest closed by the server, which
    then still answers."""
    from ads_fuzz import alive, flood

    from rthmt_mj.bridge.ams_server import MAX_PENDING

    image, proc, port = _served_process()
    try:
        held, refused = flood(port, 1100)
        assert held <= MAX_PENDING and held + refused == 1100
        assert proc.poll() is None
        assert alive(port)
    finally:
        proc.terminate()
        proc.wait(timeout=5)
        image.close()


def test_binding_beyond_loopback_needs_an_allow_list():
    image = SharedImage()
    try:
        proc = subprocess.run([sys.executable, "-m", "rthmt_mj.bridge.ads_process", image.name,
                               "0.0.0.0", "0", *NAMES], capture_output=True,
                              text=True, timeout=30)
        assert proc.returncode == 2 and "allow-list" in proc.stderr
        assert "Traceback" not in proc.stderr
    finally:
        image.close()


def test_a_thousand_idle_sockets_never_lock_the_bridge_out():
    """While a client talks to the server as the bridge does (a request every few ms), 1000
    idle sockets are opened and held: every one of the client's requests is answered, a new
    client connecting during the flood is answered at once, and the idle ones are closed
    after their hand-shake time (issue 36)."""
    import threading

    from ads_fuzz import alive

    from rthmt_mj.bridge.ams_server import HANDSHAKE_S

    image, proc, port = _served_process()
    idle, stop, answered, failures = [], threading.Event(), [0], []

    def bridge():
        with socket.create_connection(("127.0.0.1", port), timeout=2.0) as s:
            while not stop.is_set():
                try:
                    assert struct.unpack("<IHH", _request(s, 4, b"")) == (0, 5, 0)
                    answered[0] += 1
                except Exception as exc:  # noqa: BLE001 - recorded, asserted below
                    failures.append(repr(exc))
                    return
                time.sleep(0.004)

    talker = threading.Thread(target=bridge)
    try:
        talker.start()
        time.sleep(0.3)
        for _ in range(1000):
            try:
                idle.append(socket.create_connection(("127.0.0.1", port), timeout=2.0))
            except OSError:
                pass
        assert alive(port)  # a new client during the flood
        before = answered[0]
        time.sleep(HANDSHAKE_S + 1.0)
        still_open = 0
        for s in idle:
            s.settimeout(0.01)
            try:
                still_open += s.recv(1) != b""
            except (socket.timeout, TimeoutError):
                still_open += 1
            except OSError:
                pass
        stop.set()
        talker.join(timeout=10)
        assert failures == []
        assert answered[0] > before  # it kept talking through the flood
        assert still_open == 0  # every idle socket closed after its hand-shake time
        assert proc.poll() is None
    finally:
        stop.set()
        for s in idle:
            s.close()
        proc.terminate()
        proc.wait(timeout=5)
        image.close()
