"""Studies: the scripts that make a number, a table, a figure or a reference file (the decks,
tests/reference/*.json, docs' tables). Run each from the repository root as a module,
``python -m studies.NAME``; they import the installed rthmt_mj and each other as
``studies.*``, never through sys.path."""
import tomllib
from pathlib import Path

STUDIES_DIR = Path(__file__).resolve().parent
ROOT = STUDIES_DIR.parent  # the checkout: tests/reference is written there


def hull_overrides() -> list[str]:
    """The hull in water as the actuation studies run it (studies/hull.toml)."""
    return tomllib.loads((STUDIES_DIR / "hull.toml").read_text())["overrides"]
