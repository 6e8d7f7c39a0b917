"""Seeded mutants of the inputs rthmt reads (issue 20 item 4), made at test time from a seed.

    scenario_mutants(seed, n)  -> [Mutant]  scenario files (bytes and values) and --set items
    campaign_mutants(seed, n)  -> [Mutant]  campaign files
    symbol_mutants(seed, n)    -> [Mutant]  bridge/twin symbol files
    harmless(kind)             -> [Mutant]  CRLF, byte-order mark, comments: must load as the
                                            original

A Mutant is (label, files: {name: bytes | None (a directory)}, args: CLI arguments with
``{dir}`` for the folder the files are written to). Every non-harmless mutant is absurd or
malformed input that the CLI must refuse with one line and exit code 2, leaving no folder.
"""
from __future__ import annotations

import dataclasses
import json
import random
import tomllib
import typing
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "rthmt_mj" / "scenarios"


class Raw(str):
    """TOML text put into a file as is (the absurd value)."""


def _value(v) -> str:
    if isinstance(v, Raw):
        return str(v)
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    raise TypeError(v)


def dump_toml(table: dict, prefix: str = "") -> str:
    """A small TOML writer for scenario tables (scalars, lists, nested tables)."""
    lines = [f"{k} = {_value(v)}" for k, v in table.items() if not isinstance(v, dict)]
    for k, v in table.items():
        if isinstance(v, dict):
            lines.append(f"\n[{prefix}{k}]")
            lines.append(dump_toml(v, f"{prefix}{k}."))
    return "\n".join(lines) + "\n"


@dataclass
class Mutant:
    label: str
    files: dict = field(default_factory=dict)  # name -> bytes, or None for a directory
    args: list = field(default_factory=list)


def _fields():
    """(dotted key, type, check name) of every scenario parameter."""
    from rthmt_mj.scenario import Scenario

    out = []

    def walk(cls, prefix):
        hints = typing.get_type_hints(cls)
        for f in dataclasses.fields(cls):
            tp = hints[f.name]
            if dataclasses.is_dataclass(tp):
                walk(tp, prefix + f.name + ".")
                continue
            check = f.metadata.get("check")
            out.append((prefix + f.name, tp, getattr(check, "__name__", None), f.default))
    walk(Scenario, "")
    return out


def _absurd(rng: random.Random, tp, check: str | None, key: str) -> list[str]:
    """TOML values that key must refuse."""
    try:
        from rthmt_mj.scenario import RANGES
    except ImportError:  # an older tree (the corpus measured against it, for the note)
        RANGES = {}

    wrong_type = ['"heavy"', "[1, 2]", "{ a = 1 }", "1979-05-27"]
    if tp is bool:
        return ["1", '"yes"', "[true]"]
    if tp is str:
        return ["3", "[\"a\"]", "true"]
    numeric_wrong = wrong_type + (["true"] if tp in (int, float) else [])
    if tp is int:
        values = numeric_wrong + ["1.5", "-1", str(10 ** 15)]
        return values
    if tp is float or str(tp).startswith("float |"):
        values = numeric_wrong + ["nan", "-nan", "1e308", "-1e308", "1.0e10"]
        if "fault_time_s" not in key:
            values += ["inf", "-inf"]
        if check in ("positive", "non_negative") or key in ("drive.kv_per_s",
                                                           "drive.velocity_limit_m_per_s"):
            values.append(str(-rng.choice([1, 0.5, 1e-3, 1e6])))
        if key in RANGES:
            low, high = RANGES[key]
            values.append(repr(high * rng.choice([1.5, 10, 1e3]) + 1.0))
        return values
    if typing.get_origin(tp) is list:
        return ['"x"', "3", "[\"a\"]", "[nan]", "[1e300]"]
    return []


# keys whose values a dry scenario never reads are checked all the same; the deck name is a
# path (a missing deck is a separate mutant)
SKIP = {"name", "description", "fem.deck"}
BASES = ("decay", "drive_step", "rthmt_regular")
ENUMS = {"kind", "rig.model", "drive.tuning", "sine.drive", "step.drive", "link.fault",
         "rthmt.waves", "water.waves"}


