"""The OUTPUTS section of a MoorDyn deck as a time series (``rthmt fem dynamic --out FILE``).

Channels (case-insensitive, MoorDyn's names): ``FairTenN`` / ``AnchTenN`` the tension (N) at
end B / end A of deck line N (at a fixed or coupled end: the magnitude of the line's force on
the point, as MoorDyn reports it; at a free point: the end segment's tension);
``PointN`` + ``px py pz`` (m), ``vx vy vz`` (m/s), ``fx fy fz`` (N, the lines' force on a
coupled point; the net force on a free point is zero at rest). A deck without OUTPUTS gets the
fairlead and anchor tension of every mooring line. Written as Parquet: one column per channel
named ``<channel>_<unit>`` plus ``time_s``, each field's unit in its metadata.
"""
from __future__ import annotations

import os
import re
from pathlib import Path

import numpy as np

from .deck import DeckError
from .system import MooringSystem

UNITS = {"p": "m", "v": "m_per_s", "f": "N"}


def _line_end(ms: MooringSystem, index: int, end: str):
    """A function of the system giving the tension at end 'a' or 'b' of deck line ``index``."""
    m = ms.mesh
    elems = np.flatnonzero(m.deck_line_of_element == index)
    line = ms.deck.lines[index]
    pid = line.point_a if end == "a" else line.point_b
    kind = ms.deck.points[pid].kind
    # the deck line's end element: the one touching the end point's node
    nodes = [int(n) for n in np.flatnonzero(m.point_of_node == pid)]
    element = next(int(e) for e in elems if m.a[e] in nodes or m.b[e] in nodes)
    node = int(m.a[element]) if int(m.a[element]) in nodes else int(m.b[element])
    if kind == "free":
        return lambda s: float(s.T[element])
    return lambda s: float(np.linalg.norm(s.F[node]))


def channels(ms: MooringSystem) -> list[tuple[str, str, object]]:
    """(column name, unit, function of the system) for the deck's OUTPUTS."""
    deck = ms.deck
    index_of = {line.id: k for k, line in enumerate(deck.lines)}
    wanted = deck.outputs
    if not wanted:
        out = []
        for line in range(ms.n_lines):
            fair, anchor = ms._end_nodes(line)
            out.append((f"FairTen_line{line + 1}", "N",
                        lambda s, n=fair: float(np.linalg.norm(s.F[n]))))
            out.append((f"AnchTen_line{line + 1}", "N",
                        lambda s, n=anchor: float(np.linalg.norm(s.F[n]))))
        return out
    out = []
    for name, lineno in wanted:
        low = name.lower()
        m = re.fullmatch(r"(fair|anch)ten(\d+)", low)
        if m:
            lid = int(m.group(2))
            if lid not in index_of:
                raise DeckError(deck.path, lineno, f"OUTPUTS {name}: no line {lid}")
            fn = _line_end(ms, index_of[lid], "b" if m.group(1) == "fair" else "a")
            out.append((name, "N", fn))
            continue
        m = re.fullmatch(r"(?:point|con)(\d+)([pvf])([xyz])", low)
        if m:
            pid, q, axis = int(m.group(1)), m.group(2), "xyz".index(m.group(3))
            nodes = np.flatnonzero(ms.mesh.point_of_node == pid)
            if not len(nodes):
                raise DeckError(deck.path, lineno, f"OUTPUTS {name}: no point {pid} with lines")
            out.append((name, UNITS[q], _point_channel(q, int(nodes[0]), nodes, axis)))
            continue
        raise DeckError(deck.path, lineno, f"OUTPUTS channel '{name}' is not supported "
                        "(FairTenN, AnchTenN, PointN[pvf][xyz])")
    return out


class Recorder:
    def __init__(self, ms: MooringSystem):
        self.channels = channels(ms)
        self.time_s: list[float] = []
        self.rows: list[list[float]] = []

    def sample(self, ms: MooringSystem, t: float) -> None:
        self.time_s.append(t)
        self.rows.append([fn(ms) for _, _, fn in self.channels])

    def write(self, path: str | Path) -> Path:
        """Parquet, written to a temporary name and renamed: nothing half-written."""
        import pyarrow as pa
        import pyarrow.parquet as pq

        path = Path(path)
        data = np.array(self.rows, float).reshape(len(self.time_s), len(self.channels))
        fields = [pa.field("time_s", pa.float64(), metadata={"unit": "s"})]
        arrays = [pa.array(self.time_s, pa.float64())]
        for k, (name, unit, _) in enumerate(self.channels):
            fields.append(pa.field(f"{name}_{unit}", pa.float64(),
                                   metadata={"unit": unit, "channel": name}))
            arrays.append(pa.array(data[:, k], pa.float64()))
        table = pa.Table.from_arrays(arrays, schema=pa.schema(
            fields, metadata={"source": "rthmt fem dynamic", "scale": "full"}))
        tmp = path.with_name(path.name + ".part")
        pq.write_table(table, tmp)
        os.replace(tmp, path)
        return path


def _point_channel(q: str, node: int, nodes, axis: int):
    """A point's position or velocity (its first node), or the force on all its nodes."""
    if q == "p":
        return lambda state: float(state.X[node, axis])
    if q == "v":
        return lambda state: float(state.V[node, axis])
    return lambda state: float(state.F[nodes, axis].sum())
