"""Where the shipped examples live: the scenarios, campaigns, comparisons and their decks
(``scenarios/``) travel inside the package, so that a wheel installed anywhere runs from any
folder. They are found through importlib.resources, never through a repository root; no
other module knows this folder's place. (The shipped rigs are the rig room's:
rthmt_mj/rig/package.py.)"""
from __future__ import annotations

from importlib.resources import files
from pathlib import Path

# a wheel installs as plain files, so the package's folder is a real path (a zipped install,
# which would need importlib.resources.as_file, is not supported)
PACKAGE_DIR = Path(str(files("rthmt_mj")))
SCENARIOS_DIR = PACKAGE_DIR / "scenarios"
DECKS_DIR = SCENARIOS_DIR / "decks"


def scenario_names(folder: str = "") -> list[str]:
    """The shipped examples by name (``rthmt run NAME``): scenarios, or with ``folder``
    "campaigns" or "comparisons" those."""
    return sorted(p.stem for p in (SCENARIOS_DIR / folder).glob("*.toml"))


def scenario_path(name: str, folder: str = "") -> Path | None:
    """A shipped scenario's file (or with ``folder``, a campaign's or comparison's) by its
    name ("rthmt_regular" or "rthmt_regular.toml"), or None if none is called so."""
    stem = name[:-5] if name.endswith(".toml") else name
    if not stem or "/" in stem or "\\" in stem or stem.startswith("."):
        return None
    path = SCENARIOS_DIR / folder / f"{stem}.toml"
    return path if path.is_file() else None


def example_file(folder: str = ""):
    """An argparse type: a file given on the command line as it is, or, where no such file
    exists, the shipped example of that name."""
    def convert(text: str) -> Path:
        path = Path(text)
        if path.exists():
            return path
        return scenario_path(text, folder) or path
    convert.__name__ = "scenario file or shipped name"
    return convert


def deck_file(text: str) -> Path:
    """An argparse type: a deck file as given, or, where no such file exists, a shipped deck
    by name ("asgard_b_2line" or "decks/asgard_b_2line.txt")."""
    path = Path(text)
    if path.exists():
        return path
    name = path.name if path.suffix else f"{path.name}.txt"
    shipped = DECKS_DIR / name
    return shipped if len(path.parts) <= 2 and shipped.is_file() else path


def copy_examples(dest: Path) -> list[Path]:
    """The shipped scenarios, campaigns, comparisons and decks copied into ``dest`` (made if
    missing), to edit and run: the files written. Refused, with nothing written, where any of
    them exists already."""
    import shutil

    from .inputs import InputError

    pairs = [(src, dest / src.relative_to(SCENARIOS_DIR)) for src in sorted(SCENARIOS_DIR.rglob("*"))
             if src.is_file() and src.suffix in (".toml", ".txt")]
    for _, target in pairs:
        if target.exists():
            raise InputError("exists already: choose an empty folder (nothing was copied)",
                             str(target))
    for src, target in pairs:
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, target)
    return [target for _, target in pairs]
