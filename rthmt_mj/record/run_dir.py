"""The run folder: where a run's files go, written so that nothing is left half-written."""
from __future__ import annotations

import datetime as _dt
import json
import os
from pathlib import Path

import numpy as np


def new_run_dir(root: Path, name: str) -> Path:
    """runs/STAMP-NAME; ``name`` must be a plain folder name (rthmt_mj.scenario.check_name)."""
    if not name or "/" in name or "\\" in name or ".." in name or len(name) > 100:
        raise ValueError(f"not a plain folder name: {name!r}")
    stamp = _dt.datetime.now().strftime("%Y%m%d-%H%M%S")
    base = Path(root) / f"{stamp}-{name}"
    path, k = base, 1
    while path.exists():
        k += 1
        path = Path(f"{base}-{k}")
    return path


def _jsonable(value):
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, float) and not np.isfinite(value):
        return None
    return value


class RunDir:
    def __init__(self, path: Path):
        self.path = Path(path)
        self.path.mkdir(parents=True, exist_ok=True)

    @property
    def timeseries(self) -> Path:
        return self.path / "timeseries"

    def remove(self, created: bool) -> None:
        """Undo the folder of a run refused before it started: delete it if this run made
        it, else empty it (it was empty, run_scenario checks)."""
        import shutil

        if created:
            shutil.rmtree(self.path, ignore_errors=True)
        else:
            for child in self.path.iterdir():
                shutil.rmtree(child) if child.is_dir() else child.unlink()

    def write_json(self, name: str, data: dict) -> Path:
        final = self.path / name
        tmp = final.with_suffix(final.suffix + ".tmp")
        tmp.write_text(json.dumps(_jsonable(data), indent=2) + "\n", encoding="utf-8")
        os.replace(tmp, final)
        return final