def scenario_mutants(seed: int = 20, n: int = 200) -> list[Mutant]:
    rng = random.Random(seed)
    fields = [f for f in _fields() if f[0] not in SKIP]
    out: list[Mutant] = []
    base_text = {b: (SCENARIOS / f"{b}.toml").read_bytes() for b in BASES}

    def scen_file(label, data: bytes | None, *extra):
        out.append(Mutant(label, {"bad.toml": data}, ["run", "{dir}/bad.toml", *extra]))

    # the file itself
    for b in BASES:
        text = base_text[b]
        pos = rng.randrange(len(text))
        scen_file(f"{b}: a byte 0xff at {pos}", text[:pos] + b"\xff" + text[pos:])
        pos = rng.randrange(len(text))
        scen_file(f"{b}: Latin-1 text at {pos}", text[:pos] + "# Bjørn\n".encode("latin-1") + text[pos:])
        pos = rng.randrange(len(text))
        scen_file(f"{b}: a NUL byte at {pos}", text[:pos] + b"\x00" + text[pos:])
        scen_file(f"{b}: UTF-16", text.decode().encode("utf-16"))
        depth = rng.choice([40, 500, 5000])
        scen_file(f"{b}: an array nested {depth} deep",
                  text + b"\n[map]\nmasses_kg = " + b"[" * depth + b"]" * depth + b"\n")
        depth = rng.choice([40, 300])
        scen_file(f"{b}: inline tables nested {depth} deep",
                  text + b"\nx = " + b"{a = " * depth + b"1" + b"}" * depth + b"\n")
        scen_file(f"{b}: a table nested 60 deep", text + b"\n[" + b".".join([b"rig"] * 60) + b"]\n")
    scen_file("a directory", None)
    out.append(Mutant("missing file", {}, ["run", "{dir}/nothing.toml"]))
    scen_file("empty name", b'kind = "decay"\nname = ""\nduration_s = 0\n')
    for name in ("x/../../../../ESCAPED", "../up", "a" * 300, "a\\b", "..", "with space", "nul\u0000x"):
        scen_file(f"name {name[:20]!r}", f'kind = "decay"\nname = {name!r}\n'.replace("'", '"').encode())
    scen_file("a 17 MB file", b"# " + b"x" * (17 * 1024 * 1024) + b"\n")
    scen_file("an unknown table", b'kind = "decay"\n[rigg]\nx = 1\n')
    scen_file("a missing deck", b'kind = "rthmt"\n[fem]\ndeck = "decks/none.txt"\n')
    # issue 36: absurd but well-formed
    scen_file("an empty file", b"")
    scen_file("only comments", b"# nothing here\n\n# at all\n")
    scen_file("a negative natural length", b'kind = "decay"\n[rig]\nspring_preelongation_m = 2.0\n')
    scen_file("a deck that is a folder", b'kind = "rthmt"\n[fem]\ndeck = "decks"\n')
    # values, in the file and by --set
    while len(out) < n:
        key, tp, check, _ = rng.choice(fields)
        values = _absurd(rng, tp, check, key)
        if key in ENUMS:
            values = ['"' + rng.choice(["fast", "", "LEFT", "none ", "rig_2dof.xml"]) + '"', "3"]
        if not values:
            continue
        value = rng.choice(values)
        base = rng.choice(BASES)
        if rng.random() < 0.5:
            label = f"{base} --set {key}={value}"
            out.append(Mutant(label, {}, ["run", str(SCENARIOS / f"{base}.toml"), "--set",
                                          f"{key}={value}"]))
        else:
            table = tomllib.loads(base_text[base].decode())
            node = table
            *tables, leaf = key.split(".")
            for part in tables:
                node = node.setdefault(part, {})
            node[leaf] = Raw(value)
            scen_file(f"{base} file {key} = {value}", dump_toml(table).encode())
    # malformed --set items
    for item in ("noequals", "=3", "a..b=1", "rig=3", "duration_s.x=1", ".x=1", "rig.=1",
                 "duration_s=" + "[" * 3000, "kind=", "seed=1e3"):
        out.append(Mutant(f"--set {item[:30]}", {}, ["run", str(SCENARIOS / "decay.toml"),
                                                     "--set", item]))
    return out


