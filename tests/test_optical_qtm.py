"""The twin's QTM real-time stream (rthmt_mj/bridge/qtm_server.py) read by Qualisys' own
Python SDK, qtm-rt, as a basin's software would read QTM. Loopback only, bounded in time."""
from __future__ import annotations

import asyncio
import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from rthmt_mj.bridge.qtm_server import QTMServer
from rthmt_mj.rig.optical import OpticalTracker, TrackingConfig

qtm_rt = pytest.importorskip("qtm_rt")

RATE_HZ = 100.0
N_FRAMES = 30
TIMEOUT_S = 10.0
FLOAT32_MM = 1e-3  # float32 of a few hundred mm


def _tracker():
    # dropouts often enough that some frames of 30 are not tracked
    cfg = TrackingConfig(frame_rate_hz=RATE_HZ, dropout_rate_per_s=3.0, dropout_mean_s=0.03,
                         outlier_rate_per_s=0.0)
    tr = OpticalTracker(cfg, 0.001, np.random.default_rng(7))
    tr.keep_frames = True
    return tr


async def _produce(server, tracker, n):
    """The tracker on a hull surging 50 mm at 0.5 Hz and pitching 2 deg, one frame per
    1 / RATE_HZ of wall time, as QTM streams."""
    t = 0.0
    while tracker.number < n:
        x = 0.05 * math.sin(math.pi * t)
        a = math.radians(2.0) * math.sin(math.pi * t)
        rot = np.array([[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]])
        tracker.capture(t, (x, 0.0, 0.0), rot)
        server.publish(tracker.frames[-1])
        t += 1.0 / RATE_HZ
        await asyncio.sleep(1.0 / RATE_HZ)


async def _session(components):
    server = QTMServer(RATE_HZ, body_name="hull")
    await server.start()
    tracker = _tracker()
    got = []
    try:
        conn = await asyncio.wait_for(qtm_rt.connect("127.0.0.1", port=server.port), TIMEOUT_S)
        assert conn is not None
        xml = await conn.get_parameters(parameters=["general", "6d"])
        root = ET.fromstring(xml)
        names = [b.findtext("Name") for b in root.iter("Body")]
        freq = float(root.find("General/Frequency").text)
        producer = asyncio.ensure_future(_produce(server, tracker, N_FRAMES))
        done = asyncio.get_running_loop().create_future()

        def on_packet(p):
            got.append(p)
            if len(got) >= N_FRAMES // 2 and not done.done():
                done.set_result(None)

        await conn.stream_frames(components=components, on_packet=on_packet)
        await asyncio.wait_for(done, TIMEOUT_S)
        await conn.stream_frames_stop()
        await asyncio.wait_for(producer, TIMEOUT_S)
        current = await conn.get_current_frame(components=["6dres"])
        conn.disconnect()
    finally:
        await server.stop()
    return names, freq, got, tracker, current


def test_qtm_rt_streams_the_trackers_6d_residual_frames():
    names, freq, got, tracker, current = asyncio.run(_session(["6dres"]))
    assert names == ["hull"] and freq == RATE_HZ
    numbers = [p.framenumber for p in got]
    assert numbers == list(range(numbers[0], numbers[0] + len(numbers)))  # none skipped
    by_number = {f.number: f for f in tracker.frames}
    lost = 0
    for p in got:
        f = by_number[p.framenumber]
        assert p.timestamp == f.timestamp_us
        info, bodies = p.get_6d_residual()
        assert info.body_count == 1
        pos, rot, res = bodies[0]
        if not f.tracked:
            lost += 1
            assert math.isnan(pos.x) and math.isnan(res.residual)
            continue
        assert (pos.x, pos.y, pos.z) == pytest.approx(f.position_mm, abs=FLOAT32_MM)
        assert rot.matrix == pytest.approx(f.rotation, abs=1e-6)
        assert res.residual == pytest.approx(f.residual_mm, abs=1e-6)
        # the column-major matrix turns the body's x axis by the pitch it was given
        pitch = math.degrees(math.atan2(rot.matrix[2 * 3 + 0], rot.matrix[0]))
        assert pitch == pytest.approx(f.euler_deg[1], abs=1e-3)
    assert 0 < lost < len(got)  # the stream carries dropouts as NaN bodies
    # the latest frame on request
    _, bodies = current.get_6d_residual()
    assert current.framenumber == tracker.number


