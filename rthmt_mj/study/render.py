"""Marked blocks of the Markdown, rendered from result files:

    <!-- study:NAME:KEY -->
    ...the result's render[KEY], written by `rthmt study render`...
    <!-- /study -->

A block's text is replaced whole; everything outside the markers is left as it is."""
from __future__ import annotations

import re
from pathlib import Path

from ..errors import RthmtError

BLOCK = re.compile(r"<!-- study:([A-Za-z0-9_\-]+):([A-Za-z0-9_\-]+) -->\n(.*?)<!-- /study -->",
                   re.S)
OPEN = re.compile(r"<!-- study:")
# the Markdown files that may hold blocks: the README and docs/, generated results excluded
DOC_GLOBS = ("README.md", "docs/**/*.md")


FENCE = re.compile(r"^```.*?^```", re.S | re.M)


def _fenced(text: str):
    """The (start, end) spans of fenced code: a marker shown in an example is no block."""
    return [m.span() for m in FENCE.finditer(text)]


def _in(spans, pos: int) -> bool:
    return any(a <= pos < b for a, b in spans)


def doc_files(root: Path) -> list[Path]:
    out = []
    for pattern in DOC_GLOBS:
        out.extend(sorted(root.glob(pattern)))
    return out


def blocks_in(path: Path) -> list[tuple[str, str, str, int]]:
    """(study, key, text, line) of every marked block in ``path``; an opening marker without
    its close is an error naming the file and line."""
    text = path.read_text(encoding="utf-8")
    fenced = _fenced(text)
    found = []
    for m in BLOCK.finditer(text):
        if not _in(fenced, m.start()):
            found.append((m.group(1), m.group(2), m.group(3),
                          text.count("\n", 0, m.start()) + 1))
    opens = [m for m in OPEN.finditer(text) if not _in(fenced, m.start())]
    if len(found) != len(opens):
        starts = {b[3] for b in found}
        for m in opens:
            line = text.count("\n", 0, m.start()) + 1
            if line not in starts:
                raise RthmtError(f"{path}:{line}: a study block without its <!-- /study -->")
    return found


def _text(render: str) -> str:
    return render if render.endswith("\n") else render + "\n"


def render_file(path: Path, results_of, check: bool = False) -> list[str]:
    """Rewrite (or, ``check``, only compare) the blocks of ``path`` from ``results_of(name)``
    (a result dict or None). Returns (kind, message) per block that differs ("differs": with
    ``check`` unchanged, else rewritten) or cannot be made ("missing")."""
    text = path.read_text(encoding="utf-8")
    fenced = _fenced(text)
    problems = []

    def one(m):
        if _in(fenced, m.start()):
            return m.group(0)
        name, key, old = m.group(1), m.group(2), m.group(3)
        line = text.count("\n", 0, m.start()) + 1
        result = results_of(name)
        if result is None:
            problems.append(("missing", f"{path}:{line}: study {name} has no result"))
            return m.group(0)
        if key not in result.get("render", {}):
            problems.append(("missing", f"{path}:{line}: study {name}'s result has no {key!r}"))
            return m.group(0)
        new = _text(result["render"][key])
        if new != old:
            problems.append(("differs", f"{path}:{line}: block {name}:{key} differs from its result"))
        return f"<!-- study:{name}:{key} -->\n{new}<!-- /study -->"

    new_text = BLOCK.sub(one, text)
    blocks_in(path)  # unclosed markers
    if not check and new_text != text:
        path.write_text(new_text, encoding="utf-8")
    return problems


def render_all(root: Path, results_of, check: bool = False) -> list[str]:
    problems = []
    for path in doc_files(root):
        problems.extend((kind, message.replace(str(root) + "/", "")) for kind, message in
                        render_file(path, results_of, check))
    return problems
