"""Front end: parse .st, .TcPOU and .TcGVL files with blark into its dataclass tree, and turn
its errors into PLCCompileError with file:line:column and what was expected."""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from .errors import PLCCompileError

SUFFIXES = {".st", ".tcpou", ".tcgvl", ".tcdut"}


@dataclass
class Unit:
    """One parsed piece of source: a POU declaration, an implementation or a GVL."""
    item: object  # blark.transform node
    file: str
    line_map: dict[int, int] | None  # section line -> file line (TwinCAT XML files)
    identifier: str | None

    def file_line(self, line: int | None) -> int | None:
        if line is None:
            return None
        if self.line_map:
            return self.line_map.get(line, line)
        return line


FRIENDLY = {"IDENTIFIER": "a name", "INTEGER": "a number", "SEMICOLON": "';'",
            "ASSIGNMENT": "':='", "END_IF": "END_IF", "END_VAR": "END_VAR", "THEN": "THEN",
            "DO": "DO", "OF": "OF", "LPAR": "'('", "RPAR": "')'", "COLON": "':'",
            "TRUE_VALUE": "TRUE", "FALSE_VALUE": "FALSE", "UNARY_OPERATOR": "NOT or '-'"}


def _expected(exc) -> str:
    names = set(getattr(exc, "expected", None) or getattr(exc, "allowed", None) or [])
    if not names:
        return ""
    if {"IDENTIFIER", "INTEGER"} <= names:
        return "; expected an expression"
    shown = sorted({FRIENDLY.get(n, n.lower().replace("_", " ")) for n in names
                    if not n.startswith("_")})
    if not shown:
        return ""
    if len(shown) > 6:
        shown = shown[:6] + ["..."]
    return "; expected " + ", ".join(shown)


# The twin's bounds on a source file. blark parses with lark's Earley parser at ~5-10 ms a line
# on this machine, so 5 000 lines take about a minute the first time (the compile cache makes
# later start-ups instant); the rig's largest file has ~100 lines.
MAX_LINES = 5_000
MAX_BYTES = 1_000_000


# Bounds checked on the text before blark parses it: Earley parsing costs ~2-15 ms a token, so
# one 5 000-term expression took over 10 s to reach the expression-depth bound of
# rthmt_mj/plc/expressions.py (120), and blark's parser recurses once per parenthesis (60
# nested ones overflowed Python's stack). A statement of more binary operators than twice that
# depth bound, or parentheses nested deeper than MAX_PARENTHESES, is refused at once; the
# rig's ST has at most ~15 operators in a statement and 4 levels of parentheses.
MAX_STATEMENT_OPERATORS = 240
MAX_PARENTHESES = 40
# control statements nested in one another (IF in IF in FOR ...): the generated Python
# indents a level or two for each, and Python refuses more than 100 levels [choice: 40;
# TwinCAT documents no bound, and real programs nest fewer than ten]
MAX_BLOCK_NESTING = 40
_OPENS = {"IF", "CASE", "FOR", "WHILE", "REPEAT"}
_CLOSES = {"END_IF", "END_CASE", "END_FOR", "END_WHILE", "END_REPEAT"}
# loops nested in loops: each is a Python loop block, of which Python nests at most 20
# ("too many statically nested blocks", measured: 19 FOR compile) [choice: 16, a margin]
MAX_LOOP_NESTING = 16
_LOOP_OPENS = {"FOR", "WHILE", "REPEAT"}
_LOOP_CLOSES = {"END_FOR", "END_WHILE", "END_REPEAT"}
_OPERATOR_WORDS = {"AND", "OR", "XOR", "MOD", "AND_THEN", "OR_ELSE"}
_LEX = re.compile(r"//[^\n]*|\(\*.*?\*\)|/\*.*?\*/|'(?:\$.|[^'$])*'|\"(?:\$.|[^\"$])*\""
                  r"|[A-Za-z_]\w*|\d[\w.#]*(?:[eE][+-]?\d+)?|\*\*|<=|>=|<>|:=|=>|\S", re.S)