def test_qtm_rt_euler_component_and_decimation():
    async def session():
        server = QTMServer(RATE_HZ)
        await server.start()
        tracker = _tracker()
        got = []
        try:
            conn = await asyncio.wait_for(qtm_rt.connect("127.0.0.1", port=server.port), TIMEOUT_S)
            done = asyncio.get_running_loop().create_future()

            def on_packet(p):
                got.append(p)
                if len(got) >= 5 and not done.done():
                    done.set_result(None)

            producer = asyncio.ensure_future(_produce(server, tracker, N_FRAMES))
            await conn.stream_frames(frames="frequencydivisor:4", components=["6deuler"],
                                     on_packet=on_packet)
            await asyncio.wait_for(done, TIMEOUT_S)
            await conn.stream_frames_stop()
            producer.cancel()
            with pytest.raises(qtm_rt.QRTCommandException):
                await conn.get_current_frame(components=["3d"])  # the twin measures 6D only
            conn.disconnect()
        finally:
            await server.stop()
        return got, tracker

    got, tracker = asyncio.run(session())
    numbers = [p.framenumber for p in got]
    assert np.all(np.diff(numbers) == 4)
    by_number = {f.number: f for f in tracker.frames}
    for p in got:
        _, bodies = p.get_6d_euler()
        pos, euler = bodies[0]
        f = by_number[p.framenumber]
        if f.tracked:
            assert (euler.a1, euler.a2, euler.a3) == pytest.approx(f.euler_deg, abs=1e-4)


def test_a_running_loop_publishes_to_a_threaded_server():
    """The server in its own thread, fed from another thread as the twin's loop feeds it."""
    import threading

    server = QTMServer(RATE_HZ)
    server.start_thread()
    tracker = _tracker()
    got = []

    async def client():
        conn = await asyncio.wait_for(qtm_rt.connect("127.0.0.1", port=server.port), TIMEOUT_S)
        done = asyncio.get_running_loop().create_future()
        loop = asyncio.get_running_loop()

        def on_packet(p):
            got.append(p.framenumber)
            if len(got) >= 10 and not done.done():
                done.set_result(None)

        def feed():  # the loop's thread
            for k in range(N_FRAMES):
                tracker.capture(k / RATE_HZ, (0.001 * k, 0.0, 0.0), np.eye(3))
                server.publish(tracker.frames[-1])
                threading.Event().wait(1.0 / RATE_HZ)

        feeding = loop.run_in_executor(None, feed)
        # the SDK takes the first data packet as the answer to streamframes
        await conn.stream_frames(components=["6d"], on_packet=on_packet)
        await asyncio.wait_for(feeding, TIMEOUT_S)
        await asyncio.wait_for(done, TIMEOUT_S)
        conn.disconnect()

    try:
        asyncio.run(client())
    finally:
        server.stop_thread()
    assert got == list(range(got[0], got[0] + len(got)))


def test_a_known_rotation_reads_column_major_through_qtm_rt():
    """QTM streams R (P_global = R P_local + origin, R = Rx(roll) Ry(pitch) Rz(yaw) [QTM manual,
    'Rotation angle calculations in QTM']) column by column: element [i][j] is matrix[3 j + i],
    as Qualisys' own drone SDK reads it (qualisys_drone_sdk qfly/pose.py, Pose.from_qtm_6d).
    A body yawed 30 deg then pitched 10 deg, no noise: the first three floats are the body's
    x axis in the global frame, and the 6deuler component gives the same angles."""
    roll, pitch, yaw = 0.0, 10.0, 30.0
    a, b, c = (math.radians(v) for v in (roll, pitch, yaw))
    rx = np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])
    ry = np.array([[math.cos(b), 0, math.sin(b)], [0, 1, 0], [-math.sin(b), 0, math.cos(b)]])
    rz = np.array([[math.cos(c), -math.sin(c), 0], [math.sin(c), math.cos(c), 0], [0, 0, 1]])
    known = rx @ ry @ rz
    cfg = TrackingConfig(frame_rate_hz=RATE_HZ, noise_mm=0.0, noise_deg=0.0, jitter_s=0.0,
                         dropout_rate_per_s=0.0, outlier_rate_per_s=0.0)
    tracker = OpticalTracker(cfg, 0.001, np.random.default_rng(0))
    tracker.capture(0.0, (0.0, 0.0, 0.0), np.eye(3))  # the rest pose: QTM's origin
    frame = tracker.capture(0.01, (0.1, 0.0, 0.0), known)

    async def session():
        server = QTMServer(RATE_HZ)
        await server.start()
        try:
            server.publish(frame)
            conn = await asyncio.wait_for(qtm_rt.connect("127.0.0.1", port=server.port), TIMEOUT_S)
            six = await conn.get_current_frame(components=["6d"])
            euler = await conn.get_current_frame(components=["6deuler"])
            conn.disconnect()
        finally:
            await server.stop()
        return six, euler

    six, euler = asyncio.run(session())
    _, bodies = six.get_6d()
    pos, rot = bodies[0]
    m = np.array(rot.matrix)
    assert (pos.x, pos.y, pos.z) == pytest.approx((100.0, 0.0, 0.0), abs=FLOAT32_MM)
    # the body's local x axis in the global frame, R [1 0 0]: the first column, first sent
    assert m[0:3] == pytest.approx(known @ [1.0, 0.0, 0.0], abs=1e-6)
    assert m[0:3] == pytest.approx([math.cos(b) * math.cos(c), math.sin(c),
                                    -math.sin(b) * math.cos(c)], abs=1e-6)
    assert m.reshape(3, 3, order="F") == pytest.approx(known, abs=1e-6)
    # not the transpose: R[0][1] = -cos(pitch) sin(yaw) travels fourth, R[1][0] second
    assert m[3] == pytest.approx(-math.cos(b) * math.sin(c), abs=1e-6)
    assert m[1] == pytest.approx(known[1, 0], abs=1e-6) and abs(known[1, 0] - known[0, 1]) > 0.5
    _, ebodies = euler.get_6d_euler()
    _, angles = ebodies[0]
    assert (angles.a1, angles.a2, angles.a3) == pytest.approx((roll, pitch, yaw), abs=1e-4)


