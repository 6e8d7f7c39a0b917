"""The twin's 1 ms loop while its ADS server takes malformed packets and connection floods
(issue 20 item 5). Not a test (it times a real-time loop): a measurement, run by hand.

    python tests/ads_load.py [--seconds 20] [--packets 3000] [--flood 1100] [--port 48951]

Runs the twin (scenarios/rthmt_regular.toml, real time, ADS on 127.0.0.1 only) twice, idle
and under load; the load is a separate process sending the seeded corpus of tests/ads_fuzz.py
(bounded: --packets packets, one connection flood of --flood, within the run's time). Counts
the loop's overruns as its Pacer does (a cycle more than 2 ms late) and the cycles whose wall
interval exceeded 1.5 ms; prints JSON with the packets tried, the server's deaths (the server
not answering at the end, or the twin's run failing because its server died: must be 0), the
health checks it missed while loaded (every 100 packets; a busy server may miss one), and the
machine's load average. Numbers on a shared machine are noisy: compare the two runs of one
invocation.
"""
from __future__ import annotations

import argparse
import json
import multiprocessing
import os
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "tests")]
PORT = 48951


def _harmless(data: list) -> list:
    """The corpus without the packets that write a served value (the fuzzer's valid or
    still-valid writes would start RTHMT: they are a client, not malformed traffic)."""
    import subprocess

    from ads_fuzz import send

    from rthmt_mj.bridge.server import SharedImage

    names = ["MAIN.PlcTime", "MAIN.LRealFromPLC", "MAIN.DoubleFromJava", "MAIN.HlATime",
             "MAIN.bLinkFault", "MAIN.bRunEnded"]
    image = SharedImage()
    proc = subprocess.Popen([sys.executable, "-m", "rthmt_mj.bridge.ads_process", image.name,
                             "127.0.0.1", str(PORT + 1), *names], stdout=subprocess.PIPE,
                            text=True)
    proc.stdout.readline()
    keep = []
    try:
        for label, packet in data:
            before = bytes(image.buf)
            send(PORT + 1, packet, timeout_s=0.05)
            if bytes(image.buf) == before:
                keep.append((label, packet))
            else:
                image.buf[:len(before)] = before
    finally:
        proc.terminate()
        proc.wait()
        image.close()
    return keep


def _load(port: int, packets: int, flood_n: int, seconds: float, result) -> None:
    from ads_fuzz import alive, flood, packets as corpus, send

    data = _harmless(corpus(seed=20, n=300))

    t0 = time.monotonic()
    while not alive(port):  # the twin builds its FEM, then starts the server
        time.sleep(0.05)
        if time.monotonic() - t0 > 30:
            result.update(error="the server never came up")
            return
    t0 = time.monotonic()
    budget = seconds - 3.0  # the load ends before the twin does
    sent = deaths = 0
    held = refused = None
    while sent < packets and time.monotonic() - t0 < budget:
        if held is None and (sent >= packets // 2 or time.monotonic() - t0 > budget / 2):
            held, refused = flood(port, flood_n)  # once, half-way
        label, packet = data[sent % len(data)]
        try:
            send(port, packet, timeout_s=0.005)
        except OSError:
            pass
        sent += 1
        if sent % 100 == 0 and not alive(port):
            deaths += 1
    result.update(corpus=len(data), packets_tried=sent, load_s=round(time.monotonic() - t0, 1),
                  flood_held=held, flood_refused=refused, health_checks_missed=deaths,
                  server_alive_after_load=alive(port))


def run_twin(seconds: float, load: dict | None) -> dict:
    from rthmt_mj.bridge.symbols import Symbols
    from rthmt_mj.loop import hybrid
    from rthmt_mj.run import run_scenario
    from rthmt_mj.scenario import load_scenario

    stats = {"late": 0, "ticks": 0, "slow": 0, "worst_ms": 0.0}

    class CountingPacer(hybrid.Pacer):
        last = None

        def tick(self):
            now = time.perf_counter()
            if self.last is not None:
                gap = now - self.last
                stats["worst_ms"] = max(stats["worst_ms"], gap * 1e3)
                stats["slow"] += gap > 1.5e-3
            late = super().tick()
            self.last = time.perf_counter()
            stats["ticks"] += 1
            stats["late"] += late
            return late

    hybrid.Pacer = CountingPacer
    scenario = load_scenario(ROOT / "rthmt_mj" / "scenarios" / "rthmt_regular.toml",
                             [f"duration_s={seconds}"])
    proc = None
    if load is not None:
        manager = multiprocessing.Manager()
        shared = manager.dict()
        proc = multiprocessing.Process(target=_load, args=(PORT, load["packets"], load["flood"],
                                                           seconds, shared))
        proc.start()
    with tempfile.TemporaryDirectory() as tmp:
        _, summary = run_scenario(scenario, Path(tmp) / "twin", source="ads_load", report=False,
                                  ads=("127.0.0.1", PORT, Symbols(), "rthmt", None,
                                       "127.0.0.1.1.1", None, None))
    out = {"cycles": stats["ticks"], "overruns_over_2ms": stats["late"],
           "cycles_over_1_5ms": stats["slow"], "worst_cycle_ms": round(stats["worst_ms"], 2),
           "outcome": summary["outcome"], "cause": summary.get("trip_cause"),
           "error": summary.get("error"), "load_average_1min": os.getloadavg()[0]}
    if proc is not None:
        proc.join(timeout=30)
        out.update(dict(shared))
        died = "server" in str(summary.get("error") or "").lower() and \
            summary["outcome"] == "failed"
        out["server_deaths"] = int(died or not out.get("server_alive_after_load", False))
    return out


def main() -> int:
    global PORT
    parser = argparse.ArgumentParser()
    parser.add_argument("--seconds", type=float, default=20.0)
    parser.add_argument("--packets", type=int, default=3000)
    parser.add_argument("--flood", type=int, default=1100)
    parser.add_argument("--port", type=int, default=PORT, help="the twin's AMS/TCP port "
                        "(the next one serves the corpus' filter)")
    args = parser.parse_args()
    PORT = args.port
    idle = run_twin(args.seconds, None)
    loaded = run_twin(args.seconds, {"packets": args.packets, "flood": args.flood})
    print(json.dumps({"idle": idle, "under_load": loaded}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
