"""The study record and the registry: the studies themselves are listed by the checkout's
``studies/registry.py`` (``STUDIES``), imported only when asked for, so that the package
installed from a wheel carries no study and still starts."""
from __future__ import annotations

import importlib
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import RthmtError

# every dependency of a study unless it names fewer: the whole package
DEFAULT_CODE = ("rthmt_mj",)


@dataclass(frozen=True)
class Study:
    """``target``: ``"studies.module:function"``, called as function(out_dir: Path) -> dict
    (the result: ``values`` for other studies and tests, ``render`` the Markdown each marked
    block shows, by key). ``fast``: the suite re-runs it. ``inputs``, ``code``: files and
    folders (relative to the checkout) whose content the result depends on; the study's own
    module is always one. ``uses``: studies whose results it reads."""
    name: str
    target: str
    description: str
    fast: bool
    inputs: tuple[str, ...] = ()
    code: tuple[str, ...] = DEFAULT_CODE
    uses: tuple[str, ...] = field(default=())

    @property
    def module(self) -> str:
        return self.target.split(":", 1)[0]

    def function(self):
        module, name = self.target.split(":", 1)
        return getattr(importlib.import_module(module), name)

    def module_file(self, root: Path) -> str:
        return str(Path(*self.module.split("."))) + ".py"


def checkout_root() -> Path:
    """The checkout the studies run from: the one whose ``studies`` package is imported, else
    the working folder or the nearest folder above it with studies/registry.py (put first on
    the import path, as ``python -m`` does for the working folder)."""
    import sys

    loaded = sys.modules.get("studies")
    if loaded is not None and getattr(loaded, "__file__", None):
        return Path(loaded.__file__).resolve().parent.parent
    here = Path.cwd().resolve()
    for folder in (here, *here.parents):
        if (folder / "studies" / "registry.py").is_file():
            if str(folder) not in sys.path:
                sys.path.insert(0, str(folder))
            return folder
    raise RthmtError("rthmt study needs the repository's checkout (its studies/ package): "
                     "run it inside the repository")


def registered() -> list[Study]:
    checkout_root()
    from studies.registry import STUDIES  # noqa: PLC0415

    return list(STUDIES)


def find(name: str) -> Study:
    for study in registered():
        if study.name == name:
            return study
    names = ", ".join(s.name for s in registered())
    raise RthmtError(f"no study named {name!r} (registered: {names})")