def test_the_twin_streams_qtm_with_qtm_port(tmp_path):
    """`rthmt twin --qtm-port` on the hull in water: Qualisys' qtm-rt connects to the running
    twin, reads its parameters (the tracker's frame rate, one body) and streams 6D frames
    counted one by one, their position in mm from the hull's rest."""
    import subprocess
    import sys
    import time
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    from tcp_ports import free_port

    ads_port, qtm_port = free_port(), free_port()
    out = tmp_path / "twin"
    args = [sys.executable, "-m", "rthmt_mj.cli", "twin",
            str(root / "rthmt_mj" / "scenarios" / "rthmt_in_water.toml"), "--out", str(out), "--no-report",
            "--ads-port", str(ads_port), "--qtm-port", str(qtm_port)]
    for item in ("duration_s=8", "reference.enabled=false", "rthmt.watchdog_cycles=200",
                 "tracking.frame_rate_hz=100.0"):
        args += ["--set", item]
    twin = subprocess.Popen(args, cwd=root, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)

    async def client():
        deadline = time.monotonic() + 60.0
        conn = None
        while conn is None and time.monotonic() < deadline and twin.poll() is None:
            conn = await qtm_rt.connect("127.0.0.1", port=qtm_port, timeout=2)
            if conn is None:
                await asyncio.sleep(0.2)
        assert conn is not None, "the twin's QTM stream never answered"
        xml = await conn.get_parameters(parameters=["general", "6d"])
        got = []
        done = asyncio.get_running_loop().create_future()

        def on_packet(p):
            got.append(p)
            if len(got) >= 20 and not done.done():
                done.set_result(None)

        await conn.stream_frames(components=["6dres"], on_packet=on_packet)
        await asyncio.wait_for(done, 30.0)
        await conn.stream_frames_stop()
        conn.disconnect()
        return xml, got

    try:
        xml, got = asyncio.run(client())
    finally:
        try:
            twin.wait(timeout=60)
        except subprocess.TimeoutExpired:
            twin.kill()
            twin.wait()
    root_xml = ET.fromstring(xml)
    assert float(root_xml.find("General/Frequency").text) == 100.0
    assert [b.findtext("Name") for b in root_xml.iter("Body")] == ["floater"]
    numbers = [p.framenumber for p in got]
    assert numbers == list(range(numbers[0], numbers[0] + len(numbers)))
    stamps = [p.timestamp for p in got]
    assert np.allclose(np.diff(stamps), 1e4)  # 100 Hz: 10 000 us apart, twin time
    tracked = 0
    for p in got:
        _, bodies = p.get_6d_residual()
        pos, rot, res = bodies[0]
        if math.isnan(pos.x):
            continue
        tracked += 1
        assert abs(pos.x) < 500.0 and res.residual > 0  # mm from the rest pose
        m = np.array(rot.matrix).reshape(3, 3, order="F")
        assert m @ m.T == pytest.approx(np.eye(3), abs=1e-5)
    assert tracked > 0
    assert "Traceback" not in twin.stderr.read()