def check_sizes(text: str, path: str) -> None:
    """Refuse a statement of too many operators or too deep parentheses, before parsing."""
    depth = ops = blocks = loops = 0
    operand = False  # the previous token ends an operand: a following + - is binary
    line = 1
    pos = 0
    for m in _LEX.finditer(text):
        line += text.count("\n", pos, m.start())
        pos = m.start()
        tok = m.group()
        if tok.startswith(("//", "(*", "/*")):
            continue
        if tok == ";":
            ops, operand = 0, False
            continue
        word = tok.upper()
        if word in _OPENS:
            blocks += 1
            if blocks > MAX_BLOCK_NESTING:
                raise PLCCompileError(f"control statements nested more than {MAX_BLOCK_NESTING} "
                                      "deep (the twin's compiler bound; split into functions)",
                                      path, line)
        elif word in _CLOSES:
            blocks = max(blocks - 1, 0)
        if word in _LOOP_OPENS:
            loops += 1
            if loops > MAX_LOOP_NESTING:
                raise PLCCompileError(f"loops nested more than {MAX_LOOP_NESTING} deep (the "
                                      "twin's compiler bound; split into functions)", path, line)
        elif word in _LOOP_CLOSES:
            loops = max(loops - 1, 0)
        if tok == "(":
            depth += 1
            if depth > MAX_PARENTHESES:
                raise PLCCompileError(f"parentheses nested more than {MAX_PARENTHESES} deep "
                                      "(the twin's parser bound)", path, line)
            operand = False
        elif tok == ")":
            depth = max(depth - 1, 0)
            operand = True
        elif tok in ("+", "-", "*", "/", "**", "&", "=", "<", ">", "<=", ">=", "<>") or \
                word in _OPERATOR_WORDS:
            if operand:
                ops += 1
                if ops > MAX_STATEMENT_OPERATORS:
                    raise PLCCompileError(
                        f"more than {MAX_STATEMENT_OPERATORS} operators in one statement (the "
                        "twin's parser bound; split the expression)", path, line)
            operand = False
        else:
            operand = tok[0].isalnum() or tok[0] in "_'\"]"


def check_readable(path: Path) -> None:
    """A clear error for a missing, unreadable, non-UTF-8, too large or wrongly named file."""
    if not path.exists():
        raise PLCCompileError("file not found", str(path))
    if not path.is_file():
        raise PLCCompileError("not a file", str(path))
    if path.suffix.lower() not in SUFFIXES:
        raise PLCCompileError(f"unsupported file type '{path.suffix}' (expected .st, .TcPOU, "
                              ".TcGVL, .TcDUT, .plcproj or a folder)", str(path))
    size = path.stat().st_size
    if size > MAX_BYTES:
        raise PLCCompileError(f"{size} bytes: the twin reads sources of up to {MAX_BYTES} bytes",
                              str(path))
    try:
        text = path.read_bytes().decode("utf-8-sig")
    except OSError as exc:
        raise PLCCompileError(f"cannot read: {exc.strerror}", str(path)) from None
    except UnicodeDecodeError as exc:
        raise PLCCompileError(f"not UTF-8 text (byte {exc.start})", str(path)) from None
    lines = text.count("\n") + 1
    if lines > MAX_LINES:
        raise PLCCompileError(f"{lines} lines: the twin's parser takes ~5-10 ms a line, so it "
                              f"reads sources of up to {MAX_LINES} lines (split the file)",
                              str(path))
    check_sizes(text, str(path))


def parse_file(path: str | Path) -> list[Unit]:
    from blark.parse import parse

    path = Path(path)
    check_readable(path)
    units = []
    data = path.read_bytes()
    source, tmp = path, None
    if path.suffix.lower() == ".st" and data.startswith(b"\xef\xbb\xbf"):
        # a UTF-8 byte-order mark, as Windows editors write: blark reads it as a character;
        # the same file without it goes to the parser (errors still name this file)
        import tempfile

        tmp = Path(tempfile.mkdtemp(prefix="rthmt-st-"))
        source = tmp / path.name
        source.write_bytes(data[3:])
    try:
        results = list(parse(str(source)))
    except RecursionError:
        raise PLCCompileError("nested too deeply for the parser", str(path)) from None
    except Exception as exc:  # blark raises on unreadable XML
        raise PLCCompileError(f"cannot read: {exc}", str(path)) from None
    finally:
        if tmp is not None:
            import shutil

            shutil.rmtree(tmp, ignore_errors=True)
    for res in results:
        exc = res.exception
        line_map = res.line_map or None
        if exc is not None:
            line = getattr(exc, "line", None)
            col = getattr(exc, "column", None)
            if line_map and line is not None:
                line = line_map.get(line, line)
            token = getattr(exc, "token", None)
            near = f" near '{token}'" if token is not None and str(token) else ""
            if getattr(exc, "char", None):
                near = f" at '{exc.char}'"
            raise PLCCompileError(f"syntax error{near}{_expected(exc)}", str(path), line, col)
        try:
            tree = res.transform()
        except RecursionError:
            raise PLCCompileError("nested too deeply for the parser", str(path)) from None
        except Exception as exc:  # noqa: BLE001 - blark's transformer on odd input
            raise PLCCompileError(f"cannot transform: {exc}", str(path)) from None
        for item in tree.items:
            units.append(Unit(item, str(path), line_map, res.identifier))
    return units


def identifier_kind(identifier: str | None) -> str | None:
    """'declaration' / 'implementation' for TwinCAT XML sections."""
    if not identifier or "/" not in identifier:
        return None
    return re.split(r"/", identifier)[-1]
