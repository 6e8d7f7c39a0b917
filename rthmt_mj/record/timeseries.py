"""Time series of every channel at the PLC cycle, written incrementally as Parquet parts.

A run folder holds ``timeseries/part-NNNNNN.parquet``, one complete Parquet file per
``flush_rows`` rows (1 s at 1 ms) or per ``flush_wall_s`` of wall time, whichever comes first. Each part is written to a temporary name and renamed, so a
run killed with SIGKILL keeps every finished part: at most ``flush_rows`` cycles are lost.
pandas (``pd.read_parquet(folder)``) and polars (``pl.read_parquet(folder / "*.parquet")``) read
the folder as one table.
"""
from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq


class TimeSeriesWriter:
    """Rows are tuples in channel order, kept as Python tuples until a part is written (the
    cheapest thing a 1 ms loop can do); a part is cast to typed columns on flush."""

    def __init__(self, folder: Path, channels: dict[str, str], flush_rows: int = 1000,
                 flush_wall_s: float = 0.5):
        # the folder appears with its first complete part (flush), never empty: a run killed
        # before it (SIGKILL cannot be caught) leaves no timeseries/ a reader would fail on
        self.folder = Path(folder)
        self.names = list(channels)
        self.dtypes = [np.dtype(t) for t in channels.values()]
        self.flush_rows = flush_rows
        self._rows: list[tuple] = []
        self.flush_wall_s = flush_wall_s
        self._last_flush = time.monotonic()
        self.part = 0
        self.rows_written = 0
        self._types = [pa.from_numpy_dtype(d) for d in self.dtypes]

    def append(self, row: tuple) -> None:
        rows = self._rows
        rows.append(row)
        n = len(rows)
        if n >= self.flush_rows or (n % 50 == 0 and
                                    time.monotonic() - self._last_flush > self.flush_wall_s):
            self.flush()

    _queue = None
    _thread = None
    _error = None

    def start_background(self) -> None:
        """Write the parts from a thread of their own from now on (the real-time twin: a
        part's Parquet write takes milliseconds, a late 1 ms cycle if the loop made it);
        ``close`` waits for the last part and raises what the thread met."""
        import queue
        import threading

        if self._thread is not None:
            return
        self._queue = queue.Queue()
        self._thread = threading.Thread(target=self._drain, name="timeseries", daemon=True)
        self._thread.start()

    def _drain(self) -> None:
        while True:
            item = self._queue.get()
            if item is None:
                return
            if self._error is None:
                try:
                    self._write(*item)
                except BaseException as exc:  # noqa: BLE001 - raised again by close()
                    self._error = exc

    def flush(self) -> None:
        if not self._rows:
            return
        rows, part = self._rows, self.part
        if self._queue is None:
            # written first, counted after: a write interrupted (SIGINT mid-part) keeps its
            # rows for the flush at close, which writes the same part again
            self._write(part, rows)
        else:
            self._queue.put((part, rows))
        self._rows = []
        self.part += 1
        self.rows_written += len(rows)
        self._last_flush = time.monotonic()

    def _write(self, part: int, rows: list) -> None:
        columns = list(zip(*rows))
        n = len(rows)
        # each column from its numpy buffer (every channel is a fixed-width number): the same
        # values as pa.table({name: array}), without pyarrow's check for pandas objects, which
        # imports pandas (0.3-0.9 s of start-up or of the loop's first flush, issue 22)
        table = pa.Table.from_arrays([_column(np.asarray(col, dtype=dtype), typ, n) for
                                      typ, dtype, col in zip(self._types, self.dtypes, columns)],
                                     names=self.names)
        name = f"part-{part:06d}.parquet"
        if self.folder.is_dir():
            # written under a hidden name (readers skip names starting with '.') and renamed
            # whole: a kill mid-write leaves no half part
            tmp = self.folder / f".{name}.tmp"
            pq.write_table(table, tmp)
            os.replace(tmp, self.folder / name)
        else:  # the first part: its folder made beside, complete, then renamed into place
            staging = self.folder.with_name(f".{self.folder.name}.tmp")
            staging.mkdir(parents=True, exist_ok=True)
            pq.write_table(table, staging / name)
            os.replace(staging, self.folder)

    def close(self) -> None:
        self.flush()
        if self._thread is not None:
            self._queue.put(None)
            self._thread.join()
            self._thread = self._queue = None
        if self._error is not None:
            error, self._error = self._error, None
            raise error


def _column(values: np.ndarray, typ, n: int):
    if values.dtype.kind in "iuf":  # numbers: arrow's layout is numpy's buffer
        return pa.Array.from_buffers(typ, n, [None, pa.py_buffer(values)])
    return pa.array(values, typ)  # e.g. bool, bit-packed in arrow


def read_timeseries(folder: str | Path):
    """All parts of a run's time series as one pyarrow Table (sorted by part)."""
    folder = Path(folder)
    if (folder / "timeseries").is_dir():
        folder = folder / "timeseries"
    parts = sorted(folder.glob("part-*.parquet"))
    if not parts:
        raise FileNotFoundError(f"{folder}: no time series parts")
    return pa.concat_tables([pq.read_table(p) for p in parts])