CAMPAIGN = '''name = "fz"
scenario = "{scenario}"
overrides = ["duration_s=0.5"]
seeds = [0]
metrics = ["outcome"]
[grid]
"rig.carriage_mass_kg" = [5.0, 15.0]
'''


def campaign_mutants(seed: int = 20, n: int = 100) -> list[Mutant]:
    rng = random.Random(seed)
    scen = str(SCENARIOS / "decay.toml")
    base = CAMPAIGN.format(scenario=scen)
    out: list[Mutant] = []

    def camp(label, text: str | bytes | None):
        data = text.encode() if isinstance(text, str) else text
        out.append(Mutant(label, {"bad.toml": data}, ["sweep", "{dir}/bad.toml", "--out",
                                                      "{dir}/out"]))

    def head(**keys):  # the base with top-level keys replaced
        lines = [line for line in base.splitlines()
                 if not any(line.startswith(f"{k} =") for k in keys)]
        return "\n".join(f"{k} = {v}" for k, v in keys.items()) + "\n" + "\n".join(lines) + "\n"

    for v in ("3", "[\"a.toml\"]", "{ a = 1 }", "true", '""', f'"{SCENARIOS}"', '"none.toml"'):
        camp(f"scenario = {v[:30]}", head(scenario=v))
    camp("no scenario", base.replace(f'scenario = "{scen}"\n', ""))
    for v in ('"outcome"', "3", "{ a = 1 }", "[]", "[3]", '[""]', "[[\"a\"]]"):
        camp(f"metrics = {v}", head(metrics=v))
    for v in ("[]", "[-1]", '"0"', "0", "-3", "1.5", "[1.5]", "[true]", str(10 ** 7), "[-5, 2]",
              "[18446744073709551615]" if False else "[9223372036854775808]"):
        camp(f"seeds = {v}", head(seeds=v))
    for v in ("3", "[1, 2]", '"grid"'):
        camp(f"grid = {v}", base.replace("[grid]\n\"rig.carriage_mass_kg\" = [5.0, 15.0]\n",
                                         "") + f"grid = {v}\n")
    for v in ("[]", "5.0", '"x"', "{ a = 1 }"):
        camp(f"grid value {v}", base.replace("[5.0, 15.0]", v))
    for k in range(3):
        keys = "\n".join(f'"rig.friction_static_n" = [{", ".join(str(x / 10) for x in range(30))}]'
                         .replace("friction_static_n", name) for name in
                         ("friction_static_n", "friction_kinetic_n", "spring_stiffness_n_per_m")[:k + 2])
        if k == 0:
            keys = f'"decay.release_offset_m" = [{", ".join(str(0.1 + x / 1e5) for x in range(20000))}]'
        camp(f"a grid of {'20000' if k == 0 else 30 ** (k + 2)} cells", base + keys + "\n")
    for v in ('["heavy"]', "[-1.0]", "[nan]", "[1e308]"):
        camp(f"grid value for the scenario {v}", base.replace("[5.0, 15.0]", f"[15.0, {v[1:-1]}]"))
    camp("grid key unknown", base + '"rig.nope" = [1.0]\n')
    rnd = '\n[random]\n{count}seed = 0\n"rig.friction_kinetic_n" = {spec}\n'
    for cnt, spec, label in [
            ("", "{uniform = [2.0, 4.0]}", "random without count"),
            ("count = 2.5\n", "{uniform = [2.0, 4.0]}", "count 2.5"),
            ('count = "4"\n', "{uniform = [2.0, 4.0]}", "count a string"),
            ("count = true\n", "{uniform = [2.0, 4.0]}", "count true"),
            ("count = 0\n", "{uniform = [2.0, 4.0]}", "count 0"),
            ("count = -3\n", "{uniform = [2.0, 4.0]}", "count negative"),
            ("count = 10000000\n", "{uniform = [2.0, 4.0]}", "count 1e7"),
            ("count = 2\n", '{uniform = ["a", "b"]}', "uniform of strings"),
            ("count = 2\n", "{uniform = [1.0]}", "uniform of one value"),
            ("count = 2\n", "{uniform = [4.0, 2.0]}", "uniform lo > hi"),
            ("count = 2\n", "{uniform = [nan, 2.0]}", "uniform nan"),
            ("count = 2\n", "{uniform = 3}", "uniform not a list"),
            ("count = 2\n", "{normal = [3.0, -1.0]}", "normal sd < 0"),
            ("count = 2\n", "{normal = [inf, 1.0]}", "normal inf"),
            ("count = 2\n", "{choice = []}", "choice empty"),
            ("count = 2\n", '{choice = "ab"}', "choice a string"),
            ("count = 2\n", "{poisson = [1.0]}", "unknown distribution"),
            ("count = 2\n", "{uniform = [1.0, 2.0], normal = [1.0, 0.1]}", "two distributions"),
            ("count = 2\n", "3.0", "a bare value"),
            ("count = 2\n", "{uniform = [-9.0, -8.0]}", "draws outside the key's range"),
            ("count = 2\nseed = -1\n", "{uniform = [2.0, 4.0]}", "random seed negative"),
            ("count = 2\nseed = 1.5\n", "{uniform = [2.0, 4.0]}", "random seed 1.5")]:
        text = base + rnd.format(count=cnt, spec=spec)
        if "seed = -1" in cnt or "seed = 1.5" in cnt:
            text = text.replace("seed = 0\n", "", 1)
        camp(label, text)
    camp("random count only", base + "\n[random]\ncount = 3\n")
    camp("random not a table", base + "random = 3\n")
    for v in ('"x/../y"', '"' + "n" * 300 + '"', "3", '"a b"'):
        camp(f"name = {v[:20]}", head(name=v))
    camp("description = 3", head(description="3"))
    camp("overrides = \"duration_s=1\"", head(overrides='"duration_s=1"'))
    camp("overrides = [3]", head(overrides="[3]"))
    camp("overrides with an unknown key", head(overrides='["rig.nope=1"]'))
    camp("overrides with nan", head(overrides='["duration_s=nan"]'))
    camp("unknown top-level key", base + "sweep = 3\n")
    camp("a directory", None)
    camp("binary", bytes(range(256)) * 4)
    camp("non-UTF-8", base.encode() + b"# \xe9t\xe9\n")
    camp("nested 1000 deep", base + "x = " + "[" * 1000 + "]" * 1000 + "\n")
    camp("TOML syntax error", base + "metrics = = 3\n")
    # issue 36: a bad value in the middle of the grid is refused before any run starts
    grid_line = next(line for line in base.splitlines() if line.startswith('"rig.'))
    key = grid_line.split("=")[0].strip()
    for bad in ('"abc"', "-1.0"):
        camp(f"grid value {bad} in the middle", base.replace(grid_line, f"{key} = [15.0, {bad}, 14.0]"))
    while len(out) < n:  # random byte damage that keeps the file invalid
        data = bytearray(base.encode())
        pos = rng.randrange(len(data))
        data[pos:pos] = rng.choice([b"\xff", b"\x00", b"\xc3\x28", b"\xed\xa0\x80"])
        camp(f"byte damage at {pos}", bytes(data))
    return out


