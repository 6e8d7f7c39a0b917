"""MoorDyn as the loop's numerical substructure (``fem.backend = "moordyn"``).

MoorDyn's Python wheel prints to stdout every step and can segfault on a malformed deck, and
the loop steps it every 4 ms of model time, too often for a process per step. So one
persistent worker process per system (multiprocessing, spawn) holds the MoorDyn system: its
fd 1 goes to /dev/null, requests and answers go over a pipe (about 0.1 ms a round trip). A
crashed worker ends the call with FEMDivergence, which the loop turns into a link fault and a
trip (drives off, recording intact).

The interface is the part of rthmt_mj.fem.system.MooringSystem that the loop, the reference
and the criteria use: coupled_x0, initialize(x), step(x, v, t, dt), warm_up(), n_lines,
node_positions(i), node_tensions(i), fairlead_tensions(), env.depth_m. Full scale, SI.
MoorDyn's initial-condition solve can fail silently: initialize() checks the coupled
points' forces at t = 0 are finite and not all zero.
"""
from __future__ import annotations

import os
import pickle
import subprocess
import sys
from types import SimpleNamespace

import numpy as np

from .deck import read_deck
from .system import FEMDivergence


class _Pipe:
    """Pickled frames over a pair of binary files."""

    def __init__(self, rfile, wfile):
        self.r, self.w = rfile, wfile

    def send(self, obj) -> None:
        pickle.dump(obj, self.w, protocol=pickle.HIGHEST_PROTOCOL)
        self.w.flush()

    def recv(self):
        return pickle.load(self.r)


def _worker(deck: str) -> None:  # runs in the child
    answers = os.fdopen(os.dup(1), "wb")
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    conn = _Pipe(sys.stdin.buffer, answers)
    import moordyn

    s = None
    lines = []

    def coupled_forces():
        pts = [moordyn.GetPoint(s, i + 1) for i in range(moordyn.GetNumberPoints(s))]
        return np.array([moordyn.GetPointForce(p) for p in pts
                         if moordyn.GetPointType(p) == moordyn.POINT_TYPE_COUPLED], float)

    while True:
        try:
            msg = conn.recv()
        except EOFError:
            break
        op = msg[0]
        try:
            if op == "init":
                if s is not None:
                    moordyn.Close(s)
                s = moordyn.Create(deck)
                x = np.asarray(msg[1], float)
                moordyn.Init(s, x, np.zeros_like(x))
                lines = [moordyn.GetLine(s, i + 1) for i in range(moordyn.GetNumberLines(s))]
                conn.send(("ok", coupled_forces().ravel()))
            elif op == "step":
                _, x, v, t, dt = msg
                f = moordyn.Step(s, np.asarray(x, float), np.asarray(v, float), t, dt)
                conn.send(("ok", np.asarray(f, float)))
            elif op == "nodes":
                line = lines[msg[1]]
                n = moordyn.GetLineN(line)
                pos = np.array([moordyn.GetLineNodePos(line, j) for j in range(n + 1)])
                ten = np.array([np.linalg.norm(moordyn.GetLineNodeTen(line, j))
                                for j in range(n + 1)])
                conn.send(("ok", (pos, ten)))
            elif op == "close":
                break
        except Exception as exc:  # a MoorDyn error: report, keep the worker for the caller
            conn.send(("error", f"{type(exc).__name__}: {exc}"))
    if s is not None:
        moordyn.Close(s)


class MoorDynSystem:
    def __init__(self, deck_path, **_ignored):
        try:
            import moordyn  # noqa: F401  (fail here, in the parent, with a clear message)
        except ImportError:
            from ..errors import RthmtError

            raise RthmtError("fem.backend = \"moordyn\" needs MoorDyn: pip install moordyn") from None
        self.deck = read_deck(deck_path)
        self.path = str(deck_path)
        coupled = [p for p in self.deck.points.values() if p.kind == "coupled"]
        self.coupled_x0 = np.concatenate([np.array(p.position_m, float) for p in coupled])
        self.n_lines = len(self.deck.lines)
        self._fairlead = []  # (line index, end) of each line attached to a coupled point
        for i, line in enumerate(self.deck.lines):
            for end, pid in ((0, line.point_a), (-1, line.point_b)):
                if self.deck.points[pid].kind == "coupled":
                    self._fairlead.append((i, end))
        self.env = SimpleNamespace(depth_m=self.deck.depth_m)
        self._proc = subprocess.Popen(
            [sys.executable, "-m", "rthmt_mj.fem.moordyn_backend", self.path],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
        self._conn = _Pipe(self._proc.stdout, self._proc.stdin)
        self._last = np.zeros_like(self.coupled_x0)
        self.substeps_taken = 0  # MoorDyn sub-steps internally at dtM; never split here

    @classmethod
    def from_moordyn(cls, path, **kwargs) -> "MoorDynSystem":
        return cls(path, **kwargs)

    def _call(self, *msg):
        try:
            self._conn.send(msg)
            status, value = self._conn.recv()
        except (EOFError, OSError, pickle.UnpicklingError):
            code = self._proc.wait(timeout=2.0)
            raise FEMDivergence(f"MoorDyn worker died (exit {code})") from None
        if status != "ok":
            raise FEMDivergence(f"MoorDyn: {value}")
        return value

    def warm_up(self) -> None:
        pass  # the worker starts with the object

    def initialize(self, x_coupled=None) -> np.ndarray:
        x = self.coupled_x0 if x_coupled is None else np.asarray(x_coupled, float)
        f = self._call("init", x)
        if not np.isfinite(f).all() or not np.any(f):
            raise FEMDivergence("MoorDyn's initial condition gave no line force at t = 0")
        self._last = f
        return f.copy()

    def step(self, x, v, t: float, dt: float) -> np.ndarray:
        f = self._call("step", np.asarray(x, float), np.asarray(v, float), float(t), float(dt))
        if not np.isfinite(f).all():
            raise FEMDivergence(f"MoorDyn returned a non-finite force at t={t + dt:.3f} s")
        self._last = f
        return f.copy()

    def node_positions(self, line: int) -> np.ndarray:
        return self._call("nodes", line)[0]

    def node_tensions(self, line: int) -> np.ndarray:
        return self._call("nodes", line)[1][:-1]

    def fairlead_tensions(self) -> np.ndarray:
        out = []
        for i, end in self._fairlead:
            out.append(self._call("nodes", i)[1][end])
        return np.array(out)

    def close(self) -> None:
        if self._proc.poll() is None:
            try:
                self._conn.send(("close",))
                self._proc.wait(timeout=2.0)
            except (OSError, subprocess.TimeoutExpired):
                self._proc.kill()
                self._proc.wait()

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass


if __name__ == "__main__":
    _worker(sys.argv[1])
