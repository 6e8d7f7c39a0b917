"""A scope on the PLC, as TwinCAT's: chosen symbols recorded every cycle, under their own
names (``GVL.motorpos2``), beside the run's channels or in a trace file of their own.

Works on any object with ``symbol(name)`` returning something with ``get()`` and ``type``
(``rthmt_mj.plc.runtime``); the element type decides the column's dtype.
"""
from __future__ import annotations

import csv
import os
from pathlib import Path

from ..errors import RthmtError

DTYPES = {"bool": "u1", "int": "i8", "bits": "u8", "time": "u8", "real": "f8"}


def watch_channels(plc, names: list[str], option: str = "--watch") -> tuple[dict, list]:
    """{name: dtype} and the getters for ``names``; an unknown symbol or one that is not a
    number or a BOOL is a one-line error naming it."""
    channels, getters = {}, []
    for name in names:
        try:
            sym = plc.symbol(name)
        except RthmtError as exc:
            raise RthmtError(f"{option} {name}: {exc}") from None
        kind = getattr(sym.type, "kind", None)
        if kind not in DTYPES:
            raise RthmtError(f"{option} {name}: a {getattr(sym.type, 'name', 'structured')} "
                             "cannot be recorded (BOOL, integers, TIME and REALs can)")
        if kind == "int" and not getattr(sym.type, "signed", True):
            dtype = "u8"
        else:
            dtype = DTYPES[kind]
        if name in channels:
            raise RthmtError(f"{option} {name}: given twice")
        channels[name] = dtype
        getters.append(sym.get)
    return channels, getters


def write_trace(path: str | Path, names: list[str], rows: list[tuple], cycle_s: float) -> Path:
    """A trace of ``rows`` (cycle, value per name): CSV, or Parquet for a ``.parquet`` path;
    written under a temporary name and renamed."""
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    header = ["cycle", "t_s", *names]
    if path.suffix == ".parquet":
        import pyarrow as pa
        import pyarrow.parquet as pq

        columns = list(zip(*rows)) if rows else [[] for _ in range(len(names) + 1)]
        data = {"cycle": pa.array(columns[0], pa.int64()),
                "t_s": pa.array([c * cycle_s for c in columns[0]], pa.float64())}
        for name, values in zip(names, columns[1:]):
            data[name] = pa.array(values)
        pq.write_table(pa.table(data), tmp)
    else:
        with open(tmp, "w", newline="") as f:
            out = csv.writer(f)
            out.writerow(header)
            for row in rows:
                out.writerow([row[0], f"{row[0] * cycle_s:.6f}", *row[1:]])
    os.replace(tmp, path)
    return path