SYMBOLS = '''surge = "MAIN.LRealFromPLC"
force = "MAIN.DoubleFromJava"
time = "MAIN.HlATime"
fault = "MAIN.bLinkFault"
end = "MAIN.bRunEnded"
clock = "MAIN.PlcTime"
safe_force_n = 0.0
'''


def symbol_mutants(seed: int = 20, n: int = 60) -> list[Mutant]:
    """Run as `rthmt twin rthmt_regular.toml --symbols F --set duration_s=-1`: the symbol
    file is read first, so a refused file is named in the error; an accepted one would let
    the scenario's error through instead (a silent acceptance)."""
    rng = random.Random(seed)
    out: list[Mutant] = []

    def sym(label, data: bytes | None):
        out.append(Mutant(label, {"sym.toml": data},
                          ["twin", str(SCENARIOS / "rthmt_regular.toml"), "--symbols",
                           "{dir}/sym.toml", "--set", "duration_s=-1"]))

    def with_(key, value):
        lines = [line for line in SYMBOLS.splitlines() if not line.startswith(f"{key} =")]
        return ("\n".join(lines) + f"\n{key} = {value}\n").encode()

    for v in ("nan", "inf", "-inf", "1e308", "-1e12", '"0"', "true", "[0.0]"):
        sym(f"safe_force_n = {v}", with_("safe_force_n", v))
    slots = ("surge", "force", "time", "fault", "end", "clock")
    for v in ("3", "true", "[\"MAIN.x\"]", '""', '"MAIN..x"', '"MAIN.x y"', '"MAIN.x;DROP"',
              '"' + "A" * 300 + '"', '".MAIN"', '"MAIN.x["', '"1MAIN.x"', "{ a = 1 }"):
        sym(f"{rng.choice(slots)} = {v[:30]}", with_(rng.choice(slots), v))
    sym("force and time one symbol", with_("force", '"MAIN.HlATime"'))
    sym("unknown key", SYMBOLS.encode() + b"speed = \"MAIN.v\"\n")
    sym("a directory", None)
    sym("binary", bytes(range(256)))
    sym("non-UTF-8", SYMBOLS.encode() + b"# \xff\n")
    sym("syntax error", SYMBOLS.encode() + b"force = = 1\n")
    sym("nested 2000 deep", SYMBOLS.encode() + b"x = " + b"[" * 2000 + b"]" * 2000 + b"\n")
    out.append(Mutant("missing file", {}, ["twin", str(SCENARIOS / "rthmt_regular.toml"),
                                           "--symbols", "{dir}/none.toml"]))
    while len(out) < n:
        data = bytearray(SYMBOLS.encode())
        pos = rng.randrange(len(data))
        data[pos:pos] = rng.choice([b"\xff", b"\x00", b"\xc3\x28", b"\x80"])
        sym(f"byte damage at {pos}", bytes(data))
    return out


