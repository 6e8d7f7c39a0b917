"""Copies of a MoorDyn deck with another dtM or other segment counts (for MoorDyn runs that
must match our mesh)."""
from __future__ import annotations

import re
from pathlib import Path

from .deck import read_deck


def write_variant(deck_path: str | Path, out_path: str | Path, dtm_s: float | None = None,
                  segments: dict[int, int] | None = None) -> Path:
    """Rewrite ``dtM`` and the NumSegs of the lines whose row numbers (1-based file lines) are
    keys of ``segments``."""
    deck = read_deck(deck_path)
    rows = Path(deck_path).read_text().splitlines()
    if segments:
        by_row = {line.source_line: segments.get(k) for k, line in enumerate(deck.lines)}
        for row, nseg in by_row.items():
            if nseg is None:
                continue
            fields = rows[row - 1].split()
            fields[5] = str(int(nseg))
            rows[row - 1] = "  ".join(fields)
    if dtm_s is not None:
        for i, row in enumerate(rows):
            fields = row.split()
            if len(fields) >= 2 and fields[1].lower() == "dtm" and re.match(r"^[-+0-9.eE]+$", fields[0]):
                rows[i] = f"{dtm_s}  dtM  - time step (s)"
    Path(out_path).write_text("\n".join(rows) + "\n")
    return Path(out_path)
