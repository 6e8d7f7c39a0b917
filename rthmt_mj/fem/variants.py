"""Copies of a MoorDyn deck with another dtM or other segment counts (for MoorDyn runs that
must match our mesh)."""
from __future__ import annotations

import re
from pathlib import Path

from .deck import read_deck


def write_variant(deck_path: str | Path, out_path: str | Path, dtm_s: float | None = None,
                  segments: dict[int, int] | None = None,
                  options: dict[str, object] | None = None) -> Path:
    """Rewrite ``dtM``, the NumSegs of the deck lines (keys of ``segments``: 0-based index in
    the LINES section), and OPTIONS (``options``: name -> value, replaced where the deck has
    the option, else added)."""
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
    for name, value in (options or {}).items():
        hit = [i for i, row in enumerate(rows) if len(row.split()) >= 2
               and row.split()[1].lower() == name.lower()]
        if hit:
            for i in hit:
                rows[i] = f"{value}  {name}"
        else:
            opt = [i for i, row in enumerate(rows) if "options" in row.lower() and row.lstrip().startswith("--")]
            if not opt:
                raise ValueError(f"{deck_path}: no OPTIONS section to add {name} to")
            rows.insert(opt[0] + 1, f"{value}  {name}")
    Path(out_path).write_text("\n".join(rows) + "\n")
    return Path(out_path)