def harmless() -> list[tuple[str, str, bytes]]:
    """(kind, label, text) variants that must load exactly as the original."""
    out = []
    texts = {"scenario": (SCENARIOS / "decay.toml").read_bytes(),
             "campaign": CAMPAIGN.format(scenario=str(SCENARIOS / "decay.toml")).encode(),
             "symbols": SYMBOLS.encode()}
    for kind, text in texts.items():
        out.append((kind, "CRLF", text.replace(b"\n", b"\r\n")))
        out.append((kind, "byte-order mark", b"\xef\xbb\xbf" + text))
        out.append((kind, "comments and blank lines", b"# a comment\n\n" + text + b"\n\n# end\n"))
        out.append((kind, "tabs", text.replace(b" = ", b"\t=\t")))
    return out


# --- Structured Text (`rthmt plc run`) ---------------------------------------------------------

ST = ROOT / "rthmt_mj" / "rigs" / "dry" / "plc"
# the shipped program the mutants start from: a small self-contained one, so that a mutant
# compiles in a fraction of a second (the whole rig's ten files take seconds)
ST_BASES = {"TestRunSine.st": ("TestRunSine", {"BOOL": "bRun", "LREAL": "fSinePos",
                                                "DINT": "diTime"})}
ST_FAULT = "fault: "  # a mutant that compiles, as TwinCAT would, and stops the PLC at run time


def _st_insert(text: str, decls: str = "", body: str = "") -> str:
    """``decls`` into the program's first VAR block, ``body`` before its first statement
    (after its last END_VAR: TestRunSine has a VAR and a VAR_OUTPUT block)."""
    head, sep, rest = text.partition("END_VAR\n")
    if decls:
        head = head + decls + "\n"
    text = head + sep + rest
    if body:
        decl_part, sep, stmts = text.rpartition("END_VAR\n")
        text = decl_part + sep + body + "\n" + stmts
    return text


