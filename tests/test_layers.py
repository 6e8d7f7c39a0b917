"""The rooms import one way (docs/architecture.md): every import of the package, at module
level or inside a function, goes from a room to one of a lower layer, never up and never
sideways to another room of its own layer (so no circle between rooms can form)."""
import ast
import shutil
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "rthmt_mj"

# lowest first; a room is a top-level module or sub-package of rthmt_mj
LAYERS = [
    ("errors",),
    ("inputs", "proctime"),
    ("config", "scaling", "diskcache", "progress", "pacing", "guard", "shipped"),
    ("fem", "plc", "water"),  # the three physics rooms: MuJoCo in none of them
    ("rig", "link"),  # the rig in MuJoCo; the link and the one FEM coupling
    ("scenario",),  # schema, loading, checks, keys
    ("record",),  # run folder, time series, summary, reports
    ("loop",),  # the engine: rig + PLC + link + FEM at their rates
    ("design",),  # linear models of the loop, the design check
    ("procedures",),  # what each kind does and how its run is judged (one registry)
    ("bridge", "rig_check", "profile"),  # the hardware path; tools on the engine
    ("run",),  # a scenario to a run folder; wires the twin mode's servers
    ("campaign", "compare"),
    ("bench", "study", "warm"),  # speed benchmarks; studies as code; the caches filled
    ("cli",),
]
LEVEL = {room: i for i, rooms in enumerate(LAYERS) for room in rooms}


def _module(path: Path, root: Path) -> str:
    parts = list(path.relative_to(root.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imports(path: Path, root: Path):
    """(line, imported module) of every import of the package in ``path``, a ``from X import
    y`` naming the module X.y where y is one."""
    mod = _module(path, root)
    pkg = mod if path.name == "__init__.py" else mod.rsplit(".", 1)[0]
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = pkg.split(".")[:len(pkg.split(".")) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            for alias in node.names:
                sub = f"{target}.{alias.name}"
                is_module = (root.parent / Path(*sub.split("."))).with_suffix(".py").exists() \
                    or (root.parent / Path(*sub.split(".")) / "__init__.py").exists()
                yield node.lineno, sub if is_module else target
        elif isinstance(node, ast.Import):
            for alias in node.names:
                yield node.lineno, alias.name


def _room(module: str) -> str | None:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else None  # None: the package's own __init__


def violations(root: Path = PACKAGE) -> list[str]:
    """One line per import that climbs, goes sideways or names an undeclared room."""
    out = []
    for path in sorted(root.rglob("*.py")):
        src = _room(_module(path, root))
        for line, target in _imports(path, root):
            if not target.startswith(root.name):
                continue
            dst = _room(target)
            if src is None or dst is None or dst == src:
                continue
            where = f"{path.relative_to(root.parent)}:{line}"
            if src not in LEVEL or dst not in LEVEL:
                out.append(f"{where}: room {src if src not in LEVEL else dst} has no layer")
            elif LEVEL[dst] >= LEVEL[src]:
                how = "sideways" if LEVEL[dst] == LEVEL[src] else "up"
                out.append(f"{where}: {src} imports {dst} ({how})")
    return out


def test_no_import_climbs_between_rooms():
    assert violations() == []


def test_every_room_has_a_layer_and_says_what_it_may_import():
    rooms = {p.stem for p in PACKAGE.glob("*.py") if p.name != "__init__.py"}
    rooms |= {p.parent.name for p in PACKAGE.glob("*/__init__.py")}
    assert sorted(rooms - set(LEVEL)) == []
    for init in PACKAGE.glob("*/__init__.py"):  # STYLE: a room's docstring says what it is
        doc = ast.get_docstring(ast.parse(init.read_text()))
        assert doc and "import" in doc.lower(), init


@pytest.mark.parametrize("planted, room", [
    ("from ..cli import main\n", "fem/kernels.py"),  # a physics room reaching the CLI
    ("def f():\n    from ..procedures import PROCEDURES\n", "loop/rows.py"),  # in a function
    ("from ..link import model\n", "rig/params.py"),  # sideways
])
def test_the_check_finds_a_planted_upward_import(tmp_path, planted, room):
    copy = tmp_path / "rthmt_mj"
    shutil.copytree(PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__", "rigs",
                                                                 "scenarios"))
    target = copy / room
    target.write_text(target.read_text() + "\n" + planted)
    found = violations(copy)
    assert len(found) == 1 and found[0].startswith(f"rthmt_mj/{room}:"), found
