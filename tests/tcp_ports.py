"""TCP ports and addresses for the tests that serve one, chosen when the test runs (never a
fixed number): two suites on one machine, or a twin running beside, do not collide.

    free_port(ip)       -> a port nobody listens on at ip (bound and released: the OS's pick)
    free_loopback(port) -> a loopback address 127.a.b.c whose ``port`` is free, for a client
                           that always dials a fixed port (pyads' adslib dials AMS/TCP 48898)
"""
import random
import socket


def free_port(ip: str = "127.0.0.1") -> int:
    with socket.socket() as s:
        s.bind((ip, 0))
        return s.getsockname()[1]


def free_loopback(port: int = 48898, tries: int = 50) -> str:
    rng = random.SystemRandom()
    for _ in range(tries):
        ip = f"127.{rng.randint(1, 254)}.{rng.randint(0, 255)}.{rng.randint(1, 254)}"
        with socket.socket() as s:
            s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)  # as the servers bind
            try:
                s.bind((ip, port))
            except OSError:
                continue
        return ip
    raise RuntimeError(f"no loopback address with port {port} free in {tries} tries")