def st_mutants(seed: int = 20, n: int = 90) -> list[Mutant]:
    """`rthmt plc run P.st --cycles 3` on mutants of a shipped program: the findings
    of issue 20 (type errors, REAL 1e400, a 5000-term expression, endless loops, huge arrays,
    10 000 lines or declarations, BOOL := REAL, DINT := BOOL, overflowing literals, a write
    to a CONSTANT, bad --cycle-ms / --watch / --set), then seeded combinations of the same
    operators on other variables and programs. Labels starting ``fault: `` compile (as in
    TwinCAT) and must stop the PLC at run time (the cycle watchdog): exit 7, one line."""
    rng = random.Random(seed)
    out: list[Mutant] = []
    shipped = ST / "TestRunSine.st"
    base = shipped.read_text()
    prog, names = ST_BASES["TestRunSine.st"]

    def st(label, text: str | bytes, file="P.st"):
        data = text.encode() if isinstance(text, str) else text
        out.append(Mutant(label, {file: data}, ["plc", "run", f"{{dir}}/{file}", "--cycles", "3"]))

    def decl(label, d):
        st(label, _st_insert(base, decls="    " + d))

    def stmt(label, s):
        st(label, _st_insert(base, body=s))

    # issue 36: control statements nested past the compiler's bound (Python's own limits)
    stmt("IF nested 200 deep", "IF bRun THEN\n" * 200 + "fSinePos := 1.0;\n" + "END_IF\n" * 200)
    st("FOR nested 30 deep", _st_insert(base, decls="    iNest : INT;", body="FOR iNest := 1 TO 1 DO\n" * 30
                                        + "fSinePos := 1.0;\n" + "END_FOR\n" * 30))
    # declarations: initial values of the wrong type or out of range
    for d in ("xBad : INT := 'abc';", "xBad : REAL := 1e400;", "xBad : LREAL := -1e400;",
              "xBad : BOOL := 1.5;", "xBad : DINT := TRUE;", "xBad : INT := 99999;",
              "xBad : SINT := 300;", "xBad : USINT := -1;", "xBad : UINT := 70000;",
              "xBad : DINT := 3000000000;", "xBad : UDINT := -5;", "xBad : BYTE := 256;",
              "xBad : LREAL := 'x';", "xBad : STRING := 5;", "xBad : TIME := 1.5;",
              "xBad : ARRAY[0..100000000] OF LREAL;", "xBad : ARRAY[0..999, 0..999, 0..99] OF INT;",
              "xBad : ARRAY[5..1] OF INT;", "xBad : NOSUCHTYPE;", "xBad : INT := ;",
              "xBad : ARRAY[0..2] OF INT := [1, 2, 3, 4];",
              "xBad : ARRAY[0..1] OF BOOL := [1.5, 2.5];"):
        decl(f"declaration {d}", d)
    # statements: assignments of the wrong type, calls with the wrong argument, literals
    for s in ("diTime := 'abc';", "fSinePos := SIN('abc');", "bRun := 1.5;", "diTime := TRUE;",
              "diTime := 1e400;", "fSinePos := 1e400;", "diTime := 99999999999;",
              "bRun := diTime;", "fSinePos := SQRT(bRun);",
              "fSinePos := SIN();", "fSinePos := SIN(1.0, 2.0);", "fSinePos := NOSUCH(1.0);",
              "nosuch := 1;", "fSinePos := fSinePos +;", "IF bRun THEN diTime := 1;",
              "runEdge := 5;", "fSinePos := runEdge;",
              "fSinePos := 'a' + 1.0;", "bRun := NOT fSinePos;", "diTime := diTime AND 1.5;"):
        stmt(f"statement {s}", s)
    # a write to a CONSTANT
    st("write to a CONSTANT", _st_insert(base, body="cMax := 2;").replace(
        "END_VAR\n", "END_VAR\nVAR CONSTANT\n    cMax : INT := 1;\nEND_VAR\n", 1))
    # size: a 5000-term expression, 5000 parentheses, 10 000 lines, 10 000 declarations
    stmt("5000-term expression", "fSinePos := " + " + ".join(["1.0"] * 5000) + ";")
    stmt("5000 parentheses", "fSinePos := " + "(" * 5000 + "1.0" + ")" * 5000 + ";")
    stmt("10 000-line program", "\n".join(["diTime := diTime + 1;"] * 10_000))
    st("10 000 declarations", _st_insert(base, decls="\n".join(
        f"    x{i} : INT;" for i in range(10_000))))
    st("a 2 MB line", _st_insert(base, body="// " + "x" * 2_000_000))
    # endless or huge loops: compile as TwinCAT would, the cycle watchdog stops the PLC
    for s in ("WHILE TRUE DO diTime := diTime + 1; END_WHILE",
              "FOR diTime := 0 TO 2000000000 DO fSinePos := fSinePos + 1.0; END_FOR",
              "REPEAT diTime := diTime + 1; UNTIL FALSE END_REPEAT",
              "WHILE NOT FALSE DO fSinePos := SIN(fSinePos); END_WHILE"):
        stmt(f"{ST_FAULT}{s[:40]}", s)
    # files: not UTF-8, binary, empty, a directory, missing
    st("non-UTF-8 byte", base.encode() + b"// \xff\xfe\n")
    st("binary", bytes(range(256)) * 4)
    st("empty program file", b"")
    out.append(Mutant("a directory of no ST", {"sub": None},
                      ["plc", "run", "{dir}/sub", "--cycles", "3"]))
    out.append(Mutant("missing file", {}, ["plc", "run", str(shipped), "{dir}/none.st",
                                           "--cycles", "3"]))
    # options
    for extra in (["--cycle-ms", "nan"], ["--cycle-ms", "inf"], ["--cycle-ms", "-1"],
                  ["--cycle-ms", "0"], ["--watchdog-ms", "nan"], ["--cycles", "-1"],
                  ["--cycles", "1000000000000"],
                  ["--watch", f"{prog}.diTime[abc]"], ["--watch", f"{prog}.fSinePos[0]"],
                  ["--watch", f"{prog}.nosuch"], ["--watch", f"{prog}.runEdge"],
                  ["--watch", "[abc]"], ["--watch", ""],
                  ["--set", f"{prog}.diTime=abc"], ["--set", f"{prog}.diTime=1.5"],
                  ["--set", f"{prog}.diTime=99999999999"], ["--set", f"{prog}.bRun=2"],
                  ["--set", f"{prog}.bRun=maybe"], ["--set", f"{prog}.fSinePos='text'"],
                  ["--set", f"{prog}.runEdge=1"], ["--set", f"{prog}.nosuch=1"],
                  ["--set", f"{prog}.diTime"], ["--set", "=1"],
                  ["--program", "NoSuchProgram"]):
        # the shipped file itself: compiled once, then from the compile cache
        out.append(Mutant(f"option {' '.join(extra)[:50]}", {},
                          ["plc", "run", str(shipped), "--cycles", "3", *extra]))
    # seeded combinations: an operator on another variable of the program
    wrong = {"BOOL": ["1.5", "'abc'", "100", "fSinePos"], "LREAL": ["'abc'", "TRUE", "1e400"],
             "DINT": ["'abc'", "TRUE", "1.5", "1e400", "3000000000", "-3000000000"]}
    seen = {m.label for m in out}
    while len(out) < n:
        before = len(out)
        tp = rng.choice(sorted(names))
        value = rng.choice(wrong[tp])
        how = rng.choice(["statement", "declaration", "call"])
        if how == "statement":
            stmt(f"seeded statement {names[tp]} := {value}", f"{names[tp]} := {value};")
        elif how == "declaration":
            d = f"xSeed{len(out)} : {tp} := {value};"
            decl(f"seeded declaration {d}", d)
        else:
            fn = rng.choice(["SIN", "COS", "SQRT", "ABS", "LN", "EXP"])
            arg = rng.choice(["'abc'", "runEdge", "bRun"] if tp != "BOOL" else ["'abc'"])
            if fn == "ABS" and arg == "bRun":  # ABS is ANY_NUM: BOOL is still wrong
                arg = "'abc'"
            stmt(f"seeded call {fn}({arg})", f"fSinePos := {fn}({arg});")
        if len(out) > before and out[-1].label in seen:
            out.pop()  # the same mutant again would only cost time
        else:
            seen.add(out[-1].label)
    return out
